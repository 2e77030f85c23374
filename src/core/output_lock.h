// One writer per output folder: an exclusive advisory lock (flock) on DIR/.finforge.lock, held for the
// lock's lifetime and released by the kernel when the process ends, even by SIGKILL. The lock file also
// marks the folder as finforge's: a folder that holds other files and no lock file is refused.
#pragma once

#include <string>

namespace finforge {

class OutputFolderLock {
 public:
  // Creates DIR if needed. An InputError naming `field` when DIR exists and is not a folder, holds files
  // but no finforge lock file (the user's folder), or another process holds the lock.
  OutputFolderLock(const std::string& dir, const std::string& field);
  ~OutputFolderLock();
  OutputFolderLock(const OutputFolderLock&) = delete;
  OutputFolderLock& operator=(const OutputFolderLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace finforge
