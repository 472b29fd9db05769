#pragma once

// Readiness of the services as their topics show it, never as their logs say it.

#include <jig/dds/participant.h>

#include <chrono>
#include <cstddef>
#include <string>

namespace jig::testing {

/** A participant of the test's own on its domain that watches the services come
 * up. Each wait makes the channel it watches, and closes it again, so nothing of
 * it stays on the domain (or takes samples) afterwards. A wait returns false on
 * timeout; its message says what was missing. */
class Readiness {
 public:
  Readiness();  ///< on TestDomain()

  /** jig-world's map of `scene` has arrived on the durable world-map topic. */
  bool WaitForWorld(const std::string& scene, std::chrono::milliseconds timeout);
  /** A planner reads the plan requests topic. */
  bool WaitForPlanner(std::chrono::milliseconds timeout);
  /** An executor reads the commands topic and publishes its status and the robot's state. */
  bool WaitForExecutor(std::chrono::milliseconds timeout);
  /** At least `count` other fixture sessions (jig-store, clients) read the fixtures. */
  bool WaitForFixtureReaders(int count, std::chrono::milliseconds timeout);
  /** At least `versions` fixtures (live or deleted) reach a fresh session from the
   * sessions on the domain. */
  bool WaitForFixtures(std::size_t versions, std::chrono::milliseconds timeout);

  /** What the last failed wait was missing. */
  const std::string& missing() const { return missing_; }

 private:
  dds::Participant participant_;
  std::string missing_;
};

}  // namespace jig::testing
