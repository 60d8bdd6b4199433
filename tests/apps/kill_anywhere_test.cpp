// Killing a run at any moment leaves, at every output path, either the
// complete result or nothing, and the next run leaves no temporaries
// (SPEC §11, issue 20). Each run is SIGKILLed at times spread over its own
// duration (measured first), and every output path is then compared with the
// result of an uninterrupted run, byte for byte.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/apps/cli_test_util.h"

extern char** environ;

namespace dome::test {
namespace {

namespace fs = std::filesystem;

// Starts dome with `args` (stdout and stderr to /dev/null) and returns its pid.
pid_t spawn_dome(const std::vector<std::string>& args) {
  std::vector<std::string> all = {DOME_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, DOME_BINARY, &io, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&io);
  if (rc != 0) ADD_FAILURE() << "cannot start " << DOME_BINARY;
  return pid;
}

// Exit status of a run left alone.
int run_to_end(const std::vector<std::string>& args) {
  const pid_t pid = spawn_dome(args);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every regular file under `root`, by path relative to it.
std::map<std::string, std::string> files_under(const fs::path& root) {
  std::map<std::string, std::string> out;
  std::error_code ec;
  if (!fs::exists(root, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) out[fs::relative(e.path(), root).string()] = slurp(e.path());
  return out;
}

bool is_temporary(const std::string& relative) {
  return fs::path(relative).filename().string().find(".tmp-") != std::string::npos;
}

struct KillCase {
  std::string name;
  // Arguments after `dome`; "{out}" is the folder every output goes into,
  // "{in}" the folder of the shared inputs.
  std::vector<std::string> args;
  // The outputs are the same bytes on every run. A lens file is not: its
  // statistics hold the solver's timings.
  bool deterministic = true;
};

// `contents` is a whole output like `reference`: the same bytes, or, for a
// run whose outputs hold timings, a whole JSON document with the same keys
// or a CSV with the same number of complete lines.
bool whole(const std::string& name, const std::string& contents, const std::string& reference, bool deterministic) {
  if (contents == reference) return true;
  if (deterministic) return false;
  const std::string ext = fs::path(name).extension().string();
  if (ext == ".json") {
    const auto j = nlohmann::json::parse(contents, nullptr, false);
    const auto r = nlohmann::json::parse(reference);
    if (j.is_discarded() || !j.is_object()) return false;
    for (const auto& [key, value] : r.items())
      if (!j.contains(key)) return false;
    return true;
  }
  const auto lines = [](const std::string& t) { return std::count(t.begin(), t.end(), '\n'); };
  return !contents.empty() && contents.back() == '\n' && lines(contents) == lines(reference);
}
void PrintTo(const KillCase& c, std::ostream* os) { *os << c.name; }

class KillAnywhere : public ::testing::TestWithParam<KillCase> {};

std::vector<std::string> with_out(const std::vector<std::string>& args, const std::string& out) {
  std::vector<std::string> r;
  for (std::string a : args) {
    for (size_t at = a.find("{out}"); at != std::string::npos; at = a.find("{out}")) a.replace(at, 5, out);
    r.push_back(a);
  }
  return r;
}

TEST_P(KillAnywhere, LeavesTheWholeResultOrNothing) {
  const KillCase& c = GetParam();
  TempDir dir;
  // The inputs some cases read.
  ASSERT_EQ(run_to_end({"faces", "--kind", "smooth", "--face-px", "64", "--out", dir.file("faces")}), 0);

  // The reference: an uninterrupted run, timed.
  const fs::path reference = dir.path() / "reference";
  fs::create_directories(reference);
  std::vector<std::string> args = c.args;
  for (std::string& a : args)
    for (size_t at = a.find("{in}"); at != std::string::npos; at = a.find("{in}")) a.replace(at, 4, dir.path().string());
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(run_to_end(with_out(args, reference.string())), 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto expected = files_under(reference);
  ASSERT_FALSE(expected.empty());

  // Kill a run at 16 moments from its start to past its end, into one
  // folder: stale temporaries of earlier kills must not confuse later runs.
  const fs::path out = dir.path() / "killed";
  fs::create_directories(out);
  constexpr int kKills = 16;
  int partial = 0;
  for (int k = 0; k < kKills; ++k) {
    const pid_t pid = spawn_dome(with_out(args, out.string()));
    std::this_thread::sleep_for(std::chrono::duration<double>(run_s * 1.1 * k / (kKills - 1)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    for (const auto& [name, contents] : files_under(out)) {
      if (is_temporary(name)) {
        ++partial;
        continue;
      }
      const auto it = expected.find(name);
      ASSERT_NE(it, expected.end()) << "kill " << k << " left an unexpected file " << name;
      EXPECT_TRUE(whole(name, contents, it->second, c.deterministic))
          << "kill " << k << ": " << name << " is not whole (" << contents.size() << " bytes, the reference "
          << it->second.size() << ")";
    }
  }
  // The next run completes, leaves every output whole, and sweeps the
  // temporaries of the killed ones.
  ASSERT_EQ(run_to_end(with_out(args, out.string())), 0);
  const auto after = files_under(out);
  for (const auto& [name, contents] : after) EXPECT_FALSE(is_temporary(name)) << name << " left behind";
  EXPECT_EQ(after.size(), expected.size());
  for (const auto& [name, contents] : expected) {
    const auto it = after.find(name);
    ASSERT_NE(it, after.end()) << name;
    EXPECT_TRUE(whole(name, it->second, contents, c.deterministic)) << name;
  }
  RecordProperty("run_s", std::to_string(run_s));
  RecordProperty("temporaries_seen", partial);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, KillAnywhere,
    ::testing::Values(
        KillCase{"stitch_frame_mesh_maps",
                 {"stitch", "--settings", "0.43,-0.28,0,-0.6", "--faces", "{in}/faces", "--out", "{out}/frame.png",
                  "--mesh-out", "{out}/mesh.txt", "--maps-out", "{out}/maps.npy"}},
        KillCase{"faces", {"faces", "--kind", "direction", "--face-px", "256", "--out", "{out}/faces"}},
        KillCase{"lens_fit_and_readings",
                 {"lens", "fit", "--survey", std::string(DOME_SOURCE_DIR) + "/testdata/survey/survey.json", "--out",
                  "{out}/lens.json", "--readings-out", "{out}/readings.csv"},
                 false},
        KillCase{"drive_headless_frames",
                 {"drive", "--headless", "--frames", "12", "--save-every", "3", "--face-px", "128", "--out",
                  "{out}/frames"}}),
    [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace dome::test
