#pragma once

#include <jig/idl/planning.h>
#include <jig/plan/plan_request.h>

namespace jig::dds {

/** Plan requests (topic jig/plan_requests). */
idl::PlanRequestMsg ToMsg(const plan::PlanRequest& request);
/** @throws std::invalid_argument for a malformed request (a step without to=). */
plan::PlanRequest FromMsg(const idl::PlanRequestMsg& msg);

}  // namespace jig::dds
