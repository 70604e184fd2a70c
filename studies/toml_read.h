#pragma once
// Internal to fracmap::study: reading TOML with locations. Parsing (a
// syntax error becomes a located diagnostic), the entries of a table in
// file order, a node's type, label and JSON, and the collector of located
// errors every reader reports to.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "studies/diagnostics.h"

namespace fracmap::study::detail {

class Diagnostics {
 public:
  void error(Location where, std::string message);
  bool empty() const { return list_.empty(); }
  std::size_t size() const { return list_.size(); }
  void throw_if_any() const;  // throws InputError sorted by file, line, column

 private:
  std::vector<Diagnostic> list_;
};

Location locate(std::string_view file, const toml::source_region& r);

// Parses TOML; a syntax error becomes a located diagnostic.
std::optional<toml::table> parse_toml(std::string_view text, std::string_view file,
                                      Diagnostics& d);

// The entries of a table in the order they appear in the file (toml++ keeps
// tables sorted by key).
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t);

std::string node_type_name(const toml::node& n);
std::string node_label(const toml::node& n);  // value as written: 30, "30 deg", true
std::string node_json(const toml::node& n);   // compact JSON of a scalar or inline table

}  // namespace fracmap::study::detail
