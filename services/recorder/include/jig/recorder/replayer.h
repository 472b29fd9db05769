#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/recorder/recording.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace jig::recorder {

/** How a recording is played. */
struct ReplayOptions {
  /** Playback speed (2: twice as fast). @pre > 0. */
  double speed = 1.0;
  /** Seconds from the recording's start. Samples of durable topics before `from_s` are
   * written at once (so a client joining sees the state at `from_s`); the others are skipped. */
  double from_s = 0;
  /** Seconds from the start; samples after it are not played. */
  double to_s = 1e18;
};

/** Progress of a replay. */
struct ReplayProgress {
  double at_s = 0;   ///< recording time of the last sample written
  double end_s = 0;  ///< recording time where the replay ends
  std::int64_t written = 0;
  std::int64_t skipped = 0;  ///< of unknown topics or types, or before `from_s` and volatile
};

/** Checks replay options against a recording.
 * @throws std::invalid_argument "--to (T) must be after --from (F)" or
 *         "--from F is after the end of the recording (D s)". */
void CheckReplayOptions(const ReplayOptions& options, const RecordingSummary& summary);

/** Writes a recording's samples onto a participant's domain with the topics' own types, keys and
 * QoS, timed as recorded and scaled by the speed. Its writers (durable topics keep their last
 * samples for late joiners) live as long as the Replayer. */
class Replayer {
 public:
  /** @throws std::runtime_error when Fast DDS refuses a writer. */
  Replayer(dds::Participant& participant, const RecordingReader& recording);
  ~Replayer();
  Replayer(const Replayer&) = delete;
  Replayer& operator=(const Replayer&) = delete;

  /** Plays until the end (or `options.to_s`), or until `*stop`; calls `progress` after every
   * sample and when done. Returns false when stopped early.
   * @throws RecordingError when the file cannot be read, std::runtime_error when a write fails. */
  bool Run(const ReplayOptions& options, const std::atomic<bool>* stop,
           const std::function<void(const ReplayProgress&)>& progress);

  /** Waits until every reader acknowledged the durable topics' samples, up to `timeout`. */
  bool Flush(std::chrono::milliseconds timeout);

 private:
  struct Channel;
  dds::Participant& participant_;
  const RecordingReader& recording_;
  dds::PublisherPtr partitioned_publisher_;
  std::map<std::string, std::unique_ptr<Channel>> channels_;
};

}  // namespace jig::recorder
