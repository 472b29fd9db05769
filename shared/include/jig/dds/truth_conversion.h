#pragma once

#include <jig/dds/truth_types.h>
#include <jig/idl/truth.h>

namespace jig::dds {

/** The task objects' truth to its wire form (topic jig/truth). An object's trace goes
 * out as given (the sender leaves it empty when it did not grow). */
idl::TaskTruthMsg ToMsg(const TaskTruthView& truth);

/** Wire form to the truth (valid); an object whose trace was not sent has an empty
 * trace and its trace_count.
 * @throws std::invalid_argument when a pose is malformed. */
TaskTruthView FromMsg(const idl::TaskTruthMsg& msg);

}  // namespace jig::dds
