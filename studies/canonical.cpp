#include "studies/canonical.h"

#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>
#include <system_error>
#include <variant>

#include <fmt/format.h>

#include "studies/scene_schema.h"

namespace fracmap::study {

namespace {

std::string value_json(const Value& v) {
  struct Visitor {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return format_double(d); }
    std::string operator()(const std::string& s) const { return json_quote(s); }
    std::string operator()(const std::vector<double>& a) const {
      std::string out = "[";
      for (std::size_t i = 0; i < a.size(); ++i) {
        if (i > 0) out += ',';
        out += format_double(a[i]);
      }
      return out + "]";
    }
  };
  return std::visit(Visitor{}, v);
}

// A JSON object with sorted keys; values are already JSON text.
std::string object_json(const std::map<std::string, std::string>& members) {
  std::string out = "{";
  bool first = true;
  for (const auto& [k, v] : members) {
    if (!first) out += ',';
    first = false;
    out += json_quote(k);
    out += ':';
    out += v;
  }
  return out + "}";
}

}  // namespace

std::string format_double(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("format_double: non-finite value");
  if (v == 0.0) return "0";  // folds -0
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  if (res.ec != std::errc{}) throw std::runtime_error("format_double: to_chars failed");
  return std::string(buf, res.ptr);
}

std::string json_quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          out += fmt::format("\\u{:04x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string canonical_json(const engine::Scene& scene, std::string_view fidelity) {
  std::map<std::string, std::string> top;
  std::map<std::string, std::map<std::string, std::string>> groups;
  std::vector<std::map<std::string, std::string>> prefractures(scene.prefractures.size());
  static const engine::Scene defaults;
  for (const FieldSpec& f : scene_fields()) {
    if (!f.identity) continue;
    if (f.identity_when_set && f.get(scene, 0) == f.get(defaults, 0)) continue;
    if (f.scope == FieldScope::prefracture) {
      for (std::size_t i = 0; i < scene.prefractures.size(); ++i) {
        prefractures[i][std::string(f.engine_path)] = value_json(f.get(scene, i));
      }
      continue;
    }
    const std::string path(f.engine_path);
    const auto dot = path.find('.');
    if (dot == std::string::npos) {
      top[path] = value_json(f.get(scene, 0));
    } else {
      groups[path.substr(0, dot)][path.substr(dot + 1)] = value_json(f.get(scene, 0));
    }
  }
  for (const auto& [name, members] : groups) top[name] = object_json(members);
  std::string list = "[";
  for (std::size_t i = 0; i < prefractures.size(); ++i) {
    if (i > 0) list += ',';
    list += object_json(prefractures[i]);
  }
  top["prefractures"] = list + "]";
  top["fidelity"] = json_quote(fidelity);
  return object_json(top);
}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string_view model_version() { return FRACMAP_MODEL_VERSION; }

std::string run_id(std::string_view canonical) {
  std::string text(model_version());
  text += '\n';
  text += canonical;
  return fmt::format("{:016x}", fnv1a64(text));
}

}  // namespace fracmap::study
