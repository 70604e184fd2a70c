#pragma once
// Maps database errors onto the command's exit codes: a missing file, a file
// that is not (or too new for) fracmap, and refused SQL are input errors (2);
// anything else from SQLite stays a runtime failure (1).
#include <utility>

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

}  // namespace fracmap::cli
