#include "readiness.h"

#include <jig/dds/executor_channel.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/plan_channel.h>
#include <jig/dds/world_map_channel.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <set>
#include <thread>

#include "harness.h"

namespace jig::testing {
namespace {

bool Poll(const std::function<bool()>& ready, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

}  // namespace

Readiness::Readiness()
    : participant_(dds::ParticipantOptions::FromEnv(TestDomain(), "jig-test-readiness")) {}

bool Readiness::WaitForWorld(const std::string& scene, std::chrono::milliseconds timeout) {
  std::mutex mutex;
  std::set<std::string> scenes;
  dds::WorldMapSubscriber maps(participant_, [&](world::WorldMap map) {
    std::lock_guard<std::mutex> lock(mutex);
    scenes.insert(map.scene);
  });
  const bool ok = Poll(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return scenes.count(scene) > 0;
      },
      timeout);
  if (!ok) missing_ = "no world map of '" + scene + "' on the world-map topic";
  return ok;
}

bool Readiness::WaitForPlanner(std::chrono::milliseconds timeout) {
  dds::PlanClient plans(participant_, [](const plan::PlanResult&) {});
  const bool ok = Poll([&] { return plans.MatchedPlanners() > 0; }, timeout);
  if (!ok) missing_ = "no planner reads the plan requests";
  return ok;
}

bool Readiness::WaitForExecutor(std::chrono::milliseconds timeout) {
  dds::ExecutorClient executor(participant_, "readiness", [](const dds::ExecutorEventView&) {});
  const bool ok = Poll(
      [&] {
        return executor.MatchedExecutors() > 0 && executor.status().valid && executor.state().valid;
      },
      timeout);
  if (!ok) {
    missing_ = executor.MatchedExecutors() == 0 ? "no executor reads the commands"
                                                : "the executor publishes no status or state";
  }
  return ok;
}

bool Readiness::WaitForFixtureReaders(int count, std::chrono::milliseconds timeout) {
  // A session that never writes: it serves no fixtures to anyone.
  dds::FixtureSession session(participant_, {"readiness", dds::NewSessionId()},
                              [](const dds::SessionEvent&) {});
  const bool ok = Poll([&] { return session.MatchedReaders() >= count; }, timeout);
  if (!ok) missing_ = "fewer than " + std::to_string(count) + " fixture sessions read the fixtures";
  return ok;
}

bool Readiness::WaitForFixtures(std::size_t versions, std::chrono::milliseconds timeout) {
  dds::FixtureSession session(participant_, {"readiness", dds::NewSessionId()},
                              [](const dds::SessionEvent&) {});
  std::size_t known = 0;
  const bool ok = session.WaitUntil(
      [&](const core::FixtureStore& store) { return (known = store.all().size()) >= versions; },
      timeout);
  if (!ok) {
    missing_ = "a fresh session got " + std::to_string(known) + " of " + std::to_string(versions) +
               " fixtures";
  }
  return ok;
}

}  // namespace jig::testing
