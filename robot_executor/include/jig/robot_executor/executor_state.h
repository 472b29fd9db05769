#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jig::robot_executor {

/** What outlives an executor that is killed: the segments that started (so that none runs
 * twice), the one running at the time, how many events were recorded (clients order events
 * by their index), the commands already handled, and the simulated robot and task objects
 * (SimulatedRobot::SaveState). */
struct SavedExecutorState {
  std::uint64_t event_count = 0;
  std::vector<std::string> started;  ///< segment ids, in the order they started
  std::string active;                ///< the segment running when it was saved, or ""
  std::string simulator;             ///< SimulatedRobot::SaveState()'s JSON text
  /** Commands are kept by their writers for an executor that joins late (or comes back):
   * those stamped before `since_ns` (when the first executor of the run started) and each
   * writer's up to the stamp of the last one handled are not run again. */
  std::int64_t since_ns = 0;
  std::map<std::string, std::int64_t> last_command_ns;  ///< by writer GUID
};

/** The state saved in `path`; nullopt when there is no such file (a first start).
 * @throws std::invalid_argument "PATH: REASON" for a file that cannot be read or is not
 *         an executor state. */
std::optional<SavedExecutorState> LoadExecutorState(const std::string& path);

/** Writes `state` to `path` at once: into PATH.tmp, then renamed over `path`, so a kill at
 * any moment leaves the previous state or this one, never part of one.
 * @throws std::runtime_error "cannot write the executor state PATH: REASON". */
void SaveExecutorState(const std::string& path, const SavedExecutorState& state);

}  // namespace jig::robot_executor
