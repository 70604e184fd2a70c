#include "studies/cells.h"

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace fracmap::study {

std::string number_ranges(std::vector<std::size_t> numbers) {
  std::sort(numbers.begin(), numbers.end());
  numbers.erase(std::unique(numbers.begin(), numbers.end()), numbers.end());
  std::string out;
  for (std::size_t i = 0; i < numbers.size();) {
    std::size_t j = i;
    while (j + 1 < numbers.size() && numbers[j + 1] == numbers[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += j == i ? fmt::format("{}", numbers[i]) : fmt::format("{}-{}", numbers[i], numbers[j]);
    i = j + 1;
  }
  return out;
}

namespace {

// `reader` null: nothing stored.
Numbered number_with(Study& study, db::Reader* reader, const SeedRequest& request) {
  const db::StudyNumbering stored = reader ? reader->numbering(study.name) : db::StudyNumbering{};

  // The file's points grouped by cell, in file order.
  std::vector<std::vector<StudyPoint>> cells;
  for (StudyPoint& p : study.points) {
    if (p.cell >= cells.size()) cells.resize(p.cell + 1);
    cells[p.cell].push_back(std::move(p));
  }
  std::erase_if(cells, [](const auto& c) { return c.empty(); });
  std::vector<std::string> scenes;
  for (const auto& c : cells) scenes.push_back(c.front().canonical_json);
  const std::vector<std::optional<std::int64_t>> cell_numbers =
      reader ? reader->cells_of_scenes(study.name, scenes)
             : std::vector<std::optional<std::int64_t>>(scenes.size());

  // Cell numbers: stored, else the next never given.
  std::int64_t next_cell = stored.next_cell;
  std::map<std::int64_t, std::size_t> by_number;  // stored cell -> position in `cells`
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::int64_t n = cell_numbers[c] ? *cell_numbers[c] : next_cell++;
    by_number[n] = c;
    for (StudyPoint& p : cells[c]) p.cell = static_cast<std::size_t>(n);
  }

  // Stored seeds of these cells that the file does not list.
  for (const db::StoredPoint& sp : stored.points) {
    auto it = by_number.find(sp.cell);
    if (it == by_number.end()) continue;  // the cell left the study
    auto& cell = cells[it->second];
    const bool listed = std::any_of(cell.begin(), cell.end(),
                                    [&](const StudyPoint& p) { return p.run_id == sp.run_id; });
    if (listed) continue;
    StudyPoint p = with_seed(cell.front(), static_cast<std::uint64_t>(sp.seed), study.fidelity);
    // A stored run the scene no longer gives (another model version) stays
    // in the database but leaves the study.
    if (p.run_id == sp.run_id) cell.push_back(std::move(p));
  }

  std::int64_t next_point = stored.next_point;
  auto give_number = [&](StudyPoint& p) {
    auto it = stored.point_of_run.find(p.run_id);
    p.index = static_cast<std::size_t>(it != stored.point_of_run.end() ? it->second : next_point++);
  };
  for (auto& cell : cells) {
    std::stable_sort(cell.begin(), cell.end(),
                     [](const StudyPoint& a, const StudyPoint& b) { return a.seed < b.seed; });
    for (StudyPoint& p : cell) give_number(p);
  }

  // The request's selection, checked against the numbers the study has now.
  std::map<std::size_t, std::size_t> cell_of_point;  // point number -> position in `cells`
  for (std::size_t c = 0; c < cells.size(); ++c) {
    for (const StudyPoint& p : cells[c]) cell_of_point[p.index] = c;
  }
  std::set<std::size_t> selected_cells;
  for (std::size_t n : request.points) {
    auto it = cell_of_point.find(n);
    if (it == cell_of_point.end()) {
      std::vector<std::size_t> have;
      for (const auto& [k, c] : cell_of_point) have.push_back(k);
      throw std::invalid_argument(fmt::format(
          "--points {}: study {} has no point {}; its points are {} (the report and `fracmap query "
          "\"SELECT point, cell, seed FROM interaction_map WHERE study = '{}'\"` list them)",
          n, study.name, n, number_ranges(have), study.name));
    }
    selected_cells.insert(it->second);
  }

  Numbered out;
  out.selection = request.points;
  auto wanted = [&](std::size_t c) {
    if (!request.points.empty() && !selected_cells.count(c)) return cells[c].size();
    return std::max(request.at_least, cells[c].size() + request.add);
  };
  std::size_t total = 0;
  for (std::size_t c = 0; c < cells.size(); ++c) total += wanted(c);
  if (total > kMaxStudyRuns) {
    throw std::invalid_argument(fmt::format(
        "--seeds / --add-seeds: study {} would have {} runs, more than the {} a study may have",
        study.name, total, kMaxStudyRuns));
  }
  for (std::size_t c = 0; c < cells.size(); ++c) {
    auto& cell = cells[c];
    const std::size_t want = wanted(c);
    std::uint64_t seed = 0;
    for (const StudyPoint& p : cell) seed = std::max(seed, p.seed);
    while (cell.size() < want) {
      StudyPoint p = with_seed(cell.front(), ++seed, study.fidelity);
      give_number(p);
      if (!request.points.empty()) out.selection.push_back(p.index);
      cell.push_back(std::move(p));
      ++out.added_seeds;
    }
  }

  study.points.clear();
  std::set<std::uint64_t> seeds(study.seeds.begin(), study.seeds.end());
  for (auto& cell : cells) {
    for (StudyPoint& p : cell) {
      if (seeds.insert(p.seed).second) study.seeds.push_back(p.seed);
      study.points.push_back(std::move(p));
    }
  }
  std::sort(study.points.begin(), study.points.end(),
            [](const StudyPoint& a, const StudyPoint& b) { return a.index < b.index; });
  return out;
}

}  // namespace

Numbered number_study(Study& study, db::Reader& reader, const SeedRequest& request) {
  return number_with(study, &reader, request);
}

Numbered number_study(Study& study, const SeedRequest& request) {
  return number_with(study, nullptr, request);
}

}  // namespace fracmap::study
