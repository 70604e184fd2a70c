#include "studies/runner_lock.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace fracmap::study {

namespace {

// Far past the bytes SQLite locks (runner_lock.h).
constexpr off_t kLockByte = off_t{1} << 62;

}  // namespace

RunnerLock::RunnerLock(const std::string& db_path) {
  fd_ = ::open(db_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(
        fmt::format("cannot open database '{}' for writing: {}", db_path, std::strerror(errno)));
  }
  struct flock byte {};
  byte.l_type = F_WRLCK;
  byte.l_whence = SEEK_SET;
  byte.l_start = kLockByte;
  byte.l_len = 1;
  if (::fcntl(fd_, F_OFD_SETLK, &byte) != 0) {
    const int err = errno;
    ::close(fd_);
    if (err == EAGAIN || err == EACCES) {
      throw std::runtime_error(fmt::format("another `fracmap run` is using database '{}'", db_path));
    }
    throw std::runtime_error(fmt::format("cannot lock database '{}': {}", db_path, std::strerror(err)));
  }
}

RunnerLock::~RunnerLock() { ::close(fd_); }

std::optional<bool> runner_holds(const std::string& db_path) {
  const int fd = ::open(db_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct flock byte {};
  byte.l_type = F_WRLCK;
  byte.l_whence = SEEK_SET;
  byte.l_start = kLockByte;
  byte.l_len = 1;
  const int rc = ::fcntl(fd, F_OFD_GETLK, &byte);
  ::close(fd);
  if (rc != 0) return std::nullopt;
  return byte.l_type != F_UNLCK;
}

}  // namespace fracmap::study
