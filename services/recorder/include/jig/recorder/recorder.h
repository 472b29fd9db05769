#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/recorder/recording.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace jig::recorder {

/** Records every jig topic of a participant's domain into a recording: one reader per topic
 * (durable topics' earlier samples included), each sample serialised as on the wire and stamped
 * with its arrival time, written by a thread of its own and committed every `commit_period`. */
class Recorder {
 public:
  /** Starts reading. @throws std::runtime_error when Fast DDS refuses a reader. */
  Recorder(dds::Participant& participant, RecordingWriter& out,
           std::chrono::milliseconds commit_period = std::chrono::milliseconds(200));
  /** Stop() if not done yet. */
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  /** Closes the readers and commits every sample received.
   * @throws RecordingError when the last commit fails. */
  void Stop();

  /** Samples received so far (committed or queued). */
  std::int64_t received() const;
  /** The first error writing the file, "" if none. */
  std::string error() const;

 private:
  class Listener;
  void OnSample(RecordedSample sample);
  void WriterLoop();

  dds::Participant& participant_;
  RecordingWriter& out_;
  std::chrono::milliseconds commit_period_;
  std::chrono::steady_clock::time_point start_;
  dds::SubscriberPtr partitioned_subscriber_;
  std::vector<std::unique_ptr<Listener>> listeners_;
  std::vector<std::unique_ptr<dds::Reader>> readers_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<RecordedSample> queue_;
  std::int64_t received_ = 0;
  bool stopping_ = false;
  std::string error_;
  std::thread writer_;
};

}  // namespace jig::recorder
