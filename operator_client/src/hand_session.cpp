#include "hand_session.h"

#include <fmt/format.h>
#include <jig/core/text.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "robot_configuration.h"

#ifdef JIG_HAVE_SPNAV
#include <spnav.h>
#endif

namespace jig::client {

using guidance::DeviceMotion;

namespace {

constexpr auto kTick = std::chrono::milliseconds(1);
constexpr int kSendEveryTicks = 40;      // the executor gets the commanded pose at 25 Hz
constexpr int kRefreshEveryTicks = 200;  // fixture edits reach the hand within 0.2 s
constexpr int kSnapshotEveryTicks = 20;
constexpr int kPlaceEveryTicks = 10;  // fixtures on robot links follow the state at 100 Hz

Eigen::Vector3d RotationVector(const Eigen::Quaterniond& q) {
  const Eigen::AngleAxisd aa(q.normalized());
  double angle = aa.angle();
  Eigen::Vector3d axis = aa.axis();
  if (angle > M_PI) {
    angle -= 2 * M_PI;
  }
  return angle * axis;
}

void Advance(Eigen::Vector3d* remaining, double step, Eigen::Vector3d* out) {
  const double n = remaining->norm();
  if (n <= step || n < 1e-12) {
    *out += *remaining;
    remaining->setZero();
  } else {
    const Eigen::Vector3d d = *remaining * (step / n);
    *out += d;
    *remaining -= d;
  }
}

}  // namespace

// ---------------------------------------------------------------------------

DeviceMotion ScriptedDevice::Read(double dt) {
  DeviceMotion m = inner_ ? inner_->Read(dt) : DeviceMotion{};
  Advance(&remaining_, speed_ * dt, &m.translation);
  Advance(&turn_, 0.5 * dt, &m.rotation);
  return m;
}

void ScriptedDevice::Add(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation,
                         double speed) {
  remaining_ += translation;
  turn_ += rotation;
  speed_ = speed;
}

DeviceMotion KeysDevice::Read(double dt) {
  std::lock_guard<std::mutex> lock(mutex_);
  DeviceMotion m;
  if (hold_s_ > 0) {
    m.translation = velocity_ * dt;
    m.rotation = turn_rate_ * dt;
    hold_s_ -= dt;
  }
  return m;
}

bool KeysDevice::Key(char key) {
  // Screen directions: a/d left/right, w/s up/down, r/f towards/away from you;
  // j/l, i/k, u/o turn about the screen's y, x and z; +/- change the speed.
  static const struct {
    char key;
    int axis;  // 0-2 translation, 3-5 rotation
    double sign;
  } kKeys[] = {{'d', 0, 1},  {'a', 0, -1}, {'w', 1, 1}, {'s', 1, -1}, {'r', 2, 1}, {'f', 2, -1},
               {'i', 3, -1}, {'k', 3, 1},  {'l', 4, 1}, {'j', 4, -1}, {'u', 5, 1}, {'o', 5, -1}};
  std::lock_guard<std::mutex> lock(mutex_);
  if (key == '+' || key == '=') {
    speed_ = std::min(0.1, speed_ * 2);
    return true;
  }
  if (key == '-') {
    speed_ = std::max(0.00125, speed_ / 2);
    return true;
  }
  for (const auto& k : kKeys) {
    if (k.key != key) continue;
    velocity_.setZero();
    turn_rate_.setZero();
    if (k.axis < 3) {
      velocity_[k.axis] = k.sign * speed_;
    } else {
      turn_rate_[k.axis - 3] = k.sign * 10 * speed_;
    }
    // A terminal repeats a held key about every 30-50 ms after a first delay.
    hold_s_ = 0.12;
    return true;
  }
  return false;
}

#ifdef JIG_HAVE_SPNAV
namespace {
class SpacenavDevice : public guidance::HandDevice {
 public:
  SpacenavDevice() {
    if (spnav_open() == -1) {
      throw std::runtime_error(
          "device=spacenav: no 3D mouse: spacenavd is not running or has no device (start "
          "spacenavd with the mouse plugged in, or use device=keys or device=sim)");
    }
  }
  ~SpacenavDevice() override { spnav_close(); }
  DeviceMotion Read(double dt) override {
    spnav_event e;
    while (spnav_poll_event(&e) != 0) {
      if (e.type == SPNAV_EVENT_MOTION) {
        // Full deflection reads about 350; spacenavd's z points into the screen.
        axes_ << e.motion.x, e.motion.y, -e.motion.z, e.motion.rx, e.motion.ry, -e.motion.rz;
      }
    }
    DeviceMotion m;
    m.translation = axes_.head<3>() / 350.0 * 0.1 * dt;
    m.rotation = axes_.tail<3>() / 350.0 * 0.5 * dt;
    return m;
  }

 private:
  Eigen::Matrix<double, 6, 1> axes_ = Eigen::Matrix<double, 6, 1>::Zero();
};
}  // namespace

std::unique_ptr<guidance::HandDevice> OpenSpacenav() { return std::make_unique<SpacenavDevice>(); }
#else
std::unique_ptr<guidance::HandDevice> OpenSpacenav() {
  throw std::runtime_error(
      "device=spacenav: this jig was built without libspnav (install libspnav-dev and rebuild), "
      "use device=keys or device=sim");
}
#endif

// ---------------------------------------------------------------------------

HandSession::HandSession(dds::FixtureSession& fixtures, dds::ExecutorClient& executor,
                         dds::FactChannel* facts, const robot::RobotModel* model)
    : fixtures_(fixtures), executor_(executor), shared_facts_(facts), model_(model) {}

core::LinkPoseProvider HandSession::Links() const {
  if (model_ == nullptr) return nullptr;
  const dds::RobotStateView state = executor_.state();
  const std::optional<Eigen::VectorXd> configuration = ConfigurationOf(state, *model_);
  if (!configuration) return nullptr;
  const robot::RobotModel* model = model_;
  const Eigen::VectorXd q = *configuration;
  const Eigen::Isometry3d base = state.base().ToIsometry();
  return [model, q, base](const std::string& link) -> std::optional<core::Pose> {
    const int index = model->LinkIndex(link);
    if (index < 0) return std::nullopt;
    return core::Pose::FromIsometry(model->LinkPose(q, index, base));
  };
}

HandSession::~HandSession() { Stop(); }

void HandSession::Start(guidance::DeviceKind kind, const std::string& tool) {
  const core::ToolSpec& spec = core::GetTool(tool);
  guidance::Conditions conditions = guidance::Conditions::ForTool(tool);
  std::unique_ptr<guidance::HandDevice> inner;
  guidance::SimHand* sim = nullptr;
  KeysDevice* keys = nullptr;
  switch (kind) {
    case guidance::DeviceKind::kSim: {
      auto s = std::make_unique<guidance::SimHand>(&camera_);
      sim = s.get();
      inner = std::move(s);
      break;
    }
    case guidance::DeviceKind::kKeys: {
      auto k = std::make_unique<KeysDevice>();
      keys = k.get();
      inner = std::move(k);
      break;
    }
    case guidance::DeviceKind::kSpacenav:
      inner = OpenSpacenav();
      break;
  }
  // The device first: a missing 3D mouse is said whether or not a robot is there.
  // A client started a moment ago may have matched the executor before its first state
  // sample arrived: give it that moment (but no wait for an executor not matched).
  const dds::RobotStateView state = executor_.WaitForState(std::chrono::milliseconds(0));
  if (!state.valid) {
    throw std::runtime_error("no robot state yet: the hand starts where the robot's tool is (" +
                             std::string(executor_.MatchedExecutors() == 0
                                             ? "no executor is running"
                                             : "the executor has not published its state") +
                             ")");
  }
  Stop();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const std::string& fact : conditions_.facts) conditions.SetFact(fact, true);
    conditions_ = conditions;
    guide_.SetConditions(conditions_);
    device_ = std::make_unique<ScriptedDevice>(std::move(inner));
    sim_ = sim;
    keys_ = keys;
    tool_ = &spec;
    device_name_ = guidance::DeviceName(kind);
    hand_ = std::make_unique<guidance::Hand>(device_.get(), &guide_);
    hand_->SetCamera(camera_);
    const core::Pose tool_pose =
        core::Pose::FromIsometry(state.tcp.ToIsometry() * spec.point.ToIsometry());
    started_ = std::chrono::steady_clock::now();
    hand_->Start(tool_pose, 0);
    sent_tcp_ = state.tcp;
    commanded_tcp_ = state.tcp;
    unsent_ = false;
    fired_.clear();
    compiled_from_.clear();
    compiled_.reset();
    snapshot_ = HandStatus{};
    snapshot_.device = device_name_;
    snapshot_.tool = spec.name;
    snapshot_.hand = tool_pose;
    snapshot_.commanded = tool_pose;
    snapshot_.commanded_tcp = state.tcp;
    snapshot_.zoom = camera_.zoom();
    snapshot_.camera = camera_.pose();
    snapshot_.force_feedback = device_->force_feedback();
  }
  Refresh();
  stop_ = false;
  running_ = true;
  thread_ = std::thread([this] { Loop(); });
}

void HandSession::Stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (running_) Send(true);
  running_ = false;
}

void HandSession::SetCamera(const core::Pose& pose, double zoom) {
  const guidance::CameraView view(pose, zoom);
  std::lock_guard<std::mutex> lock(mutex_);
  camera_ = view;
  if (hand_) hand_->SetCamera(view);
}

guidance::CameraView HandSession::camera() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return camera_;
}

void HandSession::SetFact(const std::string& name, bool holds) {
  std::lock_guard<std::mutex> lock(mutex_);
  guidance::Conditions next = conditions_;
  next.SetFact(name, holds);
  conditions_ = next;
  guide_.SetConditions(next);
}

void HandSession::SyncFacts() {
  if (shared_facts_ == nullptr) return;
  const std::vector<std::string> holding = shared_facts_->holding();
  std::lock_guard<std::mutex> lock(mutex_);
  if (holding == conditions_.facts) return;
  guidance::Conditions next = conditions_;
  next.facts.clear();
  for (const std::string& name : holding) {
    try {
      next.SetFact(name, true);
    } catch (const std::invalid_argument&) {
      // Another implementation's writer may send any name; no fixture can name it.
    }
  }
  conditions_ = next;
  guide_.SetConditions(next);
}

std::vector<std::string> HandSession::facts() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return conditions_.facts;
}

void HandSession::Move(const Eigen::Vector3d& translation, const Eigen::Vector3d& rotation,
                       double speed) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!hand_) throw std::runtime_error("the hand is not started (see `hand start`)");
  if (sim_) {
    // The operator sees the tool where it is commanded and means to move it by
    // `translation` on the screen.
    const Eigen::Vector3d seen =
        hand_->last() ? hand_->last()->commanded.position : hand_->pose().position;
    sim_->AimAt(seen + camera_.MotionToWorld(translation), seen, camera_.RotationToWorld(rotation),
                speed);
  } else {
    device_->Add(translation, rotation, speed * camera_.zoom());
  }
}

bool HandSession::WaitSettled(std::chrono::milliseconds timeout,
                              const std::atomic<bool>* interrupt) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  // A moment for the move to begin before asking whether it has ended.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  while (std::chrono::steady_clock::now() < until) {
    if (interrupt && *interrupt) return false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const bool settled = (sim_ == nullptr || sim_->settled()) && device_ && device_->idle() &&
                           hand_ && hand_->speed() < guide_.options().rest_speed;
      if (settled && !unsent_) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void HandSession::Refresh() {
  SyncFacts();
  core::FixtureMap fixtures;
  fixtures_.Read([&](const core::FixtureStore& store) { fixtures = store.all(); });
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fixtures == compiled_from_) return;
  }
  std::vector<std::string> skipped;
  std::shared_ptr<const guidance::FieldSet> set;
  try {
    set = guidance::FieldSet::Compile(fixtures, Links(), &skipped);
  } catch (const std::invalid_argument& e) {
    // Kept out until it is fixed; the hand goes on with the set it has.
    std::lock_guard<std::mutex> lock(mutex_);
    skipped_ = {e.what()};
    return;
  }
  guide_.Publish(set);
  std::lock_guard<std::mutex> lock(mutex_);
  compiled_ = set;
  compiled_from_ = std::move(fixtures);
  skipped_ = std::move(skipped);
}

void HandSession::Place() {
  std::shared_ptr<const guidance::FieldSet> compiled;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    compiled = compiled_;
  }
  if (!compiled || !compiled->moves()) return;
  const core::LinkPoseProvider links = Links();
  if (links) guide_.Publish(compiled->Moved(links));
}

void HandSession::Send(bool force) {
  core::Pose target, sent;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!unsent_ && !force) return;
    target = commanded_tcp_;
    sent = sent_tcp_;
  }
  const Eigen::Vector3d dp = target.position - sent.position;
  const Eigen::Vector3d dr = RotationVector(target.orientation * sent.orientation.inverse());
  if (dp.norm() < 1e-9 && dr.norm() < 1e-9) {
    std::lock_guard<std::mutex> lock(mutex_);
    unsent_ = false;
    return;
  }
  try {
    executor_.Send("teleop", "", -1, {dp.x(), dp.y(), dp.z(), dr.x(), dr.y(), dr.z()});
  } catch (const std::exception&) {
    return;  // tried again at the next send
  }
  std::lock_guard<std::mutex> lock(mutex_);
  sent_tcp_ = target;
  unsent_ = !(commanded_tcp_.position == target.position &&
              commanded_tcp_.orientation.coeffs() == target.orientation.coeffs());
}

void HandSession::Loop() {
  auto next = std::chrono::steady_clock::now();
  long tick = 0;
  while (!stop_) {
    next += kTick;
    std::this_thread::sleep_until(next);
    const auto now = std::chrono::steady_clock::now();
    // Behind by more than a few ticks (the machine was busy): skip, don't race.
    if (now - next > 10 * kTick) next = now;
    ++tick;
    std::vector<FiredCommand> fired;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double t = std::chrono::duration<double>(now - started_).count();
      const guidance::GuideOutput& out = hand_->Step(t);
      if (sim_) sim_->See(out.commanded.position, out.snapped >= 0);
      const core::Pose tcp = core::Pose::FromIsometry(out.commanded.ToIsometry() *
                                                      tool_->point.ToIsometry().inverse());
      if (!(tcp.position == commanded_tcp_.position &&
            tcp.orientation.coeffs() == commanded_tcp_.orientation.coeffs())) {
        commanded_tcp_ = tcp;
        unsent_ = true;
      }
      for (std::size_t i = 0; i < out.fired_count; ++i) {
        const auto& f = out.set->fixtures()[static_cast<std::size_t>(out.fired[i].fixture)];
        fired_.push_back(FiredCommand{f.name, f.action, out.fired[i].time_s});
        fired.push_back(fired_.back());
      }
      if (tick % kSnapshotEveryTicks == 0 || !fired.empty()) {
        HandStatus s;
        s.running = true;
        s.device = device_name_;
        s.tool = tool_->name;
        for (std::size_t i = 0; i < out.active_count; ++i) {
          const auto k = static_cast<std::size_t>(out.active[i]);
          s.active.push_back(ActiveFixture{out.set->fixtures()[k].name, out.distance[k]});
        }
        std::sort(s.active.begin(), s.active.end(),
                  [](const ActiveFixture& a, const ActiveFixture& b) {
                    return a.distance_m < b.distance_m;
                  });
        if (out.snapped >= 0) {
          s.snapped = out.set->fixtures()[static_cast<std::size_t>(out.snapped)].name;
        }
        s.hand = out.hand;
        s.commanded = out.commanded;
        s.commanded_tcp = tcp;
        s.force = out.force;
        s.torque = out.torque;
        s.fired = fired_;
        s.facts = conditions_.facts;
        s.skipped = skipped_;
        s.zoom = camera_.zoom();
        s.camera = camera_.pose();
        s.force_feedback = device_->force_feedback();
        s.t_s = t;
        snapshot_ = std::move(s);
      }
    }
    if (on_fired_) {
      for (const auto& f : fired) on_fired_(f);
    }
    if (tick % kSendEveryTicks == 0) Send(false);
    if (tick % kRefreshEveryTicks == 0) Refresh();
    if (tick % kPlaceEveryTicks == 0) Place();
  }
}

HandStatus HandSession::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  HandStatus s = snapshot_;
  s.running = running_;
  if (!running_) {
    s.facts = conditions_.facts;
    s.zoom = camera_.zoom();
    s.camera = camera_.pose();
  }
  return s;
}

std::string HandSession::PromptLine() const {
  const HandStatus s = status();
  if (!s.running) return "";
  std::string line = "[hand";
  if (s.active.empty()) {
    line += ": no fixture near";
  } else {
    std::vector<std::string> names;
    for (const auto& a : s.active) names.push_back(a.name);
    line += ": " + core::Join(names, " ") + ", nearest " +
            core::FormatFixed(s.active.front().distance_m * 1000, 1) + " mm";
  }
  if (!s.snapped.empty()) line += ", snapped " + s.snapped;
  if (!s.force_feedback) line += fmt::format(", clue {} N", core::FormatFixed(s.force.norm(), 2));
  return line + "] ";
}

}  // namespace jig::client
