// Every executable refuses bad options and files with a clear message and a
// non-zero exit, and documents itself with --help.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "harness.h"

namespace jig::testing {
namespace {

using namespace std::chrono_literals;

struct Case {
  std::vector<std::string> args;
  int code;
  std::string message;
};

TEST(IntegrationTest, ExecutablesRefuseBadInputClearly) {
  const std::string dir = TestDir("cli");
  WriteFile(dir + "/bad.scene", "box b size=\"1 2\"\n");
  WriteFile(dir + "/bad.urdf",
            "<robot name=\"r\"><link name=\"a\"/>\n<joint name=\"j\" type=\"fixed\">"
            "<parent link=\"a\"/><child link=\"nope\"/></joint></robot>\n");
  const std::vector<Case> cases = {
      {{"jig", "--operator", "bad name"}, 2, "'bad name' is not a valid name"},
      {{"jig", "--operator", "ana", "--domain", "999"},
       2,
       "domain id must be an integer in 0..232 (got '999')"},
      {{"jig", "--operator", "ana", "--script", dir + "/missing.jig"}, 2, "cannot open script"},
      {{"jig", "--operator", "ana", "--bogus"},
       2,
       "jig: The following argument was not expected: --bogus"},
      {{"jig"}, 2, "jig: --operator is required"},
      {{"jig-store", "--domain", "x"}, 2, "domain id must be an integer in 0..232 (got 'x')"},
      {{"jig-world", "--domain", "5", "--scene", dir + "/bad.scene"},
       2,
       "bad.scene:1: box 'b': size must have 3 positive numbers (got \"1 2\")"},
      {{"jig-world", "--domain", "5", "--scene", dir + "/missing.scene"}, 2, "missing.scene"},
      {{"jig-planner", "--domain", "5", "--robot", dir + "/bad.urdf"},
       2,
       "refers to unknown link 'nope'"},
      {{"jig-planner", "--domain", "5", "--robot", dir + "/missing.urdf"}, 2, "cannot read file"},
      {{"jig-executor", "--domain", "5"}, 2, "--scene FILE is required"},
      {{"jig-mission", "nope"}, 2, "no scenario 'nope' (known: "},
      {{"jig-mission", "valve", "--operators", "5"}, 2, "--operators must be 0, 2, 3 or 4 (got '5')"},
      {{"jig-mission", "valve", "--model-error", "lever"},
       2,
       "--model-error needs OBJECT=\"x y z roll pitch yaw\" (got 'lever')"},
      {{"jig-mission", "valve", "--model-error", "nope=0 0 0 0 0 0"}, 2, "has no object 'nope'"},
      {{"jig-mission", "valve", "--speed", "fast"},
       2,
       "--speed must be a number in [0.1, 1000] (got 'fast')"},
      {{"jig-executor", "--domain", "5", "--scene", dir + "/bad.scene"},
       2,
       "size must have 3 positive numbers"},
      {{"jig-executor", "--domain", "5", "--scene",
        std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--link", "moon"},
       2,
       "link profile must be local, drc-good, drc-bad, drc or acoustic (got 'moon')"},
      {{"jig-executor", "--domain", "5", "--scene",
        std::string(JIG_SOURCE_DIR) + "/config/scenes/valves.scene", "--model-error",
        "nope=0 0 0 0 0 0"},
       2,
       "the scene has no task object 'nope'"},
      {{"jig-timeline", dir + "/bad.scene", "--out", dir + "/t.png"},
       2,
       dir + "/bad.scene is not a jig recording"},
      {{"jig-timeline", dir + "/a.db", "--out", dir + "/t.jpg"},
       2,
       "--out " + dir + "/t.jpg: the picture must be .png or .svg"},
      {{"jig-timeline", dir + "/a.db", dir + "/b.db", "--out", dir + "/t.png"},
       2,
       "one recording to draw a timeline of (got 2); --breakdown draws several"},
      {{"jig-timeline", dir + "/a.db", "--out", dir + "/t.png", "--scenario", "moon"},
       2,
       "--scenario: no scenario 'moon'"},
      {{"jig-mission", "valve", "--record", dir + "/bad.scene"},
       2,
       "--record " + dir + "/bad.scene exists (a recording is never overwritten)"},
      {{"jig-mission", "valve", "--record", dir + "/x.db", "--no-record"},
       2,
       "--record excludes --no-record"},
  };
  int n = 0;
  for (const auto& c : cases) {
    std::vector<std::string> args = c.args;
    args[0] = Bin(args[0]);
    const std::string log = dir + "/case" + std::to_string(n++) + ".log";
    Process p(args, log);
    EXPECT_EQ(p.Wait(20s), c.code) << c.args[0] << ": " << ReadFile(log);
    EXPECT_NE(ReadFile(log).find(c.message), std::string::npos)
        << c.args[0] << ": " << ReadFile(log);
  }
  for (const std::string exe :
       {"jig", "jig-store", "jig-world", "jig-planner", "jig-executor", "jig-mission"}) {
    const std::string log = dir + "/" + exe + "-help.log";
    Process p({Bin(exe), "--help"}, log);
    EXPECT_EQ(p.Wait(20s), 0) << exe;
    // CLI11 writes "Usage: EXE [OPTIONS]"; hand-written texts said "usage: EXE".
    const std::string help = ReadFile(log);
    EXPECT_TRUE(help.find("Usage: " + exe) != std::string::npos ||
                help.find("usage: " + exe) != std::string::npos)
        << help;
  }
}

// Every executable built (the services, the client, the benchmarks, the test
// helpers; not the test programs) documents itself in lines of at most 100 columns.
TEST(IntegrationTest, EveryExecutablesHelpFitsOneHundredColumns) {
  const std::string dir = TestDir("help");
  std::vector<std::string> executables;
  for (const auto& entry : std::filesystem::directory_iterator(JIG_BIN_DIR)) {
    const std::string name = entry.path().filename().string();
    const bool test_program = name.size() > 6 && name.substr(name.size() - 6) == "_tests";
    if (entry.is_regular_file() && name.rfind("jig", 0) == 0 && !test_program &&
        access(entry.path().c_str(), X_OK) == 0) {
      executables.push_back(name);
    }
  }
  std::sort(executables.begin(), executables.end());
  // The ones this test was built with, at least.
  for (const std::string exe : {"jig", "jig-store", "jig-world", "jig-planner", "jig-executor",
                                "jig-mission", "jig-test-inject"}) {
    EXPECT_NE(std::find(executables.begin(), executables.end(), exe), executables.end()) << exe;
  }
  for (const std::string& exe : executables) {
    const std::string log = dir + "/" + exe + ".log";
    Process p({Bin(exe), "--help"}, log);
    EXPECT_EQ(p.Wait(20s), 0) << exe << ": " << ReadFile(log);
    const std::string help = ReadFile(log);
    EXPECT_NE(help.find("Usage: " + exe), std::string::npos) << exe << ": " << help;
    std::size_t start = 0, number = 1;
    for (std::size_t end; (end = help.find('\n', start)) != std::string::npos;
         start = end + 1, ++number) {
      EXPECT_LE(end - start, 100u)
          << exe << " --help, line " << number << ": " << help.substr(start, end - start);
    }
  }
}

}  // namespace
}  // namespace jig::testing
