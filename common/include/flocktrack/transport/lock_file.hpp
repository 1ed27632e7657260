// An exclusive claim on a name, held as an flock() on a small file: the
// kernel drops it when the process dies, so a crashed claimer never blocks
// the next one. Used for DDS participant indices and domain ids, which are
// host-wide resources (UDP ports), so the folder is host-wide too.
#pragma once

#include <string>

namespace flocktrack::transport {

// $FLOCKTRACK_LOCK_DIR if set, else /tmp: one folder for every user of the
// host (TMPDIR may differ between users and sessions; the ports do not).
std::string default_lock_dir();

class LockFile {
 public:
  LockFile() = default;
  LockFile(LockFile&& other) noexcept;
  LockFile& operator=(LockFile&& other) noexcept;
  LockFile(const LockFile&) = delete;
  LockFile& operator=(const LockFile&) = delete;
  ~LockFile() { release(); }

  // Claims `path` without waiting. False when another holder has it, or when
  // the file cannot be opened (e.g. another user's file in a private folder).
  // The file is created 0644 (owner-writable, readable by all: flock() needs
  // only a read descriptor, so other users can still take part in the claim
  // protocol), never through a symlink.
  bool try_claim(const std::string& path);

  // Removes the file, then drops the lock. Idempotent.
  void release();

  bool held() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace flocktrack::transport
