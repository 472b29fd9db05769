// The picture commands of the client: a scene picture of a plan, or of one fixture in its
// surroundings. The client gathers the voxels, fixtures and robot configurations; jig::pictures
// draws them.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/frames.h>
#include <jig/core/text.h>
#include <jig/pictures/scene.h>
#include <jig/world/scene.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <stdexcept>

#include "robot_configuration.h"

namespace jig::client {
namespace {

using Eigen::Vector3d;
using pictures::FixtureGlyph;
using pictures::GlyphShape;

constexpr const char* kTip = "gripper_tcp";  // the link whose path a plan picture draws
constexpr double kSurroundings = 0.5;        // m: the least half-size of a fixture's picture
constexpr int kPathSteps = 10;  // gripper positions drawn from one waypoint to the next

bool EndsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Refuses a picture name before any work is done (DrawScene would, after it).
void CheckPicturePath(const std::string& path) {
  if (!EndsWith(path, ".png") && !EndsWith(path, ".svg")) {
    throw std::invalid_argument(path + ": the picture must be .png or .svg");
  }
}

std::vector<pictures::Voxel> Voxels(const std::optional<world::WorldMap>& map) {
  std::vector<pictures::Voxel> voxels;
  if (!map || map->octree.empty()) return voxels;
  const auto tree = world::DecodeOctree(map->octree);
  for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
    if (!tree->isNodeOccupied(*it)) continue;
    voxels.push_back({Vector3d(it.getX(), it.getY(), it.getZ()), it.getSize()});
  }
  return voxels;
}

// The robot's configuration and base as the executor last published them.
struct RobotAt {
  Eigen::VectorXd q;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  bool known = false;
};

RobotAt CurrentRobot(const dds::ExecutorClient* executor, const robot::RobotModel& model) {
  RobotAt at;
  at.q = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
  const dds::RobotStateView r = executor ? executor->state() : dds::RobotStateView{};
  const std::optional<Eigen::VectorXd> q = ConfigurationOf(r, model);
  if (!q) return at;
  at.q = *q;
  at.base = r.base().ToIsometry();
  at.known = true;
  return at;
}

// A waypoint as a configuration of `model`, by the plan's variable names when it has them.
Eigen::VectorXd Configuration(const plan::PlanResult& plan, const Eigen::VectorXd& waypoint,
                              const robot::RobotModel& model) {
  if (plan.variable_names.empty() || plan.variable_names.size() != std::size_t(waypoint.size())) {
    if (waypoint.size() != model.num_variables()) {
      throw std::invalid_argument(fmt::format(
          "plan {} has waypoints of {} joints, the robot model '{}' has {} (jig --robot URDF)",
          plan.id, waypoint.size(), model.name(), model.num_variables()));
    }
    return waypoint;
  }
  Eigen::VectorXd q = model.Clamp(Eigen::VectorXd::Zero(model.num_variables()));
  for (std::size_t i = 0; i < plan.variable_names.size(); ++i) {
    const int v = model.VariableIndex(plan.variable_names[i]);
    if (v < 0) {
      throw std::invalid_argument("plan " + plan.id + " moves joint '" + plan.variable_names[i] +
                                  "', which robot '" + model.name() +
                                  "' does not have (jig --robot URDF)");
    }
    q[v] = waypoint[static_cast<Eigen::Index>(i)];
  }
  return q;
}

pictures::RobotDrawing Bones(const robot::RobotModel& model, const Eigen::VectorXd& q,
                             const Eigen::Isometry3d& base, pictures::RobotPhase phase) {
  const auto poses = model.LinkPoses(q, base);
  pictures::RobotDrawing drawing{phase, {}};
  for (std::size_t link = 0; link < model.links().size(); ++link) {
    const int joint = model.links()[link].parent_joint;
    if (joint < 0) continue;
    const Vector3d from = poses[model.joints()[joint].parent_link].translation();
    const Vector3d to = poses[link].translation();
    if ((to - from).norm() > 1e-6) drawing.bones.emplace_back(from, to);
  }
  return drawing;
}

// A fixture as a glyph, by what its kind says it is: a turning axis, something graspable
// (a cylinder), a solid (a box), a path of points, a line, or else a point.
FixtureGlyph Glyph(const core::Fixture& f, const core::FixtureMap& all,
                   const core::LinkPoseProvider& links) {
  const core::FixtureKind& kind = core::KindRegistry::Builtin().Get(f.kind);
  const core::Pose world = core::ResolveInWorld(f.name, all, links);
  FixtureGlyph g;
  g.name = f.name;
  g.pose = world.ToIsometry();
  const auto param = [&f](const std::string& name) -> const core::ParamValue* {
    auto it = f.params.find(name);
    return it == f.params.end() ? nullptr : &it->second;
  };
  if (kind.turns_subject()) {
    core::ConstraintContext context;
    context.fixture_in_world = world;
    context.fixtures = &all;
    context.fixture_in_world_of = [&all, &links](const std::string& n) {
      return core::ResolveInWorld(n, all, links);
    };
    for (const core::Constraint& c : kind.Constraints(f, context)) {
      if (!c.usable_along) continue;
      // The region turns about its z; its offset is where the subject is at angle 0.
      g.shape = GlyphShape::kAxis;
      g.pose = c.tsr.origin.ToIsometry();
      Vector3d radial = c.tsr.offset.ToIsometry().translation();
      radial.z() = 0;
      g.radius = std::max(radial.norm(), 0.05);
      g.length = std::max(2 * g.radius, 0.2);
      if (radial.norm() > 1e-6) {
        const double a = std::atan2(radial.y(), radial.x());
        g.pose = g.pose * Eigen::AngleAxisd(a, Vector3d::UnitZ());
      }
      g.turn_rad = c.tsr.bounds(5, 1) > 0 ? c.tsr.bounds(5, 1) : c.tsr.bounds(5, 0);
      return g;
    }
  }
  const Vector3d extent = kind.Extent(f);
  if (kind.graspable() && extent.x() > 0) {
    g.shape = GlyphShape::kCylinder;
    g.radius = extent.x() / 2;
    g.length = extent.z();
  } else if (kind.solid() || extent.squaredNorm() > 0) {
    g.shape = GlyphShape::kBox;
    g.extent = extent;
  } else if (const auto* points = param("points");
             points && std::holds_alternative<core::Points>(*points)) {
    g.shape = GlyphShape::kPath;
    for (const Vector3d& p : std::get<core::Points>(*points)) g.points.push_back(g.pose * p);
    // A Path's arcs are drawn as arcs, not as chords between their points.
    if (const auto* arcs = param("arcs");
        arcs && std::holds_alternative<std::vector<double>>(*arcs)) {
      for (const double i : std::get<std::vector<double>>(*arcs)) {
        if (i >= 0) g.arcs.push_back(static_cast<std::size_t>(i));
      }
    }
    const auto* closed = param("closed");
    g.closed = closed && std::holds_alternative<double>(*closed) && std::get<double>(*closed) != 0;
  } else if (const auto* direction = param("direction"), *length = param("length");
             direction && length && std::holds_alternative<Vector3d>(*direction) &&
             std::holds_alternative<double>(*length)) {
    g.shape = GlyphShape::kPath;
    g.points = {g.pose.translation(),
                g.pose * (std::get<Vector3d>(*direction).normalized() * std::get<double>(*length))};
  }
  return g;
}

Json Xyz(const Vector3d& p) { return Json::array({p.x(), p.y(), p.z()}); }

// Where the picture's views are: with this region a SceneLayout projects as the picture did.
Json Frame(const pictures::SceneModel& scene) {
  const pictures::SceneLayout layout(scene);
  return {{"region_min", Xyz(layout.region().min())},
          {"region_max", Xyz(layout.region().max())},
          {"px_per_m", layout.scale()},
          {"width", layout.width()},
          {"height", layout.height()}};
}

}  // namespace

core::LinkPoseProvider Client::PictureLinks() const {
  return [this](const std::string& link) -> std::optional<core::Pose> {
    if (model_ == nullptr) return std::nullopt;
    const int index = model_->LinkIndex(link);
    if (index < 0) return std::nullopt;
    const RobotAt at = CurrentRobot(executor_, *model_);
    return core::Pose::FromIsometry(model_->LinkPose(at.q, index, at.base));
  };
}

bool Client::PlanRender(Call& call) {
  const CommandLine& cmd = call.options();
  if (cmd.positional.size() != 4 || !cmd.options.empty()) {
    throw std::invalid_argument("usage: " + UsageOf(call.name));
  }
  const std::string id = cmd.positional[2], path = cmd.positional[3];
  CheckPicturePath(path);
  const auto plan = plans_->Get(id);
  if (!plan) throw std::invalid_argument("no plan named '" + id + "' (see `plans`)");
  if (model_ == nullptr) {
    throw std::runtime_error("plan render needs the robot model (jig --robot URDF)");
  }
  const std::optional<world::WorldMap> map = world_map_ ? world_map_() : std::nullopt;
  pictures::SceneModel scene;
  scene.title = fmt::format("plan {} by {}: {}, {} segments", plan->id, plan->operator_name,
                            plan::StatusName(plan->status), plan->segments.size());
  scene.voxels = Voxels(map);
  const RobotAt robot = CurrentRobot(executor_, *model_);
  const core::LinkPoseProvider links = PictureLinks();
  const core::FixtureMap all = [this] {
    core::FixtureMap fixtures;
    session_.Read([&fixtures](const core::FixtureStore& s) { fixtures = s.all(); });
    return fixtures;
  }();
  Json unresolved = Json::array();
  for (const auto& [name, f] : all) {
    if (f.deleted) continue;
    try {
      scene.fixtures.push_back(Glyph(f, all, links));
    } catch (const std::invalid_argument& e) {
      unresolved.push_back({{"name", name}, {"reason", e.what()}});
    }
  }
  // The gripper's tool frame where the robot has one, else its last link.
  const int tip_link = model_->LinkIndex(kTip) >= 0 ? model_->LinkIndex(kTip)
                                                    : static_cast<int>(model_->links().size()) - 1;
  std::optional<Eigen::VectorXd> last;
  for (const plan::Segment& seg : plan->segments) {
    if (seg.waypoints.empty()) continue;
    const Eigen::VectorXd first = Configuration(*plan, seg.waypoints.front(), *model_);
    const Eigen::VectorXd final = Configuration(*plan, seg.waypoints.back(), *model_);
    // A segment usually starts where the one before it ended: that robot is drawn once.
    if (!last || (*last - first).norm() > 1e-9) {
      scene.robots.push_back(
          Bones(*model_, first, robot.base, pictures::RobotPhase::kSegmentStart));
    }
    scene.robots.push_back(Bones(*model_, final, robot.base, pictures::RobotPhase::kSegmentEnd));
    last = final;
    // The robot moves between waypoints in joint space: the gripper's path between two is a
    // curve, drawn through kPathSteps configurations on the way.
    Eigen::VectorXd previous = first;
    scene.gripper_path.push_back(model_->LinkPose(first, tip_link, robot.base).translation());
    for (std::size_t i = 1; i < seg.waypoints.size(); ++i) {
      const Eigen::VectorXd next = Configuration(*plan, seg.waypoints[i], *model_);
      for (int k = 1; k <= kPathSteps; ++k) {
        const Eigen::VectorXd q = previous + (next - previous) * (double(k) / kPathSteps);
        scene.gripper_path.push_back(model_->LinkPose(q, tip_link, robot.base).translation());
      }
      previous = next;
    }
  }
  const pictures::SceneCounts counts = pictures::DrawScene(scene, path);
  std::string human = fmt::format(
      "drew plan {} to {}: top and side views, {} voxels, {} fixtures, {} robot "
      "poses, {} gripper points",
      id, path, counts.voxels, counts.fixtures, counts.robots, counts.path_points);
  if (!map) human += "\n  no world map received yet (is jig-world running?): no voxels drawn";
  if (!robot.known) human += "\n  no robot state known: the robot's base is drawn at the origin";
  for (const auto& u : unresolved) {
    human += fmt::format("\n  fixture {} not drawn: {}", u["name"].get<std::string>(),
                         u["reason"].get<std::string>());
  }
  printer_.Result(
      call.name, true, human,
      {{"path", path},
       {"plan", id},
       {"status", plan::StatusName(plan->status)},
       {"segments", plan->segments.size()},
       {"views", {"top", "side"}},
       {"voxels", counts.voxels},
       {"fixtures", counts.fixtures},
       {"robots", counts.robots},
       {"gripper_points", counts.path_points},
       {"world", map ? Json(map->scene) : Json(nullptr)},
       {"robot_state", robot.known},
       {"gripper_end", scene.gripper_path.empty() ? Json(nullptr) : Xyz(scene.gripper_path.back())},
       {"unresolved", unresolved},
       {"layout", Frame(scene)}},
      "");
  return true;
}

bool Client::FixtureRender(Call& call) {
  const CommandLine& cmd = call.options();
  if (cmd.positional.size() != 4 || !cmd.options.empty()) {
    throw std::invalid_argument("usage: " + UsageOf(call.name));
  }
  const std::string name = cmd.positional[2], path = cmd.positional[3];
  CheckPicturePath(path);
  const auto fixture = session_.Get(name);
  if (!fixture) throw std::invalid_argument("no fixture named '" + name + "'");
  const core::FixtureMap all = [this] {
    core::FixtureMap fixtures;
    session_.Read([&fixtures](const core::FixtureStore& s) { fixtures = s.all(); });
    return fixtures;
  }();
  pictures::SceneModel scene;
  FixtureGlyph glyph;
  try {
    glyph = Glyph(*fixture, all, PictureLinks());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("fixture " + name + " cannot be drawn: " + e.what());
  }
  scene.title = fmt::format("{} ({}) r{} by {}", fixture->name, fixture->kind,
                            fixture->stamp.revision, fixture->stamp.author);
  // The surroundings: a cube about the fixture, at least kSurroundings each way.
  pictures::SceneModel alone;
  alone.fixtures = {glyph};
  const pictures::SceneLayout fit(alone);
  const Vector3d centre = glyph.pose.translation();
  const double half = std::max(kSurroundings, fit.region().sizes().maxCoeff());
  scene.region =
      Eigen::AlignedBox3d(centre - Vector3d::Constant(half), centre + Vector3d::Constant(half));
  const std::optional<world::WorldMap> map = world_map_ ? world_map_() : std::nullopt;
  scene.voxels = Voxels(map);
  scene.fixtures = {glyph};
  const pictures::SceneCounts counts = pictures::DrawScene(scene, path);
  std::string human =
      fmt::format("drew fixture {} to {}: top and side views, {} voxels within {} m", name, path,
                  counts.voxels, core::FormatFixed(half, 2));
  if (!map) human += "\n  no world map received yet (is jig-world running?): no voxels drawn";
  printer_.Result(call.name, true, human,
                  {{"path", path},
                   {"fixture", name},
                   {"kind", fixture->kind},
                   {"views", {"top", "side"}},
                   {"voxels", counts.voxels},
                   {"fixtures", counts.fixtures},
                   {"half_size_m", half},
                   {"world", map ? Json(map->scene) : Json(nullptr)},
                   {"layout", Frame(scene)}},
                  "");
  return true;
}

}  // namespace jig::client
