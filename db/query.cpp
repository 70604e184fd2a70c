#include "db/query.h"

#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "db/json_text.h"
#include "db/schema.h"

namespace fracmap::db {

namespace {

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) ==
                  std::tolower(static_cast<unsigned char>(y));
         });
}

template <std::size_t N>
bool one_of(std::string_view name, const std::array<std::string_view, N>& list) {
  return std::any_of(list.begin(), list.end(), [&](std::string_view n) { return iequals(n, name); });
}

// PRAGMAs that only report, whatever their argument (a table name, a limit).
constexpr std::array<std::string_view, 16> kReportPragmas = {
    "table_info",        "table_xinfo",   "table_list",    "index_list",
    "index_info",        "index_xinfo",   "foreign_key_list", "foreign_key_check",
    "integrity_check",   "quick_check",   "database_list", "collation_list",
    "function_list",     "module_list",   "pragma_list",   "compile_options"};
// PRAGMAs that read a setting without an argument and would change it with one.
// (Not journal_mode: even a bare read may switch modes, and
// sqlite3_stmt_readonly() reports it as a write.)
constexpr std::array<std::string_view, 14> kSettingPragmas = {
    "application_id", "user_version",   "schema_version", "page_size",   "page_count",
    "freelist_count", "encoding",       "data_version",   "auto_vacuum", "foreign_keys",
    "query_only",     "synchronous",    "cache_size",     "max_page_count"};

// Functions refused even in a read: load_extension loads code (and is off
// anyway), fts3_tokenizer returns or takes a raw pointer.
constexpr std::array<std::string_view, 2> kDeniedFunctions = {"load_extension", "fts3_tokenizer"};

// Why the authorizer refused the statement being prepared on this thread.
thread_local std::string denial;
thread_local bool denial_internal = false;  // denial is about an sqlite_* table

std::string_view opt(const char* s) { return s ? std::string_view{s} : std::string_view{}; }

std::string_view action_name(int action) {
  switch (action) {
    case SQLITE_CREATE_INDEX: return "CREATE INDEX";
    case SQLITE_CREATE_TABLE: return "CREATE TABLE";
    case SQLITE_CREATE_TEMP_INDEX: return "CREATE TEMP INDEX";
    case SQLITE_CREATE_TEMP_TABLE: return "CREATE TEMP TABLE";
    case SQLITE_CREATE_TEMP_TRIGGER: return "CREATE TEMP TRIGGER";
    case SQLITE_CREATE_TEMP_VIEW: return "CREATE TEMP VIEW";
    case SQLITE_CREATE_TRIGGER: return "CREATE TRIGGER";
    case SQLITE_CREATE_VIEW: return "CREATE VIEW";
    case SQLITE_CREATE_VTABLE: return "CREATE VIRTUAL TABLE";
    case SQLITE_DROP_INDEX: return "DROP INDEX";
    case SQLITE_DROP_TABLE: return "DROP TABLE";
    case SQLITE_DROP_TEMP_INDEX: return "DROP TEMP INDEX";
    case SQLITE_DROP_TEMP_TABLE: return "DROP TEMP TABLE";
    case SQLITE_DROP_TEMP_TRIGGER: return "DROP TEMP TRIGGER";
    case SQLITE_DROP_TEMP_VIEW: return "DROP TEMP VIEW";
    case SQLITE_DROP_TRIGGER: return "DROP TRIGGER";
    case SQLITE_DROP_VIEW: return "DROP VIEW";
    case SQLITE_DROP_VTABLE: return "DROP VIRTUAL TABLE";
    case SQLITE_INSERT: return "INSERT into";
    case SQLITE_UPDATE: return "UPDATE of";
    case SQLITE_DELETE: return "DELETE from";
    case SQLITE_ATTACH: return "ATTACH";
    case SQLITE_DETACH: return "DETACH";
    case SQLITE_ALTER_TABLE: return "ALTER TABLE";
    case SQLITE_REINDEX: return "REINDEX";
    case SQLITE_ANALYZE: return "ANALYZE";
    case SQLITE_TRANSACTION: return "transaction control";
    case SQLITE_SAVEPOINT: return "SAVEPOINT";
    default: return "a write";
  }
}

int authorize(void*, int action, const char* a1, const char* a2, const char* a3, const char*) {
  switch (action) {
    case SQLITE_FUNCTION:
      // Functions that load code or hand out a pointer stay off.
      if (one_of(opt(a2), kDeniedFunctions)) {
        if (denial.empty()) denial = fmt::format("the function {}()", opt(a2));
        return SQLITE_DENY;
      }
      return SQLITE_OK;
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_UPDATE:
      // A table-valued function (json_each, pragma_table_info) makes its
      // eponymous virtual table on first use, and SQLite asks for sqlite_master's
      // columns as it does; nothing is written. A real UPDATE of the schema is
      // still refused: defensive mode, sqlite3_stmt_readonly, the read-only
      // open and query_only each stop it.
      if (opt(a1) == "sqlite_master" && opt(a3) == "main") return SQLITE_OK;
      break;
    case SQLITE_PRAGMA:
      if (one_of(opt(a1), kReportPragmas)) return SQLITE_OK;
      if (one_of(opt(a1), kSettingPragmas) && a2 == nullptr) return SQLITE_OK;
      break;
    default:
      break;  // every write, schema change, ATTACH/DETACH, transaction, ...
  }
  // Name the user's statement, not SQLite's own bookkeeping on its schema
  // tables, which may be asked about before or after it.
  bool internal = (action == SQLITE_INSERT || action == SQLITE_UPDATE ||
                   action == SQLITE_DELETE) &&
                  opt(a1).starts_with("sqlite_");
  if (denial.empty() || (denial_internal && !internal)) {
    denial_internal = internal;
    if (action == SQLITE_PRAGMA) {
      denial = a2 ? fmt::format("PRAGMA {} = {}", opt(a1), opt(a2))
                  : fmt::format("PRAGMA {}", opt(a1));
    } else if (action == SQLITE_INSERT || action == SQLITE_UPDATE || action == SQLITE_DELETE ||
               (action >= SQLITE_CREATE_INDEX && action <= SQLITE_DROP_VIEW) ||
               action == SQLITE_CREATE_VTABLE || action == SQLITE_DROP_VTABLE) {
      // For these a1 is the table / index / trigger / view name.
      denial = fmt::format("{}{} {}{}", internal ? "a schema change (" : "", action_name(action),
                           opt(a1), internal ? ")" : "");
    } else if (action == SQLITE_ALTER_TABLE) {
      denial = fmt::format("ALTER TABLE {}", opt(a2));
    } else {
      denial = std::string(action_name(action));
    }
  }
  return SQLITE_DENY;
}

// Skips whitespace and SQL comments; true if anything else remains.
bool has_more_sql(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    if (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == ';') {
      ++i;
    } else if (s.substr(i, 2) == "--") {
      std::size_t e = s.find('\n', i);
      i = e == std::string_view::npos ? s.size() : e + 1;
    } else if (s.substr(i, 2) == "/*") {
      std::size_t e = s.find("*/", i + 2);
      i = e == std::string_view::npos ? s.size() : e + 2;
    } else {
      return true;
    }
  }
  return false;
}

[[noreturn]] void refuse(std::string_view why) {
  throw QueryError(fmt::format("refused: {}; fracmap query is read-only", why));
}

std::string hex(const std::string& bytes) {
  std::string out = "x'";
  for (char c : bytes) out += fmt::format("{:02x}", static_cast<unsigned>(static_cast<unsigned char>(c)));
  return out + "'";
}

std::string number(double v) {
  if (!std::isfinite(v)) return v > 0 ? "Inf" : (v < 0 ? "-Inf" : "NaN");
  return fmt::format("{}", v);
}

std::string cell_text(const Value& v) {
  struct V {
    std::string operator()(std::monostate) { return {}; }
    std::string operator()(std::int64_t i) { return fmt::format("{}", i); }
    std::string operator()(double d) { return number(d); }
    std::string operator()(const std::string& s) { return s; }
    std::string operator()(const Blob& b) { return hex(b.bytes); }
  };
  return std::visit(V{}, v);
}

struct Deadline {
  std::chrono::steady_clock::time_point at{};
  bool passed = false;
};

int past_deadline(void* context) {
  auto* d = static_cast<Deadline*>(context);
  d->passed = d->passed || std::chrono::steady_clock::now() > d->at;
  return d->passed ? 1 : 0;
}

}  // namespace

Connection open_guarded(const std::string& path) {
  Connection db = open_read_only(path);
  sqlite3_db_config(db.handle(), SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db.handle(), SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  db.exec("PRAGMA query_only = ON");
  sqlite3_limit(db.handle(), SQLITE_LIMIT_LENGTH, kMaxValueBytes);
  if (sqlite3_set_authorizer(db.handle(), authorize, nullptr) != SQLITE_OK) {
    db.fail("cannot install the read-only authorizer");
  }
  return db;
}

QueryStats stream_query(Connection& db, std::string_view sql, const QueryLimits& limits, RowSink& sink) {
  // Find the first statement (skipping empty ones), refusing any that is
  // denied by the authorizer or not read-only.
  sqlite3_stmt* raw = nullptr;
  const char* rest = sql.data();
  const char* end = sql.data() + sql.size();
  auto prepare = [&](const char* from) {
    denial.clear();
    denial_internal = false;
    const char* tail = nullptr;
    sqlite3_stmt* s = nullptr;
    int rc = sqlite3_prepare_v2(db.handle(), from, static_cast<int>(end - from), &s, &tail);
    if (rc != SQLITE_OK) {
      sqlite3_finalize(s);
      if (!denial.empty()) refuse(denial);
      throw QueryError(fmt::format("SQL error: {}", sqlite3_errmsg(db.handle())));
    }
    rest = tail ? tail : end;
    return s;
  };
  while (!raw && has_more_sql({rest, static_cast<std::size_t>(end - rest)})) raw = prepare(rest);
  if (!raw) throw QueryError("empty query");
  // Own the statement from here on.
  struct Finalize {
    sqlite3_stmt* s;
    ~Finalize() { sqlite3_finalize(s); }
  } owner{raw};

  if (has_more_sql({rest, static_cast<std::size_t>(end - rest)})) {
    // Compile the next one too, so a write hidden behind a SELECT is named.
    sqlite3_stmt* next = prepare(rest);
    sqlite3_finalize(next);
    throw QueryError("refused: several statements; fracmap query runs one statement at a time");
  }
  if (!sqlite3_stmt_readonly(raw)) refuse("the statement would write");

  std::vector<std::string> columns;
  int n = sqlite3_column_count(raw);
  for (int i = 0; i < n; ++i) {
    const char* name = sqlite3_column_name(raw, i);
    columns.emplace_back(name ? name : "");
  }
  sink.columns(columns);
  // The wall-time bound: SQLite calls the handler every few thousand virtual
  // machine steps; a non-zero answer interrupts the statement.
  Deadline deadline;
  if (limits.timeout_s > 0.0) {
    deadline.at = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(limits.timeout_s));
    sqlite3_progress_handler(db.handle(), 10000, past_deadline, &deadline);
  }
  struct ClearHandler {
    sqlite3* h;
    ~ClearHandler() { sqlite3_progress_handler(h, 0, nullptr, nullptr); }
  } clear{db.handle()};
  QueryStats stats;
  std::vector<Value> row;
  row.reserve(static_cast<std::size_t>(n));
  for (;;) {
    int rc = sqlite3_step(raw);
    if (rc == SQLITE_DONE) break;
    if (rc == SQLITE_INTERRUPT && deadline.passed) {
      throw QueryTimeout(fmt::format("query stopped after {} s (--timeout); {} row{} written", limits.timeout_s,
                                     stats.rows, stats.rows == 1 ? "" : "s"));
    }
    if (rc != SQLITE_ROW) {
      throw Error(fmt::format("query failed: {}", sqlite3_errmsg(db.handle())));
    }
    if (limits.max_rows > 0 && stats.rows == limits.max_rows) {
      stats.truncated = true;
      break;
    }
    row.clear();
    for (int i = 0; i < n; ++i) {
      switch (sqlite3_column_type(raw, i)) {
        case SQLITE_INTEGER: row.emplace_back(std::int64_t{sqlite3_column_int64(raw, i)}); break;
        case SQLITE_FLOAT: row.emplace_back(sqlite3_column_double(raw, i)); break;
        case SQLITE_TEXT: {
          const unsigned char* t = sqlite3_column_text(raw, i);
          auto len = static_cast<std::size_t>(sqlite3_column_bytes(raw, i));
          row.emplace_back(std::string(reinterpret_cast<const char*>(t), len));
          break;
        }
        case SQLITE_BLOB: {
          const void* b = sqlite3_column_blob(raw, i);
          auto len = static_cast<std::size_t>(sqlite3_column_bytes(raw, i));
          row.emplace_back(Blob{len ? std::string(static_cast<const char*>(b), len) : ""});
          break;
        }
        default: row.emplace_back(std::monostate{}); break;
      }
    }
    sink.row(row);
    ++stats.rows;
  }
  return stats;
}

QueryResult run_query(Connection& db, std::string_view sql) {
  struct Collect : RowSink {
    QueryResult r;
    void columns(const std::vector<std::string>& names) override { r.columns = names; }
    void row(const std::vector<Value>& values) override { r.rows.push_back(values); }
  } collect;
  stream_query(db, sql, QueryLimits{}, collect);
  return std::move(collect.r);
}

QueryResult run_query(const std::string& path, std::string_view sql) {
  Connection db = open_guarded(path);
  return run_query(db, sql);
}

std::string format_table(const QueryResult& r) {
  std::size_t n = r.columns.size();
  std::vector<std::size_t> width(n);
  std::vector<std::vector<std::string>> cells;
  for (std::size_t c = 0; c < n; ++c) width[c] = r.columns[c].size();
  for (const auto& row : r.rows) {
    std::vector<std::string> line;
    for (std::size_t c = 0; c < n; ++c) {
      std::string s = std::holds_alternative<std::monostate>(row[c]) ? "NULL" : cell_text(row[c]);
      width[c] = std::max(width[c], s.size());
      line.push_back(std::move(s));
    }
    cells.push_back(std::move(line));
  }
  // Numbers right-aligned; a column's header follows its first non-NULL value.
  auto is_number = [](const Value& v) {
    return std::holds_alternative<std::int64_t>(v) || std::holds_alternative<double>(v);
  };
  std::vector<bool> numeric_column(n, false);
  for (std::size_t c = 0; c < n; ++c) {
    for (const auto& row : r.rows) {
      if (std::holds_alternative<std::monostate>(row[c])) continue;
      numeric_column[c] = is_number(row[c]);
      break;
    }
  }
  std::string out;
  auto emit = [&](const std::vector<std::string>& line, const std::vector<Value>* values) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c) out += "  ";
      bool numeric = values ? is_number((*values)[c]) : numeric_column[c];
      std::size_t pad = width[c] - line[c].size();
      if (numeric) out.append(pad, ' ');
      out += line[c];
      if (!numeric && c + 1 < n) out.append(pad, ' ');
    }
    out += '\n';
  };
  if (n > 0) {
    emit(r.columns, nullptr);
    std::vector<std::string> rule;
    for (std::size_t c = 0; c < n; ++c) rule.emplace_back(width[c], '-');
    emit(rule, nullptr);
  }
  for (std::size_t i = 0; i < cells.size(); ++i) emit(cells[i], &r.rows[i]);
  out += fmt::format("({} row{})\n", r.rows.size(), r.rows.size() == 1 ? "" : "s");
  return out;
}

namespace {
std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}
std::string csv_header(const std::vector<std::string>& columns) {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ',';
    out += csv_field(columns[c]);
  }
  return out + "\r\n";
}

std::string csv_row(const std::vector<Value>& row) {
  std::string out;
  for (std::size_t c = 0; c < row.size(); ++c) {
    if (c) out += ',';
    out += csv_field(cell_text(row[c]));
  }
  return out + "\r\n";
}

// One row as a JSON object.
std::string json_row(const std::vector<std::string>& columns, const std::vector<Value>& row) {
  std::string out = "{";
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c) out += ", ";
    out += json_quote(columns[c]) + ": ";
    const Value& v = row[c];
    if (std::holds_alternative<std::monostate>(v)) {
      out += "null";
    } else if (const double* d = std::get_if<double>(&v); d && !std::isfinite(*d)) {
      out += "null";  // JSON has no infinities
    } else if (std::holds_alternative<std::string>(v) || std::holds_alternative<Blob>(v)) {
      out += json_quote(cell_text(v));
    } else {
      out += cell_text(v);
    }
  }
  return out + '}';
}

}  // namespace

std::string format_csv(const QueryResult& r) {
  std::string out = csv_header(r.columns);
  for (const auto& row : r.rows) out += csv_row(row);
  return out;
}

std::string format_json(const QueryResult& r) {
  std::string out = "[";
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    out += i ? ",\n " : "\n ";
    out += json_row(r.columns, r.rows[i]);
  }
  out += r.rows.empty() ? "]\n" : "\n]\n";
  return out;
}

std::string format_result(const QueryResult& r, Format f) {
  switch (f) {
    case Format::table: return format_table(r);
    case Format::csv: return format_csv(r);
    case Format::json: return format_json(r);
  }
  return format_table(r);
}

void FormattedSink::columns(const std::vector<std::string>& names) {
  table_.columns = names;
  if (format_ == Format::csv) write_(csv_header(names));
  if (format_ == Format::json) write_("[");
}

void FormattedSink::row(const std::vector<Value>& values) {
  switch (format_) {
    case Format::table: table_.rows.push_back(values); break;
    case Format::csv: write_(csv_row(values)); break;
    case Format::json: write_((rows_ ? ",\n " : "\n ") + json_row(table_.columns, values)); break;
  }
  ++rows_;
}

void FormattedSink::finish() {
  if (format_ == Format::table) write_(format_table(table_));
  if (format_ == Format::json) write_(rows_ == 0 ? "]\n" : "\n]\n");
}

}  // namespace fracmap::db
