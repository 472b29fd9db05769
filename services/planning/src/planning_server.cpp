#include "planning_server.h"

#include <fmt/format.h>
#include <jig/world/scene.h>
#include <jig/world/world_map.h>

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
      world_reader_(participant, [this](world::WorldMap map) { OnWorld(std::move(map)); }) {}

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
}

}  // namespace jig::planning_service
