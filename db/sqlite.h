#pragma once
// Small RAII wrappers over the SQLite C API, and the errors of the db module.
// Only db/ sources and tests use this header; the rest of fracmap sees the
// writer, reader and query interfaces.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

struct sqlite3;
struct sqlite3_stmt;

namespace fracmap::db {

// Any SQLite failure (I/O, constraint, busy...). Runtime failure: exit 1.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// The file is missing (readers never create it). Input error: exit 2.
struct NotFound : Error {
  using Error::Error;
};
// The file is not a fracmap database, or is newer than this binary. Exit 2.
struct SchemaError : Error {
  using Error::Error;
};

class Connection {
 public:
  // flags: SQLITE_OPEN_* bits. Throws Error (or NotFound / SchemaError).
  Connection(const std::string& path, int flags);
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // Opens path read-only and immutable (SQLite's immutable=1: no locks, no
  // -shm, the file taken as unchanging). For a database in a folder this
  // process cannot write, whose write-ahead log is empty or gone.
  static Connection open_immutable(const std::string& path);

  sqlite3* handle() const { return db_; }
  const std::string& path() const { return path_; }
  bool immutable() const { return immutable_; }
  // Runs one or more statements that return no rows of interest.
  void exec(const std::string& sql);
  // First column of the first row of a single-row query, as an integer.
  std::int64_t query_int(const std::string& sql);
  std::string query_text(const std::string& sql);
  // The connection's last error message, prefixed with context.
  [[noreturn]] void fail(std::string_view context) const;

 private:
  sqlite3* db_ = nullptr;
  std::string path_;
  bool immutable_ = false;
};

class Statement {
 public:
  Statement() = default;
  // Prepares exactly the first statement of sql.
  Statement(const Connection& db, std::string_view sql);
  ~Statement();
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binding is 1-based, as in SQLite.
  Statement& bind(int index, double v);
  Statement& bind(int index, std::int64_t v);
  Statement& bind(int index, int v) { return bind(index, std::int64_t{v}); }
  Statement& bind(int index, std::string_view v);
  Statement& bind(int index, const char* v) { return bind(index, std::string_view{v}); }
  Statement& bind(int index, const std::string& v) { return bind(index, std::string_view{v}); }
  Statement& bind_blob(int index, std::span<const std::uint8_t> v);
  Statement& bind_null(int index);

  // true: a row is ready; false: done. Throws Error on failure.
  bool step();
  // Steps a statement that returns no rows, then resets it for reuse.
  void run();
  void reset();

  int column_count() const;
  bool column_is_null(int col) const;
  std::int64_t column_int(int col) const;
  double column_double(int col) const;
  std::string column_text(int col) const;

  sqlite3_stmt* handle() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  sqlite3* db_ = nullptr;
};

// RFC 3339 UTC timestamp with milliseconds, as stored in the *_utc columns.
inline constexpr const char* kSqlNowUtc = "strftime('%Y-%m-%dT%H:%M:%fZ','now')";

}  // namespace fracmap::db
