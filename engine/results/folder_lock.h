// One writer per results folder: an exclusive flock(2) on DIR/.esv.lock, held for the whole
// command. The kernel drops it when the holder exits, however it exits (SIGKILL included), so a
// stale lock file never blocks a later run. The file holds the holder's pid, for the message.
#pragma once

#include <string>

namespace esv {

class FolderLock {
 public:
  // Creates `dir` if needed and takes its lock, or throws InputError(dir, key, ...) naming the
  // process that holds it. `key`: the option or file key that chose the folder (e.g. "--out").
  static FolderLock acquire(const std::string& dir, const std::string& key);

  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

  static constexpr const char* kFileName = ".esv.lock";

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace esv
