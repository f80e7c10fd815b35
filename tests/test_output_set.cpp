// io/OutputSet: a run's outputs committed together or not at all, into the folder or its
// partial/, and what killed runs left cleaned at the next one.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/OutputSet.hpp"

namespace fs = std::filesystem;
using bdem::OutputSet;

namespace {

std::string slurp(const fs::path& f) {
  std::ifstream in(f, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void put(const fs::path& f, const std::string& text) {
  fs::create_directories(f.parent_path());
  std::ofstream(f, std::ios::binary) << text;
}

/// The pid of a process that has ended (and been reaped).
long long dead_pid() {
  const pid_t pid = fork();
  if (pid == 0) _exit(0);
  waitpid(pid, nullptr, 0);
  return pid;
}

class OutputSetTest : public testing::Test {
protected:
  fs::path dir_ = fs::temp_directory_path() / ("bdem_output_set_" + std::to_string(::getpid()));
  void SetUp() override {
    fs::remove_all(dir_);
    put(dir_ / "a.txt", "old a");
    put(dir_ / "sub" / "b.txt", "old b");
  }
  void TearDown() override { fs::remove_all(dir_); }
};

TEST_F(OutputSetTest, NothingChangesUntilTheCommitThenEverything) {
  {
    OutputSet set(dir_);
    set.write_text("a.txt", "new a");
    set.write_text("sub/b.txt", "new b");
    set.write_text("c.txt", "new c");
    EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
    EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
  } // destroyed uncommitted: as if the run failed
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  EXPECT_EQ(slurp(dir_ / "sub" / "b.txt"), "old b");
  EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
  EXPECT_FALSE(fs::exists(dir_ / (".a.txt.tmp-" + std::to_string(::getpid()))));

  OutputSet set(dir_);
  set.write_text("a.txt", "new a");
  set.write_text("sub/b.txt", "new b");
  set.commit();
  EXPECT_EQ(slurp(dir_ / "a.txt"), "new a");
  EXPECT_EQ(slurp(dir_ / "sub" / "b.txt"), "new b");
}

TEST_F(OutputSetTest, PartialGoesBesideAndACompleteRunClearsIt) {
  {
    OutputSet set(dir_);
    set.write_text("a.txt", "partial a");
    set.write_text("sub/b.txt", "partial b");
    set.commit_partial();
  }
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  EXPECT_EQ(slurp(dir_ / "partial" / "a.txt"), "partial a");
  EXPECT_EQ(slurp(dir_ / "partial" / "sub" / "b.txt"), "partial b");
  OutputSet set(dir_);
  set.write_text("a.txt", "new a");
  set.commit();
  EXPECT_EQ(slurp(dir_ / "a.txt"), "new a");
  EXPECT_FALSE(fs::exists(dir_ / "partial"));
}

// The second rename fails (a folder holds its name): the first file is put back.
TEST_F(OutputSetTest, AFailedRenameInTheMiddlePutsBackWhatWasRenamed) {
  fs::create_directories(dir_ / "z.txt" / "occupied");
  OutputSet set(dir_);
  set.write_text("a.txt", "new a");
  set.write_text("z.txt", "new z");
  std::string msg;
  try {
    set.commit();
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("cannot move"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Is a directory"), std::string::npos) << msg;
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_NE(e.path().filename().string().find(".old-"), 0u) << e.path();
}

TEST_F(OutputSetTest, TemporariesOfDeadRunsGoThoseOfRunningOnesStay) {
  const std::string dead = std::to_string(dead_pid()), live = std::to_string(::getppid());
  put(dir_ / (".result.h5.tmp-" + dead), "killed");
  put(dir_ / "sub" / (".history.csv.tmp-" + dead), "killed");
  put(dir_ / (".result.h5.tmp-" + live), "running");
  put(dir_ / ".notes.tmp-draft", "the user's");
  OutputSet set(dir_);
  EXPECT_FALSE(fs::exists(dir_ / (".result.h5.tmp-" + dead)));
  EXPECT_FALSE(fs::exists(dir_ / "sub" / (".history.csv.tmp-" + dead)));
  EXPECT_TRUE(fs::exists(dir_ / (".result.h5.tmp-" + live)));
  EXPECT_TRUE(fs::exists(dir_ / ".notes.tmp-draft"));
}

// A run killed (-9) halfway through its renames left a journal: a.txt already replaced (its
// backup beside it), c.txt new. The next run puts the folder back as it was before that commit.
TEST_F(OutputSetTest, AnInterruptedCommitIsRolledBackByTheNextRun) {
  const std::string pid = std::to_string(dead_pid());
  put(dir_ / (".a.txt.old-" + pid), "old a");
  put(dir_ / "a.txt", "new a");
  put(dir_ / "sub" / (".b.txt.old-" + pid), "old b");
  put(dir_ / "c.txt", "new c");
  put(dir_ / (".bdem-commit.tmp-" + pid), "b a.txt\nb sub/b.txt\nn c.txt\n");
  put(dir_ / "sub" / (".b.txt.tmp-" + pid), "new b, not yet renamed");
  OutputSet set(dir_);
  EXPECT_EQ(slurp(dir_ / "a.txt"), "old a");
  EXPECT_EQ(slurp(dir_ / "sub" / "b.txt"), "old b");
  EXPECT_FALSE(fs::exists(dir_ / "c.txt"));
  std::vector<std::string> left;
  for (const auto& e : fs::recursive_directory_iterator(dir_))
    if (e.is_regular_file()) left.push_back(fs::relative(e.path(), dir_).string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"a.txt", "sub/b.txt"}));
}

TEST(OutputFile, AFailedWriteNamesTheOsReason) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full on this machine";
  std::string msg;
  try {
    bdem::OutputFile f("/dev/full");
    f.write("x");
    f.close();
  } catch (const std::runtime_error& e) {
    msg = e.what();
  }
  EXPECT_EQ(msg, "cannot write /dev/full: No space left on device");
}

} // namespace
