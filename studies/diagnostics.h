#pragma once
// Located input errors. Loading collects every problem it finds, then throws
// one InputError carrying all of them; the CLI prints one per line, exit 2.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracmap::study {

struct Location {
  std::string file;
  std::uint32_t line = 0;    // 1-based; 0: the file as a whole
  std::uint32_t column = 0;  // 1-based
};

struct Diagnostic {
  Location where;
  std::string message;
  // "FILE:LINE:COL: message" (or "FILE: message" without a position).
  std::string str() const;
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(std::vector<Diagnostic> diagnostics);
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

}  // namespace fracmap::study
