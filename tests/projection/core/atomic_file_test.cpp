#include "projection/core/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "projection/core/error.h"

namespace dome {
namespace {

namespace fs = std::filesystem;

class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("dome_atomic_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  size_t entries() const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  fs::path dir_;
};

TEST_F(AtomicFileTest, CommitReplacesTarget) {
  const std::string path = (dir_ / "out.csv").string();
  write_file_atomic(path, "old\n");
  write_file_atomic(path, "new\n");
  std::ifstream in(path);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "new");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFileTest, AbandonedWriteLeavesNothing) {
  const std::string path = (dir_ / "frame.png").string();
  {
    AtomicFile f(path);
    EXPECT_EQ(fs::path(f.temp_path()).extension(), ".png");
    f.stream() << "half";
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicFileTest, MissingFolderIsAnInputError) {
  EXPECT_THROW(write_file_atomic((dir_ / "no" / "out.csv").string(), "x"), InputError);
}

TEST_F(AtomicFileTest, AFolderInTheWayIsAnInputErrorAndLeavesNoTemporary) {
  // Once a std::filesystem / runtime_error: exit 1 instead of 2.
  fs::create_directories(dir_ / "out.csv");
  try {
    write_file_atomic((dir_ / "out.csv").string(), "x");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "out.csv").string());
    EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), 1u);  // the folder, no temporary
}

TEST_F(AtomicFileTest, ADeviceOrFifoIsNeverReplaced) {
  // As root, renaming over /dev/null would replace the device with a file.
  const fs::path fifo = dir_ / "frame.png";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(write_file_atomic(fifo.string(), "x"), InputError);
  EXPECT_TRUE(fs::is_fifo(fifo));
  EXPECT_EQ(entries(), 1u);
}

// The pid of a process that has ended.
pid_t dead_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

TEST_F(AtomicFileTest, TemporariesOfEndedProcessesAreSweptOthersKept) {
  const std::string dead = ".frame.tmp-" + std::to_string(dead_pid()) + "-12345.png";
  const std::string alive = ".frame.tmp-1-12345.png";  // init runs as long as the machine
  const std::string other = ".hidden.tmp-notapid.png";
  for (const std::string& name : {dead, alive, other}) std::ofstream(dir_ / name) << "half";
  write_file_atomic((dir_ / "other.csv").string(), "x\n");
  EXPECT_FALSE(fs::exists(dir_ / dead));
  EXPECT_TRUE(fs::exists(dir_ / alive));
  EXPECT_TRUE(fs::exists(dir_ / other));
  EXPECT_EQ(sweep_stale_temporaries(dir_.string()), 0);
}

TEST_F(AtomicFileTest, OutputSetPutsAllInPlaceOrNone) {
  const std::string a = (dir_ / "a.csv").string(), b = (dir_ / "b.csv").string();
  {
    OutputSet set;
    set.write(a, "a\n");
    set.write(b, "b\n");
    EXPECT_EQ(entries(), 2u);  // two temporaries, no output yet
    EXPECT_FALSE(fs::exists(a));
  }  // abandoned: a run that failed after writing both
  EXPECT_EQ(entries(), 0u);
  OutputSet set;
  set.write(a, "a\n");
  set.write(b, "b\n");
  set.commit();
  EXPECT_TRUE(fs::exists(a));
  EXPECT_TRUE(fs::exists(b));
  EXPECT_EQ(entries(), 2u);
}

}  // namespace
}  // namespace dome
