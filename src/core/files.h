// Every file finforge reads or writes goes through here: bounded reads of regular files only, and one
// write function (an unpredictable temporary created exclusively, never through a symbolic link, synced,
// then renamed over the target), so a reader never sees half a file, a full disk keeps the earlier one,
// and a planted link or name cannot send a write outside the output folder.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace finforge {

// At most this much of any input file is read (the largest finforge file is a few MiB).
constexpr std::size_t kMaxInputBytes = std::size_t{64} << 20;

// The contents of a regular file (not a fifo, device or folder: those would block or never end).
// InputError naming `field` (the path when empty) for anything else, a file larger than `max_bytes`, or
// one that cannot be read.
std::string read_regular_file(const std::string& path, const std::string& field = "",
                              std::size_t max_bytes = kMaxInputBytes);

// An InputError naming `field` when `path` exists and is not a regular file (a device, fifo, folder or a
// symbolic link), or its folder does not exist.
void check_output_path(const std::string& path, const std::string& field);

// Writes `text` to `path`: a temporary "<dir>/.<name>.<random>.tmp" created with O_EXCL | O_NOFOLLOW,
// written, fsync'd and renamed into place. Refuses (InputError) a path that check_output_path refuses.
// A failed write (ENOSPC included) removes the temporary, keeps the earlier file and throws
// std::runtime_error with one line naming the path and the reason.
void write_file_atomically(const std::string& path, const std::string& text);

// An InputError naming `field` when `path` is a symbolic link: appending through one (a resumed
// history.csv) would write to wherever it points.
void refuse_symlink(const std::string& path, const std::string& field);

// An InputError naming `field` unless `name` is a plain name for a file or a row: 1..100 characters,
// none a control character, a path separator, or a leading '.' (no "..", no hidden files).
void check_plain_name(const std::string& name, const std::string& field);

// An InputError naming `field` when `output` is one of `inputs` (the same file by any path): writing it
// would replace what is being read.
void refuse_same_file(const std::string& output, const std::vector<std::string>& inputs,
                      const std::string& field);

// `text` cut to `max_chars` with "... (N characters)" after it: long values quoted in messages.
std::string clip_for_message(const std::string& text, std::size_t max_chars = 80);

}  // namespace finforge
