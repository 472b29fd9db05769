#include <jig/execution/simulator.h>
#include <jig/robot/kinematics.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

namespace jig::execution {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Default inertias (kg m^2) of chimp's seven arm joints, root first: the
// shoulder moves the whole arm, the wrist little more than the gripper.
const double kDefaultInertia[] = {1.2, 1.2, 0.6, 0.6, 0.25, 0.08, 0.08};

// The rotation by `angle` about the line through `center` along `axis`.
Eigen::Isometry3d RotationAbout(const Eigen::Vector3d& center, const Eigen::Vector3d& axis,
                                double angle) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  p.translation() = center - p.linear() * center;
  return p;
}

// A joint's motion at its angle: the turn about its axis, and along it for a thread.
Eigen::Isometry3d JointMotion(const ObjectJoint& j) {
  Eigen::Isometry3d m = RotationAbout(j.center, j.axis, j.angle);
  if (j.pitch != 0) m.translation() += j.axis * (j.pitch * j.angle / (2 * M_PI));
  return m;
}

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Pair ids for the static-friction anchors: objects by index, the rest below.
constexpr int kGround = -1;
int ObstacleId(int k) { return -10 - k; }

// The ground as a box: 1 m thick with its top at z = 0, wide enough to hold any
// body near (x, y), so FCL's box-box gives a resting board its four corners.
constexpr double kGroundHalfWidth = 50;

Eigen::Matrix3d BoxInertia(double mass, const Eigen::Vector3d& half) {
  const Eigen::Vector3d s = 4 * half.cwiseProduct(half);
  return (mass / 12) * Eigen::Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y()).asDiagonal();
}

bool IsFreeBody(const TaskObject& o) {
  return o.joints.empty() &&
         (o.type == TaskObject::Type::kDebris || o.type == TaskObject::Type::kDrill ||
          o.type == TaskObject::Type::kHose);
}

using Json = nlohmann::json;

// Isometries and vectors as plain arrays: doubles round-trip exactly through the JSON text.
Json ToJson(const Eigen::Isometry3d& p) {
  Json a = Json::array();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) a.push_back(p.matrix()(r, c));
  }
  return a;
}

Eigen::Isometry3d IsometryFrom(const Json& a) {
  if (!a.is_array() || a.size() != 12) throw std::invalid_argument("a pose needs 12 numbers");
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) p.matrix()(r, c) = a.at(r * 4 + c).get<double>();
  }
  return p;
}

Json ToJson(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Eigen::Vector3d VectorFrom(const Json& a) {
  if (!a.is_array() || a.size() != 3) throw std::invalid_argument("a point needs 3 numbers");
  return Eigen::Vector3d(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
}

}  // namespace

Eigen::Isometry3d TaskObject::Body(int k) const {
  if (joints.empty()) return body_pose;
  Eigen::Isometry3d b = TruePose();
  for (int i = 0; i < k && i < static_cast<int>(joints.size()); ++i) {
    b = b * JointMotion(joints[i]);
  }
  return b;
}

Eigen::Isometry3d TaskObject::HandleBody() const { return Body(static_cast<int>(joints.size())); }

SimulatedRobot::SimulatedRobot(const robot::RobotModel& model, SimulatorOptions options)
    : model_(&model), options_(std::move(options)) {
  tip_ = model.RequireLink(options_.tip_link);
  arm_ = model.ChainVariables(tip_);
  const int n = model.num_variables();
  for (int v = 0; v < n; ++v) {
    if (std::find(arm_.begin(), arm_.end(), v) == arm_.end()) fingers_.push_back(v);
  }
  const int na = static_cast<int>(arm_.size());
  if (!options_.inertia.empty() && static_cast<int>(options_.inertia.size()) != na) {
    throw std::invalid_argument("SimulatorOptions: inertia needs " + std::to_string(na) +
                                " values (got " + std::to_string(options_.inertia.size()) + ")");
  }
  if (!options_.damping.empty() && static_cast<int>(options_.damping.size()) != na) {
    throw std::invalid_argument("SimulatorOptions: damping needs " + std::to_string(na) +
                                " values (got " + std::to_string(options_.damping.size()) + ")");
  }
  inertia_ = Eigen::VectorXd::Constant(n, 0.5);
  damping_ = Eigen::VectorXd::Constant(n, 2.0);
  for (int i = 0; i < na; ++i) {
    if (!options_.inertia.empty()) {
      inertia_[arm_[i]] = options_.inertia[i];
    } else if (i < 7) {
      inertia_[arm_[i]] = kDefaultInertia[i];
    }
    if (!options_.damping.empty()) damping_[arm_[i]] = options_.damping[i];
  }
  lower_ = model.LowerLimits();
  upper_ = model.UpperLimits();
  vmax_ = model.VelocityLimits();
  effort_ = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < n; ++v) effort_[v] = model.joints()[model.VariableJoint(v)].effort;
  tau_cmd_ = Eigen::VectorXd::Zero(n);
  state_.q = model.Clamp(Eigen::VectorXd::Zero(n));
  state_.qd = Eigen::VectorXd::Zero(n);
  // The links that touch task objects; links this robot lacks are skipped.
  for (const std::string& name : options_.contact.robot_links) {
    const int link = model.LinkIndex(name);
    if (link < 0) continue;
    for (const robot::CollisionShape& shape : model.links()[link].collision) {
      robot_shapes_.push_back({link, shape, shape.origin.ToIsometry()});
    }
  }
  for (const std::string& name : options_.contact.base_links) {
    const int link = model.LinkIndex(name);
    if (link < 0) continue;
    for (const robot::CollisionShape& shape : model.links()[link].collision) {
      base_shapes_.push_back({link, shape, shape.origin.ToIsometry()});
    }
  }
  UpdateKinematics();
}

void SimulatedRobot::LoadScene(const world::Scene& scene) {
  for (const world::SceneObject& o : scene.objects) {
    if (o.type == "box" || o.type == "wall") {
      obstacles_.push_back({o.pose.ToIsometry(), BoxShape(o.Vector("size"))});
    }
    TaskObject t;
    t.name = o.name;
    t.nominal = o.pose.ToIsometry();
    if (o.type == "valve") {
      t.type = TaskObject::Type::kValve;
      ObjectJoint j;
      j.name = "stem";
      j.inertia = 0.05;
      j.coulomb = o.Number("friction_coulomb");
      j.viscous = o.Number("friction_viscous");
      if (o.Has("stops")) {
        j.lower = o.Numbers("stops")[0];
        j.upper = o.Numbers("stops")[1];
      }
      t.joints.push_back(j);
      t.grip_half_width = o.Number("handle_radius");
      if (o.Text("kind") == "lever") {
        t.handles.push_back(
            {Eigen::Vector3d::Zero(), Eigen::Vector3d(o.Number("handle_length"), 0, 0)});
      } else {
        t.wheel_radius = o.Number("radius");
      }
    } else if (o.type == "door") {
      t.type = TaskObject::Type::kDoor;
      const Eigen::Vector3d size = o.Vector("size");
      const double th = size.x(), w = size.y();
      t.half_size = size / 2;  // the panel (contact)
      const double latch_side = o.Text("hinge") == "left" ? 1.0 : -1.0;
      const bool pull = o.Text("opens") == "pull";
      ObjectJoint hinge;
      hinge.name = "hinge";
      hinge.center = Eigen::Vector3d(0, -latch_side * w / 2, 0);
      // Positive angles open the door towards +x (pull) or -x (push).
      hinge.axis = Eigen::Vector3d(0, 0, pull ? -latch_side : latch_side);
      const double mass = 25;  // kg: a hollow-core panel
      hinge.inertia = mass * w * w / 3;
      // A door closer's damping (a spring door closes in seconds, not at once).
      hinge.viscous = o.Number("damping");
      hinge.coulomb = 0.5;
      hinge.spring = o.Number("spring");
      hinge.lower = 0;
      hinge.upper = 110 * kDeg;
      const double inset = std::min(0.07, w / 4);
      const double y = latch_side * (w / 2 - inset);
      const double z = o.Number("handle_height");
      ObjectJoint handle;
      handle.name = "handle";
      handle.center = Eigen::Vector3d(0, y, z);
      handle.axis = Eigen::Vector3d(latch_side, 0, 0);  // turns the lever down
      handle.inertia = 0.005;
      handle.viscous = 0.05;
      handle.coulomb = 0.1;
      handle.spring = 2;  // the lever's return spring
      t.latch_turn = o.Number("latch_turn");
      handle.lower = 0;
      handle.upper = t.latch_turn + 10 * kDeg;
      t.latched = true;
      t.joints = {hinge, handle};
      const double length = o.Number("handle_length");
      for (double face : {1.0, -1.0}) {
        const Eigen::Vector3d grip(face * (th / 2 + 0.06), y, z);
        t.handles.push_back({grip, grip - Eigen::Vector3d(0, latch_side * length, 0)});
      }
      t.grip_half_width = o.Number("handle_radius");
    } else if (o.type == "debris" || o.type == "drill") {
      t.type = o.type == "debris" ? TaskObject::Type::kDebris : TaskObject::Type::kDrill;
      const Eigen::Vector3d size = o.Vector("size");
      t.half_size = size / 2;
      t.mass = o.Number("mass");
      t.body_pose = t.nominal;
      t.supported = true;
      if (o.type == "drill") {
        const double hl = o.Number("handle_length");
        const Eigen::Vector3d top(-size.x() / 4, 0, -size.z() / 2);
        t.handles.push_back({top, top - Eigen::Vector3d(0, 0, hl)});
        t.grip_half_width = o.Number("handle_radius");
        t.bit_length = o.Number("bit_length");  // >= 0, checked by the scene
        t.bit_tip = Eigen::Vector3d(size.x() / 2 + t.bit_length, 0, 0);
      } else {
        t.grip_half_width = std::min(0.05, std::min(t.half_size.x(), t.half_size.y()));
      }
    } else if (o.type == "hose") {
      t.type = TaskObject::Type::kHose;
      const double c = o.Number("coupling_length") / 2;
      const double rc = o.Number("coupling_radius");
      t.coupling_half_length = c;
      // Contact: the coupling (the hose behind it is not a body here).
      t.half_size = Eigen::Vector3d(rc, rc, c);
      t.mass = o.Number("mass");
      t.body_pose = t.nominal;
      t.supported = true;
      // Graspable: the nozzle (the hose's end behind the coupling) and the coupling's rim.
      t.handles.push_back(
          {Eigen::Vector3d(0, 0, -c), Eigen::Vector3d(0, 0, -c - o.Number("nozzle_length"))});
      t.wheel_radius = rc;
      t.grip_half_width = o.Number("radius");
      ObjectJoint& th = t.thread;
      th.name = "thread";
      th.inertia = 0.01;
      th.coulomb = o.Number("friction_coulomb");
      th.viscous = o.Number("friction_viscous");
      th.pitch = o.Number("pitch");
      th.lower = 0;
      th.upper = 2 * M_PI * o.Number("thread_length") / th.pitch;
    } else if (o.type == "wye") {
      t.type = TaskObject::Type::kWye;
      t.body_pose = t.nominal;
      t.supported = true;
      t.seat_tolerance = o.Number("seat_tolerance");
      t.seat_angle = o.Number("seat_angle");
    } else if (o.type == "wall" && o.Has("cut")) {
      t.type = TaskObject::Type::kWall;
      t.half_size = o.Vector("size") / 2;
      t.body_pose = t.nominal;
      // In the wall's frame (the scene checked it has >= 3 points).
      t.cut = o.PointList("cut");
    } else {
      continue;
    }
    objects_.push_back(std::move(t));
  }
  UpdateKinematics();
}

const TaskObject* SimulatedRobot::FindObject(const std::string& name) const {
  for (const TaskObject& o : objects_) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

void SimulatedRobot::SetModelError(const std::string& object, const Eigen::Isometry3d& delta) {
  for (TaskObject& o : objects_) {
    if (o.name != object) continue;
    o.error = delta;
    if (o.joints.empty()) o.body_pose = o.nominal * delta;
    UpdateKinematics();
    return;
  }
  throw std::invalid_argument("no task object named '" + object + "'");
}

double SimulatedRobot::ObjectAngle(const std::string& object, int joint) const {
  const TaskObject* o = FindObject(object);
  if (o == nullptr) throw std::invalid_argument("no task object named '" + object + "'");
  if (joint < 0 || joint >= static_cast<int>(o->joints.size())) {
    throw std::invalid_argument("task object '" + object + "' has no joint " +
                                std::to_string(joint));
  }
  return o->joints[joint].angle;
}

void SimulatedRobot::SetConfiguration(const Eigen::VectorXd& q) {
  if (q.size() != model_->num_variables()) {
    throw std::invalid_argument("SetConfiguration: expected " +
                                std::to_string(model_->num_variables()) + " values (got " +
                                std::to_string(q.size()) + ")");
  }
  state_.q = model_->Clamp(q);
  state_.qd.setZero();
  UpdateKinematics();
}

std::string SimulatedRobot::SaveState() const {
  Json j;
  j["time"] = state_.time;
  j["q"] = std::vector<double>(state_.q.data(), state_.q.data() + state_.q.size());
  j["base"] = ToJson(state_.base.ToIsometry());
  j["gripper_closed"] = gripper_closed_;
  j["finger_stop"] = finger_stop_;
  j["grasped"] = grasped();
  j["grasp_offset"] = ToJson(grasp_offset_);
  Json objects = Json::array();
  for (const TaskObject& o : objects_) {
    Json obj;
    obj["name"] = o.name;
    Json angles = Json::array();
    for (const ObjectJoint& joint : o.joints) angles.push_back(joint.angle);
    obj["angles"] = angles;
    obj["latched"] = o.latched;
    obj["error"] = ToJson(o.error);
    obj["body_pose"] = ToJson(o.body_pose);
    obj["supported"] = o.supported;
    if (o.type == TaskObject::Type::kHose) {
      obj["seated_on"] = o.seated_on;
      obj["nominal"] = ToJson(o.nominal);
    }
    Json trace = Json::array();
    for (const Eigen::Vector3d& point : o.trace) trace.push_back(ToJson(point));
    obj["trace"] = trace;
    objects.push_back(obj);
  }
  j["objects"] = objects;
  return j.dump();
}

void SimulatedRobot::RestoreState(const std::string& text) {
  // Into a copy first, so that a state that does not fit changes nothing.
  SimulatedRobot restored(*this);
  try {
    const Json j = Json::parse(text);
    const auto q = j.at("q").get<std::vector<double>>();
    if (static_cast<int>(q.size()) != model_->num_variables()) {
      throw std::invalid_argument(std::to_string(q.size()) + " joint values for a robot of " +
                                  std::to_string(model_->num_variables()));
    }
    restored.state_.time = j.at("time").get<double>();
    restored.state_.q =
        Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    restored.state_.qd.setZero();
    restored.state_.base = core::Pose::FromIsometry(IsometryFrom(j.at("base")));
    restored.gripper_closed_ = j.at("gripper_closed").get<bool>();
    restored.state_.gripper_closed = restored.gripper_closed_;
    restored.finger_stop_ = j.at("finger_stop").get<double>();
    restored.grasp_offset_ = IsometryFrom(j.at("grasp_offset"));
    const Json& objects = j.at("objects");
    if (!objects.is_array() || objects.size() != restored.objects_.size()) {
      throw std::invalid_argument(std::to_string(objects.size()) + " task objects for a scene of " +
                                  std::to_string(restored.objects_.size()));
    }
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Json& obj = objects[i];
      TaskObject& o = restored.objects_[i];
      const std::string name = obj.at("name").get<std::string>();
      if (name != o.name) {
        throw std::invalid_argument("task object '" + name + "' where the scene has '" + o.name +
                                    "'");
      }
      if (o.type == TaskObject::Type::kHose) {
        // A seated hose end turns on its thread about the seat it was put on.
        o.seated_on = obj.at("seated_on").get<std::string>();
        o.joints.clear();
        if (!o.seated_on.empty()) {
          o.joints = {o.thread};
          o.nominal = IsometryFrom(obj.at("nominal"));
        }
      }
      const auto angles = obj.at("angles").get<std::vector<double>>();
      if (angles.size() != o.joints.size()) {
        throw std::invalid_argument(std::to_string(angles.size()) + " joint angles for '" + name +
                                    "', which has " + std::to_string(o.joints.size()));
      }
      for (std::size_t k = 0; k < angles.size(); ++k) {
        o.joints[k].angle = angles[k];
        o.joints[k].velocity = 0;
      }
      o.latched = obj.at("latched").get<bool>();
      o.error = IsometryFrom(obj.at("error"));
      o.body_pose = IsometryFrom(obj.at("body_pose"));
      o.supported = obj.at("supported").get<bool>();
      // Restored at rest, as the robot is.
      o.velocity.setZero();
      o.angular_velocity.setZero();
      o.trace.clear();
      for (const Json& point : obj.at("trace")) o.trace.push_back(VectorFrom(point));
    }
    const std::string grasped = j.at("grasped").get<std::string>();
    restored.grasped_ = -1;
    for (std::size_t i = 0; i < restored.objects_.size() && !grasped.empty(); ++i) {
      if (restored.objects_[i].name == grasped) restored.grasped_ = static_cast<int>(i);
    }
    if (!grasped.empty() && restored.grasped_ < 0) {
      throw std::invalid_argument("it holds '" + grasped + "', which the scene does not have");
    }
  } catch (const Json::exception& e) {
    throw std::invalid_argument(std::string("simulator state: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("simulator state: ") + e.what());
  }
  restored.state_.holding = restored.grasped_ >= 0;
  // Static friction starts afresh from the restored poses.
  restored.anchors_.clear();
  restored.just_released_ = -1;
  restored.tau_cmd_.setZero();
  restored.base_velocity_.setZero();
  restored.brakes_ = false;
  restored.state_.brakes = false;
  restored.UpdateKinematics();
  *this = std::move(restored);
}

void SimulatedRobot::SetBase(const core::Pose& base) {
  state_.base = base;
  base_velocity_.setZero();
  UpdateKinematics();
}

void SimulatedRobot::SendTorques(const Eigen::VectorXd& tau) {
  if (tau.size() != tau_cmd_.size()) {
    throw std::invalid_argument("SendTorques: expected " + std::to_string(tau_cmd_.size()) +
                                " values (got " + std::to_string(tau.size()) + ")");
  }
  tau_cmd_ = tau;
}

void SimulatedRobot::SetGripper(bool closed) {
  if (closed == gripper_closed_) return;
  gripper_closed_ = closed;
  state_.gripper_closed = closed;
  if (!closed && grasped_ >= 0) {
    TaskObject& o = objects_[grasped_];
    if (IsFreeBody(o)) {
      // It leaves the hand moving as the hand did.
      o.velocity = RobotVelocityAt(o.body_pose.translation());
      o.angular_velocity = (jacobian_ * state_.qd).tail<3>() +
                           Eigen::Vector3d(0, 0, brakes_ ? 0 : base_velocity_.z());
      // The fingers were around it: no contact between them until they are apart.
      just_released_ = grasped_;
    }
    grasped_ = -1;
  }
  state_.holding = grasped_ >= 0;
}

void SimulatedRobot::SetBaseVelocity(const Eigen::Vector3d& velocity) {
  base_velocity_ = velocity;
  const double speed = velocity.head<2>().norm();
  if (speed > options_.max_base_speed) base_velocity_.head<2>() *= options_.max_base_speed / speed;
  base_velocity_.z() = std::clamp(velocity.z(), -options_.max_base_turn, options_.max_base_turn);
}

void SimulatedRobot::SetBrakes(bool engaged) {
  brakes_ = engaged;
  state_.brakes = engaged;
  if (engaged) {
    state_.qd.setZero();
    base_velocity_.setZero();
  }
}

std::unique_ptr<RobotInterface> SimulatedRobot::CloneRobotOnly() const {
  auto copy = std::make_unique<SimulatedRobot>(*this);
  copy->objects_.clear();
  copy->grasped_ = -1;
  copy->grasp_offset_ = Eigen::Isometry3d::Identity();
  copy->state_.holding = false;
  copy->obstacles_.clear();
  copy->anchors_.clear();
  copy->loads_.clear();
  copy->hinge_loads_.clear();
  copy->coupling_.setZero();
  copy->contact_wrench_.setZero();
  copy->contact_points_ = 0;
  copy->just_released_ = -1;
  copy->UpdateKinematics();
  return copy;
}

std::string SimulatedRobot::grasped() const {
  return grasped_ >= 0 ? objects_[grasped_].name : std::string();
}

int SimulatedRobot::NearestGraspable(double* distance) const {
  const Eigen::Vector3d p = state_.tcp.position;
  int best = -1;
  double best_d = options_.grasp_distance;
  for (int i = 0; i < static_cast<int>(objects_.size()); ++i) {
    const TaskObject& o = objects_[i];
    const Eigen::Vector3d local = o.HandleBody().inverse() * p;
    double d = 1e9;
    for (const auto& h : o.handles) d = std::min(d, DistanceToSegment(local, h.first, h.second));
    if (o.wheel_radius > 0) {
      d = std::min(d, std::hypot(local.head<2>().norm() - o.wheel_radius, local.z()));
    }
    if (o.type == TaskObject::Type::kDebris) {
      d = std::min(d, (local.cwiseAbs() - o.half_size).cwiseMax(0.0).norm());
    }
    if (d <= best_d) {
      best_d = d;
      best = i;
    }
  }
  if (distance != nullptr) *distance = best_d;
  return best;
}

void SimulatedRobot::Grasp(int object) {
  grasped_ = object;
  objects_[object].supported = false;
  objects_[object].velocity.setZero();
  objects_[object].angular_velocity.setZero();
  grasp_offset_ = objects_[object].HandleBody().inverse() * state_.tcp.ToIsometry();
  state_.holding = true;
}

void SimulatedRobot::UpdateKinematics() {
  const Eigen::Isometry3d base = state_.base.ToIsometry();
  state_.tcp = core::Pose::FromIsometry(model_->LinkPose(state_.q, tip_, base));
  jacobian_ = model_->Jacobian(state_.q, tip_, base);
  // The coupling wrench on the tcp (and the contacts' from the last step).
  Wrench w;
  if (grasped_ >= 0) {
    const TaskObject& o = objects_[grasped_];
    if (!o.joints.empty()) {
      const Eigen::Isometry3d h = o.HandleBody() * grasp_offset_;
      // Velocity of the handle frame: the sum over the object's joints.
      Eigen::Vector3d v_h = Eigen::Vector3d::Zero(), w_h = Eigen::Vector3d::Zero();
      for (int k = 0; k < static_cast<int>(o.joints.size()); ++k) {
        const Eigen::Isometry3d body = o.Body(k);
        const Eigen::Vector3d axis = body.linear() * o.joints[k].axis;
        const Eigen::Vector3d center = body * o.joints[k].center;
        w_h += o.joints[k].velocity * axis;
        v_h += o.joints[k].velocity *
               (axis.cross(h.translation() - center) + o.joints[k].pitch / (2 * M_PI) * axis);
      }
      const Eigen::Matrix<double, 6, 1> twist = jacobian_ * state_.qd;
      // The coupling spring: the pose error from the tcp to the handle frame.
      const robot::Vector6d e = robot::PoseError(h, state_.tcp.ToIsometry());
      w.force = options_.coupling_stiffness * e.head<3>() +
                options_.coupling_damping * (v_h - twist.head<3>());
      w.torque = options_.coupling_angular_stiffness * e.tail<3>() +
                 options_.coupling_angular_damping * (w_h - twist.tail<3>());
    } else {
      // A carried body: its weight at its centre.
      w.force = Eigen::Vector3d(0, 0, -o.mass * options_.gravity);
      w.torque = (o.body_pose.translation() - state_.tcp.position).cross(w.force);
    }
  }
  coupling_ << w.force, w.torque;
  w.force += contact_wrench_.head<3>();
  w.torque += contact_wrench_.tail<3>();
  state_.wrist = w;
}

void SimulatedRobot::StepObjects(const Eigen::Matrix<double, 6, 1>& on_object) {
  const double dt = options_.dt;
  for (int i = 0; i < static_cast<int>(objects_.size()); ++i) {
    TaskObject& o = objects_[i];
    if (o.type == TaskObject::Type::kWall) continue;
    if (o.joints.empty()) {
      if (i == grasped_) {
        o.body_pose = state_.tcp.ToIsometry() * grasp_offset_.inverse();
      } else if (!o.supported) {
        StepFreeBody(o, i < static_cast<int>(loads_.size()) ? loads_[i]
                                                            : Eigen::Matrix<double, 6, 1>::Zero());
      }
      continue;
    }
    // Torques of the coupling about each true joint axis, computed before any joint moves.
    std::vector<double> coupling(o.joints.size(), 0.0);
    if (i == grasped_) {
      const Eigen::Isometry3d h = o.HandleBody() * grasp_offset_;
      for (int k = 0; k < static_cast<int>(o.joints.size()); ++k) {
        const Eigen::Isometry3d body = o.Body(k);
        const Eigen::Vector3d axis = body.linear() * o.joints[k].axis;
        const Eigen::Vector3d center = body * o.joints[k].center;
        // A thread's pitch turns a push along its axis into a torque about it too.
        coupling[k] =
            axis.dot((h.translation() - center).cross(on_object.head<3>()) + on_object.tail<3>() +
                     o.joints[k].pitch / (2 * M_PI) * on_object.head<3>());
      }
    }
    for (int k = 0; k < static_cast<int>(o.joints.size()); ++k) {
      ObjectJoint& j = o.joints[k];
      const bool door_hinge = o.type == TaskObject::Type::kDoor && k == 0;
      if (door_hinge && o.latched) {
        j.angle = 0;
        j.velocity = 0;
        continue;
      }
      const double contact =
          k == 0 && i < static_cast<int>(hinge_loads_.size()) ? hinge_loads_[i] : 0.0;
      const double tau =
          coupling[k] + contact + j.external - j.spring * j.angle - j.viscous * j.velocity;
      double v = j.velocity + dt * tau / j.inertia;
      const double stiction = j.coulomb * dt / j.inertia;
      if (std::abs(v) <= stiction) {
        v = 0;
      } else {
        v -= std::copysign(stiction, v);
      }
      j.angle += dt * v;
      if (j.angle < j.lower) {
        j.angle = j.lower;
        v = std::max(v, 0.0);
      } else if (j.angle > j.upper) {
        j.angle = j.upper;
        v = std::min(v, 0.0);
      }
      j.velocity = v;
    }
    if (o.type == TaskObject::Type::kDoor) {
      if (o.latched && o.joints[1].angle >= o.latch_turn - 1e-9) o.latched = false;
      if (!o.latched && o.joints[0].angle <= 1e-6 && o.joints[1].angle < o.latch_turn) {
        o.latched = true;
      }
    }
  }
}

void SimulatedRobot::SetExternalTorque(const std::string& object, int joint, double torque) {
  for (auto& o : objects_) {
    if (o.name != object) continue;
    if (joint < 0 || joint >= static_cast<int>(o.joints.size())) {
      throw std::invalid_argument("task object '" + object + "' has no joint " +
                                  std::to_string(joint) + " (it has " +
                                  std::to_string(o.joints.size()) + ")");
    }
    o.joints[joint].external = torque;
    return;
  }
  throw std::invalid_argument("no task object named '" + object + "'");
}

void SimulatedRobot::StepGripper() {
  const double dt = options_.dt;
  const double target = gripper_closed_ ? finger_stop_ : 0.05;
  if (gripper_closed_ && grasped_ < 0) {
    double d = 0;
    const int candidate = NearestGraspable(&d);
    finger_stop_ = candidate >= 0 ? objects_[candidate].grip_half_width : 0.0;
    bool touching = true;
    for (int f : fingers_) {
      const double next = std::max(finger_stop_, state_.q[f] - options_.finger_speed * dt);
      state_.q[f] = std::clamp(next, lower_[f], upper_[f]);
      if (state_.q[f] > finger_stop_ + 1e-9 && state_.q[f] > lower_[f] + 1e-9) touching = false;
    }
    if (touching && candidate >= 0) Grasp(candidate);
    return;
  }
  for (int f : fingers_) {
    const double step = options_.finger_speed * dt;
    const double next = std::clamp(target, state_.q[f] - step, state_.q[f] + step);
    state_.q[f] = std::clamp(next, lower_[f], upper_[f]);
  }
}

void SimulatedRobot::Step() {
  const double dt = options_.dt;
  SeatCouplings();
  ComputeContacts();
  const Eigen::Matrix<double, 6, 1> wrench = coupling_ + contact_wrench_;
  const bool articulated = grasped_ >= 0 && !objects_[grasped_].joints.empty();
  if (!brakes_) {
    const Eigen::VectorXd external = jacobian_.transpose() * wrench;
    for (int v : arm_) {
      const double cmd = std::clamp(tau_cmd_[v], -effort_[v], effort_[v]);
      const double tau = cmd + external[v] - damping_[v] * state_.qd[v];
      double qd = state_.qd[v] + dt * tau / inertia_[v];
      qd = std::clamp(qd, -vmax_[v], vmax_[v]);
      double q = state_.q[v] + dt * qd;
      if (q < lower_[v]) {
        q = lower_[v];
        qd = std::max(qd, 0.0);
      } else if (q > upper_[v]) {
        q = upper_[v];
        qd = std::min(qd, 0.0);
      }
      state_.q[v] = q;
      state_.qd[v] = qd;
    }
    // Base: planar motion in its own frame.
    if (base_velocity_.squaredNorm() > 0) {
      const double yaw = base_velocity_.z() * dt;
      const Eigen::Vector3d move(base_velocity_.x() * dt, base_velocity_.y() * dt, 0);
      core::Pose delta;
      delta.position = move;
      delta.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
      state_.base = state_.base * delta;
    }
  }
  // The reaction on the object: minus the wrench on the tcp.
  StepObjects(articulated ? Eigen::Matrix<double, 6, 1>(-coupling_)
                          : Eigen::Matrix<double, 6, 1>::Zero());
  if (!brakes_) StepGripper();
  RecordCut();
  state_.time += dt;
  UpdateKinematics();
}

void SimulatedRobot::ReleaseSupport(const std::string& object) {
  for (TaskObject& o : objects_) {
    if (o.name != object) continue;
    if (!IsFreeBody(o)) {
      throw std::invalid_argument("task object '" + object + "' is not a free body");
    }
    o.supported = false;
    return;
  }
  throw std::invalid_argument("no task object named '" + object + "'");
}

void SimulatedRobot::PlaceBody(const std::string& object, const Eigen::Isometry3d& pose) {
  for (int i = 0; i < static_cast<int>(objects_.size()); ++i) {
    TaskObject& o = objects_[i];
    if (o.name != object) continue;
    if (!IsFreeBody(o)) {
      throw std::invalid_argument("task object '" + object + "' is not a free body");
    }
    if (i == grasped_) throw std::invalid_argument("task object '" + object + "' is in the hand");
    o.body_pose = pose;
    o.velocity.setZero();
    o.angular_velocity.setZero();
    o.supported = false;
    // Its static friction starts afresh where it now is.
    for (auto it = anchors_.begin(); it != anchors_.end();) {
      it = it->first.first == i || it->first.second == i ? anchors_.erase(it) : std::next(it);
    }
    return;
  }
  throw std::invalid_argument("no task object named '" + object + "'");
}

Eigen::Vector3d SimulatedRobot::RobotVelocityAt(const Eigen::Vector3d& point) const {
  const Eigen::Matrix<double, 6, 1> twist = jacobian_ * state_.qd;
  return twist.head<3>() + twist.tail<3>().cross(point - state_.tcp.position) +
         BaseVelocityAt(point);
}

Eigen::Vector3d SimulatedRobot::BaseVelocityAt(const Eigen::Vector3d& point) const {
  if (brakes_) return Eigen::Vector3d::Zero();
  // The base's own motion, planar in its frame.
  const Eigen::Isometry3d base = state_.base.ToIsometry();
  return base.linear() * Eigen::Vector3d(base_velocity_.x(), base_velocity_.y(), 0) +
         Eigen::Vector3d(0, 0, base_velocity_.z()).cross(point - base.translation());
}

void SimulatedRobot::StepFreeBody(TaskObject& o, const Eigen::Matrix<double, 6, 1>& load) {
  // Semi-implicit Euler of a rigid box (no gyroscopic term: these bodies do not spin).
  const double dt = options_.dt;
  const Eigen::Matrix3d r = o.body_pose.linear();
  const Eigen::Matrix3d inertia = r * BoxInertia(o.mass, o.half_size) * r.transpose();
  o.velocity += dt * (load.head<3>() / o.mass - Eigen::Vector3d(0, 0, options_.gravity));
  o.angular_velocity += dt * inertia.ldlt().solve(load.tail<3>());
  o.body_pose.translation() += dt * o.velocity;
  const double turn = o.angular_velocity.norm() * dt;
  if (turn > 0) {
    const Eigen::Matrix3d rotated =
        Eigen::AngleAxisd(turn, o.angular_velocity.normalized()).toRotationMatrix() * r;
    o.body_pose.linear() = Eigen::Quaterniond(rotated).normalized().toRotationMatrix();
  }
}

void SimulatedRobot::ComputeContacts() {
  const ContactOptions& c = options_.contact;
  const int n = static_cast<int>(objects_.size());
  loads_.assign(n, Eigen::Matrix<double, 6, 1>::Zero());
  hinge_loads_.assign(n, 0.0);
  contact_wrench_.setZero();
  contact_points_ = 0;
  if (!c.enabled || n == 0) {
    anchors_.clear();
    return;
  }
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  std::vector<int> released, placed;
  for (int i = 0; i < n; ++i) {
    if (!IsFreeBody(objects_[i]) || i == grasped_) continue;
    (objects_[i].supported ? placed : released).push_back(i);
  }
  auto box_of = [&](int i) { return BoxShape(2 * objects_[i].half_size); };
  auto velocity_of = [&](int i, const Eigen::Vector3d& p) {
    const TaskObject& o = objects_[i];
    return Eigen::Vector3d(o.velocity + o.angular_velocity.cross(p - o.body_pose.translation()));
  };
  auto push = [&](int i, const Eigen::Vector3d& p, const Eigen::Vector3d& f) {
    loads_[i].head<3>() += f;
    loads_[i].tail<3>() += (p - objects_[i].body_pose.translation()).cross(f);
  };
  std::set<std::pair<int, int>> touching, slipped;

  // The force on the second shape at one contact point; `first` is the pose of
  // the first body for the static-friction anchor (nullptr: no anchor, viscous
  // friction). `v` is the second's velocity minus the first's at the point.
  auto force = [&](const ContactPoint& cp, const Eigen::Vector3d& v, std::pair<int, int> key,
                   const Eigen::Isometry3d* first, const Eigen::Isometry3d* second) {
    ++contact_points_;
    const Eigen::Vector3d& nrm = cp.normal;
    const double vn = v.dot(nrm);
    const double fn = c.stiffness * cp.depth - c.damping * vn;
    if (fn <= 0) return Eigen::Vector3d(Eigen::Vector3d::Zero());
    const Eigen::Vector3d vt = v - vn * nrm;
    Eigen::Vector3d ft = -c.tangential_damping * vt;
    if (first != nullptr) {
      touching.insert(key);
      auto it = anchors_.find(key);
      if (it != anchors_.end()) {
        // Where this point of the second body would be had the pair not moved since.
        const Eigen::Vector3d then = *first * it->second * (second->inverse() * cp.point);
        Eigen::Vector3d s = cp.point - then;
        s -= s.dot(nrm) * nrm;
        ft -= c.tangential_stiffness * s;
      }
    }
    const double limit = c.friction * fn;
    if (ft.norm() > limit) {
      ft *= limit / ft.norm();
      if (first != nullptr) slipped.insert(key);
    }
    return Eigen::Vector3d(fn * nrm + ft);
  };

  // Released bodies against the ground, the scenery and each other.
  static const Eigen::Isometry3d kWorld = Eigen::Isometry3d::Identity();
  const robot::CollisionShape ground =
      BoxShape(Eigen::Vector3d(2 * kGroundHalfWidth, 2 * kGroundHalfWidth, 1));
  for (std::size_t a = 0; a < released.size(); ++a) {
    const int i = released[a];
    const TaskObject& o = objects_[i];
    const robot::CollisionShape box = box_of(i);
    Eigen::Isometry3d floor = Eigen::Isometry3d::Identity();
    floor.translation() << o.body_pose.translation().x(), o.body_pose.translation().y(), -0.5;
    for (const ContactPoint& cp : ShapeContacts(ground, floor, box, o.body_pose, c.max_points)) {
      push(i, cp.point, force(cp, velocity_of(i, cp.point), {kGround, i}, &kWorld, &o.body_pose));
    }
    for (int k = 0; k < static_cast<int>(obstacles_.size()); ++k) {
      const Obstacle& ob = obstacles_[k];
      for (const ContactPoint& cp :
           ShapeContacts(ob.shape, ob.pose, box, o.body_pose, c.max_points)) {
        push(i, cp.point,
             force(cp, velocity_of(i, cp.point), {ObstacleId(k), i}, &kWorld, &o.body_pose));
      }
    }
    for (int j : placed) {
      const TaskObject& f = objects_[j];
      for (const ContactPoint& cp :
           ShapeContacts(box_of(j), f.body_pose, box, o.body_pose, c.max_points)) {
        push(i, cp.point, force(cp, velocity_of(i, cp.point), {j, i}, &f.body_pose, &o.body_pose));
      }
    }
    for (std::size_t b = a + 1; b < released.size(); ++b) {
      const int j = released[b];
      const TaskObject& other = objects_[j];
      for (const ContactPoint& cp :
           ShapeContacts(box, o.body_pose, box_of(j), other.body_pose, c.max_points)) {
        const Eigen::Vector3d f = force(cp, velocity_of(j, cp.point) - velocity_of(i, cp.point),
                                        {i, j}, &o.body_pose, &other.body_pose);
        push(j, cp.point, f);
        push(i, cp.point, -f);
      }
    }
  }

  // The robot's gripper and the body it holds against released bodies and door leaves.
  std::vector<std::pair<robot::CollisionShape, Eigen::Isometry3d>> hand;
  std::vector<int> leaves;
  for (int i = 0; i < n; ++i) {
    if (objects_[i].type == TaskObject::Type::kDoor && i != grasped_) leaves.push_back(i);
  }
  if (!released.empty() || !leaves.empty()) {
    const Eigen::Isometry3d base = state_.base.ToIsometry();
    for (const RobotShape& r : robot_shapes_) {
      hand.emplace_back(r.shape, model_->LinkPose(state_.q, r.link, base) * r.in_link);
    }
    if (grasped_ >= 0 && IsFreeBody(objects_[grasped_])) {
      hand.emplace_back(box_of(grasped_), objects_[grasped_].body_pose);
    }
  }
  auto on_robot = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& f_on_robot) {
    contact_wrench_.head<3>() += f_on_robot;
    contact_wrench_.tail<3>() += (p - state_.tcp.position).cross(f_on_robot);
  };
  bool still_in_hand = false;
  for (const auto& [shape, pose] : hand) {
    for (int i : released) {
      const TaskObject& o = objects_[i];
      const std::vector<ContactPoint> points =
          ShapeContacts(shape, pose, box_of(i), o.body_pose, c.max_points);
      if (i == just_released_) {
        still_in_hand = still_in_hand || !points.empty();
        continue;
      }
      for (const ContactPoint& cp : points) {
        const Eigen::Vector3d f =
            force(cp, velocity_of(i, cp.point) - RobotVelocityAt(cp.point), {}, nullptr, nullptr);
        push(i, cp.point, f);
        on_robot(cp.point, -f);
      }
    }
    for (int i : leaves) {
      const TaskObject& door = objects_[i];
      const Eigen::Vector3d size = door.half_size * 2;
      Eigen::Isometry3d panel = door.Body(1);
      panel.translation() += panel.linear() * Eigen::Vector3d(0, 0, door.half_size.z());
      const Eigen::Isometry3d hinge_frame = door.Body(0);
      const Eigen::Vector3d axis = hinge_frame.linear() * door.joints[0].axis;
      const Eigen::Vector3d center = hinge_frame * door.joints[0].center;
      for (const ContactPoint& cp :
           ShapeContacts(shape, pose, BoxShape(size), panel, c.max_points)) {
        const Eigen::Vector3d leaf_v = door.joints[0].velocity * axis.cross(cp.point - center);
        const Eigen::Vector3d f =
            force(cp, leaf_v - RobotVelocityAt(cp.point), {}, nullptr, nullptr);
        hinge_loads_[i] += axis.dot((cp.point - center).cross(f));
        on_robot(cp.point, -f);
      }
    }
  }

  // The base against every door leaf (the held door's too): it moves as
  // commanded, so only the leaf feels the force.
  if (!base_shapes_.empty()) {
    const Eigen::Isometry3d base = state_.base.ToIsometry();
    for (int i = 0; i < n; ++i) {
      const TaskObject& door = objects_[i];
      if (door.type != TaskObject::Type::kDoor) continue;
      Eigen::Isometry3d panel = door.Body(1);
      panel.translation() += panel.linear() * Eigen::Vector3d(0, 0, door.half_size.z());
      const robot::CollisionShape leaf = BoxShape(door.half_size * 2);
      const Eigen::Isometry3d hinge_frame = door.Body(0);
      const Eigen::Vector3d axis = hinge_frame.linear() * door.joints[0].axis;
      const Eigen::Vector3d center = hinge_frame * door.joints[0].center;
      for (const RobotShape& r : base_shapes_) {
        const Eigen::Isometry3d pose = model_->LinkPose(state_.q, r.link, base) * r.in_link;
        for (const ContactPoint& cp : ShapeContacts(r.shape, pose, leaf, panel, c.max_points)) {
          const Eigen::Vector3d leaf_v = door.joints[0].velocity * axis.cross(cp.point - center);
          const Eigen::Vector3d f =
              force(cp, leaf_v - BaseVelocityAt(cp.point), {}, nullptr, nullptr);
          hinge_loads_[i] += axis.dot((cp.point - center).cross(f));
        }
      }
    }
  }

  if (!still_in_hand) just_released_ = -1;

  // Anchors: new pairs start at their pose now, slipping pairs move on with it,
  // pairs apart forget theirs.
  auto pose_of = [&](int id) { return id >= 0 ? objects_[id].body_pose : kWorld; };
  for (auto it = anchors_.begin(); it != anchors_.end();) {
    it = touching.count(it->first) ? std::next(it) : anchors_.erase(it);
  }
  for (const auto& key : touching) {
    if (!anchors_.count(key) || slipped.count(key)) {
      anchors_[key] = pose_of(key.first).inverse() * pose_of(key.second);
    }
  }
}

void SimulatedRobot::SeatCouplings() {
  for (int i = 0; i < static_cast<int>(objects_.size()); ++i) {
    TaskObject& hose = objects_[i];
    // In the hand it goes where the hand takes it; on the reel it stays there.
    if (hose.type != TaskObject::Type::kHose || !hose.seated_on.empty() || i == grasped_ ||
        hose.supported) {
      continue;
    }
    const double c = hose.coupling_half_length;
    const Eigen::Vector3d face = hose.body_pose * Eigen::Vector3d(0, 0, c);
    const Eigen::Vector3d axis = hose.body_pose.linear().col(2);
    for (const TaskObject& wye : objects_) {
      if (wye.type != TaskObject::Type::kWye) continue;
      const Eigen::Isometry3d inlet = wye.TruePose();
      const Eigen::Vector3d local = inlet.inverse() * face;
      const double tilt = std::acos(std::clamp(axis.dot(inlet.linear().col(2)), -1.0, 1.0));
      if (local.head<2>().norm() > wye.seat_tolerance || tilt > wye.seat_angle ||
          local.z() < -kSeatGap || local.z() > 2 * c) {
        continue;
      }
      // Seated: the coupling's face on the inlet's, its axis the inlet's, turned
      // about it as it came (the threads catch wherever they meet).
      const Eigen::Vector3d x = inlet.linear().transpose() * hose.body_pose.linear().col(0);
      Eigen::Isometry3d seat = inlet;
      seat.rotate(Eigen::AngleAxisd(std::atan2(x.y(), x.x()), Eigen::Vector3d::UnitZ()));
      seat.translate(Eigen::Vector3d(0, 0, -c));
      hose.nominal = seat;
      hose.error = Eigen::Isometry3d::Identity();
      hose.joints = {hose.thread};
      hose.seated_on = wye.name;
      hose.velocity.setZero();
      hose.angular_velocity.setZero();
      hose.body_pose = hose.HandleBody();
      if (just_released_ == i) just_released_ = -1;
      break;
    }
  }
}

void SimulatedRobot::RecordCut() {
  if (grasped_ < 0) return;
  const TaskObject& drill = objects_[grasped_];
  if (drill.type != TaskObject::Type::kDrill || drill.bit_length <= 0) return;
  const Eigen::Vector3d tip = drill.body_pose * drill.bit_tip;
  for (TaskObject& wall : objects_) {
    if (wall.type != TaskObject::Type::kWall || wall.trace.size() >= options_.cut_trace_max)
      continue;
    const Eigen::Vector3d margin = wall.half_size - (wall.TruePose().inverse() * tip).cwiseAbs();
    // Inside the slab, and past the skin of either face (x: the slab's thickness).
    if (margin.minCoeff() < 0 || margin.x() < options_.cut_min_depth) continue;
    if (!wall.trace.empty() && (tip - wall.trace.back()).norm() < options_.cut_trace_spacing)
      continue;
    wall.trace.push_back(tip);
  }
}

}  // namespace jig::execution
