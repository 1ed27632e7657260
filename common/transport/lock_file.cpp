#include "flocktrack/transport/lock_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <utility>

namespace flocktrack::transport {

std::string default_lock_dir() {
  const char* dir = std::getenv("FLOCKTRACK_LOCK_DIR");
  return dir != nullptr && *dir != '\0' ? dir : "/tmp";
}

LockFile::LockFile(LockFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), path_(std::move(other.path_)) {}

LockFile& LockFile::operator=(LockFile&& other) noexcept {
  if (this != &other) {
    release();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

bool LockFile::try_claim(const std::string& path) {
  release();
  // A holder removes the file before it unlocks. So a lock taken on a file
  // that has since been unlinked (or replaced by a new one at the same
  // path) is worthless: someone else may lock the new file. Take the lock,
  // then check that the path still names the locked file; retry otherwise.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0) return false;
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd);
      return false;
    }
    struct stat locked{}, named{};
    if (::fstat(fd, &locked) == 0 && ::stat(path.c_str(), &named) == 0 && locked.st_dev == named.st_dev &&
        locked.st_ino == named.st_ino) {
      fd_ = fd;
      path_ = path;
      return true;
    }
    ::close(fd);  // lost the race with a release: try the new file
  }
  return false;
}

void LockFile::release() {
  if (fd_ < 0) return;
  // Unlink while still holding the lock (see try_claim). In a sticky folder
  // another user's file cannot be removed: it stays, unlocked and reusable.
  (void)::unlink(path_.c_str());
  ::close(fd_);
  fd_ = -1;
  path_.clear();
}

}  // namespace flocktrack::transport
