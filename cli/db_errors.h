#pragma once
// Maps database errors onto the command's exit codes: a missing file, a file
// that is not (or too new for) fracmap, and refused SQL are input errors (2);
// anything else from SQLite stays a runtime failure (1).
#include <cstdio>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "cli/commands.h"
#include "db/query.h"
#include "db/sqlite.h"

namespace fracmap::cli {

template <class F>
void with_db_errors(F&& body) {
  try {
    std::forward<F>(body)();
  } catch (const db::NotFound& e) {
    throw UsageError(e.what());
  } catch (const db::SchemaError& e) {
    throw UsageError(e.what());
  } catch (const db::QueryError& e) {
    throw UsageError(e.what());
  }
}

// Said once on stderr when a database was opened immutable (its folder is
// read-only): the reading is right only if nothing writes the file meanwhile.
inline void note_immutable(const std::string& path) {
  const std::string note = fmt::format(
      "fracmap: note: the folder of '{}' is read-only; the database is read as immutable (no other "
      "process may be writing it)\n",
      path);
  std::fwrite(note.data(), 1, note.size(), stderr);
}

}  // namespace fracmap::cli
