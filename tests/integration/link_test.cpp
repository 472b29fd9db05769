// The link harness over real namespaces, veth, tc and the delay line: delay, rate,
// loss and alternation measured with real packets, and jig-link's refusals and its
// clean-up after a crash and after Ctrl-C. Needs root; says so and skips otherwise.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <harness.h>
#include <jig/link/harness.h>
#include <netinet/in.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "link_dds_scenario.h"

namespace jig::link {
namespace {

using Clock = std::chrono::steady_clock;
using jig::testing::Bin;
using jig::testing::Process;
using jig::testing::ReadFile;
using jig::testing::TestDir;

sockaddr_in Address(const std::string& ip, int port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  inet_pton(AF_INET, ip.c_str(), &a.sin_addr);
  return a;
}

bool Readable(int fd, int timeout_ms) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, timeout_ms) > 0;
}

// A UDP echo on the robot side and a client on the operator side.
struct Echo {
  explicit Echo(const LinkHarness& link) {
    server = SocketInNamespace(link.ns(Side::kRobot), SOCK_DGRAM);
    client = SocketInNamespace(link.ns(Side::kOperator), SOCK_DGRAM);
    const auto a = Address(link.address(Side::kRobot), 7400);
    bind(server, reinterpret_cast<const sockaddr*>(&a), sizeof a);
    to = a;
    thread = std::thread([this] {
      char buffer[2048];
      while (!stop) {
        if (!Readable(server, 50)) continue;
        sockaddr_in from{};
        socklen_t len = sizeof from;
        const ssize_t n =
            recvfrom(server, buffer, sizeof buffer, 0, reinterpret_cast<sockaddr*>(&from), &len);
        if (n > 0) sendto(server, buffer, n, 0, reinterpret_cast<sockaddr*>(&from), len);
      }
    });
  }
  ~Echo() {
    stop = true;
    thread.join();
    close(server);
    close(client);
  }
  // One round trip in seconds; negative when no answer came within `timeout_ms`.
  double RoundTrip(int timeout_ms) {
    const char message[] = "ping";
    const auto start = Clock::now();
    sendto(client, message, sizeof message, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    if (!Readable(client, timeout_ms)) return -1;
    char buffer[64];
    recv(client, buffer, sizeof buffer, 0);
    return std::chrono::duration<double>(Clock::now() - start).count();
  }
  int server = -1, client = -1;
  sockaddr_in to{};
  std::atomic<bool> stop{false};
  std::thread thread;
};

LinkProfile Custom(const LinkState& state) {
  LinkProfile p;
  p.name = "custom";
  p.states = {state};
  return p;
}

bool NamespaceExists(const std::string& name) {
  return std::filesystem::exists("/run/netns/" + name);
}

TEST(LinkHarnessTest, DelaysBothDirectionsByTheDrcBadProfile) {
  SKIP_WITHOUT_NAMESPACES();
  HarnessOptions options;
  options.profile = FindLinkProfile("drc-bad");
  options.tag = "t1";
  LinkHarness link(options);
  EXPECT_NE(link.shaper(), Shaper::kAuto);
  std::cout << "shaper: " << ShaperName(link.shaper()) << " (" << link.shaper_reason() << ")\n";
  Echo echo(link);
  for (int i = 0; i < 3; ++i) {
    const double rtt = echo.RoundTrip(5000);
    std::cout << "round trip " << rtt << " s\n";
    EXPECT_NEAR(rtt, 2.0, 0.2);
  }
}

TEST(LinkHarnessTest, LimitsTheRateOfATcpTransfer) {
  SKIP_WITHOUT_NAMESPACES();
  HarnessOptions options;
  options.profile = Custom({1e5, 0.01, 0});
  options.tag = "t2";
  LinkHarness link(options);
  const int server = SocketInNamespace(link.ns(Side::kOperator), SOCK_STREAM);
  const int client = SocketInNamespace(link.ns(Side::kRobot), SOCK_STREAM);
  const auto a = Address(link.address(Side::kOperator), 7401);
  ASSERT_EQ(bind(server, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(listen(server, 1), 0);
  constexpr std::size_t kBytes = 50000;
  std::thread sender([&] {
    if (connect(client, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) return;
    std::vector<char> data(kBytes, 'x');
    std::size_t sent = 0;
    while (sent < kBytes) {
      const ssize_t n = send(client, data.data() + sent, kBytes - sent, 0);
      if (n <= 0) break;
      sent += static_cast<std::size_t>(n);
    }
    shutdown(client, SHUT_WR);
  });
  const int peer = accept(server, nullptr, nullptr);
  ASSERT_GE(peer, 0);
  const auto start = Clock::now();
  std::size_t received = 0;
  char buffer[4096];
  while (Readable(peer, 20000)) {
    const ssize_t n = recv(peer, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    received += static_cast<std::size_t>(n);
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  sender.join();
  close(peer);
  close(server);
  close(client);
  EXPECT_EQ(received, kBytes);
  const double rate = received * 8 / seconds;
  std::cout << "goodput " << rate << " bit/s over " << seconds << " s\n";
  // TCP and IP headers take about 5 % of a 100 kbit/s link; slow start a little more. The
  // filled token bucket's burst leaves at once, so a short transfer may come out a little
  // above the rate (101.7 kbit/s was seen on a loaded machine).
  EXPECT_GT(rate, 80e3);
  EXPECT_LT(rate, 105e3);
}

TEST(LinkHarnessTest, DropsTheLossFraction) {
  SKIP_WITHOUT_NAMESPACES();
  HarnessOptions options;
  options.profile = Custom({0, 0.001, 0.2});
  options.shaper = Shaper::kAuto;
  options.tag = "t3";
  LinkHarness link(options);
  Echo echo(link);
  int answered = 0;
  constexpr int kTries = 200;
  for (int i = 0; i < kTries; ++i) answered += echo.RoundTrip(100) >= 0 ? 1 : 0;
  // Both ways must get through: 0.8 * 0.8 of the tries, give or take four sigma.
  std::cout << answered << " of " << kTries << " answered\n";
  EXPECT_NEAR(answered, 0.64 * kTries, 4 * std::sqrt(kTries * 0.64 * 0.36));
}

TEST(LinkHarnessTest, AlternatesBetweenItsStatesEveryPeriod) {
  SKIP_WITHOUT_NAMESPACES();
  HarnessOptions options;
  options.profile = FindLinkProfile("drc");
  options.profile.period_s = 3;
  options.tag = "t4";
  std::atomic<int> changes{0};
  options.on_change = [&](const LinkState&) { ++changes; };
  LinkHarness link(options);
  Echo echo(link);
  const double good = echo.RoundTrip(3000);
  EXPECT_NEAR(good, 0.2, 0.04);
  EXPECT_EQ(link.state().delay_s, 0.1);
  std::this_thread::sleep_for(std::chrono::milliseconds(3200));
  EXPECT_EQ(changes.load(), 1);
  EXPECT_EQ(link.state().delay_s, 1.0);
  const double bad = echo.RoundTrip(5000);
  EXPECT_NEAR(bad, 2.0, 0.2);
}

TEST(LinkHarnessTest, RemovesItsNamespacesWhenDone) {
  SKIP_WITHOUT_NAMESPACES();
  HarnessOptions options;
  options.profile = FindLinkProfile("acoustic");
  options.tag = "t5";
  {
    LinkHarness link(options);
    EXPECT_TRUE(NamespaceExists("jig-t5-robot"));
    EXPECT_TRUE(NamespaceExists("jig-t5-operator"));
  }
  EXPECT_FALSE(NamespaceExists("jig-t5-robot"));
  EXPECT_FALSE(NamespaceExists("jig-t5-operator"));
}

// Runs jig-link to its end; its output goes to DIR/NAME.log.
// Without --tag its namespaces are named after its process id, returned in `*pid`.
int RunLink(const std::string& log, const std::vector<std::string>& args,
            std::vector<std::string> prefix = {}, pid_t* pid = nullptr) {
  prefix.push_back(Bin("jig-link"));
  prefix.insert(prefix.end(), args.begin(), args.end());
  Process p(prefix, log);
  if (pid) *pid = p.pid();
  const auto status = p.Wait(std::chrono::seconds(60));
  return status ? *status : -1;
}

void ExpectNoNamespaceOf(pid_t pid) {
  EXPECT_FALSE(NamespaceExists("jig-" + std::to_string(pid) + "-robot"));
  EXPECT_FALSE(NamespaceExists("jig-" + std::to_string(pid) + "-operator"));
}

TEST(JigLinkTest, RefusesBadInputClearlyAndLeavesNothingBehind) {
  const std::string dir = TestDir("link_bad_input");
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"moon", "--", "true"},
       "jig-link: link profile must be local, drc-good, drc-bad, drc or acoustic (got 'moon')"},
      {{"drc", "--rate", "-100k", "--", "true"},
       "jig-link: --rate must not be negative (got "
       "'-100k')"},
      {{"drc", "--period", "0", "--", "true"},
       "jig-link: --period must be a number in [1, 86400] (got '0')"},
      {{"drc", "--period", "soon", "--", "true"},
       "jig-link: --period must be a number in [1, 86400] (got 'soon')"},
      {{"drc-bad", "--period", "10", "--", "true"},
       "jig-link: --period applies to an alternating profile (drc); 'drc-bad' is steady"},
      {{"drc-bad", "--gateway", "maybe", "--", "true"},
       "jig-link: --gateway must be on or off (got 'maybe')"},
      {{"drc-bad"}, "jig-link: a COMMAND after -- is required"},
  };
  int n = 0;
  for (const auto& c : cases) {
    const std::string log = dir + "/case" + std::to_string(n++) + ".log";
    pid_t pid = 0;
    EXPECT_EQ(RunLink(log, c.args, {}, &pid), 2) << c.message;
    EXPECT_NE(ReadFile(log).find(c.message), std::string::npos) << ReadFile(log);
    ExpectNoNamespaceOf(pid);
  }
}

TEST(JigLinkTest, RefusesWithoutPermissionForNamespaces) {
  const std::string dir = TestDir("link_no_permission");
  const std::string log = dir + "/run.log";
  std::vector<std::string> prefix;
  if (geteuid() == 0) {
    // As root, the refusal is shown by running as an unprivileged user.
    prefix = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--"};
  }
  pid_t pid = 0;
  EXPECT_EQ(RunLink(log, {"drc-bad", "--", "true"}, prefix, &pid), 1);
  ExpectNoNamespaceOf(pid);
  EXPECT_NE(ReadFile(log).find("jig-link: network namespaces need root (CAP_SYS_ADMIN and "
                               "CAP_NET_ADMIN); run as root"),
            std::string::npos)
      << ReadFile(log);
}

// jig-link removed both namespaces of `tag` and stopped the robot-side command whose
// process id it wrote to `pid_file`.
void ExpectNothingLeft(const std::string& tag, const std::string& pid_file) {
  EXPECT_FALSE(NamespaceExists("jig-" + tag + "-robot"));
  EXPECT_FALSE(NamespaceExists("jig-" + tag + "-operator"));
  const pid_t robot = static_cast<pid_t>(std::stol(ReadFile(pid_file)));
  EXPECT_TRUE(kill(robot, 0) != 0 && errno == ESRCH) << "robot command still running";
}

TEST(JigLinkTest, CleansUpAfterTheCommandCrashes) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("link_crash");
  const std::string log = dir + "/run.log";
  const std::string pid_file = dir + "/robot.pid";
  EXPECT_EQ(RunLink(log, {"drc-bad", "--tag", "t6", "--robot",
                          "echo $$ > " + pid_file + "; exec sleep 60", "--", "sh", "-c",
                          "sleep 1; kill -SEGV $$"}),
            128 + SIGSEGV)
      << ReadFile(log);
  ExpectNothingLeft("t6", pid_file);
}

TEST(JigLinkTest, CleansUpAfterCtrlC) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("link_interrupt");
  const std::string log = dir + "/run.log";
  const std::string pid_file = dir + "/robot.pid";
  Process p({Bin("jig-link"), "drc", "--period", "2", "--tag", "t7", "--robot",
             "echo $$ > " + pid_file + "; exec sleep 60", "--", "sleep", "60"},
            log);
  ASSERT_TRUE(jig::testing::WaitForText(log, "robot side jig-t7-robot", std::chrono::seconds(10)))
      << ReadFile(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  p.Signal(SIGINT);
  const auto status = p.Wait(std::chrono::seconds(15));
  ASSERT_TRUE(status);
  EXPECT_EQ(*status, 128 + SIGINT);
  EXPECT_NE(ReadFile(log).find("the link is now 100 kbit/s, 1 s one way"), std::string::npos)
      << ReadFile(log);
  ExpectNothingLeft("t7", pid_file);
}

TEST(JigMissionLinkTest, RefusesAShapedLinkWithoutPermissionAndBadPeriods) {
  const std::string dir = TestDir("mission_link_refusals");
  std::vector<std::string> nobody;
  if (geteuid() == 0) {
    nobody = {"/usr/bin/setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", "--"};
  }
  auto run = [&](std::vector<std::string> prefix, const std::vector<std::string>& args,
                 const std::string& log, pid_t* pid) {
    prefix.push_back(Bin("jig-mission"));
    prefix.insert(prefix.end(), args.begin(), args.end());
    Process p(prefix, dir + "/" + log);
    *pid = p.pid();
    const auto status = p.Wait(std::chrono::seconds(60));
    return status ? *status : -1;
  };
  pid_t pid = 0;
  EXPECT_EQ(run(nobody, {"valve", "--link", "drc-bad"}, "nobody.log", &pid), 1);
  EXPECT_NE(ReadFile(dir + "/nobody.log")
                .find("jig-mission: --link drc-bad runs the task across a shaped link between "
                      "network namespaces, and network namespaces need root (CAP_SYS_ADMIN and "
                      "CAP_NET_ADMIN); run as root (or use --link local to run it unshaped)"),
            std::string::npos)
      << ReadFile(dir + "/nobody.log");
  ExpectNoNamespaceOf(pid);
  EXPECT_EQ(run({}, {"valve", "--link", "drc-bad", "--link-period", "10"}, "steady.log", &pid), 2);
  EXPECT_NE(ReadFile(dir + "/steady.log")
                .find("jig-mission: --link-period applies to an alternating link (drc); "
                      "'drc-bad' is steady"),
            std::string::npos)
      << ReadFile(dir + "/steady.log");
  EXPECT_EQ(run({}, {"valve", "--link", "drc", "--link-period", "0.5"}, "short.log", &pid), 2);
  EXPECT_NE(ReadFile(dir + "/short.log").find("--link-period must be a number in [1, 86400]"),
            std::string::npos)
      << ReadFile(dir + "/short.log");
  EXPECT_EQ(run({}, {"valve", "--link", "moon"}, "moon.log", &pid), 2);
  EXPECT_NE(ReadFile(dir + "/moon.log")
                .find("link profile must be local, drc-good, drc-bad, drc or acoustic (got "
                      "'moon')"),
            std::string::npos)
      << ReadFile(dir + "/moon.log");
  ExpectNoNamespaceOf(pid);
}

TEST(LinkDdsTest, FixtureEditsAndPlansCrossADrcBadLink) {
  SKIP_WITHOUT_NAMESPACES();
  CrossADrcBadLink(TestDir("link_dds"), "t8", 7, "");
}

// The same through the link gateway: one jig-bridge per side crosses the link.
TEST(LinkDdsTest, FixtureEditsAndPlansCrossADrcBadLinkThroughBridges) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("link_dds_bridges");
  CrossADrcBadLink(dir, "t10", 191, "", /*gateway=*/true);
  // Only the two bridges met across the link: each matched the other's endpoints.
  for (const std::string side : {"robot", "operator"}) {
    const std::string log = dir + "/bridge-" + side + ".log";
    EXPECT_NE(ReadFile(log).find("link endpoints matched"), std::string::npos) << ReadFile(log);
  }
}

}  // namespace
}  // namespace jig::link
