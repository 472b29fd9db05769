// DDS Security between real processes: a PKI made by scripts/pki, the store, the
// executor and clients of every role with --security, a participant of another CA,
// the wire as a raw socket on the loopback sees it, and refused certificates.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/truth_channel.h>
#include <linux/if_ether.h>
#include <linux/if_packet.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "harness.h"
#include "readiness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

const std::string kPki = std::string(JIG_SOURCE_DIR) + "/scripts/pki";

// `scripts/pki DIR ARGS`; the test fails with its output if it does.
void Pki(const std::string& dir, const std::string& args) {
  const std::string log = dir + ".pki.log";
  const int status = std::system((kPki + " " + dir + " " + args + " >" + log + " 2>&1").c_str());
  ASSERT_EQ(status, 0) << ReadFile(log);
}

// A deployment with an operator of each role and the test's own readiness probe (a
// supervisor, so it may watch the executor); JIG_SECURITY points the test's own
// participants at it.
std::string MakeDeployment(const std::string& dir) {
  const std::string pki = dir + "/pki";
  Pki(pki, "--operators alice:observer,bob:fixturer,sam:supervisor");
  Pki(pki, "--add jig-test-readiness:supervisor");
  setenv("JIG_SECURITY", pki.c_str(), 1);
  return pki;
}

Process SecureClient(const std::string& dir, const std::string& pki, const std::string& name,
                     const std::string& script) {
  WriteFile(dir + "/" + name + ".jig", script);
  return Process({Bin("jig"), "--operator", name, "--domain", std::to_string(TestDomain()),
                  "--security", pki, "--json", "--script", dir + "/" + name + ".jig"},
                 dir + "/" + name + ".log");
}

Process SecureStore(const std::string& dir, const std::string& pki) {
  return Process({Bin("jig-store"), "--domain", std::to_string(TestDomain()), "--security", pki,
                  "--db", dir + "/store.db"},
                 dir + "/store.log");
}

// The error of the only result of `command` in `log` ("" when it succeeded).
std::string ErrorOfOnly(const std::string& log, const std::string& command) {
  const auto results = Results(log, command);
  if (results.size() != 1) return "(" + std::to_string(results.size()) + " results)";
  return Field(results[0], "error");
}

std::vector<std::string> ListedFixtures(const std::string& log) {
  const auto lists = Results(log, "fixture list");
  if (lists.empty()) return {"(no list)"};
  return Names(lists.back(), "fixtures");
}

TEST(SecurityTest, EachRoleWritesOnlyWhatItMayAndARefusalIsClear) {
  const std::string dir = TestDir("security-roles");
  const std::string pki = MakeDeployment(dir);
  const std::string domain = std::to_string(TestDomain());
  Process store = SecureStore(dir, pki);
  Process executor({Bin("jig-executor"), "--domain", domain, "--security", pki, "--scene",
                    std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--speed", "20"},
                   dir + "/executor.log");
  Readiness ready;
  ASSERT_TRUE(ready.WaitForExecutor(30s)) << ready.missing() << ReadFile(executor.log());
  ASSERT_TRUE(ready.WaitForFixtureReaders(1, 30s)) << ready.missing() << ReadFile(store.log());

  // The test's own view of the executor (its probe is a supervisor).
  dds::Participant participant(
      dds::ParticipantOptions::FromEnv(TestDomain(), "jig-test-readiness"));
  dds::ExecutorClient watch(participant, "test", [](const dds::ExecutorEventView&) {});
  ASSERT_TRUE(watch.WaitUntil([](const auto& s, const auto&) { return s.valid; }, 20s));

  // The simulator's truth is the judge's: a supervisor may not even read it; jig-mission
  // reads it.
  EXPECT_THROW(dds::TruthSubscriber refused(participant), std::runtime_error);
  {
    dds::Participant judge(dds::ParticipantOptions::FromEnv(TestDomain(), "jig-mission"));
    dds::TruthSubscriber truth(judge);
    bool heard = false;
    for (int i = 0; i < 400 && !heard; ++i) {
      heard = truth.truth().valid;
      if (!heard) std::this_thread::sleep_for(50ms);
    }
    EXPECT_TRUE(heard) << "jig-mission heard no truth from the executor";
  }

  // An observer: no fixture, no release; the stop is everyone's.
  Process alice = SecureClient(dir, pki, "alice",
                               "fixture create GraspCylinder Spy radius=0.05 length=0.3\n"
                               "estop\n"
                               "estop release\n"
                               "say hello from alice\n");
  ASSERT_TRUE(alice.Wait(60s).has_value());
  const std::string alog = dir + "/alice.log";
  EXPECT_EQ(ErrorOfOnly(alog, "fixture create"),
            "operator 'alice' (observer) may not write fixtures")
      << ReadFile(alog);
  const auto stops = Results(alog, "estop");
  ASSERT_EQ(stops.size(), 2u) << ReadFile(alog);
  EXPECT_EQ(Field(stops[0], "ok"), "true") << stops[0];
  EXPECT_EQ(Field(stops[1], "error"),
            "operator 'alice' (observer) may not write executor commands");
  EXPECT_EQ(ErrorOfOnly(alog, "say"), "") << ReadFile(alog);
  EXPECT_TRUE(
      watch.WaitUntil([](const auto& s, const auto&) { return s.state == "estopped"; }, 20s))
      << watch.status().state << ReadFile(executor.log());

  // A fixturer: fixtures yes, commands to the executor no.
  Process bob = SecureClient(dir, pki, "bob",
                             "fixture create GraspCylinder Handle radius=0.05 length=0.3\n"
                             "pause\n"
                             "estop release\n");
  ASSERT_TRUE(bob.Wait(60s).has_value());
  const std::string blog = dir + "/bob.log";
  EXPECT_EQ(ErrorOfOnly(blog, "fixture create"), "") << ReadFile(blog);
  EXPECT_EQ(ErrorOfOnly(blog, "pause"), "operator 'bob' (fixturer) may not write executor commands")
      << ReadFile(blog);
  EXPECT_EQ(ErrorOfOnly(blog, "estop"), "operator 'bob' (fixturer) may not write executor commands")
      << ReadFile(blog);

  // A supervisor sees bob's fixture and not alice's, and releases the stop.
  Process sam = SecureClient(dir, pki, "sam",
                             "wait fixture Handle timeout=20\nfixture list\nestop release\n");
  ASSERT_EQ(sam.Wait(60s), 0) << ReadFile(dir + "/sam.log");
  EXPECT_EQ(ListedFixtures(dir + "/sam.log"), std::vector<std::string>{"Handle"});
  EXPECT_TRUE(
      watch.WaitUntil([](const auto& s, const auto&) { return s.state != "estopped"; }, 20s))
      << watch.status().state << ReadFile(executor.log());
  // Nothing of the refused writes reached the executor: its commands are alice's stop and
  // sam's release.
  std::vector<std::string> commands;
  for (const auto& e : watch.events()) {
    if (e.type == "command") commands.push_back(e.operator_name + ":" + e.command);
  }
  EXPECT_EQ(commands, (std::vector<std::string>{"alice:estop", "sam:release"}));
  store.Signal(SIGTERM);
  executor.Signal(SIGTERM);
  EXPECT_TRUE(store.Wait(20s).has_value());
  EXPECT_TRUE(executor.Wait(20s).has_value());
}

TEST(SecurityTest, AParticipantOfAnotherCaSeesNoFixtureAndCannotInjectOne) {
  const std::string dir = TestDir("security-foreign");
  const std::string pki = MakeDeployment(dir);
  const std::string foreign = dir + "/foreign";
  Pki(foreign, "--operators mallory:supervisor");
  Process store = SecureStore(dir, pki);
  Process bob = SecureClient(dir, pki, "bob",
                             "wait readers 1 timeout=30\n"
                             "fixture create GraspCylinder Handle radius=0.05 length=0.3\n");
  ASSERT_EQ(bob.Wait(60s), 0) << ReadFile(dir + "/bob.log");

  // mallory's own CA signed her identity and permissions: valid to her, unknown to us.
  WriteFile(dir + "/mallory.jig", "wait fixtures 1 timeout=8\nfixture list\n");
  Process mallory({Bin("jig"), "--operator", "mallory", "--domain", std::to_string(TestDomain()),
                   "--security", foreign, "--json", "--script", dir + "/mallory.jig"},
                  dir + "/mallory.log");
  ASSERT_TRUE(mallory.Wait(60s).has_value());
  EXPECT_NE(ErrorOfOnly(dir + "/mallory.log", "wait fixtures"), "")
      << ReadFile(dir + "/mallory.log");
  EXPECT_EQ(ListedFixtures(dir + "/mallory.log"), std::vector<std::string>{})
      << ReadFile(dir + "/mallory.log");
  // With mallory's client gone, a writer of her CA finds no reader to match.
  Process inject({Bin("jig-test-inject"), "--domain", std::to_string(TestDomain()), "--security",
                  foreign, "--identity", "mallory", "--name", "Injected", "--param", "radius=0.05",
                  "--param", "length=0.3"},
                 dir + "/inject.log");
  EXPECT_EQ(inject.Wait(60s), 3) << ReadFile(inject.log());
  EXPECT_NE(ReadFile(inject.log()).find("no readers matched"), std::string::npos)
      << ReadFile(inject.log());

  // Ours still see exactly bob's fixture.
  Process sam = SecureClient(dir, pki, "sam", "wait fixture Handle timeout=20\nfixture list\n");
  ASSERT_EQ(sam.Wait(60s), 0) << ReadFile(dir + "/sam.log");
  EXPECT_EQ(ListedFixtures(dir + "/sam.log"), std::vector<std::string>{"Handle"});
  store.Signal(SIGTERM);
  EXPECT_TRUE(store.Wait(20s).has_value());
}

// Every frame on the loopback while it runs (a packet socket: needs CAP_NET_RAW).
class LoopbackCapture {
 public:
  LoopbackCapture() {
    fd_ = socket(AF_PACKET, SOCK_RAW, htons(ETH_P_ALL));
    if (fd_ < 0) return;
    sockaddr_ll address{};
    address.sll_family = AF_PACKET;
    address.sll_protocol = htons(ETH_P_ALL);
    address.sll_ifindex = static_cast<int>(if_nametoindex("lo"));
    if (bind(fd_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0) {
      close(fd_);
      fd_ = -1;
      return;
    }
    thread_ = std::thread([this] {
      std::vector<char> frame(70000);
      while (!stop_) {
        pollfd p{fd_, POLLIN, 0};
        if (poll(&p, 1, 50) <= 0) continue;
        const ssize_t n = recv(fd_, frame.data(), frame.size(), 0);
        if (n <= 0) continue;
        const std::string bytes(frame.data(), static_cast<std::size_t>(n));
        if (bytes.find("RTPS") != std::string::npos) {
          ++rtps_frames_;
          wire_ += bytes;
        }
      }
    });
  }
  ~LoopbackCapture() { Stop(); }
  bool ok() const { return fd_ >= 0; }
  // Stops capturing and returns the RTPS frames' bytes.
  const std::string& Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    if (fd_ >= 0) close(fd_);
    fd_ = -1;
    return wire_;
  }
  int rtps_frames() const { return rtps_frames_; }

 private:
  int fd_ = -1;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string wire_;
  int rtps_frames_ = 0;
};

// bob creates `fixture`, sam waits for it and shows it; true when sam saw it.
bool EditAndRead(const std::string& dir, const std::string& pki, const std::string& fixture) {
  std::vector<std::string> extra;
  if (!pki.empty()) extra = {"--security", pki};
  const auto start = [&](const std::string& name, const std::string& script) {
    WriteFile(dir + "/" + name + ".jig", script);
    std::vector<std::string> argv = {Bin("jig"),
                                     "--operator",
                                     name,
                                     "--domain",
                                     std::to_string(TestDomain()),
                                     "--json",
                                     "--script",
                                     dir + "/" + name + ".jig"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return Process(argv, dir + "/" + name + (pki.empty() ? "-plain" : "") + ".log");
  };
  Process sam =
      start("sam", "wait fixture " + fixture + " timeout=30\nfixture show " + fixture + "\n");
  Process bob = start("bob", "wait readers 1 timeout=30\nfixture create GraspCylinder " + fixture +
                                 " radius=0.05 length=0.3\nsleep 1\n");
  const auto b = bob.Wait(60s);
  const auto s = sam.Wait(60s);
  return b == 0 && s == 0;
}

TEST(SecurityTest, NoFixtureNameCrossesTheWireInClear) {
  const std::string dir = TestDir("security-wire");
  {
    LoopbackCapture probe;
    if (!probe.ok()) GTEST_SKIP() << "no packet socket on lo here (needs CAP_NET_RAW)";
  }
  // Without security the same capture shows the name: the capture sees the traffic.
  {
    LoopbackCapture capture;
    ASSERT_TRUE(EditAndRead(dir, "", "ZebraPlain7731")) << ReadFile(dir + "/sam-plain.log");
    const std::string wire = capture.Stop();
    EXPECT_NE(wire.find("ZebraPlain7731"), std::string::npos) << capture.rtps_frames();
  }
  const std::string pki = MakeDeployment(dir);
  LoopbackCapture capture;
  ASSERT_TRUE(EditAndRead(dir, pki, "ZebraSecret7731"))
      << ReadFile(dir + "/sam.log") << ReadFile(dir + "/bob.log");
  const std::string wire = capture.Stop();
  EXPECT_GT(capture.rtps_frames(), 10);
  // Only a name no other test uses: the capture sees all of lo, where tests running in
  // parallel send fixture kinds such as GraspCylinder in clear.
  EXPECT_EQ(wire.find("ZebraSecret7731"), std::string::npos);
}

TEST(SecurityTest, RefusedCertificatesAreNamedBeforeAnythingStarts) {
  const std::string dir = TestDir("security-certificates");
  const std::string pki = dir + "/pki";
  Pki(pki, "--operators bob:fixturer,rex:observer");
  Pki(pki, "--add old:fixturer --not-before 20200101000000Z --not-after 20210101000000Z");
  Pki(pki, "--add future:fixturer --not-before 20990101000000Z --not-after 21000101000000Z");
  Pki(pki, "--revoke rex");
  const auto run = [&](const std::string& name) {
    Process client({Bin("jig"), "--operator", name, "--domain", std::to_string(TestDomain()),
                    "--security", pki, "--script", "-"},
                   dir + "/" + name + ".log");
    const auto status = client.Wait(30s);
    return std::make_pair(status.value_or(-1), ReadFile(dir + "/" + name + ".log"));
  };
  const auto [old_status, old_log] = run("old");
  EXPECT_EQ(old_status, 3);
  EXPECT_NE(old_log.find("jig: certificate " + pki +
                         "/identities/old.pem expired on 2021-01-01 00:00:00 UTC"),
            std::string::npos)
      << old_log;
  const auto [future_status, future_log] = run("future");
  EXPECT_EQ(future_status, 3);
  EXPECT_NE(future_log.find("jig: certificate " + pki +
                            "/identities/future.pem is not valid before 2099-01-01 00:00:00 UTC"),
            std::string::npos)
      << future_log;
  const auto [rex_status, rex_log] = run("rex");
  EXPECT_EQ(rex_status, 3);
  EXPECT_NE(rex_log.find("jig: certificate " + pki + "/identities/rex.pem was revoked on "),
            std::string::npos)
      << rex_log;
  const auto [nobody_status, nobody_log] = run("nobody");
  EXPECT_EQ(nobody_status, 3);
  EXPECT_NE(nobody_log.find("jig: no identity for 'nobody' in " + pki), std::string::npos)
      << nobody_log;
  // A directory that is no PKI is bad input (status 2), for every executable.
  Process store({Bin("jig-store"), "--domain", std::to_string(TestDomain()), "--security", dir},
                dir + "/store.log");
  EXPECT_EQ(store.Wait(30s), 2);
  EXPECT_NE(ReadFile(store.log()).find("--security: '" + dir + "' is not a jig PKI"),
            std::string::npos)
      << ReadFile(store.log());
}

}  // namespace
}  // namespace jig::testing
