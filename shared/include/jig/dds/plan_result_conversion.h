#pragma once

#include <jig/idl/planning.h>

#include "jig/planning/plan_result.h"

namespace jig::dds {

/** Plan results (topic jig/plan_results). */
idl::PlanResultMsg ToMsg(const planning::PlanResult& result);
/** @throws std::invalid_argument for a malformed result (positions not a
 *         multiple of the variable count, unknown status). */
planning::PlanResult FromMsg(const idl::PlanResultMsg& msg);

}  // namespace jig::dds
