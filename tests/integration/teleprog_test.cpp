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
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "link_namespaces.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

// The line of `log` that starts with `prefix`, "" when there is none.
std::string LineOf(const std::string& log, const std::string& prefix) {
  const std::string text = ReadFile(log);
  const auto at = text.find(prefix);
  if (at == std::string::npos) return "";
  return text.substr(at, text.find('\n', at) - at);
}

// The remote site (jig-executor --teleprog) on the robot side of a shaped acoustic link,
// static discovery, ana its one operator; `loss` replaces the profile's loss when given.
struct AcousticSite {
  explicit AcousticSite(const std::string& dir, std::optional<double> loss = std::nullopt)
      : dir(dir),
        harness(Options(loss)),
        domain(std::to_string(TestDomain())),
        site(harness.Command(link::Side::kRobot,
                             {Bin("jig-executor"), "--domain", domain, "--teleprog"}),
             dir + "/executor.log", WithEnv(Env(link::Side::kRobot))) {}
  static link::HarnessOptions Options(std::optional<double> loss) {
    link::HarnessOptions options;
    options.profile = link::FindLinkProfile("acoustic");
    if (loss) options.profile.states[0].loss = *loss;
    options.tag = "tp" + std::to_string(TestDomain());
    return options;
  }
  std::map<std::string, std::string> Env(link::Side side) const {
    auto e = harness.Environment(side);
    e["JIG_DDS_DISCOVERY"] = "static";
    e["JIG_TELEPROG_OPERATORS"] = "ana";
    return e;
  }
  // Runs ana's station on the operator side with `script` (written to ana.jig, logged to
  // ana.log), then stops the site (site_stopped says whether it left in 10 s). Ana's exit
  // status, or none if she did not finish within `timeout`.
  std::optional<int> Station(const std::string& script, std::chrono::seconds timeout) {
    WriteFile(dir + "/ana.jig", script);
    Process ana(
        harness.Command(link::Side::kOperator, {Bin("jig"), "--operator", "ana", "--domain", domain,
                                                "--json", "--script", dir + "/ana.jig"}),
        dir + "/ana.log", WithEnv(Env(link::Side::kOperator)));
    const auto status = ana.Wait(timeout);
    site.Signal(SIGINT);
    site_stopped = site.Wait(10s).has_value();
    return status;
  }

  std::string dir;
  link::LinkHarness harness;
  std::string domain;
  Process site;
  bool site_stopped = false;
};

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
  std::vector<teleprog::Ack> acks;  // the records of the site reports, in order
  std::vector<teleprog::ActualSample> samples;
  bool arrived = false;
  dds::TeleprogStationChannel station(
      participant,
      [&](const teleprog::Ack& a) {
        std::lock_guard<std::mutex> lock(mutex);
        acks.push_back(a);
      },
      [&](const teleprog::SiteReport& r) {
        std::lock_guard<std::mutex> lock(mutex);
        samples.push_back(r.sample);
        arrived = arrived || r.Received(1);
        for (const auto& a : r.acks) acks.push_back(a);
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
  station.Send({c});
  auto executed = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    int n = 0;
    for (const auto& a : acks) n += a.status == teleprog::Ack::Status::kExecuted ? 1 : 0;
    return n;
  };
  for (int i = 0; i < 100 && executed() == 0; ++i) std::this_thread::sleep_for(50ms);
  ASSERT_EQ(executed(), 1);
  station.Send({c});  // the same command again, as the station's resend would
  for (int i = 0; i < 60 && executed() < 2; ++i) std::this_thread::sleep_for(50ms);
  std::this_thread::sleep_for(1000ms);
  {
    std::lock_guard<std::mutex> lock(mutex);
    // Its arrival said by the site reports' mask, its end by one record each time.
    EXPECT_TRUE(arrived);
    ASSERT_EQ(acks.size(), 2u);
    EXPECT_EQ(acks[0].id, 1u);
    EXPECT_EQ(acks[0].status, teleprog::Ack::Status::kExecuted);
    // The duplicate: acknowledged with its last status, not run again.
    EXPECT_EQ(acks[1].id, 1u);
    EXPECT_EQ(acks[1].status, teleprog::Ack::Status::kExecuted);
    ASSERT_FALSE(samples.empty());
    // Moved by 4 cm once, not 8 cm.
    EXPECT_NEAR(samples.back().position.y(), 0.04, 0.003);
    EXPECT_NEAR(samples.back().position.x(), 0.7, 0.003);
    EXPECT_NEAR(acks[0].actual.y(), 0.04, 0.003);
    EXPECT_NEAR(acks[0].actual.z(), 0.5, 0.003);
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
// searches for the hole with taps (the one over the hole fails at the site, which says
// where), the hole's fixture is moved there, and the task ends with the truth as planned.
TEST(TeleprogTest, TheBoltsTaskAcrossTheAcousticLinkDetectsAndRecoversTheError) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("teleprog_acoustic");
  AcousticSite run(dir);
  ASSERT_TRUE(WaitForText(dir + "/executor.log", "jig-executor: ready", 30s))
      << ReadFile(dir + "/executor.log");
  const auto status = run.Station(
      "teleprogram start timeout=60\n"
      "teleprogram wait failure timeout=60\n"
      "rewind\n"
      "teleprogram search Hole3 timeout=120\n"
      "resume\n"
      "teleprogram wait done timeout=90\n"
      "teleprogram status\n"
      "history\n",
      240s);
  ASSERT_TRUE(run.site_stopped);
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
  // The hole was found where it truly is: 8 mm along +x of the model (within the grid's
  // step, which the hole's capture of a bolt covers).
  const auto found = Results(log, "teleprogram search");
  ASSERT_EQ(found.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(found[0], "ok"), "true") << found[0];
  ASSERT_TRUE(found[0].contains("offset")) << found[0];
  EXPECT_NEAR(found[0]["offset"][0].get<double>(), 0.008, 0.003) << found[0];
  EXPECT_NEAR(found[0]["offset"][1].get<double>(), 0.0, 0.003) << found[0];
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

// The bolting task across the acoustic link with 15 % of the packets lost (its rate and
// delay, the processes sized for it): commands and acknowledgements are best effort, so
// the lost ones are made good by the station sending the command again; the site, being
// idempotent by id, runs every command once however often it arrives.
TEST(TeleprogTest, ALostCommandIsSentAgainAndADuplicateNeverRunsTwiceAcrossALossyLink) {
  SKIP_WITHOUT_NAMESPACES();
  const std::string dir = TestDir("teleprog_lossy");
  AcousticSite run(dir, 0.15);
  ASSERT_TRUE(WaitForText(dir + "/executor.log", "jig-executor: ready", 30s))
      << ReadFile(dir + "/executor.log");
  const auto status = run.Station(
      "teleprogram start timeout=120\n"
      "teleprogram wait failure timeout=120\n"
      "rewind\n"
      "teleprogram search Hole3 timeout=120\n"
      "resume\n"
      "teleprogram wait done timeout=200\n"
      "teleprogram status\n"
      "history\n",
      420s);
  ASSERT_TRUE(run.site_stopped);
  ASSERT_TRUE(status.has_value()) << ReadFile(dir + "/ana.log");
  const std::string log = dir + "/ana.log";
  ASSERT_EQ(*status, 0) << ReadFile(log) << ReadFile(dir + "/executor.log");
  const auto tally = Results(log, "teleprogram status");
  ASSERT_EQ(tally.size(), 1u) << ReadFile(log);
  EXPECT_EQ(Field(tally[0], "done"), "true") << tally[0];
  // Something was lost and sent again.
  EXPECT_GT(std::stoi(Field(tally[0], "resends")), 0) << tally[0];
  // Every command that ran at the site ran once: as many started as the history says ran.
  const auto history = Results(log, "history");
  ASSERT_EQ(history.size(), 1u) << ReadFile(log);
  int ran = 0;
  for (const auto& entry : history[0]["commands"]) {
    const std::string st = entry.value("status", "");
    ran += st == "executed" || st == "failed" ? 1 : 0;
  }
  const std::string counts = [&] {
    const std::string text = ReadFile(dir + "/executor.log");
    const auto at = text.find(" commands delivered, ");
    const auto start = text.rfind('\n', at) + 1;
    return text.substr(start, text.find('\n', at) - start);
  }();
  std::cout << counts << "; " << Field(tally[0], "resends") << " resends\n";
  EXPECT_NE(counts.find(", " + std::to_string(ran) + " run"), std::string::npos)
      << counts << " against " << ran << " executed or failed in the history";
  EXPECT_EQ(LineOf(dir + "/executor.log", "jig-executor: truth: "),
            "jig-executor: truth: Hole1 empty, Hole2 empty, Hole3 bolt in (0.0 mm out); socket "
            "carrying a bolt")
      << ReadFile(dir + "/executor.log");
}

}  // namespace
}  // namespace jig::testing
