// Multi-process conformance tests: real `jig` clients and `jig-store` over real
// DDS, each test on its own domain (JIG_TEST_DOMAIN, set per test by CTest).
#include <gtest/gtest.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/dds/topics.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "harness.h"
#include "readiness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

constexpr auto kExit = 60s;

std::string Cylinder(const std::string& name, const std::string& radius = "0.05") {
  return "fixture create GraspCylinder " + name + " radius=" + radius + " length=0.3\n";
}

std::string DigestOf(const std::string& log) {
  auto r = Results(log, "fixture digest");
  return r.empty() ? "(no digest)" : Field(r.back(), "digest") + "/" + Field(r.back(), "count");
}

// Runs jig-test-inject with `args` on this test's domain, then a client `zed` who
// creates `marker` (written after the injected sample, so a reader that has the
// marker has had its chance at the sample). Returns why it failed, "" if not.
std::string Inject(const std::string& dir, const std::vector<std::string>& args,
                   const std::string& marker) {
  std::vector<std::string> argv = {Bin("jig-test-inject"), "--domain",
                                   std::to_string(TestDomain())};
  argv.insert(argv.end(), args.begin(), args.end());
  Process inject(argv, dir + "/inject.log");
  if (inject.Wait(30s) != 0) return "jig-test-inject failed: " + ReadFile(dir + "/inject.log");
  Process zed = StartClient(dir, "zed", Cylinder(marker));
  if (zed.Wait(kExit) != 0) return "zed failed: " + ReadFile(dir + "/zed.log");
  return "";
}

// The fixture a `fixture show` result describes (the client prints it under "fixture").
const Json& Shown(const Json& result) { return result.at("fixture"); }

long Count(const std::vector<std::string>& names, const std::string& name) {
  return std::count(names.begin(), names.end(), name);
}

int Failures(const std::string& log) {
  int n = 0;
  for (const auto& l : JsonLines(log)) n += Field(l, "ok") == "false";
  return n;
}

std::string FailureText(const std::string& log) {
  std::string out;
  for (const auto& l : JsonLines(log)) {
    if (Field(l, "ok") == "false") out += l.dump() + "\n";
  }
  return out;
}

TEST(ConformanceTest, FourOperatorsEditingConcurrentlyConverge) {
  const std::string dir = TestDir("four_operators");
  const std::vector<std::string> ops = {"ana", "ben", "cat", "dan"};
  std::vector<Process> clients;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string& op = ops[i];
    std::ostringstream s;
    if (op == "ana") s << Cylinder("Shared");
    for (int k = 1; k <= 5; ++k) s << Cylinder("G_" + op + "_" + std::to_string(k));
    s << Cylinder("Ready_" + op);
    for (const auto& other : ops) s << "wait fixture Ready_" << other << " timeout=30\n";
    s << "wait fixture Shared timeout=30\n";
    // Everyone edits the shared fixture and the next operator's fixtures at once.
    const std::string next = ops[(i + 1) % ops.size()];
    for (int k = 1; k <= 20; ++k) {
      s << "fixture set Shared radius=0.0" << (k % 9 + 1) << i << "\n";
      s << "fixture set G_" << next << "_" << (k % 5 + 1) << " length=0." << k << i + 1 << "\n";
    }
    s << Cylinder("Done_" + op);
    for (const auto& other : ops) s << "wait fixture Done_" << other << " timeout=30\n";
    s << "sleep 1\nfixture digest\n";
    clients.push_back(StartClient(dir, op, s.str()));
  }
  std::set<std::string> digests;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    auto rc = clients[i].Wait(kExit);
    const std::string log = dir + "/" + ops[i] + ".log";
    ASSERT_TRUE(rc.has_value()) << ops[i] << " did not finish";
    // A concurrent edit may lose; no command may be refused.
    EXPECT_EQ(Failures(log), 0) << FailureText(log);
    EXPECT_EQ(*rc, 0) << ReadFile(log);
    digests.insert(DigestOf(log));
  }
  EXPECT_EQ(digests.size(), 1u);
  EXPECT_EQ(digests.begin()->substr(digests.begin()->find('/') + 1), "29");
}

TEST(ConformanceTest, LateJoinerGetsEverythingFromTheStoreAlsoAfterItsRestart) {
  const std::string dir = TestDir("store");
  const std::string domain = std::to_string(TestDomain());
  const std::string db = dir + "/fixtures.db";
  auto store = std::make_unique<Process>(
      std::vector<std::string>{Bin("jig-store"), "--domain", domain, "--db", db},
      dir + "/store.log");
  Readiness ready;
  ASSERT_TRUE(ready.WaitForFixtureReaders(1, 10s)) << ready.missing() << ReadFile(store->log());

  // A script sees the store on the topic too.
  Process ana = StartClient(dir, "ana",
                            "wait readers 1 timeout=10\n" + Cylinder("A1") + Cylinder("A2") +
                                Cylinder("A3") + "fixture set A1 radius=0.09\n");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  auto readers = Results(dir + "/ana.log", "wait readers");
  ASSERT_EQ(readers.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Field(readers[0], "ok"), "true");
  Process ben = StartClient(dir, "ben",
                            "wait fixtures 3\nfixture delete A2\n" + Cylinder("B1") +
                                Cylinder("B2") + "fixture digest\nwait readers 50 timeout=0.3\n");
  ASSERT_EQ(ben.Wait(kExit), 1) << ReadFile(dir + "/ben.log");  // the last wait fails
  readers = Results(dir + "/ben.log", "wait readers");
  ASSERT_EQ(readers.size(), 1u) << ReadFile(dir + "/ben.log");
  const std::string error = Field(readers[0], "error");
  EXPECT_EQ(error.substr(0, error.find("(have")),
            "timed out after 0.3 s waiting for 50 fixture readers ")
      << error;
  const std::string expected = DigestOf(dir + "/ben.log");
  EXPECT_EQ(expected.substr(expected.find('/') + 1), "4");

  // Every author has quit: the store alone serves the late joiner.
  Process cat = StartClient(dir, "cat", "wait fixtures 4 timeout=20\nsleep 0.5\nfixture digest\n");
  ASSERT_EQ(cat.Wait(kExit), 0) << ReadFile(dir + "/cat.log");
  EXPECT_EQ(DigestOf(dir + "/cat.log"), expected);

  // Killed without warning, then restarted on the same file.
  store->Signal(SIGKILL);
  ASSERT_TRUE(store->Wait(10s).has_value());
  store = std::make_unique<Process>(
      std::vector<std::string>{Bin("jig-store"), "--domain", domain, "--db", db},
      dir + "/store2.log");
  // It serves what it had: 4 live and the tombstone of A2.
  ASSERT_TRUE(ready.WaitForFixtures(5, 10s)) << ready.missing() << ReadFile(store->log());
  Process dan = StartClient(
      dir, "dan", "wait fixtures 4 timeout=20\nsleep 0.5\nfixture digest\nfixture show A1\n");
  ASSERT_EQ(dan.Wait(kExit), 0) << ReadFile(dir + "/dan.log");
  EXPECT_EQ(DigestOf(dir + "/dan.log"), expected);
  auto show = Results(dir + "/dan.log", "fixture show");
  ASSERT_EQ(show.size(), 1u);
  EXPECT_EQ(Field(Shown(show[0]).at("params"), "radius"), "0.09") << show[0];
  store->Signal(SIGTERM);
  EXPECT_EQ(store->Wait(10s), 0);
}

TEST(ConformanceTest, LateJoinerGetsFixturesFromWhoeverIsStillRunning) {
  const std::string dir = TestDir("relay");
  Process ana = StartClient(
      dir, "ana", Cylinder("A1") + Cylinder("A2") + "wait fixture Ready_ben timeout=30\n");
  Process ben = StartClient(dir, "ben",
                            "wait fixtures 2 timeout=30\n" + Cylinder("Ready_ben") +
                                "wait fixture Joined_cat timeout=30\nfixture digest\n");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  // ana (the author of A1, A2) has quit before cat starts.
  Process cat = StartClient(
      dir, "cat",
      "wait fixtures 3 timeout=20\n" + Cylinder("Joined_cat") + "sleep 0.5\nfixture digest\n");
  ASSERT_EQ(cat.Wait(kExit), 0) << ReadFile(dir + "/cat.log");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(DigestOf(dir + "/cat.log"), DigestOf(dir + "/ben.log"));
}

// Every sample of fixtures named `prefix`N a reader joining now receives in `window`: the
// number of copies per fixture, and which writers sent them.
struct Copies {
  std::map<std::string, int> per_fixture;
  std::set<eprosima::fastdds::dds::InstanceHandle_t> writers;
};
Copies CopiesALateReaderGets(const std::string& prefix, std::chrono::milliseconds window) {
  using namespace eprosima::fastdds::dds;
  dds::Participant participant(
      dds::ParticipantOptions::FromEnv(TestDomain(), "jig-test-late-reader"));
  Topic* topic =
      participant.GetTopic(dds::kFixturesTopic, TypeSupport(new idl::FixtureMsgPubSubType()));
  // Each session writes in a partition of its own (jig.<session>): this reader hears them all.
  SubscriberQos sub_qos = SUBSCRIBER_QOS_DEFAULT;
  sub_qos.partition().push_back("jig.*");
  dds::SubscriberPtr subscriber = participant.CreateSubscriber(sub_qos);
  dds::Reader reader;
  reader.Open(participant, topic, dds::FixturesReaderQos(), nullptr, StatusMask::none(), "fixtures",
              subscriber.get());
  Copies copies;
  const auto until = std::chrono::steady_clock::now() + window;
  while (std::chrono::steady_clock::now() < until) {
    idl::FixtureMsg msg;
    SampleInfo info;
    while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || msg.name().rfind(prefix, 0) != 0) continue;
      ++copies.per_fixture[msg.name()];
      copies.writers.insert(info.publication_handle);
    }
    std::this_thread::sleep_for(20ms);
  }
  return copies;
}

// A late joiner gets each fixture once, from the writer that still holds it: its author
// while the author runs, one survivor's relay once the author has gone. Each session used
// to relay every peer's fixture as well, so N sessions sent a joiner N copies of each.
TEST(ConformanceTest, ALateJoinerGetsEachFixtureOnceFromTheAuthorOrOnceItLeftARelay) {
  const std::string dir = TestDir("relay_once");
  constexpr int kFixtures = 20;
  std::string fixtures;
  for (int k = 1; k <= kFixtures; ++k) fixtures += Cylinder("F" + std::to_string(k));
  Process ana =
      StartClient(dir, "ana", fixtures + "wait fixture Bye timeout=60\n" + Cylinder("Left_ana"));
  Process ben = StartClient(dir, "ben",
                            "wait fixtures " + std::to_string(kFixtures) + " timeout=30\n" +
                                Cylinder("Ready_ben") + "wait fixture End timeout=50\n" +
                                Cylinder("Got_ben"));
  Process cat = StartClient(dir, "cat",
                            "wait fixture Ready_ben timeout=30\n" + Cylinder("Ready_cat") +
                                "wait fixture End timeout=50\n" + Cylinder("Got_cat"));
  ASSERT_TRUE(WaitForText(dir + "/cat.log", "created Ready_cat", 40s))
      << ReadFile(dir + "/cat.log");
  std::this_thread::sleep_for(1s);  // ben's and cat's sessions have matched each other
  const Copies first = CopiesALateReaderGets("F", 3s);
  ASSERT_EQ(first.per_fixture.size(), static_cast<std::size_t>(kFixtures));
  for (const auto& [name, n] : first.per_fixture) EXPECT_EQ(n, 1) << name;
  EXPECT_EQ(first.writers.size(), 1u) << "only ana's writer sends them";

  // Each marker's author stays until those it is for have answered.
  Process zed = StartClient(dir, "zed", Cylinder("Bye") + "wait fixture Left_ana timeout=30\n");
  ASSERT_EQ(zed.Wait(kExit), 0) << ReadFile(dir + "/zed.log");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  std::this_thread::sleep_for(2s);  // ben and cat have seen ana's writer go, and relayed
  const Copies second = CopiesALateReaderGets("F", 3s);
  ASSERT_EQ(second.per_fixture.size(), static_cast<std::size_t>(kFixtures));
  // ben and cat both lost the writer that delivered them, so each relays them: at most one
  // copy per survivor, and none from the author who left.
  for (const auto& [name, n] : second.per_fixture) {
    EXPECT_GE(n, 1) << name;
    EXPECT_LE(n, 2) << name;
  }
  for (const auto& w : second.writers) EXPECT_EQ(first.writers.count(w), 0u);

  Process end = StartClient(
      dir, "dan",
      Cylinder("End") + "wait fixture Got_ben timeout=30\n" + "wait fixture Got_cat timeout=30\n");
  ASSERT_EQ(end.Wait(kExit), 0) << ReadFile(dir + "/dan.log");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  ASSERT_EQ(cat.Wait(kExit), 0) << ReadFile(dir + "/cat.log");
}

// The voice loop: what an operator said reaches one who joins later (while
// the speaker still runs), and waiting for what nobody said times out clearly.
TEST(ConformanceTest, VoiceLoopReachesLateJoiners) {
  const std::string dir = TestDir("voice");
  Process ana =
      StartClient(dir, "ana", "say lever fixtures ready\nwait said ben here timeout=30\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  Process ben = StartClient(
      dir, "ben",
      "wait said lever fixtures ready timeout=20\nsay ben here\nwait said nobody timeout=0.5\n");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(ben.Wait(kExit), 1) << ReadFile(dir + "/ben.log");  // the last wait fails
  auto heard = Results(dir + "/ben.log", "wait said");
  ASSERT_EQ(heard.size(), 2u) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(Field(heard[0], "ok"), "true");
  EXPECT_EQ(Field(heard[0], "operator"), "ana");
  EXPECT_EQ(Field(heard[1], "ok"), "false");
  EXPECT_EQ(Field(heard[1], "error"), "timed out after 0.5 s: nobody said \"nobody\"");
  auto ana_heard = Results(dir + "/ana.log", "wait said");
  ASSERT_EQ(ana_heard.size(), 1u);
  EXPECT_EQ(Field(ana_heard[0], "operator"), "ben");
  EXPECT_FALSE(Events(dir + "/ana.log", "said").empty());
}

// A long session: an operator may say more lines than the transcript keeps, and one who joins
// later hears the latest kChatTranscriptLines of them.
TEST(ConformanceTest, ALongVoiceLoopKeepsTheLatestLinesForLateJoiners) {
  const std::string dir = TestDir("voice_long");
  constexpr int kLines = 450;
  std::ostringstream said;
  for (int k = 0; k < kLines; ++k) said << "say line " << k << "\n";
  said << "wait said ben here timeout=30\n";
  const std::string last = "line " + std::to_string(kLines - 1);
  // cal hears every line live; ben joins only after the last one was said.
  Process cal = StartClient(dir, "cal", "wait said " + last + " timeout=60\n");
  Process ana = StartClient(dir, "ana", said.str());
  ASSERT_EQ(cal.Wait(kExit), 0) << ReadFile(dir + "/cal.log");
  Process ben = StartClient(
      dir, "ben",
      "wait said " + last + " timeout=30\nsay ben here\nwait said line 0 timeout=0.5\n");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(ben.Wait(kExit), 1) << ReadFile(dir + "/ben.log");  // line 0 is no longer kept
  auto heard = Results(dir + "/ben.log", "wait said");
  ASSERT_EQ(heard.size(), 2u) << ReadFile(dir + "/ben.log");
  EXPECT_EQ(Field(heard[0], "ok"), "true");
  EXPECT_EQ(Field(heard[1], "ok"), "false");
}

TEST(ConformanceTest, ConcurrentEditsOfOneFixtureConvergeAndTheLoserIsTold) {
  const std::string dir = TestDir("concurrent");
  std::vector<std::string> ops = {"ana", "ben"};
  std::vector<Process> clients;
  for (const auto& op : ops) {
    std::ostringstream s;
    if (op == "ana") s << Cylinder("Valve");
    s << "wait fixture Valve timeout=30\n" << Cylinder("Ready_" + op);
    for (const auto& o : ops) s << "wait fixture Ready_" << o << " timeout=30\n";
    for (int k = 0; k < 200; ++k)
      s << "fixture set Valve length=0." << (k % 9 + 1) << (op == "ana" ? 1 : 2) << "\n";
    s << Cylinder("Done_" + op);
    for (const auto& o : ops) s << "wait fixture Done_" << o << " timeout=30\n";
    s << "sleep 1\nfixture digest\nfixture show Valve\n";
    clients.push_back(StartClient(dir, op, s.str()));
  }
  int conflicts = 0;
  std::set<std::string> digests;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string log = dir + "/" + ops[i] + ".log";
    ASSERT_EQ(clients[i].Wait(kExit), 0) << ReadFile(log);
    digests.insert(DigestOf(log));
    for (const auto& e : Events(log, "conflict")) {
      ++conflicts;
      EXPECT_EQ(Field(e, "fixture"), "Valve");
      // The event names the winner, who is the other operator.
      EXPECT_EQ(Field(e, "author"), ops[1 - i]) << e;
      EXPECT_NE(Field(e, "lost_revision"), "");
    }
  }
  EXPECT_EQ(digests.size(), 1u);
  // How many of the 400 edits collide depends on scheduling; the next test makes
  // a collision happen for certain.
  std::cout << conflicts << " conflicts reported\n";
}

TEST(ConformanceTest, TheLoserOfAConcurrentEditIsToldTheWinner) {
  const std::string dir = TestDir("conflict");
  const std::string domain = std::to_string(TestDomain());
  Process ana = StartClient(
      dir, "ana",
      Cylinder("Valve") +
          "fixture set Valve length=0.4\n"
          "wait fixture Injected timeout=30\nsleep 0.5\nfixture show Valve\nfixture digest\n");
  Process ben =
      StartClient(dir, "ben",
                  "wait fixture Valve revision>=2 timeout=30\nwait fixture Injected timeout=30\n"
                  "sleep 0.5\nfixture digest\n");
  ASSERT_TRUE(WaitForResult(dir + "/ben.log", "wait fixture", 30s)) << ReadFile(dir + "/ben.log");
  // zoe edited revision 1 at the same time as ana: her revision 2 was made
  // without seeing ana's, and wins the tie on the author name.
  ASSERT_EQ(
      Inject(dir,
             {"--name", "Valve", "--author", "zoe", "--generation", "1", "--revision", "2",
              "--base", "1", "--param", "radius=0.05", "--param", "length=0.6", "--readers", "2"},
             "Injected"),
      "");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  auto conflicts = Events(dir + "/ana.log", "conflict");
  ASSERT_EQ(conflicts.size(), 1u) << ReadFile(dir + "/ana.log");
  EXPECT_EQ(Field(conflicts[0], "fixture"), "Valve");
  EXPECT_EQ(Field(conflicts[0], "author"), "zoe");
  EXPECT_EQ(Field(conflicts[0], "revision"), "2");
  EXPECT_EQ(Field(conflicts[0], "lost_revision"), "2");
  EXPECT_TRUE(Events(dir + "/ben.log", "conflict").empty());  // ben made no edit
  auto show = Results(dir + "/ana.log", "fixture show");
  ASSERT_EQ(show.size(), 1u);
  EXPECT_EQ(Field(Shown(show[0]), "author"), "zoe") << show[0];
  EXPECT_EQ(DigestOf(dir + "/ana.log"), DigestOf(dir + "/ben.log"));
}

TEST(ConformanceTest, DeleteBeatsAStaleWriteAndTheNameCanBeReused) {
  const std::string dir = TestDir("tombstone");
  const std::string domain = std::to_string(TestDomain());
  Process ana =
      StartClient(dir, "ana",
                  Cylinder("G1") +
                      "wait fixture Ready_ben timeout=30\nfixture delete G1\n"
                      "wait fixture Injected timeout=30\nsleep 0.5\nfixture list\n" +
                      Cylinder("Listed_ana") +
                      "wait fixture G1 timeout=20\nsleep 0.5\nfixture show G1\nfixture digest\n");
  Process ben =
      StartClient(dir, "ben",
                  "wait fixture G1 timeout=30\n" + Cylinder("Ready_ben") +
                      "wait gone G1 timeout=30\nwait fixture Injected timeout=30\nsleep 0.5\n"
                      "fixture list\nwait fixture Listed_ana timeout=30\n" +
                      Cylinder("G1", "0.07") + "sleep 1\nfixture digest\n");
  ASSERT_TRUE(WaitForResult(dir + "/ben.log", "wait gone", 30s)) << ReadFile(dir + "/ben.log");
  // A writer that never saw the delete publishes revision 9 of the old incarnation.
  ASSERT_EQ(
      Inject(dir,
             {"--name", "G1", "--author", "mallory", "--generation", "1", "--revision", "9",
              "--base", "8", "--param", "radius=0.1", "--param", "length=0.5", "--readers", "2"},
             "Injected"),
      "");
  ASSERT_EQ(ana.Wait(kExit), 0) << ReadFile(dir + "/ana.log");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  for (const std::string op : {"ana", "ben"}) {
    auto lists = Results(dir + "/" + op + ".log", "fixture list");
    ASSERT_EQ(lists.size(), 1u);
    EXPECT_EQ(Count(Names(lists[0], "fixtures"), "G1"), 0) << op << ": " << lists[0];
  }
  auto show = Results(dir + "/ana.log", "fixture show");
  ASSERT_EQ(show.size(), 1u);
  EXPECT_EQ(Field(Shown(show[0]).at("params"), "radius"), "0.07") << show[0];
  EXPECT_EQ(Field(Shown(show[0]), "author"), "ben") << show[0];
  EXPECT_EQ(DigestOf(dir + "/ana.log"), DigestOf(dir + "/ben.log"));
}

TEST(ConformanceTest, InvalidEditsAreRefusedAndChangeNoPeer) {
  const std::string dir = TestDir("invalid");
  const std::string domain = std::to_string(TestDomain());
  Process ben = StartClient(dir, "ben",
                            "wait fixture Checked timeout=30\nsleep 0.5\nfixture digest\n"
                            "fixture show G1\nfixture list\n");
  Process ana = StartClient(dir, "ana",
                            Cylinder("G1") + Cylinder("G0") +
                                "fixture create Box B1 parent=fixture:G1 size=\"0.1 0.1 0.1\"\n"
                                "fixture digest\n"
                                "fixture set G1 radius=-0.1\n"
                                "fixture create GraspCylinder G2 radius=abc length=0.3\n"
                                "fixture create GraspCylinder G3 radus=0.1 length=0.3\n"
                                "fixture create Wormhole W1\n"
                                "fixture attach G1 parent=fixture:G1\n"
                                "fixture attach G1 parent=fixture:Nope\n"
                                "fixture attach G1 parent=fixture:B1\n"
                                "fixture create GraspCylinder G0 radius=0.1 length=0.3\n"
                                "fixture set G1 pose=\"1 2 nan 0 0 0\"\n"
                                "fixture delete G1\n"
                                "fixture digest\n"
                                "wait fixtures 3\n");
  ASSERT_TRUE(ana.Wait(kExit).has_value());
  const std::string alog = dir + "/ana.log";
  std::vector<std::string> errors;
  for (const auto& l : JsonLines(alog)) {
    if (Field(l, "ok") == "false") errors.push_back(Field(l, "error"));
  }
  const std::vector<std::string> expected = {
      "GraspCylinder 'G1': radius must be > 0 (got -0.1)",
      "GraspCylinder 'G2': parameter radius: \"abc\" is not a number",
      "GraspCylinder 'G3': unknown parameter 'radus' (known: grasp_offset, gripper, length, "
      "pregrasp_offset, radius, roll_range, slide_range)",
      "unknown fixture kind 'Wormhole' (known: Axis, Box, ClosestSurface, GraspCylinder, Line, "
      "Path, PlanarPath, Point, RotaryCutTool, Surface, Vector)",
      "fixture 'G1' cannot be its own parent",
      "parent fixture 'Nope' of 'G1' does not exist",
      "parent fixture:B1 of 'G1' would make a cycle: G1 -> B1 -> G1",
      "fixture 'G0' already exists",
      "pose: z is not a finite number (got nan)",
      "fixture 'G1' is the parent of B1: attach or delete them first",
  };
  EXPECT_EQ(errors, expected);
  auto digests = Results(alog, "fixture digest");
  ASSERT_EQ(digests.size(), 2u);
  EXPECT_EQ(Field(digests[0], "digest"), Field(digests[1], "digest"));
  EXPECT_EQ(ana.Wait(1s), 1);  // the script had failing commands

  // A sample that a faulty peer publishes is dropped by every client, with the reason.
  ASSERT_EQ(Inject(dir,
                   {"--name", "G9", "--author", "mallory", "--param", "radius=0.05", "--param",
                    "length=0.3", "--override", "radius=-1"},
                   "Checked"),
            "");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  const std::string blog = dir + "/ben.log";
  EXPECT_EQ(Field(Results(blog, "fixture digest").at(0), "count"), "4");  // G1 G0 B1 Checked
  auto dropped = Events(blog, "dropped");
  ASSERT_FALSE(dropped.empty()) << ReadFile(blog);
  EXPECT_EQ(Field(dropped[0], "fixture"), "G9");
  EXPECT_EQ(Field(dropped[0], "detail"), "GraspCylinder 'G9': radius must be > 0 (got -1)");
  auto show = Results(blog, "fixture show");
  ASSERT_EQ(show.size(), 1u);
  EXPECT_EQ(Field(Shown(show[0]), "revision"), "1") << show[0];
  EXPECT_EQ(Count(Names(Results(blog, "fixture list").at(0), "fixtures"), "G9"), 0);
}

TEST(ConformanceTest, ClientKilledMidEditLeavesTheOthersConsistent) {
  const std::string dir = TestDir("sigkill");
  std::ostringstream edits;
  edits << Cylinder("Busy")
        << "wait fixture Ready_ben timeout=30\nwait fixture Ready_cat timeout=30\n";
  for (int k = 0; k < 20000; ++k) edits << "fixture set Busy length=0." << (k % 97 + 1) << "\n";
  Process ana = StartClient(dir, "ana", edits.str());
  const std::string watcher_tail =
      "wait fixture Busy revision>=50 timeout=30\nwait fixture Killed timeout=60\nsleep 1\n"
      "fixture digest\n";
  Process ben = StartClient(
      dir, "ben", "wait fixture Busy timeout=30\n" + Cylinder("Ready_ben") + watcher_tail);
  Process cat = StartClient(
      dir, "cat", "wait fixture Busy timeout=30\n" + Cylinder("Ready_cat") + watcher_tail);
  // Kill ana once ben has seen at least 50 of its edits (ben's second wait).
  const auto until = std::chrono::steady_clock::now() + 30s;
  while (Results(dir + "/ben.log", "wait fixture").size() < 2 &&
         std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(20ms);
  }
  ASSERT_EQ(Results(dir + "/ben.log", "wait fixture").size(), 2u) << ReadFile(dir + "/ben.log");
  ASSERT_TRUE(ana.running()) << "ana finished its 20000 edits before it could be killed";
  ana.Signal(SIGKILL);
  EXPECT_EQ(ana.Wait(10s), 128 + SIGKILL);
  // Give the survivors time to notice that ana is gone (lease 4 s).
  std::this_thread::sleep_for(5s);
  Process zed = StartClient(
      dir, "zed", Cylinder("Killed") + "wait fixtures 4 timeout=20\nsleep 1\nfixture digest\n");
  ASSERT_EQ(zed.Wait(kExit), 0) << ReadFile(dir + "/zed.log");
  ASSERT_EQ(ben.Wait(kExit), 0) << ReadFile(dir + "/ben.log");
  ASSERT_EQ(cat.Wait(kExit), 0) << ReadFile(dir + "/cat.log");
  EXPECT_EQ(DigestOf(dir + "/ben.log"), DigestOf(dir + "/cat.log"));
  EXPECT_EQ(DigestOf(dir + "/ben.log"), DigestOf(dir + "/zed.log"));
}

TEST(ConformanceTest, SimultaneousAutoNamedCreatesNeverCollide) {
  const std::string dir = TestDir("auto_names");
  const std::vector<std::string> ops = {"ana", "ben", "cat"};
  std::vector<Process> clients;
  for (const auto& op : ops) {
    std::ostringstream s;
    s << "fixture create Point Ready_" << op << "\n";
    for (const auto& o : ops) s << "wait fixture Ready_" << o << " timeout=30\n";
    for (int k = 0; k < 5; ++k)
      s << "fixture create GraspCylinder radius=0.05 length=0.3 gripper=" << op << "\n";
    s << "fixture create Point Done_" << op << "\n";
    for (const auto& o : ops) s << "wait fixture Done_" << o << " timeout=30\n";
    s << "wait fixtures 21 timeout=30\nsleep 1\nfixture digest\nfixture list\n";
    clients.push_back(StartClient(dir, op, s.str()));
  }
  std::set<std::string> digests;
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const std::string log = dir + "/" + ops[i] + ".log";
    ASSERT_EQ(clients[i].Wait(kExit), 0) << ReadFile(log);
    digests.insert(DigestOf(log));
  }
  ASSERT_EQ(digests.size(), 1u);
  // 15 cylinders, 6 sentinels: nobody's fixture was lost to a name collision.
  EXPECT_EQ(digests.begin()->substr(digests.begin()->find('/') + 1), "21");
  const std::vector<std::string> names =
      Names(Results(dir + "/ana.log", "fixture list").at(0), "fixtures");
  for (int k = 1; k <= 15; ++k)
    EXPECT_EQ(Count(names, "GraspCylinder" + std::to_string(k)), 1) << k;
}

// ana puts A_k under B_k while ben puts B_k under A_k, both at the moment Go_k arrives:
// each attach was fine where it was made, together they make a parent cycle. Each replica
// that holds it tells its operator, the later edit by (revision, operator, session) is
// undone by its author, and every replica ends with the same tree, without a cycle.
TEST(ConformanceTest, ConcurrentAttachesThatMakeACycleAreUndoneTheSameEverywhere) {
  const std::string dir = TestDir("parent_cycle");
  constexpr int kRounds = 8;
  const std::vector<std::string> ops = {"ana", "ben", "zed"};
  std::map<std::string, std::ostringstream> scripts;
  for (int k = 1; k <= kRounds; ++k) {
    scripts["ana"] << Cylinder("A" + std::to_string(k)) << "fixture create GraspCylinder B" << k
                   << " radius=0.05 length=0.3 pose=\"1 0 0 0 0 0\"\n";
  }
  scripts["ana"] << "fixture create Point Made\n";
  for (const auto& op : ops) {
    scripts[op] << "wait fixture Made timeout=30\nfixture create Point Ready_" << op << "\n";
    for (const auto& o : ops) scripts[op] << "wait fixture Ready_" << o << " timeout=30\n";
  }
  for (int k = 1; k <= kRounds; ++k) {
    const std::string a = "A" + std::to_string(k), b = "B" + std::to_string(k);
    const std::string go = "Go" + std::to_string(k);
    scripts["zed"] << "fixture create Point " << go << "\nsleep 0.3\n";
    scripts["ana"] << "wait fixture " << go << " timeout=30\nfixture attach " << a
                   << " parent=fixture:" << b << "\n";
    scripts["ben"] << "wait fixture " << go << " timeout=30\nfixture attach " << b
                   << " parent=fixture:" << a << "\n";
  }
  for (const auto& op : ops) {
    scripts[op] << "fixture create Point Done_" << op << "\n";
    for (const auto& o : ops) scripts[op] << "wait fixture Done_" << o << " timeout=30\n";
    scripts[op] << "sleep 1.5\nfixture digest\nfixture list\n";
  }
  std::vector<Process> clients;
  for (const auto& op : ops) clients.push_back(StartClient(dir, op, scripts[op].str()));
  for (std::size_t i = 0; i < ops.size(); ++i) {
    // An attach refused because the other one arrived first ends the script with 1.
    ASSERT_TRUE(clients[i].Wait(kExit).has_value()) << ops[i];
  }
  std::set<std::string> digests;
  for (const auto& op : ops) digests.insert(DigestOf(dir + "/" + op + ".log"));
  EXPECT_EQ(digests.size(), 1u) << "replicas differ";

  // The final tree (the same everywhere): no fixture's parents come back to it.
  std::map<std::string, std::string> parents;
  const std::vector<Json> lists = Results(dir + "/zed.log", "fixture list");
  ASSERT_EQ(lists.size(), 1u) << ReadFile(dir + "/zed.log");
  for (const auto& f : lists[0]["fixtures"]) {
    parents[Field(f, "name")] = Field(f, "parent");
  }
  // A, B and Go of each round; Made, and Ready and Done of each operator.
  ASSERT_EQ(parents.size(), 3u * kRounds + 7);
  for (const auto& [name, parent] : parents) {
    std::string at = parent;
    for (int hops = 0; at.rfind("fixture:", 0) == 0; ++hops) {
      ASSERT_LT(hops, 4) << name << " is in a parent cycle";
      at = parents[at.substr(8)];
    }
  }
  int cycles = 0;
  for (int k = 1; k <= kRounds; ++k) {
    const std::string a = "A" + std::to_string(k), b = "B" + std::to_string(k);
    // Both attaches went through only when neither had seen the other's.
    int refused = 0;
    for (const std::string op : {"ana", "ben"}) {
      for (const auto& r : Results(dir + "/" + op + ".log", "fixture attach")) {
        const std::string error = Field(r, "error");
        if (error.find("of '" + a + "'") != std::string::npos ||
            error.find("of '" + b + "'") != std::string::npos) {
          ++refused;
        }
      }
    }
    // Each replica that held the cycle tells its operator.
    std::map<std::string, std::vector<Json>> told_by;
    std::vector<Json> told;
    for (const auto& op : ops) {
      for (const auto& e : Events(dir + "/" + op + ".log", "parent_cycle")) {
        if (Field(e, "fixture") == a || Field(e, "fixture") == b) {
          told_by[op].push_back(e);
          told.push_back(e);
        }
      }
    }
    if (told.empty()) {
      EXPECT_EQ(refused, 1) << "round " << k << ": no cycle, so one attach saw the other";
      continue;
    }
    ++cycles;
    EXPECT_EQ(refused, 0) << "round " << k;
    // The author of the undone edit always holds the cycle, so is always told; the others
    // are told when their replica held it (one that heard the fix before the second attach
    // never did), at most once, and every replica told says the same.
    ASSERT_EQ(told_by["ben"].size(), 1u) << "round " << k;
    EXPECT_LE(told_by["ana"].size(), 1u) << "round " << k;
    EXPECT_LE(told_by["zed"].size(), 1u) << "round " << k;
    const std::string undone = Field(told[0], "fixture");
    const std::string kept = undone == a ? b : a;
    for (const auto& e : told) {
      EXPECT_EQ(Field(e, "fixture"), undone);
      EXPECT_EQ(Field(e, "detail"), Field(told[0], "detail"));
    }
    const std::string detail = Field(told[0], "detail");
    EXPECT_NE(detail.find(a + " by ana"), std::string::npos) << detail;
    EXPECT_NE(detail.find(b + " by ben"), std::string::npos) << detail;
    EXPECT_NE(detail.find("the latest edit by (revision, operator, session) is undone"),
              std::string::npos)
        << detail;
    // Equal revisions (2 each): "ben" is later than "ana", so ben's attach is undone and
    // his fixture is back in the world; ana's stays under it.
    EXPECT_EQ(undone, b) << detail;
    EXPECT_EQ(Field(told[0], "author"), "ben");
    EXPECT_EQ(parents[undone], "world");
    EXPECT_EQ(parents[kept], "fixture:" + undone);
  }
  std::cout << cycles << " of " << kRounds << " rounds made a parent cycle\n";
  EXPECT_GT(cycles, 0) << "no round made the attaches at once";
}

}  // namespace
}  // namespace jig::testing
