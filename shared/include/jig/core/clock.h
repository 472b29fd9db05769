#pragma once

#include <chrono>
#include <cstdint>

namespace jig::core {

/** Wall-clock time in nanoseconds since the Unix epoch (comparable across
 * processes on one host: stamps of writes and events). */
inline std::int64_t WallClockNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace jig::core
