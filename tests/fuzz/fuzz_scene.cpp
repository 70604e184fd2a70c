// libFuzzer target: the scene file reader on arbitrary bytes. An InputError
// is the reader's documented answer to bad input; anything else (a crash, a
// sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "studies/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)fracmap::study::load_scene_text(text, "fuzz.toml");
  } catch (const fracmap::study::InputError&) {
  }
  return 0;
}
