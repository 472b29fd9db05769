#pragma once

#include <jig/idl/planning.h>
#include <jig/plan/plan_result.h>

namespace jig::dds {

/** Plan results (topic jig/plan_results). */
idl::PlanResultMsg ToMsg(const plan::PlanResult& result);
/** @throws std::invalid_argument for a malformed result (positions not a
 *         multiple of the variable count, unknown status). */
plan::PlanResult FromMsg(const idl::PlanResultMsg& msg);

}  // namespace jig::dds
