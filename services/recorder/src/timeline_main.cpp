// jig-timeline: draws a recorded run's timeline, or the time breakdown of runs.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/mission/setup.h>
#include <jig/pictures/breakdown.h>
#include <jig/pictures/timeline.h>
#include <jig/recorder/recording.h>
#include <jig/recorder/timeline_analysis.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr const char* kDescription =
    "Draws a recorded run (jig-recorder, jig-mission) on one time axis, as the CHIMP paper's\n"
    "timeline figures: a row per fixture from its creation to its deletion with editing\n"
    "marked, the plans from request to result coloured by status, the link latency (Rx from\n"
    "the robot's state, Tx from the commands as the executor measured them), the executor's\n"
    "mode (Trj, Tel, Drv) with a tick per segment and, with --scenario, the points when the\n"
    "simulator's truth earned them. --breakdown draws the Fig. 12 bars of one or several runs\n"
    "instead: the share of trajectory execution, teleoperation, driving, planning, comms,\n"
    "fixturing and other in each task's time.";

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::string out, scenario, title;
  bool breakdown = false;
  CLI::App app(kDescription, "jig-timeline");
  app.add_option("FILE", files, "the recording(s); one without --breakdown")->required();
  app.add_option("--out", out, "the picture to write: PATH.png or PATH.svg")
      ->type_name("PATH")
      ->required();
  app.add_flag("--breakdown", breakdown, "draw the time breakdown bars of every FILE");
  app.add_option("--scenario", scenario,
                 "judge the run as this scenario (valve, door, debris, wall or a directory) "
                 "to mark the points")
      ->type_name("NAME");
  app.add_option("--title", title, "the picture's title (default: the recording's name)");
  if (const auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  const auto refuse = [](const std::string& why) {
    std::cerr << "jig-timeline: " << why << "\nRun 'jig-timeline --help' for the options.\n";
    return 2;
  };
  if (!breakdown && files.size() != 1) {
    return refuse(
        fmt::format("one recording to draw a timeline of (got {}); --breakdown draws "
                    "several",
                    files.size()));
  }
  const std::string ext = std::filesystem::path(out).extension().string();
  if (ext != ".png" && ext != ".svg") {
    return refuse("--out " + out + ": the picture must be .png or .svg");
  }
  std::optional<jig::mission::MissionSetup> setup;
  if (!scenario.empty()) {
    try {
      setup = jig::mission::MissionSetup::Load(scenario, JIG_CONFIG_DIR, {});
    } catch (const std::exception& e) {
      return refuse(std::string("--scenario: ") + e.what());
    }
  }
  try {
    std::vector<jig::pictures::BreakdownBar> bars;
    for (const std::string& file : files) {
      const jig::recorder::RecordingReader recording(file);
      std::unique_ptr<jig::mission::Judge> judge;
      if (setup) judge = std::make_unique<jig::mission::Judge>(setup->scenario, setup->scene);
      jig::recorder::RunAnalysis run = jig::recorder::AnalyzeRecording(recording, judge.get());
      const std::string name = std::filesystem::path(file).stem().string();
      if (breakdown) {
        bars.push_back({files.size() == 1 && !title.empty() ? title : name, run.breakdown});
        continue;
      }
      run.timeline.title = title.empty() ? name : title;
      jig::pictures::DrawTimeline(run.timeline, out);
      std::cout << fmt::format(
                       "jig-timeline: {} ({:.1f} s, {} fixtures, {} plans, {} segments{}{}) "
                       "drawn in {}",
                       file, run.timeline.end_s, run.timeline.fixtures.size(), run.plans,
                       run.segments, setup ? fmt::format(", {} points", run.points) : "",
                       run.undecoded ? fmt::format(", {} samples left out", run.undecoded) : "",
                       out)
                << std::endl;
    }
    if (breakdown) {
      jig::pictures::DrawBreakdown(bars, out);
      std::cout << fmt::format("jig-timeline: the breakdown of {} run(s) drawn in {}", bars.size(),
                               out)
                << std::endl;
    }
  } catch (const jig::recorder::RecordingError& e) {
    return refuse(e.what());
  } catch (const std::exception& e) {
    std::cerr << "jig-timeline: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
