// The one write function and the bounded reads: what an outside battery found (files destroyed by a full
// disk, writes through planted links, fifos and devices read forever, duplicate keys read silently).
#include "core/files.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/output_lock.h"
#include "support/test_files.h"

namespace finforge {
namespace {

namespace fs = std::filesystem;
using testing_support::read_text;
using testing_support::scratch_dir;

// Every entry of `dir` but the lock file: what a write left behind.
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".finforge.lock") out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(AtomicWrite, ReplacesTheFileAndLeavesNoTemporary) {
  const auto dir = scratch_dir("atomic");
  const auto path = (dir / "a.json").string();
  write_file_atomically(path, "first\n");
  write_file_atomically(path, "second\n");
  EXPECT_EQ(read_text(path), "second\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"a.json"});
}

TEST(AtomicWrite, AFullDiskKeepsTheEarlierFileAndNoTemporary) {
  const auto dir = scratch_dir("full_disk");
  // A 64 kB tmpfs: the real ENOSPC (needs root, as CI and the developers' machines run).
  if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=64k") != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  const auto path = (dir / "fin.stl").string();
  std::string error;
  try {
    write_file_atomically(path, std::string(20000, 'a'));
    write_file_atomically(path, std::string(200000, 'b'));
  } catch (const std::runtime_error& e) {
    error = e.what();
  }
  const std::string kept = read_text(path);
  const auto left = entries(dir);
  ::umount(dir.c_str());
  EXPECT_NE(error.find("No space left on device"), std::string::npos) << error;
  EXPECT_NE(error.find("the earlier file is kept"), std::string::npos) << error;
  EXPECT_EQ(kept, std::string(20000, 'a'));
  EXPECT_EQ(left, std::vector<std::string>{"fin.stl"});
}

TEST(AtomicWrite, AFailedWriteUnderAFileSizeLimitKeepsTheEarlierFile) {
  const auto dir = scratch_dir("fsize");
  const auto path = (dir / "history.csv").string();
  write_file_atomically(path, "kept\n");
  const pid_t child = ::fork();
  if (child == 0) {  // the limit in a child: EFBIG instead of SIGXFSZ
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{1000, 1000};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    try {
      write_file_atomically(path, std::string(5000, 'x'));
    } catch (const std::runtime_error&) {
      ::_exit(7);
    }
    ::_exit(0);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 7);
  EXPECT_EQ(read_text(path), "kept\n");
  EXPECT_EQ(entries(dir), std::vector<std::string>{"history.csv"});
}

TEST(AtomicWrite, APlantedLinkIsNeverFollowed) {
  const auto dir = scratch_dir("planted");
  const auto victim = dir / "victim.txt";
  std::ofstream(victim) << "the user's";
  fs::create_directory(dir / "out");
  // The old predictable temporary names, planted as links to the victim: unused.
  for (int pid = ::getpid() - 2; pid <= ::getpid() + 2; ++pid)
    fs::create_symlink(victim, dir / "out" / (".a.json.tmp" + std::to_string(pid)));
  write_file_atomically((dir / "out" / "a.json").string(), "finforge's");
  // The output itself a link: refused, not written through.
  fs::create_symlink(victim, dir / "out" / "b.json");
  EXPECT_THROW(write_file_atomically((dir / "out" / "b.json").string(), "finforge's"), InputError);
  EXPECT_THROW(refuse_symlink((dir / "out" / "b.json").string(), "--out"), InputError);
  EXPECT_EQ(read_text(victim), "the user's");
  EXPECT_EQ(read_text(dir / "out" / "a.json"), "finforge's");
}

TEST(BoundedRead, FifosDevicesFoldersAndHugeFilesAreRefusedAtOnce) {
  const auto dir = scratch_dir("bounded");
  const auto fifo = dir / "design.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // No writer: a blocking open would wait forever; the reader refuses it at once.
  EXPECT_THROW(read_regular_file(fifo.string()), InputError);
  EXPECT_THROW(read_json_file("/dev/zero"), InputError);
  EXPECT_THROW(read_json_file(dir.string()), InputError);
  std::ofstream(dir / "big.csv") << std::string(5000, 'x');
  EXPECT_THROW(read_regular_file((dir / "big.csv").string(), "sheet", 4096), InputError);
  EXPECT_EQ(read_regular_file((dir / "big.csv").string(), "sheet", 5000).size(), 5000u);
}

TEST(JsonReader, DuplicateKeysAreRefusedAtEveryDepth) {
  EXPECT_THROW(parse_json_text(R"({"a": 1, "a": 2})", "d.json"), InputError);
  EXPECT_THROW(parse_json_text(R"({"fin": {"segments": 3, "segments": 9}})", "d.json"), InputError);
  try {
    parse_json_text(R"({"x": [{"k": 1}, {"k": 2, "k": 3}]})", "d.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d.json: the key \"k\" appears twice"), std::string::npos)
        << e.what();
  }
  // The same key in sibling objects is not a duplicate.
  EXPECT_NO_THROW(parse_json_text(R"({"x": [{"k": 1}, {"k": 2}], "k": 0})", "d.json"));
}

TEST(PlainNames, AreNamesNotPaths) {
  for (const std::string ok : {"fin1", "1_flx980", "=HYPERLINK", "my fin"})
    EXPECT_NO_THROW(check_plain_name(ok, "n"));
  for (const std::string& bad : std::vector<std::string>{"", "../../victim", "a/b", ".hidden", "tab\there",
                                                         std::string(101, 'a'), "a\x7f"})
    EXPECT_THROW(check_plain_name(bad, "n"), InputError) << bad;
}

TEST(Messages, LongValuesAreCut) {
  const std::string cut = clip_for_message(std::string(100000, 'v'));
  EXPECT_LT(cut.size(), 120u);
  EXPECT_NE(cut.find("(100000 characters)"), std::string::npos);
}

TEST(OutputFolders, AUsersFolderIsRefusedAndFinforgesOwnIsNot) {
  const auto dir = scratch_dir("ownership");
  fs::create_directory(dir / "users");
  std::ofstream(dir / "users" / "report.html") << "mine";
  EXPECT_THROW(OutputFolderLock(dir.string() + "/users", "--out"), InputError);
  EXPECT_EQ(read_text(dir / "users" / "report.html"), "mine");
  EXPECT_FALSE(fs::exists(dir / "users" / ".finforge.lock"));
  { const OutputFolderLock lock((dir / "new").string(), "--out"); }  // created: finforge's
  std::ofstream(dir / "new" / "results.json") << "{}";
  EXPECT_NO_THROW(OutputFolderLock((dir / "new").string(), "--out"));  // its own, marked by the lock file
  fs::create_directory(dir / "empty");
  EXPECT_NO_THROW(OutputFolderLock((dir / "empty").string(), "--out"));
}

}  // namespace
}  // namespace finforge
