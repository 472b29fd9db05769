#include <jig/execution/simulator.h>
#include <jig/robot/kinematics.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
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

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Lowest world z of a free body: its box corners (and a drill's handle end).
double LowestPoint(const TaskObject& o) {
  double low = 1e9;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1 ? 1 : -1) * o.half_size.x(), (i & 2 ? 1 : -1) * o.half_size.y(),
                            (i & 4 ? 1 : -1) * o.half_size.z());
    low = std::min(low, (o.body_pose * c).z());
  }
  for (const auto& h : o.handles) {
    low = std::min({low, (o.body_pose * h.first).z(), (o.body_pose * h.second).z()});
  }
  return low;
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
    b = b * RotationAbout(joints[i].center, joints[i].axis, joints[i].angle);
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
  UpdateKinematics();
}

void SimulatedRobot::LoadScene(const world::Scene& scene) {
  for (const world::SceneObject& o : scene.objects) {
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
      const double latch_side = o.Text("hinge") == "left" ? 1.0 : -1.0;
      const bool pull = o.Text("opens") == "pull";
      ObjectJoint hinge;
      hinge.name = "hinge";
      hinge.center = Eigen::Vector3d(0, -latch_side * w / 2, 0);
      // Positive angles open the door towards +x (pull) or -x (push).
      hinge.axis = Eigen::Vector3d(0, 0, pull ? -latch_side : latch_side);
      const double mass = 25;  // kg: a hollow-core panel
      hinge.inertia = mass * w * w / 3;
      hinge.viscous = 2;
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
      o.fall_speed = 0;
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
    o.fall_speed = 0;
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
  grasp_offset_ = objects_[object].HandleBody().inverse() * state_.tcp.ToIsometry();
  state_.holding = true;
}

void SimulatedRobot::UpdateKinematics() {
  const Eigen::Isometry3d base = state_.base.ToIsometry();
  state_.tcp = core::Pose::FromIsometry(model_->LinkPose(state_.q, tip_, base));
  jacobian_ = model_->Jacobian(state_.q, tip_, base);
  // The coupling wrench on the tcp.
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
        v_h += o.joints[k].velocity * axis.cross(h.translation() - center);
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
        // Falls until its lowest point reaches the ground.
        const double low = LowestPoint(o);
        if (low > 1e-6 || o.fall_speed != 0) {
          o.fall_speed += options_.gravity * dt;
          o.body_pose.translation().z() -= o.fall_speed * dt;
          const double now = LowestPoint(o);
          if (now <= 0) {
            o.body_pose.translation().z() -= now;
            o.fall_speed = 0;
          }
        }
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
        coupling[k] =
            axis.dot((h.translation() - center).cross(on_object.head<3>()) + on_object.tail<3>());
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
      const double tau = coupling[k] + j.external - j.spring * j.angle - j.viscous * j.velocity;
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
  Eigen::Matrix<double, 6, 1> wrench;
  wrench << state_.wrist.force, state_.wrist.torque;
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
  StepObjects(articulated ? Eigen::Matrix<double, 6, 1>(-wrench)
                          : Eigen::Matrix<double, 6, 1>::Zero());
  if (!brakes_) StepGripper();
  RecordCut();
  state_.time += dt;
  UpdateKinematics();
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
