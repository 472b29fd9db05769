// jig-recorder and jig-replay as real processes over real DDS: a session
// recorded while a client edits fixtures, played back onto an empty domain where
// a late client sees the fixtures as they were, and every bad input refused.
#include <gtest/gtest.h>
#include <jig/recorder/recording.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

struct Refusal {
  std::vector<std::string> args;
  std::string message;
};

TEST(RecordingTest, ARecordedSessionReplaysOntoAnEmptyDomain) {
  const std::string dir = TestDir("recording");
  const std::string domain = std::to_string(TestDomain());
  const std::string file = dir + "/session.db";
  Process recorder({Bin("jig-recorder"), "--domain", domain, "--out", file}, dir + "/recorder.log");
  // ana edits once the recorder reads the fixtures: a reader matched later gets
  // only the last version of each fixture from the writer's history.
  Process ana = StartClient(dir, "ana",
                            "wait readers 1 timeout=20\n"
                            "fixture create GraspCylinder A1 radius=0.05 length=0.3\n"
                            "fixture create GraspCylinder A2 radius=0.05 length=0.3\n"
                            "fixture set A1 radius=0.09\n"
                            "sleep 1\n");
  ASSERT_EQ(ana.Wait(60s), 0) << ReadFile(dir + "/ana.log");
  recorder.Signal(SIGTERM);
  ASSERT_EQ(recorder.Wait(20s), 0) << ReadFile(recorder.log());
  EXPECT_NE(ReadFile(recorder.log()).find(" samples recorded in " + file), std::string::npos)
      << ReadFile(recorder.log());

  // Every edit is in the file, in order, each version once per row.
  recorder::RecordingReader recording(file);
  ASSERT_GE(recording.summary().topics.count("jig/fixtures"), 1u);
  EXPECT_EQ(recording.summary().topics.at("jig/fixtures"), 3);
  std::int64_t last = -1;
  int fixtures = 0;
  recording.ForEach(INT64_MAX, [&](const recorder::RecordedSample& s) {
    EXPECT_GE(s.time_ns, last);
    last = s.time_ns;
    if (s.topic == "jig/fixtures") {
      ++fixtures;
      EXPECT_EQ(s.type, "jig::idl::FixtureMsg");
      EXPECT_GT(s.cdr.size(), 4u);
    }
    return true;
  });
  EXPECT_EQ(fixtures, 3);

  // ana, her writers and the recorder are gone: only the replay has these fixtures.
  Process replay({Bin("jig-replay"), file, "--domain", domain, "--speed", "5", "--hold"},
                 dir + "/replay.log");
  Process ben = StartClient(dir, "ben",
                            "wait fixtures 2 timeout=20\nwait fixture A1 revision>=2 timeout=20\n"
                            "fixture show A1\nfixture list\n");
  ASSERT_EQ(ben.Wait(60s), 0) << ReadFile(dir + "/ben.log") << ReadFile(replay.log());
  const auto show = Results(dir + "/ben.log", "fixture show");
  ASSERT_EQ(show.size(), 1u);
  EXPECT_EQ(Field(show[0].at("fixture").at("params"), "radius"), "0.09") << show[0];
  EXPECT_EQ(Field(show[0].at("fixture"), "author"), "ana") << show[0];
  replay.Signal(SIGTERM);
  EXPECT_EQ(replay.Wait(20s), 0) << ReadFile(replay.log());
  EXPECT_NE(ReadFile(replay.log()).find("samples written"), std::string::npos)
      << ReadFile(replay.log());
}

TEST(RecordingTest, BadRecordingsAndOptionsAreRefusedWithTheReason) {
  const std::string dir = TestDir("recording-bad");
  const std::string domain = std::to_string(TestDomain());
  WriteFile(dir + "/notes.txt", std::string(2048, 'x'));
  // A real recording (a few rows of bytes), one cut in half, one from a newer format.
  const std::string good = dir + "/good.db";
  {
    recorder::RecordingWriter out(good, 0);
    recorder::RecordedSample s;
    s.topic = "jig/chat";
    s.type = "jig::idl::ChatMsg";
    s.cdr.assign(3000, 7);
    for (int i = 0; i < 40; ++i) {
      s.time_ns = i * 100'000'000LL;
      out.Add(s);
    }
  }
  const std::string cut = dir + "/cut.db";
  std::filesystem::copy_file(good, cut);
  const auto size = std::filesystem::file_size(cut);
  std::filesystem::resize_file(cut, size / 2);
  const std::string newer = dir + "/newer.db";
  { recorder::RecordingWriter out(newer, 0); }
  {
    // The version as a newer jig would write it.
    std::fstream f(newer, std::ios::in | std::ios::out | std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(f)), {});
    const auto at = bytes.find("format_version1");
    ASSERT_NE(at, std::string::npos);
    f.seekp(static_cast<std::streamoff>(at + 14));
    f.put('7');
  }
  const std::vector<Refusal> cases = {
      {{"jig-replay", dir + "/notes.txt", "--domain", domain},
       "jig-replay: " + dir + "/notes.txt is not a jig recording (not an SQLite database)"},
      {{"jig-replay", cut, "--domain", domain},
       "jig-replay: " + cut + " is truncated (" + std::to_string(size / 2) + " of " +
           std::to_string(size) + " bytes): the recording is incomplete"},
      {{"jig-replay", newer, "--domain", domain},
       "jig-replay: " + newer +
           " is a recording of format version 7; this jig reads version 1 and older"},
      {{"jig-replay", good, "--domain", domain, "--speed", "0"},
       "jig-replay: --speed must be a number in [0.01, 1000] (got '0')"},
      {{"jig-replay", good, "--domain", domain, "--speed", "fast"},
       "jig-replay: --speed must be a number in [0.01, 1000] (got 'fast')"},
      {{"jig-replay", good, "--domain", domain, "--from", "soon"},
       "jig-replay: --from must be a number in [0, 1000000] (got 'soon')"},
      {{"jig-replay", good, "--domain", domain, "--from", "2", "--to", "1"},
       "jig-replay: --to (1) must be after --from (2)"},
      {{"jig-replay", good, "--domain", domain, "--from", "30"},
       "jig-replay: --from 30 is after the end of the recording (3.9 s)"},
      {{"jig-recorder", "--domain", domain, "--out", good},
       "jig-recorder: " + good + " exists (a recording is never overwritten)"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv = c.args;
    argv[0] = Bin(argv[0]);
    const std::string log = dir + "/refusal.log";
    std::filesystem::remove(log);
    Process p(argv, log);
    EXPECT_EQ(p.Wait(20s), 2) << c.args[1] << ": " << ReadFile(log);
    EXPECT_NE(ReadFile(log).find(c.message), std::string::npos)
        << "expected: " << c.message << "\ngot: " << ReadFile(log);
  }
  // The refused recording is as it was.
  EXPECT_EQ(recorder::RecordingReader(good).summary().samples, 40);
}

}  // namespace
}  // namespace jig::testing
