#pragma once
// The runner's hold on its database file (`fracmap run`: one writer per
// database).
#include <optional>
#include <string>

namespace fracmap::study {

// One writer per database file: an open-file-description lock on one byte
// of the database file itself, far past the bytes SQLite locks (its lock
// bytes sit at 1 GiB), so it follows the inode through symlinks, hard links
// and relative paths, never meets SQLite's own locks, and the kernel drops
// it when the process dies (a killed runner never leaves the file locked).
class RunnerLock {
 public:
  // Throws std::runtime_error naming the file: it cannot be opened, or
  // another runner holds it.
  explicit RunnerLock(const std::string& db_path);
  ~RunnerLock();
  RunnerLock(const RunnerLock&) = delete;
  RunnerLock& operator=(const RunnerLock&) = delete;

 private:
  int fd_ = -1;
};

// Whether a `fracmap run` holds the database now (its lock, tested without
// taking it: `fracmap status`). nullopt: the file cannot be opened to test.
std::optional<bool> runner_holds(const std::string& db_path);

}  // namespace fracmap::study
