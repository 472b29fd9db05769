#pragma once

#include <chrono>

namespace jig::execution {

/** Waits until `deadline`: sleeps until `spin` before it, then spins. A plain
 * sleep on a kernel without real-time scheduling wakes up to milliseconds late,
 * which a 1 kHz control loop cannot afford. */
void WaitUntil(std::chrono::steady_clock::time_point deadline,
               std::chrono::microseconds spin = std::chrono::microseconds(400));

/** Gives the calling thread real-time (SCHED_FIFO) priority when the process is
 * allowed to; returns false (and changes nothing) otherwise. */
bool TryRealTimePriority(int priority = 40);

}  // namespace jig::execution
