#pragma once
// The single database writer: one thread owns the only write connection and
// takes work from a bounded queue, so simulation workers never touch SQLite.
// Each operation is one `BEGIN IMMEDIATE` transaction: a finished run's rows
// are present whole or not at all.
//
// Errors are never swallowed: each operation's WriteResult carries its own
// failure, failures() lists them all, and close() throws if any happened.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "db/records.h"

namespace fracmap::db {

// Completion of one queued operation. get() blocks until the writer handled
// it and throws Error with the failure message if its transaction rolled
// back. (Not std::future: an exception object shared across threads trips
// ThreadSanitizer through libstdc++'s uninstrumented reference counts.)
class WriteResult {
 public:
  struct State;
  WriteResult() = default;
  explicit WriteResult(std::shared_ptr<State> state) : state_(std::move(state)) {}
  void wait() const;
  void get() const;
  bool ready() const;

 private:
  std::shared_ptr<State> state_;
};

struct WriterOptions {
  std::size_t queue_capacity = 16;  // pushes block while this many jobs wait
  int busy_timeout_ms = 10000;      // waiting for another process's lock
};

class Writer {
 public:
  // Opens (creates, migrates) the database and starts the writer thread.
  // Throws SchemaError / Error synchronously if the file cannot be used.
  explicit Writer(const std::string& path, WriterOptions options = {});
  // Drains and stops; failures are dropped here, so call close() to see them.
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Each call blocks only while the queue is full; the result is ready once
  // the transaction committed or rolled back.

  // Records the study (text kept verbatim), replaces its points, and adds a
  // `pending` run for every run id not yet in the database.
  WriteResult register_study(StudyRecord study);
  // pending/failed/interrupted -> running; counts the attempt, stamps the
  // start, records the study (and its current text) it runs under.
  WriteResult mark_running(std::string run_id, std::string study, int threads);
  // Infrastructure stop: redone by the next `run`.
  WriteResult mark_interrupted(std::string run_id, std::string reason);
  // A failure before any record exists (for example a bad scene).
  WriteResult mark_failed(std::string run_id, std::string reason);
  // A finished run (status done or failed) and all its rows. Writing a run
  // again replaces its rows: nothing is duplicated.
  WriteResult write_run(RunRecord run);

  // Blocks until everything queued before the call has been handled.
  void flush();
  // Drains the queue, stops the thread, closes the connection. Throws Error
  // summarising the failures if any operation failed. Idempotent.
  void close();
  // One line per failed operation so far.
  std::vector<std::string> failures() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracmap::db
