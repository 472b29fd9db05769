#include <jig/teleprog/expectation.h>

#include <cmath>

namespace jig::teleprog {

namespace {

// The axis of the direction's largest component and its sign: how the station
// names "along -Z" for a guarded move.
void AxisOf(const Eigen::Vector3d& d, int* axis, int* sign) {
  Eigen::Index i = 0;
  d.cwiseAbs().maxCoeff(&i);
  *axis = static_cast<int>(i);
  *sign = d[i] < 0 ? -1 : 1;
}

Detection Make(ErrorKind kind, int axis, int sign, double value, double expected) {
  Detection d;
  d.kind = kind;
  d.axis = axis;
  d.sign = sign;
  d.value = value;
  d.expected = expected;
  return d;
}

}  // namespace

Detection CheckSensed(const Command& c, const Sensed& s) {
  if (s.elapsed_s > 3 * c.expect.duration_s) {
    return Make(ErrorKind::kTimeout, 2, 1, s.elapsed_s, c.expect.duration_s);
  }
  for (int axis = 0; axis < 3; ++axis) {
    const Range& r = c.expect.force[axis];
    if (s.force[axis] > r.max) {
      return Make(ErrorKind::kUnexpectedForce, axis, 1, s.force[axis], r.max);
    }
    if (s.force[axis] < r.min) {
      return Make(ErrorKind::kUnexpectedForce, axis, -1, s.force[axis], r.min);
    }
  }
  int axis = 2, sign = -1;
  AxisOf(c.direction, &axis, &sign);
  switch (c.expect.contact) {
    case Expectations::Contact::kAny:
      break;
    case Expectations::Contact::kNone:
      if (s.contact) {
        int f_axis = 2, f_sign = 1;
        AxisOf(s.force, &f_axis, &f_sign);
        return Make(ErrorKind::kUnexpectedContact, f_axis, f_sign, s.force.norm(), 0);
      }
      break;
    case Expectations::Contact::kMake:
      if (s.contact && s.travelled < c.contact.min) {
        return Make(ErrorKind::kEarlyContact, axis, sign, s.travelled, c.contact.min);
      }
      if (!s.contact && s.travelled > c.contact.max) {
        return Make(ErrorKind::kNoContact, axis, sign, s.travelled, c.contact.max);
      }
      break;
    case Expectations::Contact::kKeep:
      if (!s.contact) return Make(ErrorKind::kLostContact, axis, sign, 0, 0);
      break;
  }
  if (s.gripper_settled && c.type == CommandType::kCloseGripper) {
    const Range& r = c.expect.gripper;
    if (s.gripper_width < r.min)
      return Make(ErrorKind::kGripperWidth, 0, -1, s.gripper_width, r.min);
    if (s.gripper_width > r.max)
      return Make(ErrorKind::kGripperWidth, 0, 1, s.gripper_width, r.max);
  }
  return {};
}

}  // namespace jig::teleprog
