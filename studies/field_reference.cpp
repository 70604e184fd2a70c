#include "studies/field_reference.h"

#include <cmath>
#include <set>

#include <fmt/format.h>

#include "studies/toml_read.h"
#include "studies/presets.h"
#include "field_records.h"  // generated: kFieldRecordFiles

namespace fracmap::study {

FieldReference parse_field_reference(std::string_view text, std::string_view file) {
  detail::Diagnostics d;
  FieldReference out;
  out.file = file;
  auto root = detail::parse_toml(text, file, d);
  if (!root) d.throw_if_any();
  const Location whole{std::string(file), 0, 0};
  // Each table's keys: known ones read, others refused (a misspelt key is
  // not silently a missing figure).
  auto table = [&](const char* name, const std::set<std::string>& known) -> const toml::table* {
    const toml::node* n = root->get(name);
    if (n == nullptr || !n->is_table()) {
      d.error(whole, fmt::format("missing table [{}]", name));
      return nullptr;
    }
    for (const auto& [k, v] : *n->as_table()) {
      if (!known.count(std::string(k.str()))) {
        d.error(detail::locate(file, v.source()),
                fmt::format("unknown key '{}' in [{}] (known: {})", k.str(), name,
                            fmt::join(known, ", ")));
      }
    }
    return n->as_table();
  };
  auto text_of = [&](const toml::table* t, const char* table_name, const char* key, bool required) {
    if (t == nullptr) return std::string();
    const toml::node* n = t->get(key);
    if (n == nullptr) {
      if (required) d.error(whole, fmt::format("[{}] {} is missing (a string)", table_name, key));
      return std::string();
    }
    if (!n->is_string() || n->as_string()->get().empty()) {
      d.error(detail::locate(file, n->source()), fmt::format("[{}] {} must be a non-empty string", table_name, key));
      return std::string();
    }
    return n->as_string()->get();
  };
  auto number_of = [&](const toml::table* t, const char* key, bool integer) {
    if (t == nullptr) return 0.0;
    const toml::node* n = t->get(key);
    if (n == nullptr) {
      d.error(whole, fmt::format("[record] {} is missing ({})", key, integer ? "an integer" : "a number"));
      return 0.0;
    }
    std::optional<double> v;
    if (n->is_integer()) v = static_cast<double>(n->as_integer()->get());
    if (n->is_floating_point() && !integer) v = n->as_floating_point()->get();
    if (!v || !std::isfinite(*v)) {
      d.error(detail::locate(file, n->source()),
              fmt::format("[record] {} must be {}", key, integer ? "an integer" : "a finite number"));
      return 0.0;
    }
    return *v;
  };
  const toml::table* source = table("source", {"reference", "note", "scene"});
  const toml::table* record = table("record", {"events_located", "events_upper_layer", "events_lower_layer",
                                               "mw_min", "mw_max", "treating_pressure_max_MPa",
                                               "injection_hours", "fault_leakage"});
  out.reference = text_of(source, "source", "reference", true);
  out.note = text_of(source, "source", "note", false);
  out.scene = text_of(source, "source", "scene", true);
  if (!out.scene.empty() && find_preset(out.scene) == nullptr) {
    d.error(detail::locate(file, source->get("scene")->source()),
            fmt::format("[source] scene '{}' is not a preset", out.scene));
  }
  auto count = [&](const char* key) {
    const double v = number_of(record, key, true);
    if (v < 0.0) d.error(whole, fmt::format("[record] {} must be at least 0", key));
    return static_cast<std::int64_t>(v);
  };
  out.events_located = count("events_located");
  out.events_upper_layer = count("events_upper_layer");
  out.events_lower_layer = count("events_lower_layer");
  out.mw_min = number_of(record, "mw_min", false);
  out.mw_max = number_of(record, "mw_max", false);
  out.treating_pressure_max_Pa = 1e6 * number_of(record, "treating_pressure_max_MPa", false);
  out.injection_s = 3600.0 * number_of(record, "injection_hours", false);
  out.fault_leakage = text_of(record, "record", "fault_leakage", false);
  if (record != nullptr && out.mw_min > out.mw_max) {
    d.error(whole, fmt::format("[record] mw_min {} is above mw_max {}", out.mw_min, out.mw_max));
  }
  d.throw_if_any();
  return out;
}

const std::vector<FieldReference>& field_references() {
  static const std::vector<FieldReference> list = [] {
    std::vector<FieldReference> v;
    for (const FieldRecordFile& f : kFieldRecordFiles) v.push_back(parse_field_reference(f.text, f.file));
    return v;
  }();
  return list;
}

const FieldReference* find_field_reference(std::string_view preset) {
  for (const FieldReference& r : field_references()) {
    if (r.scene == preset) return &r;
  }
  return nullptr;
}

std::string scene_preset_of(std::string_view text) {
  detail::Diagnostics ignored;  // text that does not parse names no preset
  const std::optional<toml::table> parsed = detail::parse_toml(text, "study", ignored);
  if (!parsed) return {};
  const toml::table& root = *parsed;
  if (const toml::node* s = root.at_path("study.scene").node(); s != nullptr && s->is_string()) {
    const std::string ref = s->as_string()->get();
    return find_preset(ref) != nullptr ? ref : std::string();
  }
  if (const toml::node* p = root.get("preset"); p != nullptr && p->is_string()) {
    const std::string ref = p->as_string()->get();
    return find_preset(ref) != nullptr ? ref : std::string();
  }
  return {};
}

bool names_scene_file(std::string_view text) {
  detail::Diagnostics ignored;
  const std::optional<toml::table> parsed = detail::parse_toml(text, "study", ignored);
  if (!parsed) return false;
  const toml::node* s = parsed->at_path("study.scene").node();
  return s != nullptr && s->is_string() && find_preset(s->as_string()->get()) == nullptr;
}

bool is_field_preset(std::string_view preset) {
  const Preset* p = find_preset(preset);
  return p != nullptr && p->material == "field";
}

}  // namespace fracmap::study
