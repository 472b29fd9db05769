#include <jig/dds/topics.h>
#include <jig/dds/truth_channel.h>
#include <jig/dds/truth_conversion.h>
#include <jig/idl/truthPubSubTypes.h>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

Topic* TruthTopic(Participant& participant) {
  return participant.GetTopic(kTruthTopic, TypeSupport(new idl::TaskTruthMsgPubSubType()));
}

}  // namespace

TruthPublisher::TruthPublisher(Participant& participant) {
  PublisherQos qos = PUBLISHER_QOS_DEFAULT;
  qos.partition().push_back(kTruthPartition);
  publisher_ = participant.CreatePublisher(qos);
  writer_.Open(participant, TruthTopic(participant), TruthWriterQos(), "task truth", nullptr,
               StatusMask::none(), publisher_.get());
}

void TruthPublisher::Publish(const TaskTruthView& truth) {
  idl::TaskTruthMsg msg = ToMsg(truth);
  writer_.Write(&msg, "the task truth");
}

class TruthSubscriber::Listener : public DataReaderListener {
 public:
  explicit Listener(TruthSubscriber* owner) : owner_(owner) {}
  void on_data_available(DataReader*) override {
    try {
      owner_->OnData();
    } catch (const std::exception& e) {
      std::cerr << "jig: dropped a task truth sample: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  TruthSubscriber* owner_;
};

TruthSubscriber::TruthSubscriber(Participant& participant)
    : listener_(std::make_unique<Listener>(this)) {
  SubscriberQos qos = SUBSCRIBER_QOS_DEFAULT;
  qos.partition().push_back(kTruthPartition);
  subscriber_ = participant.CreateSubscriber(qos);
  reader_.Open(participant, TruthTopic(participant), TruthReaderQos(), listener_.get(),
               StatusMask::data_available(), "task truth", subscriber_.get());
}

TruthSubscriber::~TruthSubscriber() { reader_.Close(); }

void TruthSubscriber::OnData() {
  idl::TaskTruthMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    TaskTruthView v = FromMsg(msg);
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& obj : v.objects) {
      if (!obj.trace.empty() || obj.trace_count == 0) continue;
      // Not sent this time: the last one received stands.
      for (const auto& old : truth_.objects) {
        if (old.name == obj.name) obj.trace = old.trace;
      }
    }
    truth_ = std::move(v);
  }
}

TaskTruthView TruthSubscriber::truth() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return truth_;
}

}  // namespace jig::dds
