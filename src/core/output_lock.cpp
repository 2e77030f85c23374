#include "core/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/files.h"

namespace finforge {

OutputFolderLock::OutputFolderLock(const std::string& dir, const std::string& field) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(field + ": '" + dir + "' exists and is not a folder (expected an output folder)");
  // Ownership: finforge writes only into a folder it created, an empty one, or one it wrote before (its
  // lock file marks it), so that no file of the user's is ever overwritten or deleted by a run.
  if (fs::is_directory(dir, ec) && !fs::is_empty(dir, ec) &&
      !fs::exists(fs::path(dir) / ".finforge.lock", ec))
    throw InputError(field + ": '" + clip_for_message(dir) +
                     "' holds files finforge did not write (expected a new or empty folder, or one of "
                     "finforge's own)");
  fs::create_directories(dir, ec);
  if (ec) throw InputError(field + ": '" + dir + "' cannot be created (" + ec.message() + ")");
  const std::string path = (fs::path(dir) / ".finforge.lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(field + ": '" + dir + "' cannot be locked (" + std::strerror(errno) +
                     "; expected a writable folder)");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(field + ": '" + dir +
                     "' is being written by another finforge (expected one writer per folder: wait for it, "
                     "or choose another folder)");
  }
}

OutputFolderLock::~OutputFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace finforge
