// The interactive client through a pseudo-terminal: the status line at the start of
// the prompt follows the guided hand as it moves, shows the other operators' activity and
// the progress of plans and segments, and the line being typed survives every redraw;
// Tab completes fixture names; Ctrl-C drops a line or stops a command, twice leaves.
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
#include "readiness.h"
#include "robot_side.h"
#include "valve_services.h"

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
  // Whether the client has not exited (yet).
  bool Running() const { return pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == 0; }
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
  // Until `text` shows, ending in what arrives from now on (a prompt already shown, then
  // the typed line's echo, count).
  bool ReadUntil(const std::string& text, std::chrono::milliseconds timeout) {
    const std::size_t from = out_.size() + 1 > text.size() ? out_.size() + 1 - text.size() : 0;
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

// Tab completes a fixture's name; another real client's edit is printed above the line
// being typed, which stays intact; what the other operator edits shows in the status line
// until it leaves; Ctrl-C drops the typed line (it does not run) and does not end the
// client, stops a running command, and a second Ctrl-C in a row leaves; so does Ctrl-D.
TEST(IntegrationTest, TheInteractiveClientCompletesShowsRemoteEditsAndHandlesCtrlC) {
  const std::string dir = TestDir("terminal_keys");
  const std::string prompt = "pat@" + std::to_string(TestDomain()) + "> ";
  PtyClient pty(dir, "pat");
  ASSERT_TRUE(pty.ok());
  ASSERT_TRUE(pty.ReadUntil(prompt, 20s)) << pty.output();
  Process rem = StartClient(dir, "rem",
                            "fixture create Point LeftValve pose=\"1 0 1 0 0 0\"\n"
                            "fixture create Point RightValve pose=\"1 0.5 1 0 0 0\"\n"
                            "wait said go timeout=60\n"
                            "fixture edit LeftValve\n"
                            "fixture set LeftValve pose=\"1 0.1 1 0 0 0\"\n"
                            "wait said bye timeout=60\n");
  ASSERT_TRUE(pty.ReadUntil("* rem created RightValve (r1)", 20s)) << pty.output();

  // Tab completion: "Le" is LeftValve alone; the completed line runs.
  pty.Type("fixture show Le\t");
  ASSERT_TRUE(pty.ReadUntil("ftValve ", 5s)) << pty.output();
  pty.Type("\r");
  EXPECT_TRUE(pty.ReadUntil("LeftValve (Point) r1 by rem", 10s)) << pty.output();
  // A wizard's name, then its fixtures; Ctrl-U clears the line again.
  pty.Type("wizard pi\t");
  ASSERT_TRUE(pty.ReadUntil("wizard pick ", 5s)) << pty.output();
  pty.Type("Ri\t");
  ASSERT_TRUE(pty.ReadUntil("wizard pick RightValve ", 5s)) << pty.output();
  pty.Type("\x15");

  // Ctrl-C while typing drops the line and keeps the client.
  pty.Type("fixture li");
  ASSERT_TRUE(pty.ReadUntil(prompt + "fixture li", 5s)) << pty.output();
  const std::size_t dropped_at = pty.output().size();
  pty.Type("\x03");
  ASSERT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        const std::size_t said = all.find("^C (Ctrl-C again or Ctrl-D to leave)", dropped_at);
        return said != std::string::npos && all.find(prompt, said) != std::string::npos;
      },
      5s))
      << pty.output();
  EXPECT_TRUE(pty.Running()) << "one Ctrl-C ended the client: " << pty.output();

  // A remote edit while a line is half typed: printed above it, the line redrawn intact.
  pty.Type("fixture li");
  ASSERT_TRUE(pty.ReadUntil(prompt + "fixture li", 5s)) << pty.output();
  const std::size_t edit_at = pty.output().size();
  Process go = StartClient(dir, "go", "wait readers 2\nsay go\n");
  ASSERT_TRUE(pty.ReadUntil("* rem updated LeftValve (r2)", 20s)) << pty.output().substr(edit_at);
  // The event came after the prompt; the prompt with the typed line is shown again after it,
  // with what rem edits in the status line.
  const std::regex redrawn(R"(\* rem updated LeftValve \(r2\)[\s\S]*\[rem editing LeftValve\] )" +
                           std::string("pat@[0-9]+> fixture li"));
  EXPECT_TRUE(pty.ReadUntil(
      [&](const std::string& all) { return std::regex_search(all.substr(edit_at), redrawn); }, 5s))
      << pty.output().substr(edit_at);
  pty.Type("st\r");
  // The list shows LeftValve at r2: the finished line was `fixture list`.
  EXPECT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        return std::regex_search(all.substr(edit_at), std::regex(R"(LeftValve +Point +r2 )"));
      },
      10s))
      << pty.output().substr(edit_at);
  EXPECT_EQ(go.Wait(20s), 0) << ReadFile(dir + "/go.log");

  // A dropped line does not run: the deletion typed, then Ctrl-C, leaves RightValve.
  pty.Type("fixture delete RightValve");
  ASSERT_TRUE(pty.ReadUntil(prompt + "fixture delete RightValve", 5s)) << pty.output();
  pty.Type("\x03");
  ASSERT_TRUE(pty.ReadUntil("^C (Ctrl-C again or Ctrl-D to leave)", 5s)) << pty.output();
  pty.Type("fixture show RightValve\r");
  EXPECT_TRUE(pty.ReadUntil("RightValve (Point) r1 by rem", 10s)) << pty.output();
  EXPECT_EQ(pty.output().find("deleted RightValve"), std::string::npos) << pty.output();

  // While a command runs, the status line shows what runs, and events are printed as they
  // come: rem leaves during the sleep, its activity is printed and leaves the status line.
  const std::size_t sleep_at = pty.output().size();
  pty.Type("sleep 60\r");
  ASSERT_TRUE(pty.ReadUntil("... sleep 60 (Ctrl-C stops it)", 5s)) << pty.output().substr(sleep_at);
  EXPECT_NE(pty.output().find("[rem editing LeftValve] ... sleep 60", sleep_at), std::string::npos)
      << pty.output().substr(sleep_at);
  Process bye = StartClient(dir, "bye", "say bye\n");
  EXPECT_EQ(bye.Wait(20s), 0) << ReadFile(dir + "/bye.log");
  EXPECT_EQ(rem.Wait(20s), 0) << ReadFile(dir + "/rem.log");
  ASSERT_TRUE(pty.ReadUntil("* rem is idle", 10s)) << pty.output().substr(sleep_at);
  const std::size_t idle_at = pty.output().find("* rem is idle", sleep_at);
  // Still sleeping: no prompt since the sleep began.
  EXPECT_EQ(pty.output().find(prompt, pty.output().find("... sleep 60", sleep_at)),
            std::string::npos)
      << pty.output().substr(sleep_at);
  ASSERT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        return all.find("... sleep 60 (Ctrl-C stops it)", idle_at) != std::string::npos;
      },
      5s))
      << pty.output().substr(idle_at);
  EXPECT_EQ(pty.output().find("[rem editing", idle_at), std::string::npos)
      << pty.output().substr(idle_at);
  // Ctrl-C while a command runs stops the command, not the client, and does not count
  // towards leaving: the next Ctrl-C at the prompt only drops the line.
  const auto stopped_from = std::chrono::steady_clock::now();
  pty.Type("\x03");
  ASSERT_TRUE(pty.ReadUntil(prompt, 5s)) << pty.output().substr(idle_at);
  EXPECT_LT(std::chrono::steady_clock::now() - stopped_from, 5s);
  EXPECT_TRUE(pty.Running()) << pty.output();
  const std::size_t list_at = pty.output().size();
  pty.Type("fixture list\r");
  ASSERT_TRUE(pty.ReadUntil("RightValve", 10s)) << pty.output();
  // Keys typed while the command's output ends and the line editor takes the terminal
  // back can be lost with the mode change: wait for the prompt and one redraw of it,
  // which the editor's key loop makes.
  ASSERT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        const std::size_t first = all.find(prompt, all.find("RightValve", list_at));
        return first != std::string::npos && all.find(prompt, first + 1) != std::string::npos;
      },
      10s))
      << pty.output().substr(list_at);

  // Two Ctrl-Cs in a row: the first drops the line, the second leaves, cleanly.
  pty.Type("fixture");
  ASSERT_TRUE(pty.ReadUntil(prompt + "fixture", 5s)) << pty.output();
  pty.Type("\x03");
  ASSERT_TRUE(pty.ReadUntil("^C (Ctrl-C again or Ctrl-D to leave)", 5s)) << pty.output();
  pty.Type("\x03");
  EXPECT_EQ(pty.Wait(20s), 0) << pty.output();
  // The dropped lines are not in the history; the lines run are.
  // (The line editor writes a space in the history file as \040.)
  const std::string history =
      std::regex_replace(ReadFile(dir + "/.jig_history"), std::regex(R"(\\040)"), " ");
  EXPECT_NE(history.find("fixture show RightValve"), std::string::npos) << history;
  EXPECT_EQ(history.find("fixture delete"), std::string::npos) << history;

  // Ctrl-D on an empty line leaves too.
  PtyClient quinn(dir, "quinn");
  ASSERT_TRUE(quinn.ok());
  ASSERT_TRUE(quinn.ReadUntil("quinn@", 20s)) << quinn.output();
  // A key typed before the line editor reads keys (its first prompt is printed a moment
  // before) can be lost with the terminal's mode change: wait for the prompt's first
  // redraw, which the editor's key loop makes.
  ASSERT_TRUE(quinn.ReadUntil(
      [](const std::string& all) {
        const std::size_t first = all.find("quinn@");
        return first != std::string::npos && all.find("quinn@", first + 1) != std::string::npos;
      },
      20s))
      << quinn.output();
  quinn.Type("\x04");
  EXPECT_EQ(quinn.Wait(20s), 0) << quinn.output();
}

// While this operator's plan is computed the status line shows a spinner and the seconds
// waited; while a segment runs, its plan, segment i/n and how far along its trajectory it
// is, growing, with the queue behind it.
TEST(IntegrationTest, TheInteractivePromptShowsPlanningAndSegmentProgress) {
  // Real time: a segment lasts long enough to be seen going.
  Services services("terminal_progress", "1");
  const std::string& dir = services.dir;
  const std::string domain = std::to_string(TestDomain());
  Process ana = StartClient(dir, "ana", kLeverFixtures);
  ASSERT_EQ(ana.Wait(30s), 0) << ReadFile(dir + "/ana.log");
  PtyClient pty(dir, "pat");
  ASSERT_TRUE(pty.ok());
  ASSERT_TRUE(pty.ReadUntil("pat@" + domain + "> ", 20s)) << pty.output();
  ASSERT_TRUE(pty.ReadUntil("[Trj idle, 0 queued] ", 20s)) << pty.output();
  pty.Type("fixture list\r");
  ASSERT_TRUE(pty.ReadUntil("LeverHandle", 20s)) << pty.output();
  const std::size_t plan_at = pty.output().size();
  pty.Type("plan Plan(to=LeverHandle.pregrasp) budget=10\r");
  EXPECT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        return std::regex_search(all.substr(plan_at),
                                 std::regex(R"(\[[|/\\-] planning pat-1 [0-9]+\.[0-9] s\])"));
      },
      20s))
      << pty.output().substr(plan_at);
  ASSERT_TRUE(pty.ReadUntil("* plan pat-1 (pat): 1 segments", 60s)) << pty.output().substr(plan_at);
  // Answered: no longer shown as being computed.
  const std::size_t answered_at = pty.output().size();
  pty.Type("plans\r");
  const std::regex listed("pat-1 +pat +success[^\n]*\n[^\n]*pat@" + domain + "> ");
  ASSERT_TRUE(pty.ReadUntil(
      [&](const std::string& all) { return std::regex_search(all.substr(answered_at), listed); },
      10s))
      << pty.output().substr(answered_at);
  // The prompt after the list (the one before may have been drawn before the answer came).
  const std::size_t listed_at = pty.output().find("success", answered_at);
  EXPECT_EQ(pty.output().find("planning pat-1", listed_at), std::string::npos)
      << pty.output().substr(answered_at);
  const std::size_t run_at = pty.output().size();
  pty.Type("execute pat-1\r");
  const std::regex progress(R"(\[pat-1 segment 1/1 ([0-9]+)% ([0-9.]+)/([0-9.]+) s\])");
  std::set<int> percents;
  pty.ReadUntil(
      [&](const std::string& all) {
        const std::string since = all.substr(run_at);
        percents.clear();
        for (std::sregex_iterator it(since.begin(), since.end(), progress), end; it != end; ++it) {
          percents.insert(std::stoi((*it)[1]));
        }
        // It ended, or the robot said why not.
        return since.find("segment_ended pat-1/0") != std::string::npos ||
               since.find("! robot") != std::string::npos;
      },
      60s);
  EXPECT_NE(pty.output().find("segment_ended pat-1/0", run_at), std::string::npos)
      << pty.output().substr(run_at);
  EXPECT_GE(percents.size(), 3u) << "the segment's progress did not grow: "
                                 << pty.output().substr(run_at);
  if (!percents.empty()) {
    EXPECT_LE(*percents.rbegin(), 100);
    EXPECT_LT(*percents.begin(), *percents.rbegin());
  }
  const std::size_t ended_at = pty.output().find("segment_ended pat-1/0", run_at);
  EXPECT_TRUE(pty.ReadUntil(
      [&](const std::string& all) {
        // The idle status, whatever the link part after it says, then the prompt.
        static const std::regex idle(R"(\[Trj idle, 0 queued\] (\[rtt [^\]]*\] )?pat@)");
        return ended_at != std::string::npos && std::regex_search(all.substr(ended_at), idle);
      },
      20s))
      << pty.output().substr(run_at);
  pty.Type("quit\r");
  EXPECT_EQ(pty.Wait(20s), 0) << pty.output();
  for (Process* p : {&services.executor, &services.planner, &services.world}) p->Signal(SIGTERM);
  EXPECT_EQ(services.executor.Wait(10s), 0);
  EXPECT_EQ(services.planner.Wait(10s), 0);
  EXPECT_EQ(services.world.Wait(10s), 0);
}

}  // namespace
}  // namespace jig::testing
