#include <jig/dds/fixture_conversion.h>
#include <jig/dds/pose_conversion.h>

#include <stdexcept>
#include <string>
#include <variant>

namespace jig::dds {
namespace {

idl::ParamKind KindOf(core::ParamType type) {
  switch (type) {
    case core::ParamType::kNumber:
      return idl::PARAM_NUMBER;
    case core::ParamType::kText:
      return idl::PARAM_TEXT;
    case core::ParamType::kVector:
      return idl::PARAM_VECTOR;
    case core::ParamType::kPoints:
      return idl::PARAM_POINTS;
    case core::ParamType::kLabels:
      return idl::PARAM_LABELS;
    case core::ParamType::kNumbers:
      return idl::PARAM_NUMBERS;
  }
  return idl::PARAM_NUMBER;
}

idl::ParamMsg ParamToMsg(const std::string& name, const core::ParamValue& value) {
  idl::ParamMsg msg;
  msg.name(name);
  msg.type(KindOf(core::TypeOf(value)));
  std::visit(
      [&msg](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) {
          msg.numbers().push_back(v);
        } else if constexpr (std::is_same_v<T, std::string>) {
          msg.text(v);
        } else if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
          msg.numbers({v.x(), v.y(), v.z()});
        } else if constexpr (std::is_same_v<T, core::Points>) {
          for (const auto& p : v) {
            msg.numbers().insert(msg.numbers().end(), {p.x(), p.y(), p.z()});
          }
        } else if constexpr (std::is_same_v<T, core::Labels>) {
          for (const auto& [label, number] : v) {
            msg.labels().push_back(label);
            msg.numbers().push_back(number);
          }
        } else {
          msg.numbers(v);
        }
      },
      value);
  return msg;
}

core::ParamValue ParamFromMsg(const idl::ParamMsg& msg) {
  const auto& n = msg.numbers();
  auto need = [&msg, &n](bool ok, const std::string& what) {
    if (!ok) {
      throw std::invalid_argument("parameter " + msg.name() + ": " + what + " (got " +
                                  std::to_string(n.size()) + " numbers)");
    }
  };
  switch (msg.type()) {
    case idl::PARAM_NUMBER:
      need(n.size() == 1, "a number needs exactly 1 number");
      return n[0];
    case idl::PARAM_TEXT:
      return msg.text();
    case idl::PARAM_VECTOR:
      need(n.size() == 3, "a vector needs exactly 3 numbers");
      return Eigen::Vector3d(n[0], n[1], n[2]);
    case idl::PARAM_POINTS: {
      need(n.size() % 3 == 0, "points need a multiple of 3 numbers");
      core::Points points;
      for (std::size_t i = 0; i < n.size(); i += 3) points.emplace_back(n[i], n[i + 1], n[i + 2]);
      return points;
    }
    case idl::PARAM_LABELS: {
      need(n.size() == msg.labels().size(), "labels need one number per label");
      core::Labels labels;
      for (std::size_t i = 0; i < n.size(); ++i) labels[msg.labels()[i]] = n[i];
      return labels;
    }
    case idl::PARAM_NUMBERS:
      return n;
  }
  throw std::invalid_argument("parameter " + msg.name() + ": unknown type " +
                              std::to_string(static_cast<unsigned>(msg.type())));
}

}  // namespace

idl::FixtureMsg ToMsg(const core::Fixture& f) {
  idl::FixtureMsg msg;
  msg.name(f.name);
  msg.kind(f.kind);
  msg.parent(f.parent.ToString());
  msg.pose(ToMsg(f.pose));
  for (const auto& [name, value] : f.params) msg.params().push_back(ParamToMsg(name, value));
  msg.deleted(f.deleted);
  msg.auto_named(f.auto_named);
  auto& s = msg.stamp();
  s.generation(f.stamp.generation);
  s.revision(f.stamp.revision);
  s.base_revision(f.stamp.base_revision);
  s.base_author(f.stamp.base_author);
  s.base_session(f.stamp.base_session);
  s.author(f.stamp.author);
  s.session(f.stamp.session);
  s.stamp_ns(f.stamp.stamp_ns);
  return msg;
}

core::Fixture FromMsg(const idl::FixtureMsg& msg) {
  core::Fixture f;
  f.name = msg.name();
  f.kind = msg.kind();
  f.deleted = msg.deleted();
  f.auto_named = msg.auto_named();
  const auto& s = msg.stamp();
  f.stamp.generation = s.generation();
  f.stamp.revision = s.revision();
  f.stamp.base_revision = s.base_revision();
  f.stamp.base_author = s.base_author();
  f.stamp.base_session = s.base_session();
  f.stamp.author = s.author();
  f.stamp.session = s.session();
  f.stamp.stamp_ns = s.stamp_ns();
  if (f.deleted) return f;  // a tombstone carries no geometry
  f.parent = core::FrameRef::Parse(msg.parent());
  f.pose = FromMsg(msg.pose());
  for (const auto& param : msg.params()) {
    if (f.params.count(param.name())) {
      throw std::invalid_argument("parameter " + param.name() + " appears twice");
    }
    f.params.emplace(param.name(), ParamFromMsg(param));
  }
  return f;
}

}  // namespace jig::dds
