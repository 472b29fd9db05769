#include "jig/dds/executor_channel.h"

#include <iostream>
#include <stdexcept>

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <jig/idl/executorPubSubTypes.h>

#include "jig/core/clock.h"
#include "jig/dds/topics.h"

namespace jig::dds {

using namespace eprosima::fastdds::dds;

core::Pose RobotStateView::base() const {
  return core::Pose::FromXyzRpy(base_x, base_y, 0, 0, 0, base_yaw);
}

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
    : participant_(participant), operator_(std::move(operator_name)), on_event_(std::move(on_event)) {
  state_listener_ = std::make_unique<Listener>([this] { OnState(); });
  status_listener_ = std::make_unique<Listener>([this] { OnStatus(); });
  Topic* commands = participant_.GetTopic(kExecutorCommandsTopic, TypeSupport(new idl::ExecutorCommandMsgPubSubType()));
  Topic* state = participant_.GetTopic(kRobotStateTopic, TypeSupport(new idl::RobotStateMsgPubSubType()));
  Topic* status = participant_.GetTopic(kExecutorStatusTopic, TypeSupport(new idl::ExecutorStatusMsgPubSubType()));
  command_writer_ = participant_.publisher()->create_datawriter(commands, ExecutorCommandsWriterQos());
  participant_.CreateReader(state, RobotStateReaderQos(), state_listener_.get(), StatusMask::data_available(),
                            &state_reader_);
  participant_.CreateReader(status, ExecutorStatusReaderQos(), status_listener_.get(), StatusMask::data_available(),
                            &status_reader_);
  if (!command_writer_ || !state_reader_ || !status_reader_) {
    throw std::runtime_error("Fast DDS refused to create the executor readers and writer");
  }
}

ExecutorClient::~ExecutorClient() {
  for (DataReader* r : {state_reader_, status_reader_}) {
    if (r) {
      r->set_listener(nullptr);
      participant_.subscriber()->delete_datareader(r);
    }
  }
  if (command_writer_) participant_.publisher()->delete_datawriter(command_writer_);
}

void ExecutorClient::Send(const std::string& command, const std::string& plan_id, int step,
                          const std::vector<double>& values) {
  idl::ExecutorCommandMsg msg;
  msg.id(operator_ + "-" + std::to_string(core::WallClockNs()) + "-" + std::to_string(++sequence_));
  msg.operator_name(operator_);
  msg.command(command);
  msg.plan_id(plan_id);
  msg.step(step);
  msg.values(values);
  msg.stamp_ns(core::WallClockNs());
  if (!command_writer_->write(&msg)) throw std::runtime_error("Fast DDS refused to write the command " + command);
}

int ExecutorClient::MatchedExecutors() const {
  PublicationMatchedStatus status;
  command_writer_->get_publication_matched_status(status);
  return status.current_count;
}

void ExecutorClient::OnState() {
  idl::RobotStateMsg msg;
  SampleInfo info;
  while (state_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    RobotStateView v;
    v.valid = true;
    v.sim_time_s = msg.sim_time_s();
    v.joint_names = msg.joint_names();
    v.q = Eigen::Map<const Eigen::VectorXd>(msg.positions().data(), static_cast<Eigen::Index>(msg.positions().size()));
    v.qd = Eigen::Map<const Eigen::VectorXd>(msg.velocities().data(), static_cast<Eigen::Index>(msg.velocities().size()));
    v.base_x = msg.base_x();
    v.base_y = msg.base_y();
    v.base_yaw = msg.base_yaw();
    if (msg.tcp_pose().size() == 7) {
      const auto& p = msg.tcp_pose();
      v.tcp = core::Pose::FromQuaternion(Eigen::Vector3d(p[0], p[1], p[2]), p[3], p[4], p[5], p[6]);
    }
    if (msg.wrist_wrench().size() == 6) {
      v.wrench = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(msg.wrist_wrench().data());
    }
    v.gripper_opening = msg.gripper_opening();
    v.grasped = msg.grasped();
    v.mode = msg.mode();
    for (const auto& o : msg.objects()) {
      RobotStateView::Object obj{o.name(), o.kind(), {}, o.angles(), {}};
      if (o.pose().size() == 7) {
        const auto& p = o.pose();
        obj.pose = core::Pose::FromQuaternion(Eigen::Vector3d(p[0], p[1], p[2]), p[3], p[4], p[5], p[6]);
      }
      for (std::size_t i = 0; i + 2 < o.trace().size(); i += 3) {
        obj.trace.emplace_back(o.trace()[i], o.trace()[i + 1], o.trace()[i + 2]);
      }
      obj.trace_count = o.trace_count();
      if (o.trace().empty() && obj.trace_count > 0) {
        // Not sent this time: the last one received stands.
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& old : state_.objects) {
          if (old.name == obj.name) obj.trace = old.trace;
        }
      }
      v.objects.push_back(std::move(obj));
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      state_ = std::move(v);
    }
    changed_.notify_all();
  }
}

void ExecutorClient::OnStatus() {
  idl::ExecutorStatusMsg msg;
  SampleInfo info;
  while (status_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ExecutorStatusView s;
    s.valid = true;
    s.mode = msg.mode();
    s.state = msg.state();
    s.current_segment = msg.current_segment();
    s.last_stop_reason = msg.last_stop_reason();
    s.queue = msg.queue();
    s.event_count = msg.event_count();
    std::vector<ExecutorEventView> fresh;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      status_ = s;
      // recent_events are the last events, ending with index event_count - 1.
      const std::uint64_t first = msg.event_count() - msg.recent_events().size();
      for (std::size_t i = 0; i < msg.recent_events().size(); ++i) {
        const std::uint64_t index = first + i;
        if (!events_.empty() && index <= events_.back().index) continue;
        const auto& e = msg.recent_events()[i];
        ExecutorEventView v{index,       e.stamp_ns(), e.sim_time_s(), e.type(),
                            e.segment(), e.detail(),   e.command(),    e.operator_name(),
                            e.plan_id(), e.step(),     e.delay_ms()};
        events_.push_back(v);
        fresh.push_back(v);
      }
    }
    changed_.notify_all();
    if (on_event_) {
      for (const auto& e : fresh) on_event_(e);
    }
  }
}

RobotStateView ExecutorClient::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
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
    const std::function<bool(const ExecutorStatusView&, const std::vector<ExecutorEventView>&)>& done,
    std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return done(status_, events_); });
}

}  // namespace jig::dds
