// Teleprogramming over real DDS between real processes: jig-executor --teleprog (the
// remote site on the simulated bolting box) and a station, on loopback and across the
// shaped acoustic link (10 kbit/s, 5 s each way, 1 % loss). The link tests need root
// for network namespaces; they say so and skip otherwise.
#include <gtest/gtest.h>
#include <harness.h>
#include <jig/dds/participant.h>
#include <jig/dds/teleprog_channel.h>
#include <jig/link/harness.h>
#include <signal.h>

#include <chrono>
#include <mutex>
#include <thread>

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

#define SKIP_WITHOUT_NAMESPACES()                                                     \
  do {                                                                                \
    const std::string why = link::NamespacesUnavailable();                            \
    if (!why.empty()) GTEST_SKIP() << "skipped: no network namespaces here: " << why; \
  } while (0)

core::SubprocessOptions WithEnv(std::map<std::string, std::string> env) {
  core::SubprocessOptions options;
  options.env = std::move(env);
  return options;
}

// The line of `log` that starts with `prefix`, "" when there is none.
std::string LineOf(const std::string& log, const std::string& prefix) {
  const std::string text = ReadFile(log);
  const auto at = text.find(prefix);
  if (at == std::string::npos) return "";
  return text.substr(at, text.find('\n', at) - at);
}

// A station in this process, talking to a real jig-executor over loopback: the same
// command delivered twice is acknowledged twice and runs once.
TEST(TeleprogTest, ADuplicateCommandDeliveryNeverMovesTheRobotTwice) {
  const std::string dir = TestDir("teleprog_duplicate");
  const std::string domain = std::to_string(TestDomain());
  Process site({Bin("jig-executor"), "--domain", domain, "--teleprog"}, dir + "/executor.log");
  ASSERT_TRUE(WaitForText(dir + "/executor.log", "jig-executor: ready", 30s))
      << ReadFile(dir + "/executor.log");

  dds::ParticipantOptions options;
  options.domain = TestDomain();
  options.name = "jig:tester";
  dds::Participant participant(options);
  std::mutex mutex;
  std::vector<teleprog::Ack> acks;
  std::vector<teleprog::ActualSample> samples;
  dds::TeleprogStationChannel station(
      participant,
      [&](const teleprog::Ack& a) {
        std::lock_guard<std::mutex> lock(mutex);
        acks.push_back(a);
      },
      [&](const teleprog::ActualSample& s) {
        std::lock_guard<std::mutex> lock(mutex);
        samples.push_back(s);
      });
  ASSERT_TRUE(station.WaitForSite(30s));

  // 4 cm along +y from where the tool starts (0.7, 0, 0.5), in the world frame.
  teleprog::Command c;
  c.id = 1;
  c.seq = 1;
  c.type = teleprog::CommandType::kMoveBy;
  c.target = {0, 0.04, 0};
  c.expect.duration_s = 0.5;
  teleprog::Validate(c);
  station.Send(c);
  auto executed = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const auto& a : acks) n += a.status == teleprog::Ack::Status::kExecuted ? 1 : 0;
    return n;
  };
  for (int i = 0; i < 100 && executed() == 0; ++i) std::this_thread::sleep_for(50ms);
  ASSERT_EQ(executed(), 1);
  station.Send(c);  // the same command again, as a resend across a lossy link would
  std::this_thread::sleep_for(1500ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(acks.size(), 3u);
    EXPECT_EQ(acks[0].status, teleprog::Ack::Status::kReceived);
    EXPECT_EQ(acks[1].status, teleprog::Ack::Status::kExecuted);
    // The duplicate: acknowledged with its last status, not run again.
    EXPECT_EQ(acks[2].id, 1u);
    EXPECT_EQ(acks[2].status, teleprog::Ack::Status::kExecuted);
    ASSERT_FALSE(samples.empty());
    // Moved by 4 cm once, not 8 cm.
    EXPECT_NEAR(samples.back().position.y(), 0.04, 0.003);
    EXPECT_NEAR(samples.back().position.x(), 0.7, 0.003);
    EXPECT_NEAR(acks[1].actual.y(), 0.04, 0.003);
    EXPECT_NEAR(acks[1].actual.z(), 0.5, 0.003);
  }
  site.Signal(SIGINT);
  ASSERT_TRUE(site.Wait(10s).has_value());
  EXPECT_EQ(LineOf(dir + "/executor.log", "jig-executor: 2 commands"),
            "jig-executor: 2 commands delivered, 1 of them again, 1 run")
      << ReadFile(dir + "/executor.log");
  EXPECT_NE(ReadFile(dir + "/executor.log").find("command 1 delivered again"), std::string::npos);
}

// The bolting task across the acoustic link: the insertion into the hole the model has
// 8 mm wrong fails at the remote site, the report crosses back, the operator winds back,
// moves the hole's fixture and resumes, and the task ends with the truth as planned.
TEST(TeleprogTest, TheBoltsTaskAcrossTheAcousticLinkDetectsAndRecoversTheError) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("teleprog_acoustic");
  link::HarnessOptions options;
  options.profile = link::FindLinkProfile("acoustic");
  options.tag = "tp" + std::to_string(TestDomain());
  link::LinkHarness harness(options);
  auto env = [&](link::Side side) {
    auto e = harness.Environment(side);
    e["JIG_DDS_DISCOVERY"] = "static";
    e["JIG_TELEPROG_OPERATORS"] = "ana";
    return e;
  };
  const std::string domain = std::to_string(TestDomain());
  Process site(
      harness.Command(link::Side::kRobot, {Bin("jig-executor"), "--domain", domain, "--teleprog"}),
      dir + "/executor.log", WithEnv(env(link::Side::kRobot)));
  ASSERT_TRUE(WaitForText(dir + "/executor.log", "jig-executor: ready", 30s))
      << ReadFile(dir + "/executor.log");
  WriteFile(dir + "/ana.jig",
            "teleprogram start timeout=60\n"
            "teleprogram wait failure timeout=60\n"
            "rewind\n"
            "teleprogram move Hole3 0.008 0 0\n"
            "resume\n"
            "teleprogram wait done timeout=90\n"
            "teleprogram status\n"
            "history\n");
  Process ana(
      harness.Command(link::Side::kOperator, {Bin("jig"), "--operator", "ana", "--domain", domain,
                                              "--json", "--script", dir + "/ana.jig"}),
      dir + "/ana.log", WithEnv(env(link::Side::kOperator)));
  const auto status = ana.Wait(240s);
  site.Signal(SIGINT);
  ASSERT_TRUE(site.Wait(10s).has_value());
  ASSERT_TRUE(status.has_value()) << ReadFile(dir + "/ana.log");
  const std::string log = dir + "/ana.log";
  EXPECT_EQ(*status, 0) << ReadFile(log) << ReadFile(dir + "/executor.log");

  const auto started = Results(log, "teleprogram start");
  ASSERT_EQ(started.size(), 1u) << ReadFile(log);
  std::cout << "the site matched after " << Field(started[0], "matched_s") << " s ("
            << Field(started[0], "discovery") << " discovery)\n";
  const auto failures = Events(log, "teleprogram failure");
  ASSERT_EQ(failures.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(failures[0], "state"), "inserting") << failures[0];
  EXPECT_NE(Field(failures[0], "cause").find("missed the hole"), std::string::npos) << failures[0];
  const auto done = Results(log, "teleprogram wait");
  ASSERT_EQ(done.size(), 2u) << ReadFile(log);
  EXPECT_EQ(Field(done[1], "ok"), "true") << done[1];
  std::cout << "the task took " << Field(done[1], "elapsed_s") << " s\n";
  // Judged against the site's truth.
  EXPECT_EQ(LineOf(dir + "/executor.log", "jig-executor: truth: "),
            "jig-executor: truth: Hole1 empty, Hole2 empty, Hole3 bolt in (0.0 mm out); socket "
            "carrying a bolt")
      << ReadFile(dir + "/executor.log");
}

}  // namespace
}  // namespace jig::testing
