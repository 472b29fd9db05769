#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/plan/plan_request.h>
#include <jig/plan/plan_result.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace jig::dds {

/** The operator's side of planning: sends requests, keeps every result seen
 * (from every operator). A request sent while no planner is matched, or not yet
 * answered when a planner (re)appears, is sent again then, so none is lost.
 * Thread-safe. */
class PlanClient {
 public:
  /** `on_result` runs on a middleware thread for every new or changed result. */
  PlanClient(Participant& participant, std::function<void(const plan::PlanResult&)> on_result);
  ~PlanClient();
  PlanClient(const PlanClient&) = delete;
  PlanClient& operator=(const PlanClient&) = delete;

  /** @throws std::runtime_error when the middleware refuses the write. */
  void Send(const plan::PlanRequest& request);
  /** Planners currently matched: readers of plan requests, or for one whose permissions
   * refuse requests, writers of plan results. */
  int MatchedPlanners() const;
  std::optional<plan::PlanResult> Get(const std::string& id) const;
  std::vector<plan::PlanResult> All() const;
  /** Waits for the result of `id`; true if it arrived within `timeout`. */
  bool WaitFor(const std::string& id, std::chrono::milliseconds timeout) const;

 private:
  class Listener;
  void OnResults();
  Participant& participant_;
  std::function<void(const plan::PlanResult&)> on_result_;
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::map<std::string, plan::PlanResult> results_;
  std::map<std::string, plan::PlanRequest> unanswered_;
  bool stopping_ = false;
  // Destroyed in reverse: the reader before anything its listener uses.
  std::unique_ptr<Listener> listener_;
  Writer writer_;
  Reader reader_;
  std::thread resender_;
};

/** The planner's side: receives requests, publishes results. */
class PlanServer {
 public:
  /** `on_request` runs on a middleware thread; it must only queue the request. */
  PlanServer(Participant& participant, std::function<void(plan::PlanRequest)> on_request);
  ~PlanServer();
  PlanServer(const PlanServer&) = delete;
  PlanServer& operator=(const PlanServer&) = delete;

  /** @throws std::runtime_error when the middleware refuses the write. */
  void Publish(const plan::PlanResult& result);

 private:
  class Listener;
  void OnRequests();
  Participant& participant_;
  std::function<void(plan::PlanRequest)> on_request_;
  std::unique_ptr<Listener> listener_;
  Writer writer_;
  Reader reader_;
};

}  // namespace jig::dds
