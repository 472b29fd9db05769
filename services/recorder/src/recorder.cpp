#include <fastdds/rtps/common/SerializedPayload.h>
#include <fmt/format.h>
#include <jig/recorder/recorded_topics.h>
#include <jig/recorder/recorder.h>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>

namespace jig::recorder {

using namespace eprosima::fastdds::dds;

namespace {

std::string WriterId(const InstanceHandle_t& handle) {
  std::string text;
  for (int i = 0; i < 16; ++i) text += fmt::format("{:02x}", handle.value[i]);
  return text;
}

}  // namespace

class Recorder::Listener : public DataReaderListener {
 public:
  Listener(Recorder* recorder, const RecordedTopic& topic)
      : recorder_(recorder), topic_(topic.name), type_(topic.type()) {}

  const TypeSupport& type() const { return type_; }

  void on_data_available(DataReader* reader) override {
    // Nothing may escape into Fast DDS' thread; a sample that cannot be encoded is counted lost.
    try {
      void* data = type_.create_data();
      SampleInfo info;
      while (reader->take_next_sample(data, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        eprosima::fastrtps::rtps::SerializedPayload_t payload(
            type_.get_serialized_size_provider(data)());
        if (!type_.serialize(data, &payload)) continue;
        RecordedSample s;
        s.source_ns = info.source_timestamp.to_ns();
        s.topic = topic_;
        s.type = type_.get_type_name();
        s.writer = WriterId(info.publication_handle);
        s.cdr.assign(payload.data, payload.data + payload.length);
        recorder_->OnSample(std::move(s));
      }
      type_.delete_data(data);
    } catch (...) {
    }
  }

 private:
  Recorder* recorder_;
  std::string topic_;
  TypeSupport type_;
};

Recorder::Recorder(dds::Participant& participant, RecordingWriter& out,
                   std::chrono::milliseconds commit_period)
    : participant_(participant), out_(out), commit_period_(commit_period), start_(out.start()) {
  writer_ = std::thread([this] { WriterLoop(); });
  try {
    SubscriberQos every_partition = SUBSCRIBER_QOS_DEFAULT;
    every_partition.partition().push_back("jig.*");
    partitioned_subscriber_ = participant_.CreateSubscriber(every_partition);
    for (const auto& topic : RecordedTopics()) {
      listeners_.push_back(std::make_unique<Listener>(this, topic));
      Topic* t = participant_.GetTopic(topic.name, listeners_.back()->type());
      readers_.push_back(std::make_unique<dds::Reader>());
      readers_.back()->Open(
          participant_, t, topic.reader_qos, listeners_.back().get(), StatusMask::data_available(),
          topic.name,
          topic.partitioned || !topic.partition.empty() ? partitioned_subscriber_.get() : nullptr);
    }
  } catch (...) {
    readers_.clear();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    cv_.notify_all();
    writer_.join();
    throw;
  }
}

Recorder::~Recorder() {
  try {
    Stop();
  } catch (...) {
    // Reported by Stop() to callers who call it.
  }
}

void Recorder::OnSample(RecordedSample sample) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    // Stamped under the lock: the rows' times increase in the order they are written.
    sample.time_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now() - start_)
                         .count();
    queue_.push_back(std::move(sample));
    ++received_;
  }
  cv_.notify_one();
}

void Recorder::WriterLoop() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    cv_.wait_for(lock, commit_period_, [this] { return stopping_; });
    std::deque<RecordedSample> batch;
    batch.swap(queue_);
    const bool last = stopping_;
    lock.unlock();
    try {
      for (const auto& s : batch) out_.Add(s);
      out_.Commit();
    } catch (const std::exception& e) {
      lock.lock();
      if (error_.empty()) error_ = e.what();
      lock.unlock();
    }
    lock.lock();
    if (last && queue_.empty()) return;
  }
}

void Recorder::Stop() {
  if (!writer_.joinable()) return;
  // The readers first: no sample arrives after this.
  for (auto& reader : readers_) reader->Close();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  writer_.join();
  if (!error_.empty()) throw RecordingError(error_);
}

std::int64_t Recorder::received() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return received_;
}

std::string Recorder::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace jig::recorder
