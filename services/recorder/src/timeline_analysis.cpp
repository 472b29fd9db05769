#include <fastdds/rtps/common/SerializedPayload.h>
#include <jig/dds/activity_conversion.h>
#include <jig/dds/executor_status_conversion.h>
#include <jig/dds/plan_result_conversion.h>
#include <jig/dds/robot_state_conversion.h>
#include <jig/dds/topics.h>
#include <jig/dds/truth_conversion.h>
#include <jig/idl/activityPubSubTypes.h>
#include <jig/idl/executorPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>
#include <jig/idl/planningPubSubTypes.h>
#include <jig/idl/truthPubSubTypes.h>
#include <jig/mission/task_record.h>
#include <jig/recorder/timeline_analysis.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <utility>

namespace jig::recorder {
namespace {

using pictures::Span;

// A recorded sample's CDR bytes back into its IDL type; false when they do not decode.
template <typename PubSubType, typename Msg>
bool Decode(const RecordedSample& s, Msg* msg) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(s.cdr.size()));
  std::memcpy(payload.data, s.cdr.data(), s.cdr.size());
  payload.length = static_cast<std::uint32_t>(s.cdr.size());
  PubSubType type;
  return type.deserialize(&payload, msg);
}

mission::ClientLine Result(const std::string& command, const std::string& id = "") {
  mission::ClientLine line;
  line.type = mission::ClientLine::Type::kResult;
  line.command = command;
  line.ok = true;
  line.id = id;
  return line;
}

// Rx figures are kept one per bucket (the largest), so that a long run's plot stays readable.
constexpr double kRxBucket_s = 0.25;
// The truth is judged at most this often.
constexpr double kJudgePeriod_s = 0.5;

class Analysis {
 public:
  Analysis(const RecordingSummary& summary, mission::Judge* judge)
      : start_ns_(summary.start_unix_ns), judge_(judge) {
    out_.timeline.end_s = static_cast<double>(summary.duration_ns) * 1e-9;
    out_.timeline.latency_source =
        "Rx: robot state, published by the executor to heard by the recorder; "
        "Tx: commands, sent by an operator to received by the executor";
  }

  // A sample whose values are refused (a pose that is no rotation, ...) is left out.
  void On(const RecordedSample& s) {
    try {
      if (!OnSample(s)) ++out_.undecoded;
    } catch (const std::invalid_argument&) {
      ++out_.undecoded;
    }
  }

  bool OnSample(const RecordedSample& s) {
    const double t = static_cast<double>(s.time_ns) * 1e-9;
    const std::int64_t wall = start_ns_ + s.time_ns;
    if (s.topic == dds::kFixturesTopic) {
      idl::FixtureMsg m;
      if (!Decode<idl::FixtureMsgPubSubType>(s, &m)) return false;
      OnFixture(m, t, wall);
    } else if (s.topic == dds::kActivityTopic) {
      idl::ActivityMsg m;
      if (!Decode<idl::ActivityMsgPubSubType>(s, &m)) return false;
      OnActivity(dds::FromMsg(m), t);
    } else if (s.topic == dds::kPlanRequestsTopic) {
      idl::PlanRequestMsg m;
      if (!Decode<idl::PlanRequestMsgPubSubType>(s, &m)) return false;
      if (!requested_.count(m.id())) {
        requested_[m.id()] = t;
        record_.OnClientResult(m.operator_name(), Result("plan send", m.id()), wall);
      }
    } else if (s.topic == dds::kPlanResultsTopic) {
      idl::PlanResultMsg m;
      if (!Decode<idl::PlanResultMsgPubSubType>(s, &m)) return false;
      OnPlanResult(dds::FromMsg(m), t, wall);
    } else if (s.topic == dds::kExecutorCommandsTopic) {
      idl::ExecutorCommandMsg m;
      if (!Decode<idl::ExecutorCommandMsgPubSubType>(s, &m)) return false;
      if (commands_.insert(m.id()).second) {
        record_.OnClientResult(m.operator_name(), Result(m.command()), wall);
      }
    } else if (s.topic == dds::kExecutorStatusTopic) {
      idl::ExecutorStatusMsg m;
      if (!Decode<idl::ExecutorStatusMsgPubSubType>(s, &m)) return false;
      OnStatus(dds::FromMsg(m));
    } else if (s.topic == dds::kRobotStateTopic) {
      idl::RobotStateMsg m;
      if (!Decode<idl::RobotStateMsgPubSubType>(s, &m)) return false;
      OnState(dds::FromMsg(m), t, wall);
    } else if (s.topic == dds::kTruthTopic) {
      idl::TaskTruthMsg m;
      if (!Decode<idl::TaskTruthMsgPubSubType>(s, &m)) return false;
      if (judge_) Judge(dds::FromMsg(m), t);
    }
    return true;
  }

  RunAnalysis Finish() {
    auto& tl = out_.timeline;
    const double end = tl.end_s;
    for (auto& [op, open] : editing_) CloseEditing(open, end);
    if (!mode_.empty()) tl.modes.push_back({mode_, {mode_since_, end}});
    for (const auto& [id, t] : requested_) {
      if (!answered_.count(id)) tl.plans.push_back({id, {t, end}, ""});
    }
    std::sort(tl.plans.begin(), tl.plans.end(),
              [](const auto& a, const auto& b) { return a.span.begin_s < b.span.begin_s; });
    for (const auto& [bucket, sample] : rx_) tl.rx.push_back(sample);
    out_.plans = static_cast<int>(tl.plans.size());
    out_.segments = static_cast<int>(tl.segment_starts_s.size());
    out_.breakdown = record_.Figures(record_.last_ns()).breakdown;
    return std::move(out_);
  }

 private:
  struct OpenEditing {
    std::string fixture;
    double since_s = 0;
  };

  void OnFixture(const idl::FixtureMsg& m, double t, std::int64_t wall) {
    auto& fixtures = out_.timeline.fixtures;
    const auto version = std::make_pair(m.stamp().generation(), m.stamp().revision());
    const auto seen = versions_.find(m.name());
    if (seen != versions_.end() && seen->second == version) return;  // heard again
    versions_[m.name()] = version;
    record_.OnFixturing(wall, wall);
    const auto live = live_.find(m.name());
    if (m.deleted()) {
      if (live != live_.end()) {
        fixtures[live->second].life.end_s = t;
        live_.erase(live);
      }
      return;
    }
    if (live != live_.end()) {
      fixtures[live->second].edits_s.push_back(t);
      return;
    }
    live_[m.name()] = fixtures.size();
    fixtures.push_back({m.name(), {t, out_.timeline.end_s}, {}, {}});
  }

  // The time an operator's activity says it edited a fixture is the run's fixturing.
  void CloseEditing(const OpenEditing& open, double t) {
    if (t <= open.since_s) return;
    record_.OnFixturing(Wall(open.since_s), Wall(t));
    const auto live = live_.find(open.fixture);
    if (live == live_.end()) return;
    out_.timeline.fixtures[live->second].editing.push_back({open.since_s, t});
  }

  void OnActivity(const dds::Activity& a, double t) {
    const auto open = editing_.find(a.operator_name);
    if (open != editing_.end()) {
      if (a.action == "editing" && open->second.fixture == a.fixture) return;
      CloseEditing(open->second, t);
      editing_.erase(open);
    }
    if (a.action == "editing" && !a.fixture.empty()) editing_[a.operator_name] = {a.fixture, t};
  }

  void OnPlanResult(const plan::PlanResult& r, double t, std::int64_t wall) {
    if (!answered_.insert(r.id).second) return;  // a durable result heard again
    const auto req = requested_.find(r.id);
    const double begin = req != requested_.end() ? req->second : t - r.planning_time_s;
    out_.timeline.plans.push_back({r.id, {std::max(begin, 0.0), t}, plan::StatusName(r.status)});
    record_.OnPlan(r, wall);
  }

  void OnStatus(const dds::ExecutorStatusView& status) {
    for (const auto& e : status.recent_events) {
      if (!events_.insert(e.index).second) continue;
      const double t = static_cast<double>(e.stamp_ns - start_ns_) * 1e-9;
      record_.OnRobotEvent({e.stamp_ns, e.sim_time_s, e.type, e.segment, e.detail, e.delay_ms});
      if (e.type == "segment_started") out_.timeline.segment_starts_s.push_back(t);
      if (e.type == "command") out_.timeline.tx.push_back({t, e.delay_ms});
    }
  }

  void OnState(const dds::RobotStateView& state, double t, std::int64_t wall) {
    const auto bucket = static_cast<long long>(t / kRxBucket_s);
    const pictures::LatencySample rx{t, static_cast<double>(wall - state.stamp_ns) * 1e-6};
    auto [it, added] = rx_.emplace(bucket, rx);
    if (!added && rx.ms > it->second.ms) it->second = rx;
    if (state.mode != mode_) {
      if (!mode_.empty()) out_.timeline.modes.push_back({mode_, {mode_since_, t}});
      mode_ = state.mode;
      mode_since_ = t;
    }
  }

  // A cut trace comes whole only when it grew: the last whole one stands for it in between.
  void Judge(const dds::TaskTruthView& state, double t) {
    std::vector<mission::ObjectTruth> truth;
    for (const auto& o : state.objects) {
      auto& trace = traces_[o.name];
      if (!o.trace.empty() && o.trace.size() == o.trace_count) trace = o.trace;
      truth.push_back({o.name, o.kind, o.pose, o.angles, trace});
    }
    judge_->Observe(truth);
    if (t < next_judging_s_) return;
    next_judging_s_ = t + kJudgePeriod_s;
    const mission::ScoreSheet sheet = judge_->Score(truth);
    best_.resize(sheet.subtasks.size(), 0);
    for (std::size_t i = 0; i < sheet.subtasks.size(); ++i) {
      const auto& sub = sheet.subtasks[i];
      if (sub.points <= best_[i]) continue;
      out_.timeline.points.push_back({t, sub.points - best_[i], sub.label});
      out_.points += sub.points - best_[i];
      best_[i] = sub.points;
    }
  }

  std::int64_t Wall(double t_s) const { return start_ns_ + static_cast<std::int64_t>(t_s * 1e9); }

  std::int64_t start_ns_;
  mission::Judge* judge_;
  RunAnalysis out_;
  mission::TaskRecord record_;
  std::map<std::string, std::pair<std::uint32_t, std::uint64_t>> versions_;
  std::map<std::string, std::size_t> live_;  ///< fixture name -> its row while it lives
  std::map<std::string, OpenEditing> editing_;
  std::map<std::string, double> requested_;
  std::set<std::string> answered_;
  std::set<std::string> commands_;
  std::set<std::uint64_t> events_;
  std::map<long long, pictures::LatencySample> rx_;
  std::string mode_;
  double mode_since_ = 0;
  std::map<std::string, std::vector<Eigen::Vector3d>> traces_;
  std::vector<int> best_;
  double next_judging_s_ = 0;
};

}  // namespace

RunAnalysis AnalyzeRecording(const RecordingReader& recording, mission::Judge* judge) {
  Analysis analysis(recording.summary(), judge);
  recording.ForEach(std::numeric_limits<std::int64_t>::max(), [&](const RecordedSample& s) {
    analysis.On(s);
    return true;
  });
  return analysis.Finish();
}

}  // namespace jig::recorder
