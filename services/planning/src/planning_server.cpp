#include "planning_server.h"

#include <fastdds/rtps/common/SerializedPayload.h>
#include <fmt/format.h>
#include <jig/dds/plan_result_conversion.h>
#include <jig/idl/planningPubSubTypes.h>
#include <jig/world/scene.h>
#include <jig/world/world_map.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>
#include <vector>

namespace jig::planning_service {

PlanningServer::PlanningServer(dds::Participant& participant, planning::Planner& planner,
                               Eigen::VectorXd home, PlanningServerOptions options)
    : planner_(planner),
      home_(std::move(home)),
      options_(options),
      fixtures_(participant, {"jig-planner", dds::NewSessionId()},
                [](const dds::SessionEvent& e) {
                  if (e.type == dds::SessionEvent::Type::kDropped) {
                    std::cerr << "jig-planner: dropped " << e.fixture << ": " << e.detail << "\n";
                  }
                }),
      // Plans start from the robot's current state when the executor publishes it.
      robot_state_(participant, "jig-planner", nullptr),
      server_(participant, [this](plan::PlanRequest r) { OnRequest(std::move(r)); }),
      world_reader_(participant, [this](world::WorldMap map) { OnWorld(std::move(map)); }) {
  Restore();
}

// The state file: one record per answer, its length (4 bytes, little endian) then the
// PlanResultMsg's CDR bytes. A kill may leave the last record short: it is cut off.
void PlanningServer::Restore() {
  if (options_.state_file.empty()) return;
  std::ifstream in(options_.state_file, std::ios::binary);
  if (!in) return;
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  in.close();
  idl::PlanResultMsgPubSubType type;
  std::size_t at = 0;
  while (at + 4 <= bytes.size()) {
    std::uint32_t length = 0;
    for (int i = 0; i < 4; ++i) {
      length |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
    }
    if (at + 4 + length > bytes.size()) break;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(length);
    std::memcpy(payload.data, bytes.data() + at + 4, length);
    payload.length = length;
    idl::PlanResultMsg msg;
    if (!type.deserialize(&payload, &msg)) break;
    at += 4 + length;
    try {
      const plan::PlanResult result = dds::FromMsg(msg);
      answered_.insert(result.id);
      server_.Publish(result);
      ++restored_;
    } catch (const std::exception& e) {
      std::cerr << "jig-planner: " << options_.state_file << ": dropped a kept answer: " << e.what()
                << "\n";
    }
  }
  if (at < bytes.size()) {
    std::cerr << "jig-planner: " << options_.state_file << ": " << bytes.size() - at
              << " bytes of an answer cut short by a crash left out\n";
    std::filesystem::resize_file(options_.state_file, at);
  }
}

void PlanningServer::Keep(const plan::PlanResult& result) {
  if (options_.state_file.empty()) return;
  idl::PlanResultMsg msg = dds::ToMsg(result);
  idl::PlanResultMsgPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  if (!type.serialize(&msg, &payload)) {
    std::cerr << "jig-planner: cannot keep the answer to " << result.id << "\n";
    return;
  }
  std::string record(4, '\0');
  for (int i = 0; i < 4; ++i) record[i] = static_cast<char>((payload.length >> (8 * i)) & 0xff);
  record.append(reinterpret_cast<const char*>(payload.data), payload.length);
  std::ofstream out(options_.state_file, std::ios::binary | std::ios::app);
  out << record;
  out.flush();
  if (!out) std::cerr << "jig-planner: cannot write " << options_.state_file << "\n";
}

void PlanningServer::OnRequest(plan::PlanRequest request) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (requests_.size() >= options_.max_queued) {
    lock.unlock();
    plan::PlanResult busy;
    busy.id = request.id;
    busy.operator_name = request.operator_name;
    busy.status = plan::PlanResult::Status::kBusy;
    busy.reason = fmt::format("the planner has {} requests queued; try again", options_.max_queued);
    server_.Publish(busy);
    return;
  }
  std::cout << "jig-planner: queued " << request.id << " from " << request.operator_name << " ("
            << request.steps.size() << " steps)" << std::endl;
  requests_.push_back(std::move(request));
  lock.unlock();
  cv_.notify_one();
}

void PlanningServer::OnWorld(world::WorldMap map) {
  try {
    auto tree = world::DecodeOctree(map.octree);
    std::cout << "jig-planner: world '" << map.scene << "' r" << map.revision << " ("
              << map.octree.size() << " bytes, " << map.resolution << " m voxels)" << std::endl;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      world_ = std::move(tree);
      world_changed_ = true;
    }
    cv_.notify_one();
  } catch (const std::exception& e) {
    std::cerr << "jig-planner: dropped a world map: " << e.what() << "\n";
  }
}

void PlanningServer::Run(const std::atomic<bool>& stop) {
  while (!stop) {
    if (!robot_known_) {
      const dds::RobotStateView s = robot_state_.state();
      if (s.valid) {
        robot_known_ = true;
        std::cout << "jig-planner: robot state from the executor (base " << s.base_x << " "
                  << s.base_y << ", yaw " << s.base_yaw << ")" << std::endl;
      }
    }
    plan::PlanRequest request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(100),
                   [&] { return !requests_.empty() || world_changed_; });
      if (world_changed_) {
        planner_.SetWorld(world_);
        world_changed_ = false;
      }
      if (requests_.empty()) continue;
      request = std::move(requests_.front());
      requests_.pop_front();
    }
    Answer(request, stop);
  }
}

void PlanningServer::Answer(const plan::PlanRequest& request, const std::atomic<bool>& stop) {
  // A client re-sends what it sent before it saw this planner: the answer is
  // already published (durably), so one plan per id is enough.
  if (!answered_.insert(request.id).second) {
    std::cout << "jig-planner: " << request.id << ": already answered" << std::endl;
    return;
  }
  // A request can overtake the fixtures it names (another operator's edit on
  // another topic, from a participant not yet fully discovered): give a name we
  // have not heard of a moment to arrive before calling it unknown.
  std::vector<std::string> names;
  for (const auto& step : request.steps) {
    names.push_back(step.to.fixture);
    names.push_back(step.along.fixture);
  }
  fixtures_.WaitForNames(names, options_.name_wait);
  core::FixtureMap map;
  fixtures_.Read([&map](const core::FixtureStore& store) { map = store.all(); });
  // A request from the robot's current state, sent as the robot comes up: wait a
  // moment for its first state rather than plan from a guess.
  if (!request.start) {
    for (int i = 0; i < options_.state_wait.count() / 20 && !robot_state_.state().valid && !stop;
         ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  Eigen::VectorXd current = home_;
  const dds::RobotStateView state = robot_state_.state();
  if (state.valid && state.q.size() == current.size()) {
    current = state.q;
    planner_.SetBase(state.base());
  }
  // Without a world map there is nothing to check collisions against: wait a
  // moment for it (the map is durable, so it comes with discovery), then refuse
  // rather than call an unchecked plan a success.
  if (!planner_.has_world()) {
    const auto until = std::chrono::steady_clock::now() + options_.world_wait;
    std::unique_lock<std::mutex> lock(mutex_);
    while (world_ == nullptr && !stop && std::chrono::steady_clock::now() < until) {
      cv_.wait_for(lock, std::chrono::milliseconds(100));
    }
    if (world_changed_) {
      planner_.SetWorld(world_);
      world_changed_ = false;
    }
  }
  plan::PlanResult result = planner_.Plan(request, map, current);
  if (result.status == plan::PlanResult::Status::kNoWorld) {
    result.reason += fmt::format(" (no world service heard from in {:g} s)",
                                 options_.world_wait.count() / 1000.0);
  }
  std::string line = fmt::format("jig-planner: {}: {}", result.id, plan::StatusName(result.status));
  line += result.ok() ? fmt::format(", {} segments", result.segments.size()) : ": " + result.reason;
  std::cout << line
            << fmt::format(" ({} ms)", static_cast<int>(result.planning_time_s * 1000 + 0.5))
            << std::endl;
  server_.Publish(result);
  Keep(result);
}

}  // namespace jig::planning_service
