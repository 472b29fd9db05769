#include <fastdds/rtps/common/SerializedPayload.h>
#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/dds/fixture_session.h>
#include <jig/recorder/recorded_topics.h>
#include <jig/recorder/replayer.h>

#include <chrono>
#include <cstring>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <stdexcept>
#include <thread>

namespace jig::recorder {

using namespace eprosima::fastdds::dds;

void CheckReplayOptions(const ReplayOptions& options, const RecordingSummary& summary) {
  if (options.to_s <= options.from_s) {
    throw std::invalid_argument(
        fmt::format("--to ({}) must be after --from ({})", options.to_s, options.from_s));
  }
  const double duration_s = static_cast<double>(summary.duration_ns) * 1e-9;
  if (options.from_s > duration_s) {
    throw std::invalid_argument(fmt::format("--from {} is after the end of the recording ({} s)",
                                            options.from_s, core::FormatFixed(duration_s, 1)));
  }
}

struct Replayer::Channel {
  std::string type_name;
  TypeSupport type;
  bool durable = false;
  dds::PublisherPtr publisher;  ///< its own, for a topic in a partition of its own
  dds::Writer writer;           // after the publisher: deleted first
};

Replayer::Replayer(dds::Participant& participant, const RecordingReader& recording)
    : participant_(participant), recording_(recording) {
  // A partition of its own, like every fixture session's: each client reads every other.
  PublisherQos own_partition = PUBLISHER_QOS_DEFAULT;
  own_partition.partition().push_back(dds::FixturesWriterPartition(dds::NewSessionId()).c_str());
  partitioned_publisher_ = participant_.CreatePublisher(own_partition);
  for (const auto& topic : RecordedTopics()) {
    if (!recording_.summary().topics.count(topic.name)) continue;
    auto channel = std::make_unique<Channel>();
    channel->type = topic.type();
    channel->type_name = channel->type.get_type_name();
    channel->durable = topic.writer_qos.durability().kind != VOLATILE_DURABILITY_QOS;
    Topic* t = participant_.GetTopic(topic.name, channel->type);
    Publisher* publisher = topic.partitioned ? partitioned_publisher_.get() : nullptr;
    if (!topic.partition.empty()) {
      PublisherQos qos = PUBLISHER_QOS_DEFAULT;
      qos.partition().push_back(topic.partition.c_str());
      channel->publisher = participant_.CreatePublisher(qos);
      publisher = channel->publisher.get();
    }
    channel->writer.Open(participant_, t, topic.writer_qos, topic.name, nullptr, StatusMask::none(),
                         publisher);
    channels_[topic.name] = std::move(channel);
  }
}

Replayer::~Replayer() {
  for (auto& [name, channel] : channels_) channel->writer.Close();
}

bool Replayer::Run(const ReplayOptions& options, const std::atomic<bool>* stop,
                   const std::function<void(const ReplayProgress&)>& progress) {
  using Clock = std::chrono::steady_clock;
  const auto from_ns = static_cast<std::int64_t>(options.from_s * 1e9);
  const auto to_ns =
      options.to_s >= 1e6 ? INT64_MAX : static_cast<std::int64_t>(options.to_s * 1e9);
  ReplayProgress p;
  p.at_s = options.from_s;
  p.end_s = std::min(options.to_s, static_cast<double>(recording_.summary().duration_ns) * 1e-9);
  const Clock::time_point start = Clock::now();
  bool stopped = false;
  recording_.ForEach(to_ns, [&](const RecordedSample& s) {
    auto it = channels_.find(s.topic);
    if (it == channels_.end() || it->second->type_name != s.type ||
        (s.time_ns < from_ns && !it->second->durable)) {
      ++p.skipped;
      return true;
    }
    Channel& channel = *it->second;
    if (s.time_ns > from_ns) {
      const auto due = start + std::chrono::nanoseconds(static_cast<std::int64_t>(
                                   static_cast<double>(s.time_ns - from_ns) / options.speed));
      // Short sleeps, so a stop request is seen within 50 ms also during a long pause.
      while (Clock::now() < due) {
        if (stop && *stop) break;
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(50)));
      }
    }
    if (stop && *stop) {
      stopped = true;
      return false;
    }
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(s.cdr.size()));
    std::memcpy(payload.data, s.cdr.data(), s.cdr.size());
    payload.length = static_cast<std::uint32_t>(s.cdr.size());
    void* data = channel.type.create_data();
    const bool decoded = channel.type.deserialize(&payload, data);
    if (decoded) {
      try {
        channel.writer.Write(data, "a replayed " + s.topic + " sample");
      } catch (...) {
        channel.type.delete_data(data);
        throw;
      }
      ++p.written;
    } else {
      ++p.skipped;
    }
    channel.type.delete_data(data);
    p.at_s = std::max(options.from_s, static_cast<double>(s.time_ns) * 1e-9);
    if (progress) progress(p);
    return true;
  });
  if (!stopped && progress) {
    p.at_s = p.end_s;
    progress(p);
  }
  return !stopped;
}

bool Replayer::Flush(std::chrono::milliseconds timeout) {
  bool all = true;
  const eprosima::fastrtps::Duration_t wait(
      static_cast<std::int32_t>(timeout.count() / 1000),
      static_cast<std::uint32_t>(timeout.count() % 1000) * 1000000u);
  for (auto& [name, channel] : channels_) {
    if (channel->writer.MatchedReaders() == 0) continue;
    if (channel->writer->wait_for_acknowledgments(wait) != ReturnCode_t::RETCODE_OK) all = false;
  }
  return all;
}

}  // namespace jig::recorder
