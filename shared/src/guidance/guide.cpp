#include <jig/core/fixture_kind.h>
#include <jig/core/text.h>
#include <jig/core/tools.h>
#include <jig/guidance/guide.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>

namespace jig::guidance {
namespace {

double Num(const core::Fixture& f, const std::string& p) {
  return std::get<double>(f.params.at(p));
}
const std::string& Text(const core::Fixture& f, const std::string& p) {
  return std::get<std::string>(f.params.at(p));
}

Mode ModeOf(const std::string& mode) {
  if (mode == "repulsive") return Mode::kRepulsive;
  if (mode == "command") return Mode::kCommand;
  return Mode::kAttractive;
}

PathPiece Arc(const Eigen::Vector3d& a, const Eigen::Vector3d& m, const Eigen::Vector3d& b) {
  // The circumcentre of a m b, as the Path kind's constraint has it.
  const Eigen::Vector3d u = a - b, v = m - b, w = u.cross(v);
  PathPiece arc;
  arc.arc = true;
  arc.a = a;
  arc.b = b;
  arc.center = b + (u.squaredNorm() * v - v.squaredNorm() * u).cross(w) / (2 * w.squaredNorm());
  const Eigen::Vector3d normal = (m - a).cross(b - m).normalized();
  arc.radius = (a - arc.center).norm();
  arc.x = (a - arc.center) / arc.radius;
  arc.y = normal.cross(arc.x);
  arc.sweep = std::atan2(arc.y.dot(b - arc.center), arc.x.dot(b - arc.center));
  if (arc.sweep <= 0) arc.sweep += 2 * M_PI;
  return arc;
}

Feature FeatureOf(const core::Fixture& f, const core::Pose& world) {
  const Eigen::Isometry3d x = world.ToIsometry();
  Feature feature;
  feature.a = world.position;
  feature.rotation = x.linear();
  if (f.kind == "Point") {
    feature.shape = Feature::Shape::kPoint;
  } else if (f.kind == "Line") {
    feature.shape = Feature::Shape::kSegment;
    const Eigen::Vector3d d = std::get<Eigen::Vector3d>(f.params.at("direction")).normalized();
    feature.b = x * (Num(f, "length") * d);
  } else if (f.kind == "Path") {
    feature.shape = Feature::Shape::kPath;
    const auto& points = std::get<core::Points>(f.params.at("points"));
    std::set<long> mids;
    for (double a : std::get<std::vector<double>>(f.params.at("arcs"))) {
      mids.insert(static_cast<long>(a));
    }
    std::size_t i = 0;
    while (i + 1 < points.size()) {
      if (mids.count(static_cast<long>(i + 1)) > 0 && i + 2 < points.size()) {
        feature.pieces.push_back(Arc(x * points[i], x * points[i + 1], x * points[i + 2]));
        i += 2;
      } else {
        PathPiece line;
        line.a = x * points[i];
        line.b = x * points[i + 1];
        feature.pieces.push_back(line);
        i += 1;
      }
    }
    feature.a = x * points.front();
  } else {
    const bool box = f.kind == "ClosestSurface";
    feature.shape = box ? Feature::Shape::kBox : Feature::Shape::kRectangle;
    feature.half = Eigen::Vector3d(0.5 * Num(f, "size_x"), 0.5 * Num(f, "size_y"),
                                   box ? Num(f, "size_z") : 0.0);
  }
  return feature;
}

Pairing PairingOf(const std::string& kind, Mode mode) {
  if (kind == "Point") return Pairing::kPointPoint;
  if (kind == "Line") return Pairing::kPointLine;
  if (kind == "Path") return Pairing::kPointPath;
  if (kind == "ClosestSurface") return Pairing::kClosestSurfaceSurface;
  // A button or a wall acts on the tool point; an attractive surface brings a face on.
  return mode == Mode::kAttractive ? Pairing::kSurfaceSurface : Pairing::kPointSurface;
}

bool IsSurface(const GuideFixture& f) {
  return f.feature.shape == Feature::Shape::kRectangle || f.feature.shape == Feature::Shape::kBox;
}

bool IsFactName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------

bool FieldSet::Guides(const std::string& kind) {
  return kind == "Point" || kind == "Line" || kind == "Path" || kind == "Surface" ||
         kind == "ClosestSurface";
}

std::shared_ptr<const FieldSet> FieldSet::Compile(const core::FixtureMap& fixtures,
                                                  const core::LinkPoseProvider& links,
                                                  std::vector<std::string>* skipped) {
  const core::LinkPoseProvider no_links = [](const std::string&) -> std::optional<core::Pose> {
    return std::nullopt;
  };
  std::vector<GuideFixture> out;
  for (const auto& [name, f] : fixtures) {
    if (f.deleted || !Guides(f.kind)) continue;
    core::KindRegistry::Builtin().Validate(f);
    const core::ParentChain chain = core::WalkParents(name, fixtures);
    core::Pose world;
    std::optional<core::Pose> link_pose;
    try {
      world = core::ResolveInWorld(chain, links ? links : no_links);
      if (chain.end == core::ParentChain::End::kLink) link_pose = links(chain.end_name);
    } catch (const std::invalid_argument& e) {
      if (skipped) skipped->push_back(name + ": " + e.what());
      continue;
    }
    GuideFixture g;
    if (link_pose) {
      // Kept in the link's frame, so that the feature follows the link as it moves.
      g.link = chain.end_name;
      g.local = FeatureOf(f, chain.InEndFrame());
    }
    g.name = name;
    g.kind = f.kind;
    g.mode = ModeOf(Text(f, "mode"));
    g.pairing = PairingOf(f.kind, g.mode);
    g.feature = link_pose ? Transformed(g.local, link_pose->ToIsometry()) : FeatureOf(f, world);
    g.activation_distance = Num(f, "activation_distance");
    g.k1 = Num(f, "k1");
    g.k2 = Num(f, "k2");
    g.k = Num(f, "k");
    g.snap_distance = Num(f, "snap_distance");
    g.travel = Num(f, "travel");
    g.action = Text(f, "action");
    const std::string& tool = Text(f, "tool");
    if (!tool.empty()) {
      const auto& tools = core::KnownTools();
      g.tool = static_cast<int>(&core::GetTool(tool) - tools.data());
    }
    g.context = Text(f, "context");
    if (!g.context.empty() && g.context[0] == '!') {
      g.context_negated = true;
      g.context.erase(0, 1);
    }
    out.push_back(std::move(g));
  }
  return FromFixtures(std::move(out));
}

std::shared_ptr<const FieldSet> FieldSet::FromFixtures(std::vector<GuideFixture> fixtures) {
  auto set = std::make_shared<FieldSet>();
  set->fixtures_ = std::move(fixtures);
  set->by_name_.resize(set->fixtures_.size());
  for (std::size_t i = 0; i < set->by_name_.size(); ++i) set->by_name_[i] = static_cast<int>(i);
  const auto& f = set->fixtures_;
  std::sort(set->by_name_.begin(), set->by_name_.end(),
            [&](int a, int b) { return f[a].name < f[b].name; });
  set->moves_ =
      std::any_of(f.begin(), f.end(), [](const GuideFixture& g) { return !g.link.empty(); });
  return set;
}

std::shared_ptr<const FieldSet> FieldSet::Moved(const core::LinkPoseProvider& links) const {
  auto set = std::make_shared<FieldSet>(*this);
  if (!moves_ || !links) return set;
  for (GuideFixture& g : set->fixtures_) {
    if (g.link.empty()) continue;
    if (const auto pose = links(g.link)) g.feature = Transformed(g.local, pose->ToIsometry());
  }
  return set;
}

int FieldSet::Find(const std::string& name) const {
  const auto it =
      std::lower_bound(by_name_.begin(), by_name_.end(), name,
                       [&](int i, const std::string& n) { return fixtures_[i].name < n; });
  return it != by_name_.end() && fixtures_[*it].name == name ? *it : -1;
}

// ---------------------------------------------------------------------------

Conditions Conditions::ForTool(const std::string& tool) {
  const auto& tools = core::KnownTools();
  Conditions c;
  c.tool = static_cast<int>(&core::GetTool(tool) - tools.data());
  return c;
}

bool Conditions::Holds(const std::string& fact) const {
  return std::binary_search(facts.begin(), facts.end(), fact);
}

void CheckFactName(const std::string& name) {
  if (!IsFactName(name)) {
    throw std::invalid_argument("a fact name has letters, digits, _ . - only (got \"" + name +
                                "\")");
  }
}

void Conditions::SetFact(const std::string& name, bool holds) {
  CheckFactName(name);
  const auto it = std::lower_bound(facts.begin(), facts.end(), name);
  const bool present = it != facts.end() && *it == name;
  if (holds && !present) facts.insert(it, name);
  if (!holds && present) facts.erase(it);
}

// ---------------------------------------------------------------------------

struct Guide::State {
  double level = 0;   // 0..1: how far the fixture is blended in
  bool armed = true;  // command fixtures: ready to fire
};

struct Guide::Slot {
  std::shared_ptr<const FieldSet> set;
  std::vector<State> state;
  std::vector<int> active;
  std::vector<double> distance;
  std::vector<CommandFired> fired;
  int snapped = -1;
};

Guide::Guide(GuideOptions options) : options_(options) {
  conditions_ = std::make_unique<Conditions>();
  retired_.reserve(2);
  retired_conditions_.reserve(2);
}

Guide::~Guide() = default;

void Guide::Publish(std::shared_ptr<const FieldSet> set) {
  auto slot = std::make_unique<Slot>();
  const std::size_t n = set ? set->size() : 0;
  slot->set = set;
  slot->state.resize(n);
  slot->active.resize(n);
  slot->distance.resize(n);
  slot->fired.resize(n);
  std::unique_ptr<Slot> replaced;
  std::vector<std::unique_ptr<Slot>> freed;
  {
    std::lock_guard<std::mutex> lock(handover_);
    freed.swap(retired_);
    retired_.reserve(2);
    replaced = std::move(pending_);
    pending_ = std::move(slot);
    latest_ = std::move(set);
  }
}

void Guide::SetConditions(Conditions conditions) {
  auto next = std::make_unique<const Conditions>(std::move(conditions));
  std::unique_ptr<const Conditions> replaced;
  std::vector<std::unique_ptr<const Conditions>> freed;
  {
    std::lock_guard<std::mutex> lock(handover_);
    freed.swap(retired_conditions_);
    retired_conditions_.reserve(2);
    replaced = std::move(pending_conditions_);
    pending_conditions_ = std::move(next);
  }
}

std::shared_ptr<const FieldSet> Guide::set() const {
  std::lock_guard<std::mutex> lock(handover_);
  return latest_;
}

void Guide::Adopt(Slot* next) {
  if (!current_) return;
  const FieldSet& old = *current_->set;
  const FieldSet& now = *next->set;
  for (std::size_t i = 0; i < now.size(); ++i) {
    const int j = old.Find(now.fixtures()[i].name);
    if (j >= 0) next->state[i] = current_->state[static_cast<std::size_t>(j)];
  }
  if (current_->snapped >= 0) {
    next->snapped = now.Find(old.fixtures()[static_cast<std::size_t>(current_->snapped)].name);
  }
}

void Guide::Reset() {
  if (current_) {
    for (State& s : current_->state) s = State{};
    current_->snapped = -1;
  }
  started_ = false;
}

const GuideOutput& Guide::Tick(const core::Pose& hand, double hand_speed, double t_s) {
  std::unique_lock<std::mutex> lock(handover_, std::try_to_lock);
  if (lock.owns_lock()) {
    if (pending_) {
      if (pending_->set) Adopt(pending_.get());
      if (current_) retired_.push_back(std::move(current_));
      current_ = std::move(pending_);
    }
    if (pending_conditions_) {
      retired_conditions_.push_back(std::move(conditions_));
      conditions_ = std::move(pending_conditions_);
    }
    lock.unlock();
  }
  const double dt = started_ ? std::max(0.0, t_s - last_t_) : 0.0;
  started_ = true;
  last_t_ = t_s;

  GuideOutput& out = out_;
  out.hand = hand;
  out.commanded = hand;
  out.force.setZero();
  out.torque.setZero();
  out.snapped = -1;
  out.nearest = -1;
  out.nearest_distance = 0;
  out.active_count = 0;
  out.fired_count = 0;
  out.active = nullptr;
  out.distance = nullptr;
  out.fired = nullptr;
  out.set = nullptr;
  if (!current_ || !current_->set) return out;
  Slot& slot = *current_;
  const FieldSet& set = *slot.set;
  out.set = &set;
  out.active = slot.active.data();
  out.distance = slot.distance.data();
  out.fired = slot.fired.data();

  const Conditions& cond = *conditions_;
  const Eigen::Vector3d p = hand.position;
  const Eigen::Matrix3d tool = hand.orientation.toRotationMatrix();
  const double ramp = options_.blend_time_s > 0 ? dt / options_.blend_time_s : 1.0;
  const double lever2 = options_.orientation_lever * options_.orientation_lever;
  const auto& fixtures = set.fixtures();
  int snap_candidate = -1;
  double snap_candidate_d = 0;
  for (std::size_t i = 0; i < fixtures.size(); ++i) {
    const GuideFixture& f = fixtures[i];
    State& st = slot.state[i];
    const bool tool_ok = f.tool < 0 || f.tool == cond.tool;
    const bool context_ok = f.context.empty() || cond.Holds(f.context) != f.context_negated;
    st.level =
        tool_ok && context_ok ? std::min(1.0, st.level + ramp) : std::max(0.0, st.level - ramp);
    // The clue follows a C1 smoothstep of the ramp: its rate of change starts and ends
    // at zero, so that a condition changing never kinks the force either.
    const double level = st.level * st.level * (3 - 2 * st.level);
    const Closest c = ClosestOn(f.feature, p);
    slot.distance[i] = c.distance;
    const double ta = f.activation_distance;
    const bool surface = IsSurface(f);
    if (f.mode == Mode::kCommand && !st.armed) {
      const bool away = surface ? (!c.over || c.height > options_.rearm_fraction * f.travel)
                                : c.distance > options_.release_factor * f.snap_distance;
      if (away || st.level <= 0 || c.distance >= ta) st.armed = true;
    }
    if (st.level <= 0 || c.distance >= ta) continue;
    slot.active[out.active_count++] = static_cast<int>(i);
    if (out.nearest < 0 || c.distance < out.nearest_distance) {
      out.nearest = static_cast<int>(i);
      out.nearest_distance = c.distance;
    }
    const double w = Weight(c.distance, f.k1, f.k2);
    const double blend = BlendOut(c.distance, (1 - options_.blend_fraction) * ta, ta);
    const Eigen::Vector3d pull = level * blend * w * f.k * (c.point - p);
    switch (f.mode) {
      case Mode::kAttractive: {
        out.force += pull;
        if (f.pairing == Pairing::kSurfaceSurface || f.pairing == Pairing::kClosestSurfaceSurface) {
          const Eigen::Vector3d n =
              f.feature.shape == Feature::Shape::kRectangle ? f.feature.rotation.col(2) : c.normal;
          out.torque += level * blend * w * f.k * lever2 * FaceAlignmentTorque(tool, n);
        } else if (f.pairing == Pairing::kPointPath && c.piece >= 0 &&
                   f.feature.pieces[static_cast<std::size_t>(c.piece)].arc) {
          // On an arc the Path kind constrains the whole frame, not only the point.
          const Eigen::Matrix3d target =
              ArcFrame(f.feature.pieces[static_cast<std::size_t>(c.piece)], c.point);
          out.torque += level * blend * w * f.k * lever2 * OrientationTorque(tool, target);
        }
        if (f.snap_distance > 0 && st.level >= 1 && c.distance < f.snap_distance &&
            (snap_candidate < 0 || c.distance < snap_candidate_d)) {
          snap_candidate = static_cast<int>(i);
          snap_candidate_d = c.distance;
        }
        break;
      }
      case Mode::kRepulsive: {
        // Zero at the activation distance (so it comes in without a jump), growing
        // towards the feature.
        // A plane without volume is a one-sided wall: it always pushes along its
        // normal, by the distance to its extent, so that nothing jumps at its rim.
        if (f.feature.shape == Feature::Shape::kBox && f.feature.half.z() > 0) {
          out.force += level * f.k * (ta - c.height) * c.normal;
        } else if (surface) {
          out.force += level * f.k * (ta - c.distance) * f.feature.rotation.col(2);
        } else {
          out.force += level * f.k * (ta - c.distance) * c.normal;
        }
        break;
      }
      case Mode::kCommand: {
        if (surface && c.over && c.height < 0) {
          // Pressed: the button's spring, then the detent's wall below its travel.
          const double depth = -c.height;
          const Eigen::Vector3d n = f.feature.shape == Feature::Shape::kRectangle
                                        ? Eigen::Vector3d(f.feature.rotation.col(2))
                                        : c.normal;
          double push = f.k * depth;
          if (depth > f.travel) push += 10 * f.k * (depth - f.travel);
          out.force += level * push * n;
          if (st.armed && st.level >= 1) {
            st.armed = false;
            slot.fired[out.fired_count++] = CommandFired{static_cast<int>(i), t_s};
          }
        } else {
          out.force += pull;  // guides the tool onto the button
          if (!surface && st.armed && st.level >= 1 && c.distance < f.snap_distance) {
            st.armed = false;
            slot.fired[out.fired_count++] = CommandFired{static_cast<int>(i), t_s};
          }
        }
        break;
      }
    }
  }

  // Snapping: engage on a resting hand near a fully active feature, release once
  // the hand has moved deliberately away.
  if (slot.snapped >= 0) {
    const auto s = static_cast<std::size_t>(slot.snapped);
    const GuideFixture& f = fixtures[s];
    if (slot.state[s].level < 1 || slot.distance[s] > options_.release_factor * f.snap_distance) {
      slot.snapped = -1;
    }
  }
  if (slot.snapped < 0 && snap_candidate >= 0 && hand_speed < options_.rest_speed) {
    slot.snapped = snap_candidate;
  }
  if (slot.snapped >= 0) {
    const GuideFixture& f = fixtures[static_cast<std::size_t>(slot.snapped)];
    const Closest c = ClosestOn(f.feature, p);
    out.snapped = slot.snapped;
    out.commanded.position = c.point;
    if (f.pairing == Pairing::kSurfaceSurface || f.pairing == Pairing::kClosestSurfaceSurface) {
      const Eigen::Vector3d n =
          f.feature.shape == Feature::Shape::kRectangle ? f.feature.rotation.col(2) : c.normal;
      if (n.squaredNorm() > 0) {
        out.commanded.orientation = Eigen::Quaterniond(AlignNearestAxis(tool, n)).normalized();
      }
    } else if (f.pairing == Pairing::kPointPath && c.piece >= 0 &&
               f.feature.pieces[static_cast<std::size_t>(c.piece)].arc) {
      out.commanded.orientation =
          Eigen::Quaterniond(ArcFrame(f.feature.pieces[static_cast<std::size_t>(c.piece)], c.point))
              .normalized();
    }
  }
  return out;
}

}  // namespace jig::guidance
