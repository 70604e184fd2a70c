#include "studies/scene_file.h"

#include <fstream>
#include <sstream>

#include "studies/scene_layers.h"

namespace fracmap::study {

namespace {

std::string read_text(const std::filesystem::path& file) {
  std::error_code ec;
  std::ifstream in(file, std::ios::binary);
  if (!std::filesystem::is_regular_file(file, ec) || !in) throw InputError({Diagnostic{Location{file.string(), 0, 0}, "cannot open file"}});
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

engine::Scene load_scene_text(std::string_view text, std::string_view file_name,
                              std::string_view fidelity) {
  detail::Diagnostics d;
  auto root = detail::parse_toml(text, file_name, d);
  d.throw_if_any();
  detail::SceneSource src;
  src.file = file_name;
  src.name = std::filesystem::path(file_name).stem().string();
  detail::parse_scene_table(*root, file_name, src, d);
  d.throw_if_any();
  std::string_view fid = !fidelity.empty()         ? fidelity
                         : !src.fidelity.empty()   ? std::string_view(src.fidelity)
                                                   : kDefaultFidelity;
  const Fidelity* f = find_fidelity(fid);
  if (f == nullptr) {
    throw InputError({Diagnostic{Location{std::string(file_name), 0, 0},
                                 "unknown fidelity \"" + std::string(fid) + "\""}});
  }
  engine::Scene s = detail::resolve_scene(src, *f, {}, d);
  d.throw_if_any();
  return s;
}

engine::Scene load_scene_file(const std::filesystem::path& file, std::string_view fidelity) {
  return load_scene_text(read_text(file), file.string(), fidelity);
}

}  // namespace fracmap::study
