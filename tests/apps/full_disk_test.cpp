// A disk that fills up mid-run is reported like bad input (exit 2, one line
// naming the file) and leaves nothing behind: not a truncated frame, not a
// run log cut short with exit 0 (issue 20). The full disk is a 64 KiB tmpfs,
// which needs root (CI's container has it); elsewhere the test is skipped
// and says so.
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "tests/apps/cli_test_util.h"

namespace dome::test {
namespace {

class FullDisk : public ::testing::Test {
 protected:
  void SetUp() override {
    disk_ = dir_.path() / "disk";
    std::filesystem::create_directories(disk_);
    if (::mount("tmpfs", disk_.c_str(), "tmpfs", 0, "size=64k") != 0)
      GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << std::strerror(errno);
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) ::umount(disk_.c_str());
  }
  size_t entries() const {
    return static_cast<size_t>(std::distance(std::filesystem::directory_iterator(disk_),
                                             std::filesystem::directory_iterator()));
  }

  TempDir dir_;
  std::filesystem::path disk_;
  bool mounted_ = false;
};

TEST_F(FullDisk, StitchedFrameTooBigForTheDiskIsExitTwoAndNothing) {
  ASSERT_EQ(run_dome({"faces", "--kind", "direction", "--face-px", "256", "--out", dir_.file("faces")}).exit_code, 0);
  // A 16-bit direction-coded frame of 1024 x 768 is megabytes: far over 64 KiB.
  const RunResult r = run_dome({"stitch", "--settings", "0,0,0,0", "--faces", dir_.file("faces"), "--out",
                                (disk_ / "frame.png").string()});
  expect_bad_input(r, "frame.png");
  EXPECT_EQ(entries(), 0u) << "a temporary or a truncated frame was left";
}

TEST_F(FullDisk, RunLogThatFillsTheDiskIsExitTwo) {
  const std::string script = dir_.write("s.csv", "t,left,right\n0,50,50\n60,0,0\n");
  // A minute at 50 lines a second is ~300 KiB of log.
  const RunResult r = run_dome({"sim", "--world", "hall", "--script", script, "--log", (disk_ / "run.csv").string()});
  expect_bad_input(r, "run.csv");
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dome::test
