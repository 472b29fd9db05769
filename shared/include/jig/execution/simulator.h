#pragma once

#include <jig/core/pose.h>
#include <jig/execution/contact.h>
#include <jig/execution/robot_interface.h>
#include <jig/robot/robot_model.h>
#include <jig/world/scene.h>

#include <Eigen/Core>
#include <cstddef>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace jig::execution {

/** Parameters of the simulated robot and of its contact with task objects.
 *
 * Arm model: every arm joint i is a rigid joint with a constant inertia I_i and
 * a viscous damping b_i (no coupling between joints, no gravity: the real
 * CHIMP's drives compensate gravity, so the simulation leaves it out):
 *
 *   I_i qdd_i = sat(tau_cmd_i, effort_i) + (J^T w)_i - b_i qd_i
 *
 * integrated with semi-implicit Euler at `dt`; |qd_i| is clamped to the URDF
 * velocity limit and q_i to the URDF position limits (hard stops: the velocity
 * into a stop is zeroed). w is the wrench the grasped object exerts on the tcp. */
struct SimulatorOptions {
  double dt = 1e-3;  ///< s (1 kHz)
  std::string tip_link = "gripper_tcp";
  /** kg m^2 per arm joint, root first; empty = the defaults below for chimp's 7 joints
   * (others 0.5). */
  std::vector<double> inertia;
  std::vector<double> damping;   ///< N m s/rad per arm joint; empty = 2 each
  double grasp_distance = 0.02;  ///< m from the tcp to a handle's centre line / a body
  double finger_speed = 0.1;     ///< m/s of each finger (URDF limit)
  /** The grasp: a stiff spring and damper between the tcp and the grasped handle
   * frame, both ways (tcp and object). */
  double coupling_stiffness = 20000;       ///< N/m
  double coupling_damping = 150;           ///< N s/m
  double coupling_angular_stiffness = 50;  ///< N m/rad
  double coupling_angular_damping = 1;     ///< N m s/rad
  double max_base_speed = 0.5;             ///< m/s
  double max_base_turn = 1.0;              ///< rad/s
  double gravity = 9.81;                   ///< m/s^2, for held and falling bodies only
  /** The cut trace of a wall (see SimulatedRobot): the held drill's bit tip is
   * recorded once it is this far past a face of the slab (m)... */
  double cut_min_depth = 0.003;
  double cut_trace_spacing = 0.002;  ///< ... and moved this far since the last point (m)
  std::size_t cut_trace_max = 5000;  ///< points kept per wall (later ones are dropped)
  /** Contact between free bodies, the ground, the scene's boxes and walls, door
   * leaves and the robot's gripper (see SimulatedRobot and ContactOptions). */
  ContactOptions contact;
};

/** One revolute joint of a task object (valve stem, door hinge, door handle). */
struct ObjectJoint {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< a point of the axis, parent body frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit, parent body frame
  double angle = 0;                                  ///< rad
  double velocity = 0;                               ///< rad/s
  double inertia = 0.05;                             ///< kg m^2
  double coulomb = 0;                                ///< N m (dry friction, with stiction)
  double viscous = 0;                                ///< N m s/rad
  double spring = 0;                                 ///< N m/rad towards angle 0
  double lower = -1e9, upper = 1e9;                  ///< rad (hard stops)
  double external = 0;  ///< N m applied from outside (a gust of wind, a push)
  /** m along the axis per turn: a thread (a helical joint, turning by angle moves the
   * body pitch * angle / 2 pi along the axis); 0 = a plain revolute joint. */
  double pitch = 0;
};

/** A task object of the scene as the simulator models it. */
struct TaskObject {
  enum class Type { kValve, kDoor, kDebris, kDrill, kWall, kHose, kWye };
  std::string name;
  Type type = Type::kValve;
  /** The scene's pose (what the operators' fixtures were made from). */
  Eigen::Isometry3d nominal = Eigen::Isometry3d::Identity();
  /** Model error in the object's frame: true pose = nominal * error. */
  Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
  /** Serial chain of joints: body k+1 turns about joint k in body k (body 0 = the
   * object frame). Valve: the stem; door: the hinge, then the handle. */
  std::vector<ObjectJoint> joints;
  /** Door: the hinge (joint 0) is latched at 0 until the handle (joint 1) is
   * turned by at least this angle (rad); it latches again when closed. */
  double latch_turn = 0;
  bool latched = false;
  /** Graspable centre lines (pairs of points) in the last body's frame. */
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> handles;
  double wheel_radius = 0;     ///< wheel valve: the rim circle (z = 0) is graspable
  double grip_half_width = 0;  ///< m: where the closing fingers stop on it
  /** Free bodies (debris, drill, a hose end off its wye: the coupling's box): the box
   * half size and the pose of the body in the world. Door: the panel's half size (the
   * leaf, bottom centre at the hinge body's origin). */
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();
  /** True world pose of a free body (nominal * error at load). */
  Eigen::Isometry3d body_pose = Eigen::Isometry3d::Identity();
  double mass = 0;  ///< kg
  /** A free body's velocity (world, of its centre) and angular velocity (world). */
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  /** A free body stays where the scene put it (on a table, leaning on a backstop)
   * until it is first grasped (or SimulatedRobot::ReleaseSupport): until then it
   * does not move and is a fixed obstacle to other free bodies. Once released it
   * is a rigid body under gravity and contact. */
  bool supported = false;
  /** Drill: the bit, from the centre of the body's +x face along +x to its tip
   * (body frame); bit_length 0 = no bit. */
  double bit_length = 0;
  Eigen::Vector3d bit_tip = Eigen::Vector3d::Zero();
  /** Wall with a cut: the slab's half size (half_size, object frame), the cut
   * polygon (object frame) and the cut trace: world points of the bit tip while
   * it was inside the slab (true pose), in the order they were cut. */
  std::vector<Eigen::Vector3d> cut;
  std::vector<Eigen::Vector3d> trace;
  /** Hose end (body frame: origin at the coupling's centre, z along the hose out of
   * the coupling): a free body until its coupling is seated on a wye, then turning
   * on `thread` (its only joint, about the wye's axis; body 0 = the seat). */
  ObjectJoint thread;
  double coupling_half_length = 0;  ///< m: the coupling's front face is at z = +this
  std::string seated_on;            ///< the wye it is threaded onto ("" = not seated)
  /** Wye (frame: origin at the centre of the inlet's face, z along the inlet's axis
   * into the wye): how far off the axis (m) and how tilted (rad) a coupling's face can
   * be and still seat. */
  double seat_tolerance = 0;
  double seat_angle = 0;

  /** True pose of the object frame. */
  Eigen::Isometry3d TruePose() const { return nominal * error; }
  /** World pose of the last body (the graspable one) for articulated objects;
   * the body pose for free bodies. */
  Eigen::Isometry3d HandleBody() const;
  /** World pose of body k (0 = the object frame). */
  Eigen::Isometry3d Body(int k) const;
};

/** The simulated CHIMP arm, its gripper and the scene's task objects with their
 * TRUE poses. Copyable; Executor::Preview runs on a copy without the task objects
 * (CloneRobotOnly). Faster than real time: call Step() in a loop.
 *
 * Gripper: SetGripper(true) closes the fingers at `finger_speed`; when they
 * touch (the nearest graspable object within `grasp_distance` of the tcp: its
 * handle radius, else fully closed) that object is grasped. An articulated
 * object (valve, door) is then held by the coupling spring (see
 * SimulatorOptions), its wrench acting on the arm (J^T w) and on its joints
 * (the torque about each TRUE axis); a free body (debris, drill, hose end) rides
 * rigidly on the tcp and its weight loads the wrist. Opening releases it; a free body
 * then moves as a rigid body (a box of its mass, uniform density) under gravity
 * and contact.
 *
 * Contact (SimulatorOptions::contact, the penalty model of ContactOptions), each
 * step before the bodies move, with FCL's contact points:
 * - a released free body against the ground (z = 0), the scene's `box` and
 *   `wall` objects, free bodies still where the scene put them, and the other
 *   released free bodies: they rest on each other without sinking further than
 *   their weight compresses the contact springs (< 1 mm for a 2 kg board);
 * - the robot's contact links (ContactOptions::robot_links) and the free body
 *   it holds against released free bodies and door leaves (a door's leaf is its
 *   panel box, turning with the hinge): the force pushes the body or turns the
 *   leaf about its TRUE hinge axis, and its reaction acts on the arm through the
 *   tcp's Jacobian and shows in the wrist wrench;
 * - the robot's base links (ContactOptions::base_links) against door leaves, the
 *   held door's included: the base drives a door open or holds a spring door
 *   open as it passes; the base moves as commanded (no reaction on the robot).
 * Not modelled: the rest of the arm touching anything, the base touching
 * anything but door leaves, a held body
 * touching the ground or fixed scenery, a door leaf touching free bodies, the
 * object being grasped touching the gripper (the grasp models that), and free
 * bodies the scene placed touching each other.
 *
 * Hose and wye: a hose end is a free body (carried like debris, graspable on its
 * nozzle and on its coupling's rim) until a step finds it out of the hand with its
 * coupling seated on a wye's inlet (by the TRUE poses): the coupling's axis within
 * the wye's `seat_angle` of the inlet's axis, the centre of its front face within
 * `seat_tolerance` of that axis and in contact with the inlet's face (at most
 * kSeatGap in front of it, at most the coupling's length past it). From then on it
 * turns on its thread about the inlet's axis (a helical joint: each turn moves it
 * `pitch` further on, between 0 and its thread length), like a valve: a grasp on its
 * rim turns it through the coupling spring.
 *
 * Cutting: while a drill with a bit is held, its true bit tip is checked against
 * every wall with a `cut=` polygon (its true pose; the slab = the wall's box).
 * When the tip is inside the slab deeper than `cut_min_depth` past either face
 * and has moved at least `cut_trace_spacing` since the wall's last trace point,
 * it is appended to that wall's trace (at most `cut_trace_max` points). The
 * bit passes through the wall freely (no contact forces). */
class SimulatedRobot final : public RobotInterface {
 public:
  /** @throws std::invalid_argument if the tip link is unknown or an option has the
   *         wrong size. `model` must outlive this object and its copies. */
  explicit SimulatedRobot(const robot::RobotModel& model, SimulatorOptions options = {});

  /** Adds the scene's task objects (valve, door, debris, drill, hose, wye, and walls
   * with a `cut=` polygon); others are ignored.
   * @throws std::invalid_argument for a parameter it cannot read. */
  void LoadScene(const world::Scene& scene);
  /** Sets the true pose of `object` to nominal * delta (delta in the object's frame).
   * @throws std::invalid_argument "no task object named 'x'". */
  void SetModelError(const std::string& object, const Eigen::Isometry3d& delta);
  const std::vector<TaskObject>& objects() const { return objects_; }
  /** nullptr if unknown. */
  const TaskObject* FindObject(const std::string& name) const;
  /** Angle of joint `joint` of `object` (valve: the stem; door: 0 hinge, 1 handle).
   * @throws std::invalid_argument for an unknown object or joint. */
  double ObjectAngle(const std::string& object, int joint = 0) const;
  /** A torque (N m) on joint `joint` of `object` from outside the robot (wind on a
   * door, a person's push), applied every step until changed.
   * @throws std::invalid_argument for an unknown object or joint. */
  void SetExternalTorque(const std::string& object, int joint, double torque);
  /** A free body the scene placed becomes a rigid body under gravity and contact
   * at once (as if it were knocked loose), without being grasped.
   * @throws std::invalid_argument for an unknown object or one that is not a free body. */
  void ReleaseSupport(const std::string& object);
  /** A hose end seats on a wye when its coupling's face is at most this far (m) in
   * front of the inlet's face. */
  static constexpr double kSeatGap = 0.003;

  /** Puts a free body at world pose `pose`, at rest and no longer where the scene
   * placed it: a person setting it down there, or letting go of it (a hose end let
   * go of on a wye's inlet seats in the next step).
   * @throws std::invalid_argument for an unknown object, one that is not a free body,
   *         or the one in the hand. */
  void PlaceBody(const std::string& object, const Eigen::Isometry3d& pose);

  /** Contact points found in the last step. */
  int contact_points() const { return contact_points_; }

  /** Places the robot at rest at `q` (clamped into the limits). */
  void SetConfiguration(const Eigen::VectorXd& q);

  /** Everything that changes as the simulation runs, as one JSON object: the time, the
   * robot (joints, base, gripper, what it holds and how) and each task object (joint
   * angles, latch, a free body's pose and support, a wall's cut trace). Velocities and
   * commanded torques are left out: a restored robot is at rest. */
  std::string SaveState() const;
  /** Puts back a SaveState() of a simulator of the same robot and scene, at rest (joint,
   * object and base velocities zero, no torque commanded): where a robot whose controller
   * died stands, held by its brakes. Nothing changes when it throws.
   * @throws std::invalid_argument "simulator state: REASON" for text that is not such a
   *         state (not JSON, a missing field, another robot's joint count, an object the
   *         scene does not have). */
  void RestoreState(const std::string& text);

  // RobotInterface
  RobotState ReadState() const override { return state_; }
  void SendTorques(const Eigen::VectorXd& tau) override;
  void SetGripper(bool closed) override;
  void SetBaseVelocity(const Eigen::Vector3d& velocity) override;
  void SetBrakes(bool engaged) override;
  void Step() override;
  std::unique_ptr<RobotInterface> Clone() const override {
    return std::make_unique<SimulatedRobot>(*this);
  }
  /** A copy without the task objects: nothing grasped, no contact, no truth. */
  std::unique_ptr<RobotInterface> CloneRobotOnly() const override;

  const robot::RobotModel& model() const { return *model_; }
  const SimulatorOptions& options() const { return options_; }
  /** Arm variables (the tip's chain), root first. */
  const std::vector<int>& arm_variables() const { return arm_; }
  int tip() const { return tip_; }
  /** Sets the base pose in the world (teleports; zero base velocity). */
  void SetBase(const core::Pose& base);
  core::Pose tcp() const { return state_.tcp; }
  /** The grasped object's name, or "". */
  std::string grasped() const;

 private:
  void UpdateKinematics();
  void StepObjects(const Eigen::Matrix<double, 6, 1>& wrench_on_object_at_handle);
  void StepGripper();
  int NearestGraspable(double* distance) const;
  void Grasp(int object);
  void RecordCut();
  void SeatCouplings();
  void ComputeContacts();
  void StepFreeBody(TaskObject& o, const Eigen::Matrix<double, 6, 1>& load);
  Eigen::Vector3d RobotVelocityAt(const Eigen::Vector3d& point) const;
  Eigen::Vector3d BaseVelocityAt(const Eigen::Vector3d& point) const;

  /** A static box of the scene (box, wall): what released free bodies rest on. */
  struct Obstacle {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    robot::CollisionShape shape;
  };
  /** A collision shape of one of the robot's contact links. */
  struct RobotShape {
    int link = -1;
    robot::CollisionShape shape;
    Eigen::Isometry3d in_link = Eigen::Isometry3d::Identity();
  };

  const robot::RobotModel* model_;
  SimulatorOptions options_;
  int tip_ = -1;
  std::vector<int> arm_;
  std::vector<int> fingers_;
  Eigen::VectorXd inertia_, damping_, effort_, lower_, upper_, vmax_;
  Eigen::VectorXd tau_cmd_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian_;
  RobotState state_;
  Eigen::Vector3d base_velocity_ = Eigen::Vector3d::Zero();  // vx, vy (base frame), yaw rate
  bool brakes_ = false;
  bool gripper_closed_ = false;
  double finger_stop_ = 0;
  std::vector<TaskObject> objects_;
  int grasped_ = -1;
  Eigen::Isometry3d grasp_offset_ = Eigen::Isometry3d::Identity();  // tcp in the grasped body
  Eigen::Matrix<double, 6, 1> coupling_ = Eigen::Matrix<double, 6, 1>::Zero();  // grasp, on the tcp
  Eigen::Matrix<double, 6, 1> contact_wrench_ = Eigen::Matrix<double, 6, 1>::Zero();  // on the tcp
  std::vector<Obstacle> obstacles_;
  std::vector<RobotShape> robot_shapes_;
  std::vector<RobotShape> base_shapes_;  // ContactOptions::base_links
  // Per object, from the last contact pass: force and torque about a free body's
  // centre, and the torque about a door's hinge.
  std::vector<Eigen::Matrix<double, 6, 1>> loads_;
  std::vector<double> hinge_loads_;
  // Static friction: the relative pose (second in first) of each touching pair
  // when it came into contact or last slipped, keyed by the pair's ids.
  std::map<std::pair<int, int>, Eigen::Isometry3d> anchors_;
  int contact_points_ = 0;
  int just_released_ = -1;  // the body the fingers opened on, until they are apart from it
};

}  // namespace jig::execution
