// The interactive client through a pseudo-terminal: the status line at the start of
// the prompt follows the guided hand as it moves, and the line being typed survives
// every redraw.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <jig/core/pose.h>
#include <jig/core/text.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <set>
#include <string>
#include <thread>

#include "harness.h"
#include "robot_side.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

// `jig` on the other side of a pseudo-terminal, as a person's terminal runs it.
class PtyClient {
 public:
  PtyClient(const std::string& dir, const std::string& name) {
    const std::string bin = Bin("jig");
    const std::string domain = std::to_string(TestDomain());
    winsize size{};
    size.ws_col = 200;
    size.ws_row = 40;
    pid_ = forkpty(&fd_, nullptr, nullptr, &size);
    if (pid_ == 0) {
      setenv("TERM", "xterm", 1);
      setenv("HOME", dir.c_str(), 1);
      execl(bin.c_str(), bin.c_str(), "--operator", name.c_str(), "--domain", domain.c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    fcntl(fd_, F_SETFL, fcntl(fd_, F_GETFL) | O_NONBLOCK);
  }
  ~PtyClient() {
    if (pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (fd_ >= 0) close(fd_);
  }
  bool ok() const { return pid_ > 0 && fd_ >= 0; }
  void Type(const std::string& keys) {
    ASSERT_EQ(write(fd_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  }
  // Reads what the terminal shows until `done(all output)` or the timeout.
  bool ReadUntil(const std::function<bool(const std::string&)>& done,
                 std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, 50) > 0) {
        char buf[4096];
        const ssize_t n = read(fd_, buf, sizeof buf);
        if (n > 0) out_.append(buf, static_cast<std::size_t>(n));
      }
      if (done(out_)) return true;
    }
    return done(out_);
  }
  bool ReadUntil(const std::string& text, std::chrono::milliseconds timeout) {
    const std::size_t from = out_.size();
    return ReadUntil(
        [&](const std::string& all) { return all.find(text, from) != std::string::npos; }, timeout);
  }
  const std::string& output() const { return out_; }
  // The exit status, or -1 if it did not exit within `timeout`.
  int Wait(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < until) {
      ReadUntil([](const std::string&) { return false; }, 50ms);
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string out_;
};

TEST(IntegrationTest, TheInteractivePromptFollowsTheHandAndKeepsTheTypedLine) {
  RobotSide side = StartRobot("hand_prompt");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const std::string& dir = side.dir;
  const std::string domain = std::to_string(TestDomain());
  Process& executor = side.executor;
  const core::Pose tcp = side.tcp;
  const Eigen::Vector3d target = tcp.position + Eigen::Vector3d(0.06, 0, 0);

  PtyClient pty(dir, "pat");
  ASSERT_TRUE(pty.ok());
  ASSERT_TRUE(pty.ReadUntil("pat@" + domain + "> ", 20s)) << pty.output();
  pty.Type("fixture create Point Target pose=\"" + core::FormatVector(target) + " 0 0 0\"\r");
  ASSERT_TRUE(pty.ReadUntil("created", 10s)) << pty.output();
  pty.Type("hand start device=sim\r");
  ASSERT_TRUE(pty.ReadUntil("no fixture near", 20s)) << pty.output();
  // The executor's mode and queue lead the status line.
  EXPECT_TRUE(pty.ReadUntil("[Tel ", 5s)) << pty.output();
  pty.Type("hand move 0.06 0 0 speed=0.02 wait=false\r");
  ASSERT_TRUE(pty.ReadUntil("hand moving", 10s)) << pty.output();
  // A line half typed while the hand moves: the prompt is redrawn around it.
  pty.Type("fixture li");
  const std::size_t typed_at = pty.output().size();
  const std::regex nearest(
      R"(\[hand: Target, nearest ([0-9.]+) mm[^\]]*\] pat@[0-9]+> fixture li)");
  std::set<std::string> seen;
  pty.ReadUntil(
      [&](const std::string& all) {
        const std::string since = all.substr(typed_at);
        seen.clear();
        for (std::sregex_iterator it(since.begin(), since.end(), nearest), end; it != end; ++it) {
          seen.insert((*it)[1]);
        }
        return seen.size() >= 3 && since.find("snapped Target") != std::string::npos;
      },
      30s);
  EXPECT_GE(seen.size(), 3u) << "the distance shown did not follow the hand: "
                             << pty.output().substr(typed_at);
  EXPECT_NE(pty.output().find("snapped Target", typed_at), std::string::npos) << pty.output();
  // What was typed is still the line: finishing it runs `fixture list`.
  pty.Type("st\r");
  EXPECT_TRUE(pty.ReadUntil("Point", 10s)) << pty.output().substr(typed_at);
  pty.Type("hand stop\r");
  EXPECT_TRUE(pty.ReadUntil("hand stopped", 10s)) << pty.output();
  // The hand's teleop steps are not echoed, one line each, into the terminal.
  EXPECT_EQ(pty.output().find("motion_started"), std::string::npos) << pty.output();
  pty.Type("quit\r");
  EXPECT_EQ(pty.Wait(20s), 0) << pty.output();
  executor.Signal(SIGTERM);
  EXPECT_EQ(executor.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
