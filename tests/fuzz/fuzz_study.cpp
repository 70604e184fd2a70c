// libFuzzer target: the study file reader on arbitrary bytes. An InputError
// is the reader's documented answer to bad input; anything else (a crash, a
// sanitizer report, another exception) is a finding. Relative scene files
// resolve against $FRACMAP_FUZZ_BASE (run_fuzz.sh points it at a folder
// holding the scene files the seed studies name).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string_view>

#include "studies/study.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path base = [] {
    const char* b = std::getenv("FRACMAP_FUZZ_BASE");
    return std::filesystem::path(b != nullptr ? b : ".");
  }();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fracmap::study::load_study_text(text, "fuzz.toml", base);
  } catch (const fracmap::study::InputError&) {
  }
  return 0;
}
