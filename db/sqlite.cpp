#include "db/sqlite.h"

#include <sqlite3.h>

#include <utility>

#include <fmt/format.h>

namespace fracmap::db {

Connection::Connection(const std::string& path, int flags) : path_(path) {
  int rc = sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw Error(fmt::format("cannot open database '{}': {}", path, msg));
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection Connection::open_immutable(const std::string& path) {
  // A URI names the file: '%', '?' and '#' are escaped, as is anything
  // outside printable ASCII.
  std::string uri = "file:";
  for (char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '%' || c == '?' || c == '#' || c < 0x21 || c > 0x7e) {
      uri += fmt::format("%{:02X}", static_cast<unsigned>(c));
    } else {
      uri += static_cast<char>(c);
    }
  }
  uri += "?immutable=1";
  Connection db(uri, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI);
  db.path_ = path;
  db.immutable_ = true;
  return db;
}

Connection::~Connection() {
  if (db_) sqlite3_close_v2(db_);
}

Connection::Connection(Connection&& other) noexcept
    : db_(std::exchange(other.db_, nullptr)), path_(std::move(other.path_)), immutable_(other.immutable_) {}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (db_) sqlite3_close_v2(db_);
    db_ = std::exchange(other.db_, nullptr);
    path_ = std::move(other.path_);
    immutable_ = other.immutable_;
  }
  return *this;
}

void Connection::fail(std::string_view context) const {
  int code = sqlite3_extended_errcode(db_);
  std::string msg = fmt::format("{}: {}: {}", path_, context, sqlite3_errmsg(db_));
  // A file that is not SQLite at all is an input problem, not a crash.
  if ((code & 0xff) == SQLITE_NOTADB) throw SchemaError(msg);
  throw Error(msg);
}

void Connection::exec(const std::string& sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
    std::string msg = err ? err : "unknown error";
    sqlite3_free(err);
    int code = sqlite3_extended_errcode(db_);
    std::string full = fmt::format("{}: {}", path_, msg);
    if ((code & 0xff) == SQLITE_NOTADB) throw SchemaError(full);
    throw Error(full);
  }
}

std::int64_t Connection::query_int(const std::string& sql) {
  Statement s(*this, sql);
  if (!s.step()) throw Error(fmt::format("{}: no row from '{}'", path_, sql));
  return s.column_int(0);
}

std::string Connection::query_text(const std::string& sql) {
  Statement s(*this, sql);
  if (!s.step()) throw Error(fmt::format("{}: no row from '{}'", path_, sql));
  return s.column_text(0);
}

Statement::Statement(const Connection& db, std::string_view sql) : db_(db.handle()) {
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
      SQLITE_OK) {
    db.fail(fmt::format("cannot prepare '{}'", sql));
  }
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

Statement::Statement(Statement&& other) noexcept
    : stmt_(std::exchange(other.stmt_, nullptr)), db_(std::exchange(other.db_, nullptr)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = std::exchange(other.stmt_, nullptr);
    db_ = std::exchange(other.db_, nullptr);
  }
  return *this;
}

namespace {
void check_bind(sqlite3* db, int rc, int index) {
  if (rc != SQLITE_OK) {
    throw Error(fmt::format("cannot bind parameter {}: {}", index, sqlite3_errmsg(db)));
  }
}
}  // namespace

Statement& Statement::bind(int index, double v) {
  check_bind(db_, sqlite3_bind_double(stmt_, index, v), index);
  return *this;
}

Statement& Statement::bind(int index, std::int64_t v) {
  check_bind(db_, sqlite3_bind_int64(stmt_, index, v), index);
  return *this;
}

Statement& Statement::bind(int index, std::string_view v) {
  check_bind(db_,
             sqlite3_bind_text64(stmt_, index, v.data(), v.size(), SQLITE_TRANSIENT,
                                 SQLITE_UTF8),
             index);
  return *this;
}

Statement& Statement::bind_blob(int index, std::span<const std::uint8_t> v) {
  // A zero-length blob must stay a blob, not NULL: SQLite needs a non-null pointer.
  static const std::uint8_t empty = 0;
  const void* data = v.empty() ? &empty : v.data();
  check_bind(db_, sqlite3_bind_blob64(stmt_, index, data, v.size(), SQLITE_TRANSIENT), index);
  return *this;
}

Statement& Statement::bind_null(int index) {
  check_bind(db_, sqlite3_bind_null(stmt_, index), index);
  return *this;
}

bool Statement::step() {
  int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  std::string msg = sqlite3_errmsg(db_);
  const char* sql = sqlite3_sql(stmt_);
  std::string full = fmt::format("{} (in '{}')", msg, sql ? sql : "");
  sqlite3_reset(stmt_);  // leave a cached statement reusable after a failure
  if ((rc & 0xff) == SQLITE_NOTADB) {
    const char* file = sqlite3_db_filename(db_, "main");
    throw SchemaError(fmt::format("'{}' is not a fracmap database: {}", file ? file : "", msg));
  }
  throw Error(full);
}

void Statement::run() {
  while (step()) {
  }
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int Statement::column_count() const { return sqlite3_column_count(stmt_); }

bool Statement::column_is_null(int col) const {
  return sqlite3_column_type(stmt_, col) == SQLITE_NULL;
}

std::int64_t Statement::column_int(int col) const { return sqlite3_column_int64(stmt_, col); }

double Statement::column_double(int col) const { return sqlite3_column_double(stmt_, col); }

std::string Statement::column_text(int col) const {
  const unsigned char* t = sqlite3_column_text(stmt_, col);
  if (!t) return {};
  auto n = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col));
  return std::string(reinterpret_cast<const char*>(t), n);
}

}  // namespace fracmap::db
