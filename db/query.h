#pragma once
// `fracmap query`: one SQL statement against the database, read-only by
// construction. Defence in depth: the connection is SQLITE_OPEN_READONLY
// with PRAGMA query_only=ON and an authorizer that denies every write,
// ATTACH/DETACH, transactions and any PRAGMA that is not a pure read; each
// statement must also pass sqlite3_stmt_readonly(). One statement per query.
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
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

// A column's number: its REAL or INTEGER value, else `fallback` (NULL, text, blob).
inline double value_number(const Value& v, double fallback = 0.0) {
  if (const auto* d = std::get_if<double>(&v)) return *d;
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return fallback;
}

struct QueryResult {
  std::vector<std::string> columns;
  std::vector<std::vector<Value>> rows;
};

// A query ran past its wall-time limit (QueryLimits::timeout_s): exit 1.
struct QueryTimeout : Error {
  using Error::Error;
};

// Opens path read-only with every guard installed, and SQLite's own length
// limit (kMaxValueBytes for any string, blob or row) so that randomblob(1e9)
// fails at once instead of filling memory. Throws NotFound, SchemaError or
// Error.
Connection open_guarded(const std::string& path);
inline constexpr int kMaxValueBytes = 256 << 20;

// Bounds of one query. 0: no bound.
struct QueryLimits {
  std::uint64_t max_rows = 0;  // rows delivered; the query stops after them
  double timeout_s = 0.0;      // s, wall time; past it the query is interrupted
};

// Receives a query's columns once, then its rows one at a time.
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void columns(const std::vector<std::string>& names) = 0;
  virtual void row(const std::vector<Value>& values) = 0;
};

struct QueryStats {
  std::uint64_t rows = 0;   // rows delivered
  bool truncated = false;   // stopped at max_rows with more to come
};

// Runs one read-only statement, streaming its rows to `sink`. Throws
// QueryError when it is refused or does not compile, QueryTimeout past the
// limit, Error when it fails while running (out of memory included).
QueryStats stream_query(Connection& guarded, std::string_view sql, const QueryLimits& limits, RowSink& sink);

// Runs one read-only statement and collects every row (no limits).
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

// A sink that writes each row as it comes (csv, json) or, for the aligned
// table, collects the rows and writes them at finish(). `write` gets each
// piece of text in order.
class FormattedSink : public RowSink {
 public:
  using Write = std::function<void(std::string_view text)>;
  FormattedSink(Format format, Write write) : format_(format), write_(std::move(write)) {}
  void columns(const std::vector<std::string>& names) override;
  void row(const std::vector<Value>& values) override;
  void finish();

 private:
  Format format_;
  Write write_;
  QueryResult table_;  // table format: the rows so far
  std::uint64_t rows_ = 0;
};

}  // namespace fracmap::db
