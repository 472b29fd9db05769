#include "jig/core/frames.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <jig/core/text.h>

namespace jig::core {
namespace {

const Fixture* FindLive(const FixtureMap& fixtures, const std::string& name) {
  const auto it = fixtures.find(name);
  // A tombstone is as good as missing: its pose and parent are meaningless.
  if (it == fixtures.end() || it->second.deleted) return nullptr;
  return &it->second;
}

std::string Chain(const std::vector<std::string>& names) { return Join(names, " -> "); }

}  // namespace

Pose ResolveInWorld(const std::string& name, const FixtureMap& fixtures,
                    const LinkPoseProvider& links) {
  const Fixture* fixture = FindLive(fixtures, name);
  if (fixture == nullptr) throw std::invalid_argument("fixture '" + name + "' does not exist");
  std::vector<std::string> chain{name};
  // Poses from `name` up to its root; the world pose is their product in reverse.
  std::vector<const Pose*> poses{&fixture->pose};
  Pose root = Pose::Identity();
  while (true) {
    const FrameRef& parent = fixture->parent;
    if (parent.kind == FrameRef::Kind::kWorld) break;
    if (parent.kind == FrameRef::Kind::kLink) {
      std::optional<Pose> link_pose;
      if (links) link_pose = links(parent.name);
      if (!link_pose) {
        throw std::invalid_argument("link '" + parent.name + "' of fixture '" + fixture->name +
                                    "' is unknown to the robot model");
      }
      root = *link_pose;
      break;
    }
    if (std::find(chain.begin(), chain.end(), parent.name) != chain.end()) {
      chain.push_back(parent.name);
      throw std::invalid_argument("cycle: " + Chain(chain));
    }
    const Fixture* next = FindLive(fixtures, parent.name);
    if (next == nullptr) {
      throw std::invalid_argument("parent fixture '" + parent.name + "' of '" + fixture->name +
                                  "' does not exist");
    }
    chain.push_back(parent.name);
    poses.push_back(&next->pose);
    fixture = next;
  }
  Pose world = root;
  for (auto it = poses.rbegin(); it != poses.rend(); ++it) world = world * **it;
  return world;
}

void CheckParent(const std::string& name, const FrameRef& parent, const FixtureMap& fixtures) {
  if (parent.kind != FrameRef::Kind::kFixture) return;
  if (parent.name == name) {
    throw std::invalid_argument("fixture '" + name + "' cannot be its own parent");
  }
  const Fixture* next = FindLive(fixtures, parent.name);
  if (next == nullptr) {
    throw std::invalid_argument("parent fixture '" + parent.name + "' of '" + name +
                                "' does not exist");
  }
  std::vector<std::string> chain{name, parent.name};
  while (next->parent.kind == FrameRef::Kind::kFixture) {
    const std::string& up = next->parent.name;
    if (up == name) {
      chain.push_back(name);
      throw std::invalid_argument("parent " + parent.ToString() + " of '" + name +
                                  "' would make a cycle: " + Chain(chain));
    }
    // A cycle that does not go through `name` is not this edit's doing; and a
    // missing ancestor is reported when the fixture is resolved.
    if (std::find(chain.begin(), chain.end(), up) != chain.end()) return;
    next = FindLive(fixtures, up);
    if (next == nullptr) return;
    chain.push_back(up);
  }
}

}  // namespace jig::core
