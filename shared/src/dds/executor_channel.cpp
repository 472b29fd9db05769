#include <jig/core/clock.h>
#include <jig/dds/executor_channel.h>
#include <jig/dds/executor_command_conversion.h>
#include <jig/dds/executor_status_conversion.h>
#include <jig/dds/robot_description_conversion.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/dds/topics.h>
#include <jig/idl/executorPubSubTypes.h>

#include <algorithm>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

class ExecutorClient::Listener : public DataReaderListener {
 public:
  explicit Listener(std::function<void()> f) : f_(std::move(f)) {}
  void on_data_available(DataReader*) override {
    try {
      f_();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading the executor: " << e.what() << '\n';
    } catch (...) {
    }
  }

 private:
  std::function<void()> f_;
};

ExecutorClient::ExecutorClient(Participant& participant, std::string operator_name,
                               std::function<void(const ExecutorEventView&)> on_event)
    : participant_(participant),
      operator_(std::move(operator_name)),
      on_event_(std::move(on_event)) {
  state_listener_ = std::make_unique<Listener>([this] { OnState(); });
  status_listener_ = std::make_unique<Listener>([this] { OnStatus(); });
  description_listener_ = std::make_unique<Listener>([this] { OnDescription(); });
  Topic* commands = participant_.GetTopic(kExecutorCommandsTopic,
                                          TypeSupport(new idl::ExecutorCommandMsgPubSubType()));
  Topic* state =
      participant_.GetTopic(kRobotStateTopic, TypeSupport(new idl::RobotStateMsgPubSubType()));
  Topic* status = participant_.GetTopic(kExecutorStatusTopic,
                                        TypeSupport(new idl::ExecutorStatusMsgPubSubType()));
  Topic* estop =
      participant_.GetTopic(kEStopTopic, TypeSupport(new idl::ExecutorCommandMsgPubSubType()));
  Topic* description = participant_.GetTopic(kRobotDescriptionTopic,
                                             TypeSupport(new idl::RobotDescriptionMsgPubSubType()));
  command_writer_.Open(participant_, commands, ExecutorCommandsWriterQos(), "executor command");
  estop_writer_.Open(participant_, estop, ExecutorCommandsWriterQos(), "emergency stop");
  state_reader_.Open(participant_, state, RobotStateReaderQos(), state_listener_.get(),
                     StatusMask::data_available(), "robot state");
  status_reader_.Open(participant_, status, ExecutorStatusReaderQos(), status_listener_.get(),
                      StatusMask::data_available(), "executor status");
  description_reader_.Open(participant_, description, RobotDescriptionReaderQos(),
                           description_listener_.get(), StatusMask::data_available(),
                           "robot description");
}

ExecutorClient::~ExecutorClient() = default;

void ExecutorClient::Send(const std::string& command, const std::string& plan_id, int step,
                          const std::vector<double>& values) {
  ExecutorCommand c;
  c.id = operator_ + "-" + std::to_string(core::WallClockNs()) + "-" + std::to_string(++sequence_);
  c.operator_name = operator_;
  c.command = command;
  c.plan_id = plan_id;
  c.step = step;
  c.values = values;
  c.stamp_ns = core::WallClockNs();
  idl::ExecutorCommandMsg msg = ToMsg(c);
  (command == "estop" ? estop_writer_ : command_writer_).Write(&msg, "the command " + command);
}

// An observer has no command writer, yet its stops reach the executor.
int ExecutorClient::MatchedExecutors() const {
  return std::max(command_writer_.MatchedReaders(), estop_writer_.MatchedReaders());
}

void ExecutorClient::OnState() {
  idl::RobotStateMsg msg;
  SampleInfo info;
  while (state_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    RobotStateView v = FromMsg(msg);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state_ = std::move(v);
    }
    changed_.notify_all();
  }
}

void ExecutorClient::OnDescription() {
  idl::RobotDescriptionMsg msg;
  SampleInfo info;
  while (description_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    RobotDescriptionView d = FromMsg(msg);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      description_ = std::move(d);
    }
    changed_.notify_all();
  }
}

void ExecutorClient::OnStatus() {
  idl::ExecutorStatusMsg msg;
  SampleInfo info;
  while (status_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ExecutorStatusView s = FromMsg(msg);
    std::vector<ExecutorEventView> fresh;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& e : s.recent_events) {
        if (!events_.empty() && e.index <= events_.back().index) continue;
        events_.push_back(e);
        fresh.push_back(e);
      }
      status_ = std::move(s);
    }
    changed_.notify_all();
    if (on_event_) {
      for (const auto& e : fresh) on_event_(e);
    }
  }
}

RobotStateView ExecutorClient::WaitForState(std::chrono::milliseconds match,
                                            std::chrono::milliseconds first) const {
  const auto poll = std::chrono::milliseconds(10);
  const auto matched_by = std::chrono::steady_clock::now() + match;
  while (MatchedExecutors() == 0 && std::chrono::steady_clock::now() < matched_by) {
    std::this_thread::sleep_for(poll);
  }
  RobotStateView s = state();
  const auto first_by = std::chrono::steady_clock::now() + first;
  while (!s.valid && MatchedExecutors() > 0 && std::chrono::steady_clock::now() < first_by) {
    std::this_thread::sleep_for(poll);
    s = state();
  }
  return s;
}

RobotStateView ExecutorClient::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  RobotStateView s = state_;
  if (s.valid && description_.valid && description_.robot == s.robot &&
      description_.joint_names_id == s.joint_names_id) {
    s.joint_names = description_.joint_names;
  }
  return s;
}

RobotDescriptionView ExecutorClient::description() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return description_;
}

ExecutorStatusView ExecutorClient::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::vector<ExecutorEventView> ExecutorClient::events() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return events_;
}

bool ExecutorClient::WaitUntil(
    const std::function<bool(const ExecutorStatusView&, const std::vector<ExecutorEventView>&)>&
        done,
    std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return done(status_, events_); });
}

}  // namespace jig::dds
