#include <jig/core/clock.h>
#include <jig/dds/plan_channel.h>
#include <jig/dds/plan_request_conversion.h>
#include <jig/dds/plan_result_conversion.h>
#include <jig/dds/topics.h>
#include <jig/idl/planningPubSubTypes.h>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Runs `f` for data_available, never letting an exception reach the middleware.
class CallbackListener : public DataReaderListener {
 public:
  explicit CallbackListener(std::function<void()> f) : f_(std::move(f)) {}
  void on_data_available(DataReader*) override {
    try {
      f_();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading plans: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  std::function<void()> f_;
};

}  // namespace

class PlanClient::Listener : public CallbackListener {
  using CallbackListener::CallbackListener;
};
class PlanServer::Listener : public CallbackListener {
  using CallbackListener::CallbackListener;
};

PlanClient::PlanClient(Participant& participant,
                       std::function<void(const plan::PlanResult&)> on_result)
    : participant_(participant), on_result_(std::move(on_result)) {
  listener_ = std::make_unique<Listener>([this] { OnResults(); });
  Topic* requests =
      participant_.GetTopic(kPlanRequestsTopic, TypeSupport(new idl::PlanRequestMsgPubSubType()));
  Topic* results =
      participant_.GetTopic(kPlanResultsTopic, TypeSupport(new idl::PlanResultMsgPubSubType()));
  writer_.Open(participant_, requests, PlanRequestsWriterQos(), "plan request");
  reader_.Open(participant_, results, PlanResultsReaderQos(), listener_.get(),
               StatusMask::data_available(), "plan result");
  // Watches for planners appearing and re-sends what they have not answered.
  resender_ = std::thread([this] {
    int known = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
      changed_.wait_for(lock, std::chrono::milliseconds(200));
      if (stopping_) break;
      lock.unlock();
      const int now = MatchedPlanners();
      lock.lock();
      if (now > known && !unanswered_.empty()) {
        std::vector<plan::PlanRequest> again;
        for (const auto& [id, r] : unanswered_) again.push_back(r);
        lock.unlock();
        for (const auto& r : again) {
          idl::PlanRequestMsg msg = ToMsg(r);
          msg.stamp_ns(core::WallClockNs());
          try {
            writer_.Write(&msg, "plan request " + r.id);
          } catch (const std::exception& e) {
            std::cerr << "jig: " << e.what() << " (again, for a new planner)\n";
          }
        }
        lock.lock();
      }
      known = now;
    }
  });
}

PlanClient::~PlanClient() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (resender_.joinable()) resender_.join();
}

void PlanClient::Send(const plan::PlanRequest& request) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    unanswered_[request.id] = request;
  }
  idl::PlanRequestMsg msg = ToMsg(request);
  msg.stamp_ns(core::WallClockNs());
  writer_.Write(&msg, "plan request " + request.id);
}

int PlanClient::MatchedPlanners() const {
  if (writer_.refusal().empty()) return writer_.MatchedReaders();
  // One that may not request plans (a watcher) still sees the planners answer.
  SubscriptionMatchedStatus status;
  if (!reader_ || reader_->get_subscription_matched_status(status) != ReturnCode_t::RETCODE_OK) {
    return 0;
  }
  return status.current_count;
}

void PlanClient::OnResults() {
  idl::PlanResultMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    plan::PlanResult result;
    try {
      result = FromMsg(msg);
    } catch (const std::exception& e) {
      std::cerr << "jig: dropped a malformed plan result: " << e.what() << '\n';
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      unanswered_.erase(result.id);
      results_[result.id] = result;
    }
    changed_.notify_all();
    if (on_result_) on_result_(result);
  }
}

std::optional<plan::PlanResult> PlanClient::Get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = results_.find(id);
  if (it == results_.end()) return std::nullopt;
  return it->second;
}

std::vector<plan::PlanResult> PlanClient::All() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<plan::PlanResult> out;
  for (const auto& [id, r] : results_) out.push_back(r);
  return out;
}

bool PlanClient::WaitFor(const std::string& id, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return results_.count(id) > 0; });
}

PlanServer::PlanServer(Participant& participant, std::function<void(plan::PlanRequest)> on_request)
    : participant_(participant), on_request_(std::move(on_request)) {
  listener_ = std::make_unique<Listener>([this] { OnRequests(); });
  Topic* requests =
      participant_.GetTopic(kPlanRequestsTopic, TypeSupport(new idl::PlanRequestMsgPubSubType()));
  Topic* results =
      participant_.GetTopic(kPlanResultsTopic, TypeSupport(new idl::PlanResultMsgPubSubType()));
  writer_.Open(participant_, results, PlanResultsWriterQos(), "plan result");
  reader_.Open(participant_, requests, PlanRequestsReaderQos(), listener_.get(),
               StatusMask::data_available(), "plan request");
}

PlanServer::~PlanServer() = default;

void PlanServer::OnRequests() {
  idl::PlanRequestMsg msg;
  SampleInfo info;
  while (reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    plan::PlanRequest request;
    try {
      request = FromMsg(msg);
    } catch (const std::exception& e) {
      // A malformed request is still answered, so its author is not left waiting.
      plan::PlanResult r;
      r.id = msg.id();
      r.operator_name = msg.operator_name();
      r.status = plan::PlanResult::Status::kInvalidRequest;
      r.reason = e.what();
      Publish(r);
      continue;
    }
    on_request_(std::move(request));
  }
}

void PlanServer::Publish(const plan::PlanResult& result) {
  idl::PlanResultMsg msg = ToMsg(result);
  msg.stamp_ns(core::WallClockNs());
  writer_.Write(&msg, "plan result " + result.id);
}

}  // namespace jig::dds
