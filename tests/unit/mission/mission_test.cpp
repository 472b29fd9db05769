#include <gtest/gtest.h>
#include <jig/mission/judge.h>
#include <jig/mission/scenario.h>
#include <jig/mission/timeline.h>
#include <jig/world/scene.h>
#include <support/expect_throw_message.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace jig::mission {
namespace {

const std::string kConfig = std::string(JIG_SOURCE_DIR) + "/config";

std::string Write(const std::string& name, const std::string& text) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("jig_mission_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ScenarioTest, EveryShippedScenarioLoads) {
  for (const std::string name : {"valve", "door", "debris", "wall", "hose"}) {
    const std::string path = kConfig + "/scenarios/" + name + "/scenario";
    Scenario s = Scenario::FromFile(path, kConfig);
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.max_points(), 0) << name;
    EXPECT_FALSE(s.model_errors.empty()) << name << ": every scenario has a model error";
    Playbook p = Playbook::FromFile(s.playbook_path);
    EXPECT_FALSE(p.lines.empty());
    world::Scene scene = world::Scene::FromFile(s.scene_path);
    EXPECT_NO_THROW(Judge(s, scene)) << name;
  }
}

TEST(ScenarioTest, RefusesBadDirectivesWithFileAndLine) {
  Write("play.jig", "fix: sleep 1\n");
  const std::string bad_kind =
      Write("a", "scene valves.scene\nplaybook play.jig\nscore \"x\" lever_valve turned min=1\n");
  EXPECT_THROW_MESSAGE(
      Scenario::FromFile(bad_kind, kConfig),
      bad_kind +
          ":3: unknown score kind 'turned' (angle, in_zone, cut_edge, through, past, "
          "touch or threaded)");
  const std::string bad_min = Write(
      "b", "scene valves.scene\nplaybook play.jig\nscore \"x\" lever_valve angle min=ninety\n");
  EXPECT_THROW_MESSAGE(
      Scenario::FromFile(bad_min, kConfig),
      bad_min + ":3: min must be a number (rad, or degrees as 90deg) (got 'ninety')");
  const std::string unknown = Write("c", "scene valves.scene\nspeed 3\n");
  EXPECT_THROW_MESSAGE(
      Scenario::FromFile(unknown, kConfig),
      unknown +
          ":2: unknown directive 'speed' (description, scene, base, model_error, score, playbook)");
  const std::string no_scene = Write("d", "scene nowhere.scene\n");
  EXPECT_THROW_MESSAGE(Scenario::FromFile(no_scene, kConfig),
                       no_scene + ":1: no scene file 'nowhere.scene'");
  const std::string no_score = Write("e", "scene valves.scene\nplaybook play.jig\n");
  EXPECT_THROW_MESSAGE(Scenario::FromFile(no_score, kConfig),
                       no_score + ": no `score` directive: nothing to judge");
  const std::string ok = Write("f",
                               "scene valves.scene\nplaybook play.jig\nscore \"lever\" lever_valve "
                               "angle min=85deg points=2\n");
  Scenario s = Scenario::FromFile(ok, kConfig);
  ASSERT_EQ(s.scores.size(), 1u);
  EXPECT_NEAR(s.scores[0].min, 85 * M_PI / 180, 1e-12);
  EXPECT_EQ(s.max_points(), 2);
}

TEST(ScenarioTest, FromStringReadsAsFromFileAndNamesItsSource) {
  const std::string path = kConfig + "/scenarios/valve/scenario";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const Scenario from_file = Scenario::FromFile(path, kConfig);
  const Scenario from_text = Scenario::FromString(text.str(), path, kConfig);
  EXPECT_EQ(from_text.name, "valve");
  EXPECT_EQ(from_text.scene_path, from_file.scene_path);
  EXPECT_EQ(from_text.playbook_path, from_file.playbook_path);
  EXPECT_EQ(from_text.max_points(), from_file.max_points());
  EXPECT_THROW_MESSAGE(Scenario::FromString("scene valves.scene\nspeed 3\n", "typed", kConfig),
                       "typed:2: unknown directive 'speed' (description, scene, base, "
                       "model_error, score, playbook)");
  EXPECT_THROW_MESSAGE(Playbook::FromString("\n", "typed.jig"),
                       "typed.jig: the playbook has no commands");
}

TEST(PlaybookTest, SplitsByRoleInOrderAndRefusesUntaggedLines) {
  const std::string path = Write("p.jig",
                                 "# comment\nfix: fixture create Point P\nsup: wait fixture "
                                 "P\n\ntel: gripper close\nsup: say done\n");
  Playbook p = Playbook::FromFile(path);
  EXPECT_EQ(p.ScriptFor({"sup"}), "wait fixture P\nsay done\n");
  EXPECT_EQ(p.ScriptFor({"sup", "tel"}), "wait fixture P\ngripper close\nsay done\n");
  const std::string bad = Write("q.jig", "fix: sleep 1\ngripper close\n");
  EXPECT_THROW_MESSAGE(Playbook::FromFile(bad),
                       bad +
                           ":2: a playbook line starts with its role (fix:, fix2:, sup: or tel:), "
                           "got 'gripper close'");
  EXPECT_EQ(AssignRoles(2).at("ben"), (std::vector<std::string>{"sup", "tel"}));
  EXPECT_EQ(AssignRoles(4).size(), 4u);
  EXPECT_THROW_MESSAGE(AssignRoles(5), "--operators must be 2, 3 or 4 (got 5)");
}

class JudgeTest : public ::testing::Test {
 protected:
  Scenario Make(const std::string& scores, const std::string& scene_name) {
    Write("play.jig", "fix: sleep 1\n");
    return Scenario::FromFile(Write("s", "scene " + scene_name + "\nplaybook play.jig\n" + scores),
                              kConfig);
  }
};

TEST_F(JudgeTest, AnglesAtTheEndOrTheMost) {
  Scenario s = Make(
      "score \"turned\" lever_valve angle min=85deg\nscore \"opened\" lever_valve angle min=30deg "
      "at=max\n",
      "valves.scene");
  Judge judge(s, world::Scene::FromFile(s.scene_path));
  ObjectTruth lever{"lever_valve", "valve", {}, {40 * M_PI / 180}, {}};
  judge.Observe({lever});
  lever.angles = {10 * M_PI / 180};
  ScoreSheet sheet = judge.Score({lever});
  ASSERT_EQ(sheet.subtasks.size(), 2u);
  EXPECT_EQ(sheet.subtasks[0].points, 0);
  EXPECT_EQ(sheet.subtasks[0].detail, "turned 10.0 deg (needs 85.0)");
  EXPECT_EQ(sheet.subtasks[1].points, 1);
  EXPECT_EQ(sheet.subtasks[1].detail, "turned at most 40.0 deg (needs 30.0)");
  EXPECT_EQ(sheet.points, 1);
  EXPECT_EQ(sheet.max_points, 2);
  // An object the simulator did not report scores nothing, with the reason.
  EXPECT_EQ(judge.Score({}).subtasks[0].detail, "the simulator reported no object 'lever_valve'");
}

TEST_F(JudgeTest, DropZoneFootprint) {
  Scenario s = Make("score \"dropped\" board1 in_zone zone=drop\n", "debris.scene");
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  Judge judge(s, scene);
  const core::Pose zone = scene.Find("drop")->pose;
  ObjectTruth board{
      "board1", "debris", core::Pose{zone.position + Eigen::Vector3d(0.1, 0.1, 0.02), {}}, {}, {}};
  EXPECT_EQ(judge.Score({board}).points, 1);
  board.pose.position = zone.position + Eigen::Vector3d(2, 0, 0.02);
  EXPECT_EQ(judge.Score({board}).points, 0);
  board.pose.position = zone.position + Eigen::Vector3d(0, 0, 1.2);  // still in the hand above it
  EXPECT_EQ(judge.Score({board}).points, 0);
  EXPECT_THROW_MESSAGE(
      Judge(Make("score \"x\" board1 in_zone zone=nowhere\n", "debris.scene"), scene),
      "score 'x': the scene has no drop_zone 'nowhere'");
}

TEST_F(JudgeTest, DebrisPointsForFiveAndForTenPieces) {
  const std::string file = Write("s", "");  // Make writes the scenario here
  // As the Trials scored it: 1 point once five pieces are cleared, 1 more for all ten.
  std::string all;
  for (int i = 1; i <= 10; ++i)
    all += (i > 1 ? "," : "") + std::string("board") + std::to_string(i);
  Scenario s = Make("score \"five\" " + all + " in_zone zone=drop count=5\nscore \"ten\" " + all +
                        " in_zone zone=drop count=10\n",
                    "debris.scene");
  ASSERT_EQ(s.scores[0].objects.size(), 10u);
  EXPECT_EQ(s.scores[0].count, 5);
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  Judge judge(s, scene);
  const core::Pose zone = scene.Find("drop")->pose;
  std::vector<ObjectTruth> truth;
  for (int i = 1; i <= 10; ++i) {
    // Seven in the zone (piled up), three left on the backstop.
    const Eigen::Vector3d at = i <= 7 ? zone.position + Eigen::Vector3d(0.05 * i - 0.2, 0, 0.02 * i)
                                      : Eigen::Vector3d(1.03, 0.3 * i - 1.0, 0.3);
    truth.push_back({"board" + std::to_string(i), "debris", core::Pose{at, {}}, {}, {}});
  }
  ScoreSheet sheet = judge.Score(truth);
  ASSERT_EQ(sheet.subtasks.size(), 2u);
  EXPECT_EQ(sheet.subtasks[0].points, 1);
  EXPECT_EQ(sheet.subtasks[0].detail, "7 of 10 inside 'drop' (needs 5)");
  EXPECT_EQ(sheet.subtasks[1].points, 0);
  EXPECT_EQ(sheet.subtasks[1].detail,
            "7 of 10 inside 'drop' (needs 10); not in it: board8 at 1.03 1.40 0.30, board9 at "
            "1.03 1.70 0.30, board10 at 1.03 2.00 0.30");
  EXPECT_EQ(sheet.points, 1);
  EXPECT_EQ(sheet.max_points, 2);
  truth.pop_back();  // one the simulator did not report counts as not in the zone
  EXPECT_EQ(judge.Score(truth).subtasks[1].detail,
            "7 of 10 inside 'drop' (needs 10); not in it: board8 at 1.03 1.40 0.30, board9 at "
            "1.03 1.70 0.30, board10 (not reported)");
  EXPECT_THROW_MESSAGE(
      Make("score \"x\" board1,board2 in_zone zone=drop count=3\n", "debris.scene"),
      file + ":3: count=3 but 2 objects are listed");
  EXPECT_THROW_MESSAGE(
      Judge(Make("score \"x\" board1,plank in_zone zone=drop count=1\n", "debris.scene"), scene),
      "score 'x': the scene has no object 'plank'");
}

TEST_F(JudgeTest, DrivingThroughTheDoorway) {
  const std::string file = Write("s", "");  // Make writes the scenario here
  Scenario s = Make("score \"through\" robot through doorway=exit\n", "debris.scene");
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  const core::Pose door = scene.Find("exit")->pose;
  auto robot_at = [&](double x, double y) {
    return ObjectTruth{
        "robot", "robot", core::Pose{door * Eigen::Vector3d(x, y, -door.position.z()), {}}, {}, {}};
  };
  {
    Judge judge(s, scene);
    EXPECT_EQ(judge.Score({}).subtasks[0].detail,
              "did not drive through 'exit' (no robot position was seen)");
    // Up to the opening and back again is not through it.
    judge.Observe({robot_at(1.0, 0)});
    judge.Observe({robot_at(0.02, 0.1)});
    judge.Observe({robot_at(1.0, 0.1)});
    EXPECT_EQ(judge.Score({}).points, 0);
    EXPECT_EQ(judge.Score({}).subtasks[0].detail, "did not drive through 'exit'");
    // Past the wall beside the opening is not through it either.
    judge.Observe({robot_at(1.0, 0.8)});
    judge.Observe({robot_at(-1.0, 0.8)});
    judge.Observe({robot_at(1.0, 0.8)});
    EXPECT_EQ(judge.Score({}).points, 0);
    // Through the opening, between two observations far apart, counts.
    judge.Observe({robot_at(1.0, 0.2)});
    judge.Observe({robot_at(-0.5, 0.3)});
    EXPECT_EQ(judge.Score({}).points, 1);
    EXPECT_EQ(judge.Score({}).subtasks[0].detail, "drove through 'exit'");
  }
  EXPECT_THROW_MESSAGE(Make("score \"x\" board1 through doorway=exit\n", "debris.scene"),
                       file + ":3: a through score is the robot's (got 'board1')");
  EXPECT_THROW_MESSAGE(
      Judge(Make("score \"x\" robot through doorway=drop\n", "debris.scene"), scene),
      "score 'x': the scene has no doorway or door 'drop'");
  EXPECT_THROW_MESSAGE(
      Judge(Make("score \"x\" robot through doorway=exit min=30deg\n", "debris.scene"), scene),
      "score 'x': min= needs a door ('exit' is a doorway, which has no leaf)");
}

// Through a door held open: the base crosses the door's plane within its panel's
// width while the hinge is open at least min= (judged on the true door pose).
TEST_F(JudgeTest, DrivingThroughADoorHeldOpen) {
  Scenario s = Make("score \"through\" robot through doorway=door min=40deg\n", "door.scene");
  s.model_errors.push_back({"door", core::Pose::FromXyzRpy(0, 0.1, 0, 0, 0, 0)});
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  const core::Pose door = scene.Find("door")->pose;  // x towards the robot
  auto robot_at = [&](double x, double y) {
    return ObjectTruth{"robot", "robot", core::Pose{door * Eigen::Vector3d(x, y, 0), {}}, {}, {}};
  };
  auto door_open = [&](double deg) {
    return ObjectTruth{"door", "door", door, {deg * M_PI / 180, 0}, {}};
  };
  Judge judge(s, scene);
  // Through while it was open 20 deg only: crossed, not scored.
  judge.Observe({robot_at(0.5, -0.2), door_open(20)});
  judge.Observe({door_open(20), robot_at(-0.5, -0.2)});
  EXPECT_EQ(judge.Score({}).points, 0);
  EXPECT_EQ(judge.Score({}).subtasks[0].detail,
            "drove through 'door' with it open 20.0 deg (needs 40.0)");
  // Beside the true door's opening (0.44 m either side of y = 0.1): not through it.
  judge.Observe({robot_at(-0.5, -0.4), door_open(60)});
  judge.Observe({robot_at(0.5, -0.4), door_open(60)});
  EXPECT_EQ(judge.Score({}).points, 0);
  // Back through it open 55 deg.
  judge.Observe({robot_at(0.5, 0.3), door_open(55)});
  judge.Observe({robot_at(-0.5, 0.3), door_open(55)});
  EXPECT_EQ(judge.Score({}).points, 1);
  EXPECT_EQ(judge.Score({}).subtasks[0].detail,
            "drove through 'door' with it open 55.0 deg (needs 40.0)");
}

TEST_F(JudgeTest, CutEdgesCoveredWithoutDamage) {
  Scenario s = Make(
      "score \"e0\" drywall cut_edge edge=0 tolerance=0.01\nscore \"e1\" drywall cut_edge edge=1 "
      "tolerance=0.01\n",
      "wall.scene");
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  Judge judge(s, scene);
  const world::SceneObject& wall = *scene.Find("drywall");
  const std::vector<Eigen::Vector3d>& v = wall.PointList("cut");
  // A cut along edge 0 only, 4 mm off the line, every 2 mm.
  ObjectTruth truth{"drywall", "wall", wall.pose, {}, {}};
  for (double t = 0; t <= 1.0; t += 0.002 / (v[1] - v[0]).norm()) {
    truth.trace.push_back(wall.pose *
                          (v[0] + t * (v[1] - v[0]) + Eigen::Vector3d(-0.005, 0, 0.004)));
  }
  ScoreSheet sheet = judge.Score({truth});
  EXPECT_EQ(sheet.subtasks[0].points, 1) << sheet.subtasks[0].detail;
  EXPECT_EQ(sheet.subtasks[1].points, 0) << sheet.subtasks[1].detail;
  // A slip 5 cm outside the lines next to edge 0 damages the wall: no point for it.
  truth.trace.push_back(wall.pose * (0.5 * (v[0] + v[1]) + Eigen::Vector3d(0, 0, -0.05)));
  sheet = judge.Score({truth});
  EXPECT_EQ(sheet.subtasks[0].points, 0) << sheet.subtasks[0].detail;
  EXPECT_NE(sheet.subtasks[0].detail.find("1 cut points beside it (damage)"), std::string::npos)
      << sheet.subtasks[0].detail;
}

// The hose, judged on the truth: its coupling carried across the marker's line,
// its face within the tolerance of the wye's TRUE inlet at some time, and seated
// on that wye (the simulator reports the thread's angle) turned far enough.
TEST_F(JudgeTest, HoseCarriedPastTheMarkerTouchedToTheWyeAndThreaded) {
  Scenario s = Make(
      "score \"past\" hose past marker=line\nscore \"touched\" hose touch wye=wye "
      "tolerance=0.01\nscore \"threaded\" hose threaded wye=wye min=355deg\n",
      "hose.scene");
  s.model_errors.push_back({"wye", core::Pose::FromXyzRpy(0, 0.02, 0, 0, 0, 0)});
  const world::Scene scene = world::Scene::FromFile(s.scene_path);
  Judge judge(s, scene);
  const core::Pose on_reel = scene.Find("hose")->pose;
  // The true inlet: 2 cm off the scene's along the wye's y (world y).
  const core::Pose inlet = scene.Find("wye")->pose * core::Pose::FromXyzRpy(0, 0.02, 0, 0, 0, 0);
  const double c = 0.02;  // the coupling's half length: its face is 2 cm ahead of its centre
  auto hose_at = [&](const Eigen::Vector3d& p, std::vector<double> angles = {}) {
    return ObjectTruth{"hose", "hose", core::Pose{p, on_reel.orientation}, std::move(angles), {}};
  };
  auto face_at = [&](const Eigen::Vector3d& in_inlet, std::vector<double> angles = {}) {
    return hose_at(inlet * in_inlet - on_reel.orientation * Eigen::Vector3d(0, 0, c),
                   std::move(angles));
  };
  judge.Observe({hose_at(on_reel.position)});
  ScoreSheet sheet = judge.Score({hose_at(on_reel.position)});
  EXPECT_EQ(sheet.points, 0);
  EXPECT_EQ(sheet.subtasks[0].detail, "'hose' never crossed 'line'");
  EXPECT_EQ(sheet.subtasks[2].detail, "'hose' is not threaded onto 'wye'");
  // Carried across the line (y = 0.6) beside its 2 m: not past it.
  judge.Observe({hose_at(Eigen::Vector3d(2.5, 0.5, 1.0))});
  judge.Observe({hose_at(Eigen::Vector3d(2.5, 0.7, 1.0))});
  EXPECT_EQ(judge.Score({}).subtasks[0].points, 0);
  // Across it, then half a centimetre in front of the inlet where the scene has
  // it (2.1 cm from the true inlet): not touched yet.
  judge.Observe({hose_at(Eigen::Vector3d(0.9, 0.5, 1.0))});
  judge.Observe({hose_at(Eigen::Vector3d(0.9, 0.7, 1.0))});
  judge.Observe({face_at(Eigen::Vector3d(0, -0.02, -0.005))});
  sheet = judge.Score({face_at(Eigen::Vector3d(0, -0.02, -0.005))});
  EXPECT_EQ(sheet.subtasks[0].points, 1);
  EXPECT_EQ(sheet.subtasks[0].detail, "'hose' carried past 'line'");
  EXPECT_EQ(sheet.subtasks[1].points, 0);
  EXPECT_EQ(sheet.subtasks[1].detail, "the coupling came within 2.1 cm of 'wye' (needs 1.0)");
  // Touched for one observation, then taken away again: the touch counts.
  judge.Observe({face_at(Eigen::Vector3d(0.004, 0, -0.002))});
  sheet = judge.Score({hose_at(Eigen::Vector3d(0.9, 1.6, 0.2))});
  EXPECT_EQ(sheet.subtasks[1].points, 1);
  EXPECT_EQ(sheet.subtasks[1].detail, "the coupling came within 0.4 cm of 'wye' (needs 1.0)");
  // Seated and turned 300 degrees: not threaded far enough; 360: threaded.
  sheet = judge.Score({face_at(Eigen::Vector3d(0, 0, 0.003), {300 * M_PI / 180})});
  EXPECT_EQ(sheet.subtasks[2].points, 0);
  EXPECT_EQ(sheet.subtasks[2].detail, "turned 300.0 deg onto 'wye' (needs 355.0)");
  sheet = judge.Score({face_at(Eigen::Vector3d(0, 0, 0.0034), {2 * M_PI})});
  EXPECT_EQ(sheet.subtasks[2].points, 1);
  EXPECT_EQ(sheet.subtasks[2].detail, "turned 360.0 deg onto 'wye' (needs 355.0)");
  EXPECT_EQ(sheet.points, 3);
  EXPECT_EQ(sheet.max_points, 3);
  // Rules naming what the scene lacks, or a hose rule on something else, are refused.
  EXPECT_THROW_MESSAGE(Judge(Make("score \"x\" hose past marker=wye\n", "hose.scene"), scene),
                       "score 'x': the scene has no marker 'wye'");
  EXPECT_THROW_MESSAGE(Judge(Make("score \"x\" hose touch wye=line\n", "hose.scene"), scene),
                       "score 'x': the scene has no wye 'line'");
  EXPECT_THROW_MESSAGE(Judge(Make("score \"x\" wye threaded wye=wye min=1\n", "hose.scene"), scene),
                       "score 'x': 'wye' is a wye, not a hose");
}

TEST(ScenarioTest, HoseRulesNeedTheirTarget) {
  Write("play.jig", "fix: sleep 1\n");
  const std::string no_marker =
      Write("h1", "scene hose.scene\nplaybook play.jig\nscore \"x\" hose past\n");
  EXPECT_THROW_MESSAGE(Scenario::FromFile(no_marker, kConfig),
                       no_marker + ":3: a past score needs marker=");
  const std::string no_min =
      Write("h2", "scene hose.scene\nplaybook play.jig\nscore \"x\" hose threaded wye=wye\n");
  EXPECT_THROW_MESSAGE(Scenario::FromFile(no_min, kConfig),
                       no_min + ":3: a threaded score needs min=");
  const std::string no_wye =
      Write("h3", "scene hose.scene\nplaybook play.jig\nscore \"x\" hose touch tolerance=0.01\n");
  EXPECT_THROW_MESSAGE(Scenario::FromFile(no_wye, kConfig),
                       no_wye + ":3: a touch score needs wye=");
}

TEST(TimelineTest, CriticalPathCountsEachInstantOnce) {
  Timeline t;
  const std::int64_t s = 1'000'000'000;
  t.Add(Activity::kTrajExec, 2 * s, 5 * s);
  t.Add(Activity::kFixturing, 1 * s,
        4 * s);  // pipelined: fixtures for the next piece while the robot moves
  t.Add(Activity::kPlanning, 6 * s, 7 * s);
  t.Add(Activity::kComms, 5 * s, 6500'000'000);
  t.Add(Activity::kDriving, 9 * s, 8 * s);  // reversed: ignored
  Breakdown b = t.Summarize(0, 10 * s);
  EXPECT_DOUBLE_EQ(b.task_s, 10);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kTrajExec)], 3);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kFixturing)], 1);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kPlanning)], 1);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kComms)], 1);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kDriving)], 0);
  EXPECT_DOUBLE_EQ(b.seconds[static_cast<int>(Activity::kOther)], 4);
  EXPECT_DOUBLE_EQ(b.share(Activity::kTrajExec), 0.3);
  EXPECT_DOUBLE_EQ(t.Total(Activity::kFixturing, 0, 10 * s), 3);
}

}  // namespace
}  // namespace jig::mission
