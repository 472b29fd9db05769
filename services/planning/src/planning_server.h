// The planner's DDS side: plan requests in (queued with back-pressure, each id
// planned once), the world map, fixtures and robot state kept current, results out.
#pragma once

#include <jig/dds/executor_channel.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/dds/plan_channel.h>
#include <jig/dds/world_map_channel.h>
#include <jig/planning/planner.h>
#include <octomap/octomap.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <set>
#include <string>

namespace jig::planning_service {

struct PlanningServerOptions {
  std::size_t max_queued = 8;  ///< more requests than this are answered kBusy
  /** How long a request waits for fixtures it names that are not known yet (a
   * request can overtake them), and for the robot's first state. */
  std::chrono::milliseconds name_wait{2000}, state_wait{2000};
  /** How long a request waits for the first world map before it is refused as
   * kNoWorld (nothing to check collisions against). */
  std::chrono::milliseconds world_wait{5000};
  /** Where every answer is kept (its CDR bytes, appended): a restarted planner publishes
   * them again, so that plans outlive it (an executor that comes back later still finds
   * them), and it answers none of those requests twice. "" for nowhere. */
  std::string state_file;
};

class PlanningServer {
 public:
  /** `planner` must outlive this; `home` is where plans start while the robot's
   * state is unknown. @throws std::runtime_error if Fast DDS refuses an entity. */
  PlanningServer(dds::Participant& participant, planning::Planner& planner, Eigen::VectorXd home,
                 PlanningServerOptions options = {});
  PlanningServer(const PlanningServer&) = delete;
  PlanningServer& operator=(const PlanningServer&) = delete;

  /** Plans the queued requests, one at a time, until `stop`. */
  void Run(const std::atomic<bool>& stop);
  /** The answers restored from the state file and published again. */
  std::size_t restored() const { return restored_; }

 private:
  void OnRequest(plan::PlanRequest request);
  void OnWorld(world::WorldMap map);
  void Answer(const plan::PlanRequest& request, const std::atomic<bool>& stop);
  void Restore();
  void Keep(const plan::PlanResult& result);

  planning::Planner& planner_;
  const Eigen::VectorXd home_;
  PlanningServerOptions options_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<plan::PlanRequest> requests_;
  std::shared_ptr<octomap::OcTree> world_;
  bool world_changed_ = false;
  std::set<std::string> answered_;  // the planning thread's
  bool robot_known_ = false;
  std::size_t restored_ = 0;

  // Last, in this order: readers stop before what their callbacks use.
  dds::FixtureSession fixtures_;
  dds::ExecutorClient robot_state_;
  dds::PlanServer server_;
  dds::WorldMapSubscriber world_reader_;
};

}  // namespace jig::planning_service
