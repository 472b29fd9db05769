#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/teleprog/command.h>

#include <cmath>
#include <stdexcept>

namespace jig::teleprog {

namespace {

struct TypeName {
  CommandType type;
  const char* name;
};
constexpr TypeName kTypes[] = {
    {CommandType::kMoveTo, "move_to"},
    {CommandType::kMoveBy, "move_by"},
    {CommandType::kGuardedMove, "guarded"},
    {CommandType::kSlide, "slide"},
    {CommandType::kCloseGripper, "close"},
    {CommandType::kOpenGripper, "open"},
    {CommandType::kToolOn, "tool_on"},
    {CommandType::kToolOff, "tool_off"},
    {CommandType::kTap, "tap"},
};

std::string RangeText(const Range& r) { return fmt::format("[{}, {}]", r.min, r.max); }

void CheckRange(const Command& c, const Range& r, const std::string& what) {
  if (std::isnan(r.min) || std::isnan(r.max)) {
    throw std::invalid_argument(
        fmt::format("command {}: {} {} is not a number", c.id, what, RangeText(r)));
  }
  if (r.min > r.max) {
    throw std::invalid_argument(
        fmt::format("command {}: {} {} has min > max", c.id, what, RangeText(r)));
  }
}

}  // namespace

const char* CommandTypeName(CommandType type) {
  for (const auto& t : kTypes) {
    if (t.type == type) return t.name;
  }
  return "unknown";
}

CommandType ParseCommandType(const std::string& name) {
  std::vector<std::string> known;
  for (const auto& t : kTypes) {
    if (name == t.name) return t.type;
    known.emplace_back(t.name);
  }
  throw std::invalid_argument(
      fmt::format("unknown command type '{}' (known: {})", name, core::Join(known)));
}

bool HasDirection(CommandType type) {
  return type == CommandType::kGuardedMove || type == CommandType::kTap;
}

bool HasTarget(CommandType type) {
  return type == CommandType::kMoveTo || type == CommandType::kMoveBy ||
         type == CommandType::kSlide || type == CommandType::kGuardedMove ||
         type == CommandType::kTap;
}

std::string LabelRef::ToString() const {
  switch (kind) {
    case Kind::kWorld:
      return "world";
    case Kind::kFixture:
      return "fixture:" + name;
    case Kind::kContact:
      return fmt::format("contact:{}", contact);
  }
  return "world";
}

const char* AxisName(int axis) {
  static const char* kNames[] = {"x", "y", "z"};
  return axis >= 0 && axis < 3 ? kNames[axis] : "?";
}

void Validate(const Command& c) {
  if (c.frame.kind == LabelRef::Kind::kFixture) {
    if (c.frame.name.empty()) {
      throw std::invalid_argument(fmt::format("command {}: label name must not be empty", c.id));
    }
    if (c.frame.name.size() > kMaxLabelName) {
      throw std::invalid_argument(
          fmt::format("command {}: label name '{}' is longer than {} characters", c.id,
                      c.frame.name, kMaxLabelName));
    }
  }
  if (!c.target.allFinite()) {
    throw std::invalid_argument(
        fmt::format("command {}: target ({}) is not finite", c.id, core::FormatVector(c.target)));
  }
  if (HasDirection(c.type) &&
      (!c.direction.allFinite() || std::abs(c.direction.norm() - 1) > 1e-3)) {
    throw std::invalid_argument(fmt::format("command {}: direction ({}) is not a unit vector", c.id,
                                            core::FormatVector(c.direction)));
  }
  if (HasDirection(c.type)) {
    CheckRange(c, c.contact, "contact distance");
    if (c.contact.min < 0 || !std::isfinite(c.contact.max)) {
      throw std::invalid_argument(
          fmt::format("command {}: contact distance {} m must be finite and not negative", c.id,
                      RangeText(c.contact)));
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    CheckRange(c, c.expect.force[axis], fmt::format("force {} bounds", AxisName(axis)));
  }
  CheckRange(c, c.expect.gripper, "gripper width");
  if (!(c.expect.duration_s > 0) || !std::isfinite(c.expect.duration_s)) {
    throw std::invalid_argument(fmt::format("command {}: duration {} s must be positive", c.id,
                                            core::FormatNumber(c.expect.duration_s)));
  }
  if (c.expect.duration_s > 65.535) {
    throw std::invalid_argument(fmt::format("command {}: duration {} s is over 65.535 s", c.id,
                                            core::FormatNumber(c.expect.duration_s)));
  }
}

std::string Describe(const Command& c) {
  std::string text = fmt::format("#{} {}", c.id, CommandTypeName(c.type));
  if (HasTarget(c.type)) {
    text += fmt::format(
        " {} ({}) in {}", c.type == CommandType::kMoveBy ? "by" : "to",
        core::FormatVector(c.target.unaryExpr([](double v) { return std::round(v * 1e4) / 1e4; })),
        c.frame.ToString());
  }
  if (HasDirection(c.type)) {
    text += fmt::format(" along ({}), contact in [{}, {}] m", core::FormatVector(c.direction),
                        core::FormatFixed(c.contact.min, 4), core::FormatFixed(c.contact.max, 4));
  }
  if (c.type == CommandType::kCloseGripper && c.expect.gripper.bounded()) {
    text += fmt::format(" expecting width [{}, {}] m", core::FormatFixed(c.expect.gripper.min, 3),
                        core::FormatFixed(c.expect.gripper.max, 3));
  }
  if (c.type == CommandType::kToolOn) {
    text += fmt::format(" for {} s", core::FormatFixed(c.expect.duration_s, 2));
  }
  if (c.verification) text += " (verification)";
  return text;
}

}  // namespace jig::teleprog
