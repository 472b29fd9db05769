#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/teleprog/labels.h>

#include <stdexcept>

namespace jig::teleprog {

void LabelTable::SetFixture(const std::string& name, const Eigen::Isometry3d& frame) {
  if (name.empty()) throw std::invalid_argument("label name must not be empty");
  if (name.size() > kMaxLabelName) {
    throw std::invalid_argument(
        fmt::format("label name '{}' is longer than {} characters", name, kMaxLabelName));
  }
  fixtures_[name] = frame;
}

void LabelTable::SetContact(std::uint32_t id, const Eigen::Vector3d& position) {
  contacts_[id] = position;
}

void LabelTable::RemoveContact(std::uint32_t id) { contacts_.erase(id); }

bool LabelTable::Has(const LabelRef& label) const {
  switch (label.kind) {
    case LabelRef::Kind::kWorld:
      return true;
    case LabelRef::Kind::kFixture:
      return fixtures_.count(label.name) > 0;
    case LabelRef::Kind::kContact:
      return contacts_.count(label.contact) > 0;
  }
  return false;
}

Eigen::Isometry3d LabelTable::Frame(const LabelRef& label) const {
  switch (label.kind) {
    case LabelRef::Kind::kWorld:
      return Eigen::Isometry3d::Identity();
    case LabelRef::Kind::kFixture: {
      auto it = fixtures_.find(label.name);
      if (it != fixtures_.end()) return it->second;
      break;
    }
    case LabelRef::Kind::kContact: {
      auto it = contacts_.find(label.contact);
      if (it != contacts_.end()) {
        return Eigen::Isometry3d(Eigen::Translation3d(it->second));
      }
      break;
    }
  }
  throw std::invalid_argument(
      fmt::format("no label '{}' (known: {})", label.ToString(), core::Join(Names())));
}

Eigen::Vector3d LabelTable::ToWorld(const LabelRef& label, const Eigen::Vector3d& local) const {
  return Frame(label) * local;
}

Eigen::Vector3d LabelTable::DirectionIn(const LabelRef& label, const Eigen::Vector3d& world) const {
  return Frame(label).linear().transpose() * world;
}

std::vector<std::string> LabelTable::Names() const {
  std::vector<std::string> names = {"world"};
  for (const auto& [name, frame] : fixtures_) names.push_back("fixture:" + name);
  for (const auto& [id, p] : contacts_) names.push_back(fmt::format("contact:{}", id));
  return names;
}

}  // namespace jig::teleprog
