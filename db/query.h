#pragma once
// `fracmap query`: one SQL statement against the database, read-only by
// construction. Defence in depth: the connection is SQLITE_OPEN_READONLY
// with PRAGMA query_only=ON and an authorizer that denies every write,
// ATTACH/DETACH, transactions and any PRAGMA that is not a pure read; each
// statement must also pass sqlite3_stmt_readonly(). One statement per query.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "db/sqlite.h"

namespace fracmap::db {

// Bad or refused SQL (would write, several statements, syntax): exit 2.
struct QueryError : Error {
  using Error::Error;
};

struct Blob {
  std::string bytes;
};
using Value = std::variant<std::monostate, std::int64_t, double, std::string, Blob>;

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<Value>> rows;
};

// Opens path read-only with every guard installed. Throws NotFound,
// SchemaError or Error.
Connection open_guarded(const std::string& path);

// Runs one read-only statement. Throws QueryError when it is refused or
// does not compile, Error when it fails while running.
QueryResult run_query(Connection& guarded, std::string_view sql);
QueryResult run_query(const std::string& path, std::string_view sql);

enum class Format { table, csv, json };

// Aligned columns with a header and a row count.
std::string format_table(const QueryResult& r);
// RFC 4180: header line, CRLF line ends, fields with a comma, quote, CR or
// LF quoted and quotes doubled. NULL is an empty field.
std::string format_csv(const QueryResult& r);
// A JSON array of objects, one per row; NULL as null, blobs as hex strings.
std::string format_json(const QueryResult& r);
std::string format_result(const QueryResult& r, Format f);

}  // namespace fracmap::db
