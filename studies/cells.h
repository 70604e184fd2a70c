#pragma once
// Cells and stable point numbers (docs/decisions/0019). A cell is a point of
// a study without its seed. The database numbers points and cells once and
// for good: a run keeps its point number, and a cell its number, whatever
// seeds or cells are added later, so `--points` and SQL keyed on a point
// never change meaning.
#include <cstddef>
#include <vector>

#include "db/reader.h"
#include "studies/study.h"

namespace fracmap::study {

// Seeds to add on top of the file's (`fracmap run --seeds N`, `--add-seeds K`).
struct SeedRequest {
  std::size_t at_least = 0;         // every selected cell gets at least this many seeds
  std::size_t add = 0;              // every selected cell gets this many more
  std::vector<std::size_t> points;  // select the cells of these points; empty: every cell
};

// What numbering decided: the runs to run.
struct Numbered {
  std::vector<std::size_t> selection;  // point numbers to run; empty: all
  std::size_t added_seeds = 0;         // points added by the request
};

// Gives `study` the database's numbering. Points of its cells that the file
// no longer lists (seeds added by an earlier request) join it, the request's
// seeds are added (each cell's next integers above its largest seed), and
// every point and cell gets its stored number or the next never given, in
// the study's order. study.points ends sorted by number. Throws
// std::invalid_argument when `request.points` names a number the study
// does not have.
Numbered number_study(Study& study, db::Reader& reader, const SeedRequest& request);
// As a database that has never seen the study numbers it (`slurm submit
// --dry-run` before the main database exists).
Numbered number_study(Study& study, const SeedRequest& request);

// "0-3, 8, 10-11": numbers written as ranges.
std::string number_ranges(std::vector<std::size_t> numbers);

}  // namespace fracmap::study
