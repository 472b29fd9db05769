// jig-planner: answers plan requests that name fixtures, with trajectory
// segments tagged with the fixtures they satisfy. It wires the planner core to
// DDS and does nothing else.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <iostream>
#include <mutex>
#include <set>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <jig/idl/worldPubSubTypes.h>

#include "jig/core/cli.h"
#include "jig/dds/executor_channel.h"
#include "jig/dds/fixture_session.h"
#include "jig/dds/participant.h"
#include "jig/dds/plan_channel.h"
#include "jig/dds/topics.h"
#include "jig/dds/world_map_conversion.h"
#include "jig/planning/planner.h"
#include "jig/world/scene.h"

namespace {

using namespace eprosima::fastdds::dds;

std::atomic<bool> g_stop{false};

constexpr std::size_t kMaxQueued = 8;

const char* kUsage =
    "usage: jig-planner --domain N [--robot URDF] [--start \"q1 q2 ...\"] [--base \"x y z r p y\"]\n"
    "\n"
    "Answers plan requests that reference fixtures (Plan(to=F.c), Plan(along=F.c, to=G.d))\n"
    "with trajectory segments tagged with the fixtures they satisfy, planning against the\n"
    "voxel world that jig-world publishes.\n"
    "\n"
    "  --domain N     DDS domain id 0..232 (default: $JIG_DOMAIN)\n"
    "  --robot URDF   the robot (default: the built-in CHIMP-like robot)\n"
    "  --start Q      the configuration plans start from until the executor publishes\n"
    "                 the robot's state (default: all joints at 0 within limits)\n"
    "  --base POSE    the robot base's pose in the world while its state is unknown\n"
    "                 (default: the origin)\n"
    "  --help         this text\n";

// Requests and world updates for the planning thread, in arrival order.
struct Work {
  std::mutex mutex;
  std::condition_variable cv;
  std::deque<jig::plan::PlanRequest> requests;
  std::shared_ptr<octomap::OcTree> world;
  bool world_changed = false;
};

class WorldListener : public DataReaderListener {
 public:
  explicit WorldListener(Work& work) : work_(work) {}
  void on_data_available(DataReader* reader) override {
    try {
      jig::idl::WorldMapMsg msg;
      SampleInfo info;
      while (reader->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        const jig::world::WorldMap map = jig::dds::FromMsg(msg);
        auto tree = jig::world::DecodeOctree(map.octree);
        std::cout << "jig-planner: world '" << map.scene << "' r" << map.revision << " ("
                  << map.octree.size() << " bytes, " << map.resolution << " m voxels)" << std::endl;
        {
          std::lock_guard<std::mutex> lock(work_.mutex);
          work_.world = std::move(tree);
          work_.world_changed = true;
        }
        work_.cv.notify_one();
      }
    } catch (const std::exception& e) {
      std::cerr << "jig-planner: dropped a world map: " << e.what() << "\n";
    }
  }

 private:
  Work& work_;
};

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string robot_path = JIG_DEFAULT_ROBOT;
  std::string start_text;
  jig::core::Pose base;
  try {
    jig::core::ArgReader args(argc, argv);
    while (args.Next()) {
      const std::string& a = args.option();
      if (args.IsHelp()) {
        std::cout << kUsage;
        return 0;
      } else if (a == "--domain") {
        domain = jig::dds::ParseDomain(args.Value());
      } else if (a == "--robot") {
        robot_path = args.Value();
      } else if (a == "--start") {
        start_text = args.Value();
      } else if (a == "--base") {
        base = jig::core::Pose::Parse(args.Value());
      } else {
        args.Unknown();
      }
    }
    if (domain < 0) domain = jig::dds::DomainFromEnv(-1);
    if (domain < 0) throw std::invalid_argument("--domain N is required");
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: " << e.what() << "\n\n" << kUsage;
    return 2;
  }
  std::optional<jig::robot::RobotModel> loaded;
  try {
    loaded = jig::robot::RobotModel::FromUrdfFile(robot_path);
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: " << e.what() << "\n";
    return 2;
  }

  jig::core::StopOnSignals(&g_stop);

  try {
    const jig::robot::RobotModel& model = *loaded;
    Eigen::VectorXd home = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
    if (!start_text.empty()) {
      std::stringstream in(start_text);
      std::vector<double> values;
      for (double v; in >> v;) values.push_back(v);
      if (static_cast<int>(values.size()) != model.num_variables()) {
        throw std::invalid_argument("--start needs " + std::to_string(model.num_variables()) +
                                    " numbers (got " + std::to_string(values.size()) + ")");
      }
      home = Eigen::Map<Eigen::VectorXd>(values.data(), model.num_variables());
    }
    jig::planning::Planner planner(model);
    planner.SetBase(base);

    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-planner"));
    std::random_device rd;
    jig::dds::FixtureSession fixtures(participant, {"jig-planner", (static_cast<std::uint64_t>(rd()) << 32) ^ rd()},
                                      [](const jig::dds::SessionEvent& e) {
                                        if (e.type == jig::dds::SessionEvent::Type::kDropped) {
                                          std::cerr << "jig-planner: dropped " << e.fixture << ": " << e.detail << "\n";
                                        }
                                      });
    Work work;
    jig::dds::PlanServer* server_ptr = nullptr;
    jig::dds::PlanServer server(participant, [&work, &server_ptr](jig::plan::PlanRequest request) {
      std::unique_lock<std::mutex> lock(work.mutex);
      if (work.requests.size() >= kMaxQueued && server_ptr) {
        lock.unlock();
        jig::plan::PlanResult busy;
        busy.id = request.id;
        busy.operator_name = request.operator_name;
        busy.status = jig::plan::PlanResult::Status::kBusy;
        busy.reason = "the planner has " + std::to_string(kMaxQueued) + " requests queued; try again";
        server_ptr->Publish(busy);
        return;
      }
      std::cout << "jig-planner: queued " << request.id << " from " << request.operator_name << " ("
                << request.steps.size() << " steps)" << std::endl;
      work.requests.push_back(std::move(request));
      lock.unlock();
      work.cv.notify_one();
    });
    server_ptr = &server;
    WorldListener world_listener(work);
    Topic* world_topic = participant.GetTopic(jig::dds::kWorldMapTopic, TypeSupport(new jig::idl::WorldMapMsgPubSubType()));
    DataReader* world_reader = participant.subscriber()->create_datareader(
        world_topic, jig::dds::WorldMapReaderQos(), &world_listener, StatusMask::data_available());
    if (!world_reader) throw std::runtime_error("Fast DDS refused to create the world map reader");

    // Plans start from the robot's current state when the executor publishes it.
    jig::dds::ExecutorClient robot_state(participant, "jig-planner", nullptr);
    std::cout << "jig-planner: " << model.name() << " (" << model.num_variables()
              << " joints), domain " << domain << std::endl;
    std::cout << "jig-planner: ready" << std::endl;
    std::set<std::string> answered;
    bool robot_known = false;
    while (!g_stop) {
      if (!robot_known) {
        const jig::dds::RobotStateView s = robot_state.state();
        if (s.valid) {
          robot_known = true;
          std::cout << "jig-planner: robot state from the executor (base " << s.base_x << " " << s.base_y << ", yaw "
                    << s.base_yaw << ")" << std::endl;
        }
      }
      jig::plan::PlanRequest request;
      {
        std::unique_lock<std::mutex> lock(work.mutex);
        work.cv.wait_for(lock, std::chrono::milliseconds(100),
                         [&] { return !work.requests.empty() || work.world_changed; });
        if (work.world_changed) {
          planner.SetWorld(work.world);
          work.world_changed = false;
        }
        if (work.requests.empty()) continue;
        request = std::move(work.requests.front());
        work.requests.pop_front();
      }
      // A client re-sends what it sent before it saw this planner: the answer
      // is already published (durably), so one plan per id is enough.
      if (!answered.insert(request.id).second) {
        std::cout << "jig-planner: " << request.id << ": already answered" << std::endl;
        continue;
      }
      // A request can overtake the fixtures it names (another operator's edit
      // on another topic, from a participant not yet fully discovered): give a
      // name we have not heard of a moment to arrive before calling it unknown.
      auto names_known = [&] {
        for (const auto& step : request.steps) {
          for (const std::string& ref : {step.to.fixture, step.along.fixture}) {
            if (ref.empty()) continue;
            bool found = false;
            for (const auto& f : fixtures.All()) found = found || f.name == ref;
            if (!found) return false;
          }
        }
        return true;
      };
      for (int i = 0; i < 100 && !names_known() && !g_stop; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      jig::core::FixtureMap map;
      for (const auto& f : fixtures.All()) map.emplace(f.name, f);
      Eigen::VectorXd current = home;
      // A request from the robot's current state, sent as the robot comes up:
      // wait a moment for its first state rather than plan from a guess.
      for (int i = 0; i < 100 && !request.start && !robot_state.state().valid && !g_stop; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      const jig::dds::RobotStateView state = robot_state.state();
      if (state.valid && state.q.size() == model.num_variables()) {
        current = state.q;
        planner.SetBase(state.base());
      }
      const jig::plan::PlanResult result = planner.Plan(request, map, current);
      std::cout << "jig-planner: " << result.id << ": " << jig::plan::StatusName(result.status);
      if (result.ok()) {
        std::cout << ", " << result.segments.size() << " segments";
      } else {
        std::cout << ": " << result.reason;
      }
      std::cout << " (" << static_cast<int>(result.planning_time_s * 1000 + 0.5) << " ms)" << std::endl;
      server.Publish(result);
    }
    world_reader->set_listener(nullptr);
    participant.subscriber()->delete_datareader(world_reader);
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
