// The study's axes: [axes] (lists and ranges), [[linked]] axes that move
// several fields together, and [[points]] / [[exclude]].
#include "studies/study_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include <fmt/format.h>

#include "studies/canonical.h"

namespace fracmap::study::detail {

void StudyReader::read_range_axis(const Entry& e, const toml::table& spec) {
  const Location at = locate(file_, spec.source());
  const Location kat = locate(file_, e.key->source());
  auto match = detail::resolve_key(e.name, true, kat, d_);
  std::optional<std::string> kind;
  const toml::array* args = nullptr;
  for (const auto& [k, v] : detail::in_file_order(spec)) {
    const std::string_view key = k->str();
    if (key != "linspace" && key != "logspace") {
      constexpr std::array<std::string_view, 2> valid{"linspace", "logspace"};
      d_.error(locate(file_, k->source()), unknown_message("range", key, valid));
      return;
    }
    if (kind) {
      d_.error(locate(file_, k->source()), "a range takes one of linspace or logspace");
      return;
    }
    kind = std::string(key);
    args = v->as_array();
    if (args == nullptr || args->size() != 3) {
      d_.error(locate(file_, v->source()),
               fmt::format("{} expects [start, stop, count]", key));
      return;
    }
  }
  if (!kind) {
    d_.error(at, fmt::format("axis '{}' is a table: expected {{linspace = [start, stop, count]}} "
                             "or {{logspace = [...]}}",
                             e.name));
    return;
  }
  auto number = [&](const toml::node& n) -> std::optional<double> {
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    if (n.is_floating_point() && std::isfinite(n.as_floating_point()->get())) {
      return n.as_floating_point()->get();
    }
    d_.error(locate(file_, n.source()),
             fmt::format("{} bounds must be finite numbers, got {}", *kind, node_type_name(n)));
    return std::nullopt;
  };
  auto start = number((*args)[0]);
  auto stop = number((*args)[1]);
  const toml::node& count_node = (*args)[2];
  const toml::value<std::int64_t>* count_value = count_node.as_integer();
  std::optional<std::int64_t> count;
  if (count_value == nullptr || count_value->get() < 1 || count_value->get() > kMaxRangeCount) {
    d_.error(locate(file_, count_node.source()),
             fmt::format("{} count must be an integer from 1 to {}", *kind, kMaxRangeCount));
  } else {
    count = count_value->get();
  }
  if (!match || !start || !stop || !count) return;
  if (match->ref.field->kind != ValueKind::number) {
    d_.error(kat, fmt::format("'{}' is not a number field; ranges need one", e.name));
    return;
  }
  Axis axis{e.name, kat, {}};
  const auto n = static_cast<std::size_t>(*count);
  for (std::size_t i = 0; i < n; ++i) {
    // Endpoints exact; interior points from the start.
    const double u = n == 1 ? *start
                     : i + 1 == n
                         ? *stop
                         : *start + (*stop - *start) * static_cast<double>(i) /
                                        static_cast<double>(n - 1);
    const double x = *kind == "logspace" ? std::pow(10.0, u) : u;
    toml::value<double> node(x);
    auto value = detail::convert_value(node, *match, nullptr, e.name, file_, d_, &at);
    if (!value) return;
    AxisEntry entry;
    entry.shown = {e.name, format_double(x), format_double(x)};
    entry.at = at;
    entry.layer.sets.push_back(Assignment{match->ref, std::move(*value), at, e.name});
    axis.entries.push_back(std::move(entry));
  }
  parts_.axes.push_back(std::move(axis));
}

void StudyReader::read_axis(const Entry& e) {
  const Location kat = locate(file_, e.key->source());
  if (const toml::table* spec = e.node->as_table()) {
    read_range_axis(e, *spec);
    return;
  }
  const toml::array* arr = e.node->as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, e.node->source()),
             fmt::format("axis '{}' must be an array of values, an array of tables (linked keys) "
                         "or {{linspace = [start, stop, count]}}",
                         e.name));
    return;
  }
  if (arr->empty()) {
    d_.error(locate(file_, e.node->source()), fmt::format("axis '{}' has no values", e.name));
    return;
  }
  const bool tables = arr->get(0)->is_table();
  Axis axis{e.name, kat, {}};
  std::optional<KeyMatch> match;
  if (!tables) {
    match = detail::resolve_key(e.name, true, kat, d_);
    if (!match) return;
  }
  const UnitSpelling* unit = tables ? group_unit(e.name) : nullptr;
  std::vector<std::string> first_keys;
  std::map<std::vector<std::pair<std::string, Value>>, std::size_t> seen_values;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const toml::node& v = *arr->get(i);
    const Location vat = locate(file_, v.source());
    if (v.is_table() != tables) {
      d_.error(vat, fmt::format("axis '{}' mixes tables and plain values", e.name));
      continue;
    }
    AxisEntry entry;
    entry.at = vat;
    entry.shown = {e.name, node_label(v), node_json(v)};
    if (tables) {
      const std::size_t before = d_.size();
      read_table(*v.as_table(), unit, e.name, false, entry.layer, nullptr);
      if (d_.size() != before) continue;
      std::vector<std::string> keys;
      for (const Assignment& a : entry.layer.sets) keys.push_back(a.ref.path());
      std::sort(keys.begin(), keys.end());
      if (i == 0 || first_keys.empty()) {
        first_keys = keys;
      } else if (keys != first_keys) {
        auto join = [](const std::vector<std::string>& ks) {
          std::string s;
          for (const auto& k : ks) s += (s.empty() ? "" : ", ") + k;
          return s;
        };
        d_.error(vat, fmt::format("mismatched linked axis '{}': this entry sets {{{}}} but the "
                                  "first sets {{{}}}",
                                  e.name, join(keys), join(first_keys)));
        continue;
      }
    } else {
      auto value = detail::convert_value(v, *match, nullptr, e.name, file_, d_);
      if (!value) continue;
      entry.layer.sets.push_back(Assignment{match->ref, std::move(*value), vat, e.name});
    }
    // Two entries that set the same values would give the same run twice.
    // Looked up in an ordered index, so 10^5 values cost n log n, not n^2.
    std::vector<std::pair<std::string, Value>> key;
    for (const Assignment& a : entry.layer.sets) key.emplace_back(a.ref.path(), a.value);
    auto [it, fresh] = seen_values.emplace(std::move(key), axis.entries.size());
    if (!fresh) {
      const AxisEntry& other = axis.entries[it->second];
      d_.error(vat, fmt::format("axis '{}': duplicate value {} (also at {}:{})", e.name,
                                entry.shown.label, other.at.line, other.at.column));
      continue;
    }
    axis.entries.push_back(std::move(entry));
  }
  parts_.axes.push_back(std::move(axis));
}

void StudyReader::read_axes(const toml::node& node) {
  const toml::table* t = node.as_table();
  if (t == nullptr) {
    d_.error(locate(file_, node.source()), "'axes' must be a table: write [axes]");
    return;
  }
  std::vector<Entry> entries;
  flatten(*t, "", entries);
  for (const Entry& e : entries) read_axis(e);
}

void StudyReader::read_linked(const toml::node& node) {
  const toml::array* arr = node.as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, node.source()), "'linked' must be an array of tables: write [[linked]]");
    return;
  }
  for (const toml::node& item : *arr) {
    const toml::table* t = item.as_table();
    const Location at = locate(file_, item.source());
    if (t == nullptr) {
      d_.error(at, "[[linked]] entries must be tables");
      continue;
    }
    std::string name;
    const toml::array* keys = nullptr;
    const toml::array* rows = nullptr;
    bool ok = true;
    for (const auto& [k, v] : detail::in_file_order(*t)) {
      const std::string_view key = k->str();
      const Location vat = locate(file_, v->source());
      if (key == "name") {
        if (!v->is_string()) {
          d_.error(vat, fmt::format("'name' expects a string, got {}", node_type_name(*v)));
          ok = false;
        } else {
          name = v->as_string()->get();
        }
      } else if (key == "keys") {
        keys = v->as_array();
        if (keys == nullptr || keys->empty()) {
          d_.error(vat, "'keys' expects a non-empty array of key names");
          ok = false;
        }
      } else if (key == "values") {
        rows = v->as_array();
        if (rows == nullptr || rows->empty()) {
          d_.error(vat, "'values' expects a non-empty array of rows, e.g. [[13, 3], [10, 3]]");
          ok = false;
        }
      } else {
        constexpr std::array<std::string_view, 3> valid{"name", "keys", "values"};
        d_.error(locate(file_, k->source()), unknown_message("key", key, valid, " in [[linked]]"));
        ok = false;
      }
    }
    if (ok && keys == nullptr) {
      d_.error(at, "[[linked]] needs 'keys'");
      ok = false;
    }
    if (ok && rows == nullptr) {
      d_.error(at, "[[linked]] needs 'values'");
      ok = false;
    }
    if (!ok) continue;
    std::vector<std::optional<KeyMatch>> matches;
    std::vector<std::string> written;
    std::set<std::string> paths;
    for (const toml::node& kn : *keys) {
      const Location kat = locate(file_, kn.source());
      if (!kn.is_string()) {
        d_.error(kat, fmt::format("'keys' entries are key names, got {}", node_type_name(kn)));
        ok = false;
        continue;
      }
      written.push_back(kn.as_string()->get());
      auto m = detail::resolve_key(written.back(), true, kat, d_);
      if (m && !paths.insert(m->ref.path()).second) {
        d_.error(kat, fmt::format("'{}' is listed twice in this linked axis", written.back()));
        ok = false;
      }
      if (!m) ok = false;
      matches.push_back(m);
    }
    if (!ok) continue;
    if (name.empty()) {
      for (const auto& w : written) name += (name.empty() ? "" : "+") + w;
    }
    Axis axis{name, at, {}};
    for (const toml::node& row : *rows) {
      const Location rat = locate(file_, row.source());
      const toml::array* cells = row.as_array();
      if (cells == nullptr) {
        d_.error(rat, fmt::format("linked axis '{}': each row is an array of {} values", name,
                                  matches.size()));
        continue;
      }
      if (cells->size() != matches.size()) {
        d_.error(rat, fmt::format("mismatched linked axis '{}': row has {} values but keys has {}",
                                  name, cells->size(), matches.size()));
        continue;
      }
      AxisEntry entry;
      entry.at = rat;
      std::string label;
      std::string json = "{";
      bool row_ok = true;
      for (std::size_t j = 0; j < cells->size(); ++j) {
        const toml::node& cell = *cells->get(j);
        auto value = detail::convert_value(cell, *matches[j], nullptr, written[j], file_, d_);
        if (!value) {
          row_ok = false;
          continue;
        }
        entry.layer.sets.push_back(
            Assignment{matches[j]->ref, std::move(*value), locate(file_, cell.source()), written[j]});
        label += fmt::format("{}{}={}", label.empty() ? "" : " ", written[j], node_label(cell));
        json += fmt::format("{}{}:{}", j == 0 ? "" : ",", json_quote(written[j]), node_json(cell));
      }
      if (!row_ok) continue;
      entry.shown = {name, label, json + "}"};
      axis.entries.push_back(std::move(entry));
    }
    parts_.axes.push_back(std::move(axis));
  }
}

void StudyReader::read_points(const toml::node& node, std::string_view what,
                              std::vector<PointSpec>& out) {
  const toml::array* arr = node.as_array();
  if (arr == nullptr) {
    d_.error(locate(file_, node.source()),
             fmt::format("'{}' must be an array of tables: write [[{}]]", what, what));
    return;
  }
  for (const toml::node& item : *arr) {
    PointSpec p;
    p.at = locate(file_, item.source());
    const toml::table* t = item.as_table();
    if (t == nullptr) {
      d_.error(p.at, fmt::format("[[{}]] entries must be tables", what));
      continue;
    }
    if (t->empty()) {
      d_.error(p.at, fmt::format("[[{}]] entry sets no keys", what));
      continue;
    }
    read_table(*t, nullptr, "", true, p.layer, &p.shown);
    out.push_back(std::move(p));
  }
}

}  // namespace fracmap::study::detail
