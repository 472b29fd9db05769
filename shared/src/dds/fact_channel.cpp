#include <jig/core/clock.h>
#include <jig/dds/fact_channel.h>
#include <jig/dds/topics.h>
#include <jig/idl/factPubSubTypes.h>

#include <algorithm>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

class FactChannel::Listener : public DataReaderListener {
 public:
  explicit Listener(FactChannel* owner) : owner_(owner) {}
  void on_data_available(DataReader*) override {
    try {
      owner_->OnData();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading facts: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  FactChannel* owner_;
};

FactChannel::FactChannel(Participant& participant, std::string operator_name, std::uint64_t session,
                         std::function<void(const FactSetting&)> on_fact)
    : participant_(participant),
      operator_(std::move(operator_name)),
      session_(session),
      on_fact_(std::move(on_fact)) {
  listener_ = std::make_unique<Listener>(this);
  Topic* topic = participant_.GetTopic(kFactsTopic, TypeSupport(new idl::FactMsgPubSubType()));
  writer_.Open(participant_, topic, FactsWriterQos(), "facts");
  reader_.Open(participant_, topic, FactsReaderQos(), listener_.get(), StatusMask::data_available(),
               "facts");
}

FactChannel::~FactChannel() = default;

FactSetting FactChannel::Set(const std::string& name, bool holds) {
  writer_.CheckMayWrite();
  FactSetting fact{name, holds, operator_, session_, core::WallClockNs()};
  {
    // After every setting heard of, even one from a clock that runs ahead of ours.
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = facts_.find(name);
    if (it != facts_.end()) fact.stamp_ns = std::max(fact.stamp_ns, it->second.stamp_ns + 1);
  }
  idl::FactMsg msg = ToMsg(fact);
  writer_.Write(&msg, "the fact " + name);
  Merge(fact);
  return fact;
}

void FactChannel::OnData() {
  idl::FactMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data || msg.session() == session_) continue;
    const FactSetting fact = FromMsg(msg);
    if (Merge(fact) && on_fact_) on_fact_(fact);
  }
}

bool FactChannel::Merge(const FactSetting& fact) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = facts_.find(fact.name);
    if (it != facts_.end() && !fact.Newer(it->second)) return false;
    facts_[fact.name] = fact;
  }
  changed_.notify_all();
  return true;
}

std::map<std::string, FactSetting> FactChannel::settings() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return facts_;
}

std::vector<std::string> FactChannel::holding() const {
  std::vector<std::string> names;
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [name, fact] : facts_) {
    if (fact.holds) names.push_back(name);
  }
  return names;
}

bool FactChannel::WaitUntil(
    const std::function<bool(const std::map<std::string, FactSetting>&)>& done,
    std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return done(facts_); });
}

void FactChannel::Flush(std::chrono::milliseconds timeout) {
  if (!writer_) return;  // refused by the permissions: nothing was set
  const auto ms = timeout.count();
  // A reader that does not acknowledge in time is not waited for: leaving goes on.
  (void)writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
      static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1000000)));
}

}  // namespace jig::dds
