#pragma once

#include <functional>
#include <optional>
#include <string>

#include "jig/core/fixture.h"

namespace jig::core {

/** World pose of a robot link, or nullopt when the link is unknown.
 * The robot model fills this in; without one, every link is unknown. */
using LinkPoseProvider = std::function<std::optional<Pose>(const std::string& link)>;

/** Resolves the world pose of live fixture `name` by walking its parents.
 * @throws std::invalid_argument when the fixture or a parent is missing or
 *         deleted, a link is unknown to `links`, or the parents form a cycle;
 *         the message names the chain, e.g. "cycle: A -> B -> A". */
Pose ResolveInWorld(const std::string& name, const FixtureMap& fixtures,
                    const LinkPoseProvider& links);

/** Checks that live fixtures in `fixtures` plus `name` with parent `parent`
 * form no cycle and that a fixture parent exists and is live.
 * @throws std::invalid_argument "fixture 'A' cannot be its own parent",
 *         "parent fixture 'B' of 'A' does not exist", "parent fixture:B of 'A'
 *         would make a cycle: A -> B -> C -> A". */
void CheckParent(const std::string& name, const FrameRef& parent, const FixtureMap& fixtures);

}  // namespace jig::core
