#include "projection/core/atomic_file.h"

#include <gtest/gtest.h>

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
    EXPECT_NE(std::string(e.what()).find("cannot put the finished file in place"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(entries(), 1u);  // the folder, no temporary
}

}  // namespace
}  // namespace dome
