#include <gtest/gtest.h>
#include <jig/core/subprocess.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace jig::core {
namespace {

using namespace std::chrono_literals;

class SubprocessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("jig-subprocess-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static std::vector<std::string> Shell(const std::string& script) {
    return {"/bin/sh", "-c", script};
  }

  std::filesystem::path dir_;
};

// Running, or stopped: not gone and not a zombie that no one has reaped yet.
bool Alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!std::getline(in, stat)) return false;
  const auto paren = stat.rfind(')');
  return paren != std::string::npos && paren + 2 < stat.size() && stat[paren + 2] != 'Z';
}

TEST_F(SubprocessTest, ReportsTheExitStatusAndAppendsOutputToTheLog) {
  const std::string log = Path("out.log");
  { std::ofstream(log) << "before\n"; }
  Subprocess p(Shell("echo out; echo err >&2; exit 7"), log);
  EXPECT_GT(p.pid(), 0);
  EXPECT_EQ(p.Wait(10s), 7);
  EXPECT_FALSE(p.running());
  EXPECT_EQ(p.Poll(), 7);  // the status stays
  EXPECT_EQ(Read(log), "before\nout\nerr\n");
  EXPECT_EQ(p.log(), log);
}

TEST_F(SubprocessTest, StandardInputIsEmptyAndTheEnvironmentIsOursWithOverrides) {
  const std::string log = Path("env.log");
  SubprocessOptions options;
  options.env = {{"JIG_SUBPROCESS_TEST", "set"}, {"HOME", "/nowhere"}};
  Subprocess p(Shell("cat; echo \"$JIG_SUBPROCESS_TEST $HOME ${PATH:+path}\""), log, options);
  EXPECT_EQ(p.Wait(10s), 0);
  EXPECT_EQ(Read(log), "set /nowhere path\n");
}

TEST_F(SubprocessTest, WaitTimesOutWhileItRunsAndASignalEndsIt) {
  Subprocess p(Shell("exec sleep 30"), Path("sleep.log"));
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(p.Wait(100ms), std::nullopt);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 100ms);
  EXPECT_TRUE(p.running());
  p.Signal(SIGTERM);
  EXPECT_EQ(p.Wait(10s), 128 + SIGTERM);
}

TEST_F(SubprocessTest, KillReachesTheWholeProcessGroup) {
  const std::string pid_file = Path("grandchild.pid");
  SubprocessOptions options;
  options.own_group = true;
  Subprocess p(Shell("sleep 30 & echo $! > " + pid_file + "; wait"), Path("group.log"), options);
  std::string text;
  for (int i = 0; i < 500 && text.find('\n') == std::string::npos; ++i) {
    std::this_thread::sleep_for(10ms);
    text = Read(pid_file);
  }
  ASSERT_NE(text.find('\n'), std::string::npos) << "the shell never started its child";
  const pid_t grandchild = std::stoi(text);
  ASSERT_TRUE(Alive(grandchild));
  p.Kill();
  EXPECT_EQ(p.Poll(), 128 + SIGKILL);
  // The grandchild is not ours to reap: killed, it is at most a zombie of init's.
  for (int i = 0; i < 500 && Alive(grandchild); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(Alive(grandchild));
}

TEST_F(SubprocessTest, StopSendsTermAndKillsAfterTheGrace) {
  Subprocess polite(Shell("trap 'exit 3' TERM; while :; do sleep 0.01; done"), Path("a.log"));
  std::this_thread::sleep_for(200ms);  // the trap is set
  polite.Stop(5s);
  EXPECT_EQ(polite.Poll(), 3);

  Subprocess stubborn(Shell("trap '' TERM; while :; do sleep 0.01; done"), Path("b.log"));
  std::this_thread::sleep_for(200ms);
  const auto start = std::chrono::steady_clock::now();
  stubborn.Stop(300ms);
  EXPECT_GE(std::chrono::steady_clock::now() - start, 300ms);
  EXPECT_EQ(stubborn.Poll(), 128 + SIGKILL);
}

TEST_F(SubprocessTest, DestructionKillsAProcessStillRunning) {
  pid_t pid = -1;
  {
    Subprocess p(Shell("exec sleep 30"), Path("d.log"));
    pid = p.pid();
    ASSERT_TRUE(Alive(pid));
  }
  EXPECT_FALSE(Alive(pid));  // killed and reaped: no zombie left either
}

TEST_F(SubprocessTest, OutputLineByLineGoesToTheCallbackAndTheLog) {
  const std::string log = Path("lines.log");
  std::mutex mutex;
  std::vector<std::string> lines;
  SubprocessOptions options;
  options.on_line = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    lines.push_back(line);
  };
  Subprocess p(Shell("echo one; echo two >&2; printf three"), log, options);
  EXPECT_EQ(p.Wait(10s), 0);  // the reader has finished once the status is known
  std::lock_guard<std::mutex> lock(mutex);
  EXPECT_EQ(lines, (std::vector<std::string>{"one", "two", "three"}));
  EXPECT_EQ(Read(log), "one\ntwo\nthree");
}

TEST_F(SubprocessTest, MovingKeepsOneOwner) {
  Subprocess a(Shell("exit 4"), Path("m.log"));
  Subprocess b = std::move(a);
  EXPECT_EQ(b.Wait(10s), 4);
}

TEST_F(SubprocessTest, AProgramThatCannotStartThrowsWithTheReason) {
  try {
    Subprocess p({Path("missing-program")}, Path("x.log"));
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot start " + Path("missing-program") + ": No such file or directory");
  }
  try {
    Subprocess p(Shell("true"), Path("no-such-dir/x.log"));
    ADD_FAILURE() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot start /bin/sh: cannot write the log '" +
                                         Path("no-such-dir/x.log") +
                                         "': No such file or directory");
  }
}

}  // namespace
}  // namespace jig::core
