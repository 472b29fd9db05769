#pragma once

#include <jig/core/fixture.h>
#include <jig/idl/fixture.h>

namespace jig::dds {

/** Domain fixture to its wire form (topic jig/fixtures). */
idl::FixtureMsg ToMsg(const core::Fixture& fixture);

/** Wire form to a domain fixture. Checks the shape only (parent syntax,
 * parameter arity, quaternion); validate the result against the kind registry.
 * @throws std::invalid_argument describing what is malformed. */
core::Fixture FromMsg(const idl::FixtureMsg& msg);

}  // namespace jig::dds
