#pragma once

#include <jig/core/fixture.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace jig::core {

/** A live fixture's parent chain: the fixtures from it up to where the chain
 * ends, and why it ends there. */
struct ParentChain {
  enum class End {
    kWorld,    ///< the top fixture's parent is the world
    kLink,     ///< the top fixture's parent is robot link `end_name`
    kMissing,  ///< fixture `end_name` (a parent, or the start) is missing or deleted
    kCycle,    ///< the top fixture's parent `end_name` is already in the chain
  };
  std::vector<const Fixture*> fixtures;  ///< the start first; empty when it is missing
  End end = End::kWorld;
  std::string end_name;

  /** The names of `fixtures`, in order. */
  std::vector<std::string> Names() const;
  /** The start's pose in the frame the chain ends in (the world or the link): the
   * product of the fixtures' poses, top first; with `end_frame` (that frame's own
   * pose) in front, the start's pose where `end_frame` is expressed. */
  Pose InEndFrame(const Pose& end_frame = Pose::Identity()) const;
};

/** Walks the parents of fixture `name` through the live fixtures of `fixtures`
 * (the one walk of fixture frames in jig; it never throws). */
ParentChain WalkParents(const std::string& name, const FixtureMap& fixtures);

/** World pose of a robot link, or nullopt when the link is unknown.
 * The robot model fills this in; without one, every link is unknown. */
using LinkPoseProvider = std::function<std::optional<Pose>(const std::string& link)>;

/** Resolves the world pose of live fixture `name` by walking its parents.
 * @throws std::invalid_argument when the fixture or a parent is missing or
 *         deleted, a link is unknown to `links`, or the parents form a cycle;
 *         the message names the chain, e.g. "cycle: A -> B -> A". */
Pose ResolveInWorld(const std::string& name, const FixtureMap& fixtures,
                    const LinkPoseProvider& links);

/** The world pose at the start of a chain already walked (so a caller that looks
 * at the chain first does not walk it again). @throws as ResolveInWorld. */
Pose ResolveInWorld(const ParentChain& chain, const LinkPoseProvider& links);

/** Checks that live fixtures in `fixtures` plus `name` with parent `parent`
 * form no cycle and that a fixture parent exists and is live.
 * @throws std::invalid_argument "fixture 'A' cannot be its own parent",
 *         "parent fixture 'B' of 'A' does not exist", "parent fixture:B of 'A'
 *         would make a cycle: A -> B -> C -> A". */
void CheckParent(const std::string& name, const FrameRef& parent, const FixtureMap& fixtures);

/** A parent cycle among live fixtures. Each edit is checked by CheckParent against what
 * its author knew, so only concurrent attaches by different authors make one (A under B
 * by one, B under A by another).
 *
 * The rule, the same at every replica because it reads only the winning versions: of the
 * cycle's members, the one whose winning write is the latest by (revision, author,
 * session), then by name, is `undone`: its author's session detaches it back to the parent
 * it had before that edit (FixtureSession does, at reception). */
struct ParentCycle {
  /** From `undone` along its parents, each member once: undone -> parent -> ... */
  std::vector<std::string> members;
  std::string undone;
  std::string undone_author;  ///< the author of undone's winning write
  std::uint64_t undone_session = 0;
  std::uint64_t undone_revision = 0;

  /** "A -> B -> A". */
  std::string Text() const;
};

/** True when `a`'s write is later than `b`'s under the cycle rule: (revision, author,
 * session, name), compared in that order. */
bool LaterInCycle(const Fixture& a, const Fixture& b);

/** The parent cycle that live fixture `name` is a member of; nullopt if none (also when
 * its chain only runs into a cycle it is not part of). */
std::optional<ParentCycle> FindParentCycle(const std::string& name, const FixtureMap& fixtures);

/** Every parent cycle among the live fixtures, each once, sorted by `undone`. */
std::vector<ParentCycle> FindParentCycles(const FixtureMap& fixtures);

}  // namespace jig::core
