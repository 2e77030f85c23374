#include "core/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "core/error.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;

std::string errno_text(int error) {
  return std::strerror(error);
}

// 16 hex digits from the kernel's random source: a name another user cannot guess and plant.
std::string random_suffix() {
  std::random_device device;
  std::uniform_int_distribution<unsigned> digit(0, 15);
  std::string out;
  for (int i = 0; i < 16; ++i) out += "0123456789abcdef"[digit(device)];
  return out;
}

// Writes all of `text` to `fd`; false with errno set on failure (ENOSPC, EIO, ...).
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

std::string read_regular_file(const std::string& path, const std::string& field, std::size_t max_bytes) {
  const std::string name = field.empty() ? path : field + ": " + path;
  // O_NONBLOCK: opening a fifo must not wait for a writer; it is refused below.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError(name + ": cannot be read (" + errno_text(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(name + ": is not a regular file (expected a file, not a folder, fifo or device)");
  }
  if (static_cast<std::size_t>(st.st_size) > max_bytes) {
    ::close(fd);
    throw InputError(name + ": " + std::to_string(st.st_size) + " bytes (expected at most " +
                     std::to_string(max_bytes >> 20) + " MiB)");
  }
  std::string text;
  std::array<char, 1 << 16> buffer{};
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int error = errno;
      ::close(fd);
      throw InputError(name + ": cannot be read (" + errno_text(error) + ")");
    }
    if (n == 0) break;
    text.append(buffer.data(), static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {  // grew while being read
      ::close(fd);
      throw InputError(name + ": more than " + std::to_string(max_bytes >> 20) + " MiB (expected less)");
    }
  }
  ::close(fd);
  return text;
}

void check_output_path(const std::string& path, const std::string& field) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st))
    throw InputError(
        field + ": '" + clip_for_message(path) +
        "' exists and is not a regular file (expected a file path, not a link, folder or device)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw InputError(field + ": '" + clip_for_message(path) +
                     "' is in no existing folder (expected a path in a folder that exists)");
}

void write_file_atomically(const std::string& path, const std::string& text) {
  check_output_path(path, "output");
  const fs::path target(path);
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::string temp;
  int fd = -1;
  for (int attempt = 0; fd < 0 && attempt < 8; ++attempt) {
    std::string name = ".";  // built by appending: GCC 12 warns falsely (-Wrestrict) on "." + string
    name += target.filename().string();
    name += ".";
    name += random_suffix();
    name += ".tmp";
    temp = (dir / name).string();
    fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) throw std::runtime_error(path + ": cannot write (" + errno_text(errno) + ")");
  const auto fail = [&](int error) {
    if (fd >= 0) ::close(fd);
    ::unlink(temp.c_str());
    throw std::runtime_error(path + ": cannot write (" + errno_text(error) + "); the earlier file is kept");
  };
  if (!write_all(fd, text) || ::fsync(fd) != 0) fail(errno);
  const int closed = ::close(fd);
  fd = -1;
  if (closed != 0) fail(errno);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail(errno);
}

void refuse_symlink(const std::string& path, const std::string& field) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(path, ec)))
    throw InputError(field + ": '" + clip_for_message(path) +
                     "' is a symbolic link (expected finforge's own file; it is not followed)");
}

void check_plain_name(const std::string& name, const std::string& field) {
  const auto bad = [&](const std::string& why) {
    throw InputError(field + ": '" + clip_for_message(name) + "' is not a plain name (" + why + ")");
  };
  if (name.empty() || name.size() > 100) bad("expected 1 .. 100 characters");
  if (name.front() == '.') bad("expected no leading '.'");
  for (const char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) bad("expected no control characters");
    if (c == '/' || c == '\\') bad("expected no path separators");
  }
}

void refuse_same_file(const std::string& output, const std::vector<std::string>& inputs,
                      const std::string& field) {
  std::error_code ec;
  const fs::path out = fs::weakly_canonical(output, ec);
  for (const std::string& in : inputs) {
    std::error_code e1;
    const bool same =
        fs::exists(output, e1) ? fs::equivalent(output, in, e1) : fs::weakly_canonical(in, e1) == out;
    if (same && !e1)
      throw InputError(field + ": '" + clip_for_message(output) +
                       "' is also an input (expected another file: writing it would replace what is read)");
  }
}

std::string clip_for_message(const std::string& text, std::size_t max_chars) {
  if (text.size() <= max_chars) return text;
  return text.substr(0, max_chars) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace finforge
