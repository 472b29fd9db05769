#pragma once

#include <jig/dds/endpoint.h>
#include <jig/dds/participant.h>
#include <jig/dds/truth_types.h>

#include <memory>
#include <mutex>

namespace jig::dds {

/** The truth's writer (the simulated robot's executor): reliable, transient local, the
 * latest sample per robot, in partition kTruthPartition. A real robot has none. */
class TruthPublisher {
 public:
  /** @throws std::runtime_error if Fast DDS refuses the writer. */
  explicit TruthPublisher(Participant& participant);
  /** @throws std::runtime_error when the write is refused (by the permissions, too). */
  void Publish(const TaskTruthView& truth);

 private:
  PublisherPtr publisher_;
  Writer writer_;
};

/** The truth's reader (the judge: jig-mission). Keeps the latest sample; a wall's trace
 * not sent in it is the last one received. */
class TruthSubscriber {
 public:
  /** @throws std::runtime_error if Fast DDS refuses the reader. */
  explicit TruthSubscriber(Participant& participant);
  ~TruthSubscriber();
  TruthSubscriber(const TruthSubscriber&) = delete;
  TruthSubscriber& operator=(const TruthSubscriber&) = delete;

  /** The latest truth (valid false until one arrived). */
  TaskTruthView truth() const;

 private:
  class Listener;
  void OnData();

  mutable std::mutex mutex_;
  TaskTruthView truth_;
  std::unique_ptr<Listener> listener_;
  SubscriberPtr subscriber_;
  Reader reader_;  // last: closed first
};

}  // namespace jig::dds
