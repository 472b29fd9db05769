#include <jig/core/frames.h>
#include <jig/core/text.h>

#include <stdexcept>
#include <vector>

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

std::vector<std::string> ParentChain::Names() const {
  std::vector<std::string> names;
  names.reserve(fixtures.size());
  for (const Fixture* f : fixtures) names.push_back(f->name);
  return names;
}

Pose ParentChain::InEndFrame(const Pose& end_frame) const {
  Pose pose = end_frame;
  for (auto it = fixtures.rbegin(); it != fixtures.rend(); ++it) pose = pose * (*it)->pose;
  return pose;
}

ParentChain WalkParents(const std::string& name, const FixtureMap& fixtures) {
  ParentChain chain;
  const Fixture* fixture = FindLive(fixtures, name);
  if (fixture == nullptr) {
    chain.end = ParentChain::End::kMissing;
    chain.end_name = name;
    return chain;
  }
  chain.fixtures.push_back(fixture);
  while (true) {
    const FrameRef& parent = fixture->parent;
    chain.end_name = parent.name;
    if (parent.kind == FrameRef::Kind::kWorld) {
      chain.end = ParentChain::End::kWorld;
      return chain;
    }
    if (parent.kind == FrameRef::Kind::kLink) {
      chain.end = ParentChain::End::kLink;
      return chain;
    }
    for (const Fixture* seen : chain.fixtures) {
      if (seen->name == parent.name) {
        chain.end = ParentChain::End::kCycle;
        return chain;
      }
    }
    fixture = FindLive(fixtures, parent.name);
    if (fixture == nullptr) {
      chain.end = ParentChain::End::kMissing;
      return chain;
    }
    chain.fixtures.push_back(fixture);
  }
}

Pose ResolveInWorld(const std::string& name, const FixtureMap& fixtures,
                    const LinkPoseProvider& links) {
  return ResolveInWorld(WalkParents(name, fixtures), links);
}

Pose ResolveInWorld(const ParentChain& chain, const LinkPoseProvider& links) {
  if (chain.fixtures.empty()) {
    throw std::invalid_argument("fixture '" + chain.end_name + "' does not exist");
  }
  const std::string& top = chain.fixtures.back()->name;
  switch (chain.end) {
    case ParentChain::End::kWorld:
      return chain.InEndFrame();
    case ParentChain::End::kLink: {
      std::optional<Pose> link_pose;
      if (links) link_pose = links(chain.end_name);
      if (!link_pose) {
        throw std::invalid_argument("link '" + chain.end_name + "' of fixture '" + top +
                                    "' is unknown to the robot model");
      }
      return chain.InEndFrame(*link_pose);
    }
    case ParentChain::End::kMissing:
      throw std::invalid_argument("parent fixture '" + chain.end_name + "' of '" + top +
                                  "' does not exist");
    case ParentChain::End::kCycle: {
      std::vector<std::string> names = chain.Names();
      names.push_back(chain.end_name);
      throw std::invalid_argument("cycle: " + Chain(names));
    }
  }
  throw std::logic_error("ResolveInWorld: unknown end of a parent chain");
}

void CheckParent(const std::string& name, const FrameRef& parent, const FixtureMap& fixtures) {
  if (parent.kind != FrameRef::Kind::kFixture) return;
  if (parent.name == name) {
    throw std::invalid_argument("fixture '" + name + "' cannot be its own parent");
  }
  const ParentChain chain = WalkParents(parent.name, fixtures);
  if (chain.fixtures.empty()) {
    throw std::invalid_argument("parent fixture '" + parent.name + "' of '" + name +
                                "' does not exist");
  }
  // The new parent's chain reaching `name` (as it is now, or where it would be
  // missing) closes a cycle. A cycle that does not go through `name` is not this
  // edit's doing, and a missing ancestor is reported when the fixture is resolved.
  std::vector<std::string> names{name};
  for (const Fixture* f : chain.fixtures) {
    if (f->name == name) break;
    names.push_back(f->name);
  }
  const bool reaches = names.size() <= chain.fixtures.size() ||
                       (chain.end == ParentChain::End::kMissing && chain.end_name == name);
  if (!reaches) return;
  names.push_back(name);
  throw std::invalid_argument("parent " + parent.ToString() + " of '" + name +
                              "' would make a cycle: " + Chain(names));
}

std::string ParentCycle::Text() const {
  std::vector<std::string> names = members;
  if (!names.empty()) names.push_back(names.front());
  return Chain(names);
}

bool LaterInCycle(const Fixture& a, const Fixture& b) {
  if (a.stamp.revision != b.stamp.revision) return a.stamp.revision > b.stamp.revision;
  if (const int c = a.stamp.author.compare(b.stamp.author)) return c > 0;
  if (a.stamp.session != b.stamp.session) return a.stamp.session > b.stamp.session;
  return a.name > b.name;
}

std::optional<ParentCycle> FindParentCycle(const std::string& name, const FixtureMap& fixtures) {
  const ParentChain chain = WalkParents(name, fixtures);
  // A member's own walk comes back to it; a fixture that only hangs below a cycle ends
  // at a member that is not itself.
  if (chain.end != ParentChain::End::kCycle || chain.end_name != name) return std::nullopt;
  const Fixture* undone = chain.fixtures.front();
  for (const Fixture* f : chain.fixtures) {
    if (LaterInCycle(*f, *undone)) undone = f;
  }
  ParentCycle cycle;
  cycle.undone = undone->name;
  cycle.undone_author = undone->stamp.author;
  cycle.undone_session = undone->stamp.session;
  cycle.undone_revision = undone->stamp.revision;
  // The same members, starting at the undone one (as its own walk lists them).
  cycle.members = WalkParents(undone->name, fixtures).Names();
  return cycle;
}

std::vector<ParentCycle> FindParentCycles(const FixtureMap& fixtures) {
  std::vector<ParentCycle> cycles;
  for (const auto& [name, fixture] : fixtures) {
    std::optional<ParentCycle> cycle = FindParentCycle(name, fixtures);
    // Each cycle once: as seen from the member it undoes.
    if (cycle && cycle->undone == name) cycles.push_back(std::move(*cycle));
  }
  return cycles;
}

}  // namespace jig::core
