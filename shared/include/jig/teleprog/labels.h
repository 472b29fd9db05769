#pragma once

#include <jig/teleprog/command.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace jig::teleprog {

/** The symbolically labelled places a command's position can be relative to:
 * fixture features (a frame: position and axes) and contacts (a position, world
 * axes). The station keeps the places of its model; the remote site keeps the
 * same labels with what it sensed (where the contact really was), so "2 cm above
 * the contact" means the same to both even where the model is wrong. */
class LabelTable {
 public:
  /** Adds or moves fixture feature `name` (world frame of the feature).
   * @throws std::invalid_argument "label name 'NAME' is longer than 11 characters"
   *         or "label name must not be empty". */
  void SetFixture(const std::string& name, const Eigen::Isometry3d& frame);
  /** Adds or moves the contact of command `id` (m, world). */
  void SetContact(std::uint32_t id, const Eigen::Vector3d& position);
  /** Forgets the contact of command `id` (its command was undone); no-op if unknown. */
  void RemoveContact(std::uint32_t id);

  bool Has(const LabelRef& label) const;
  /** The label's frame in the world; the world frame for LabelRef::World().
   * @throws std::invalid_argument "no label 'fixture:Hole9' (known: world,
   *         fixture:Hole1, contact:3)". */
  Eigen::Isometry3d Frame(const LabelRef& label) const;
  /** `local` (m, in the label's frame) in the world. @throws as Frame. */
  Eigen::Vector3d ToWorld(const LabelRef& label, const Eigen::Vector3d& local) const;
  /** A world direction in the label's frame. @throws as Frame. */
  Eigen::Vector3d DirectionIn(const LabelRef& label, const Eigen::Vector3d& world) const;
  /** "world", then every fixture label, then every contact label. */
  std::vector<std::string> Names() const;
  const std::map<std::string, Eigen::Isometry3d>& fixtures() const { return fixtures_; }
  const std::map<std::uint32_t, Eigen::Vector3d>& contacts() const { return contacts_; }

 private:
  std::map<std::string, Eigen::Isometry3d> fixtures_;
  std::map<std::uint32_t, Eigen::Vector3d> contacts_;
};

}  // namespace jig::teleprog
