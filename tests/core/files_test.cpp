#include "grft/core/files.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <utility>

#include "grft/core/error.hpp"

namespace grft {
namespace {
namespace fs = std::filesystem;

fs::path TempDir() {
  fs::path d = fs::temp_directory_path() /
               ("grft-files-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(WriteFileAtomic, WritesWholeContent) {
  const fs::path d = TempDir();
  WriteFileAtomic(d / "a.txt", std::string("hello\n"));
  EXPECT_EQ(ReadFile(d / "a.txt"), "hello\n");
  fs::remove_all(d);
}

TEST(WriteFileAtomic, FailingWriterLeavesExistingFileAndNoTemporary) {
  const fs::path d = TempDir();
  WriteFileAtomic(d / "keep.csv", std::string("precious\n"));
  EXPECT_THROW(WriteFileAtomic(d / "keep.csv",
                               [](std::ostream& os) {
                                 os << "partial";
                                 throw Error("boom");
                               }),
               Error);
  EXPECT_EQ(ReadFile(d / "keep.csv"), "precious\n");
  int n = 0;
  for (const auto& e : fs::directory_iterator(d)) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, 1) << "temporary file left behind";
  fs::remove_all(d);
}

TEST(WriteFileAtomic, MissingDirectoryIsNamed) {
  try {
    WriteFileAtomic("/nonexistent-grft-dir/x.csv", std::string("x"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "cannot write /nonexistent-grft-dir/x.csv: directory /nonexistent-grft-dir does "
                 "not exist");
  }
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(WriteFileAtomic, RefusesSymbolicLinksDirectoriesAndSpecialFiles) {
  // Renaming over a link would replace the link, over a device node the
  // device (as root, --out /dev/null). A FIFO stands in for the device.
  const fs::path d = TempDir();
  const fs::path target = d / "target.txt", link = d / "link.txt", fifo = d / "fifo";
  WriteFileAtomic(target, "original\n");
  fs::create_symlink(target, link);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const auto& [p, what] : {std::pair{link, "symbolic link"}, {d, "directory"}, {fifo, "special file"}}) {
    try {
      WriteFileAtomic(p, "new\n");
      ADD_FAILURE() << p;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(Slurp(target), "original\n");
  // A regular file is still replaced.
  WriteFileAtomic(target, "replaced\n");
  EXPECT_EQ(Slurp(target), "replaced\n");
}

TEST(WriteFileAtomic, RemovesTemporariesAKilledWriterLeft) {
  const fs::path d = TempDir();
  const fs::path target = d / "table.csv";
  // PID 2^22 + 1 is above Linux's pid_max (2^22): no such process.
  const fs::path stale = d / ".table.csv.tmp.4194305.1a2b", live = d / (".table.csv.tmp." + std::to_string(::getppid()) + ".3c4d");
  const fs::path other = d / ".other.csv.tmp.4194305.1a2b";
  for (const auto& p : {stale, live, other}) WriteFileAtomic(p.string() + "-x", "");  // (regular files)
  for (const auto& p : {stale, live, other}) fs::rename(p.string() + "-x", p);
  WriteFileAtomic(target, "a\n");
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));   // its writer may still be running
  EXPECT_TRUE(fs::exists(other));  // another file's
  EXPECT_EQ(Slurp(target), "a\n");
}

TEST(ReadFile, StopsAtTheLimitAndRefusesDirectories) {
  if (fs::exists("/dev/zero")) {
    try {
      ReadFile("/dev/zero", std::size_t{4} << 20);  // endless: must stop after 4 MiB
      FAIL();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("larger than 4 MiB"), std::string::npos) << e.what();
    }
  }
  const fs::path d = TempDir();
  EXPECT_THROW(ReadFile(d), Error);
  WriteFileAtomic(d / "small.txt", std::string(3000, 'x'));
  EXPECT_EQ(ReadFile(d / "small.txt").size(), 3000u);
  EXPECT_THROW(ReadFile(d / "small.txt", 2000), Error);
}

TEST(OneLineMessage, EscapesLineBreaksAndControlsAndCapsTheLength) {
  EXPECT_EQ(OneLineMessage("a\nb\rc\td\x01" "e\x7f"), "a\\nb\\rc\\td\\x01" "e\\x7f");
  EXPECT_EQ(OneLineMessage("x\xE2\x80\xA8y\xE2\x80\xA9z"), "x\\u2028y\\u2029z");
  EXPECT_EQ(OneLineMessage("caf\xC3\xA9 \xCE\xB2"), "caf\xC3\xA9 \xCE\xB2");  // other UTF-8 kept
  const std::string big(10000, 'v');
  const std::string m = OneLineMessage(big, 100);
  EXPECT_EQ(m, std::string(100, 'v') + " ... (9900 more bytes)");
}

TEST(Fnv1a64, MatchesPublishedTestVectors) {
  // Reference values of the FNV-1a 64-bit hash (Fowler/Noll/Vo test suite).
  EXPECT_EQ(Fnv1a64Hex(""), "cbf29ce484222325");
  EXPECT_EQ(Fnv1a64Hex("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(Fnv1a64Hex("foobar"), "85944171f73967e8");
}

}  // namespace
}  // namespace grft
