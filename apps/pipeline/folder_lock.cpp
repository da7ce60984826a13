#include "apps/pipeline/folder_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/error.hpp"

namespace bodytwin::pipeline {

namespace {
/// What the holder wrote into the lock file ("pid 1234"), or "" if unreadable.
std::string holder_of(int fd) {
  char buf[64] = {};
  const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
  std::string s = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  s.erase(s.find_last_not_of(" \n") + 1);
  return s;
}
}  // namespace

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(dir + ": cannot create the lock file " + kFileName + " (" + std::strerror(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    const std::string holder = holder_of(fd_);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw InputError(dir + ": cannot lock the output folder (" + std::strerror(err) + ")");
    throw InputError(dir + ": another bodytwin run is writing this output folder" +
                     (holder.empty() ? std::string() : " (" + holder + ")") +
                     "; wait for it to finish or give another output folder");
  }
  // The pid only names the holder in another run's message; the lock holds without it.
  const std::string me = "pid " + std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) < 0) errno = 0;
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the flock
}

}  // namespace bodytwin::pipeline
