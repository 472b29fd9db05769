#pragma once

#include <jig/idl/planning.h>

#include "jig/planning/plan_request.h"

namespace jig::dds {

/** Plan requests (topic jig/plan_requests). */
idl::PlanRequestMsg ToMsg(const planning::PlanRequest& request);
/** @throws std::invalid_argument for a malformed request (a step without to=). */
planning::PlanRequest FromMsg(const idl::PlanRequestMsg& msg);

}  // namespace jig::dds
