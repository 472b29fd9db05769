#pragma once

#include <jig/idl/activity.h>

#include <cstdint>
#include <string>

namespace jig::dds {

/** Who is doing what to which fixture. */
struct Activity {
  std::string operator_name;
  std::string fixture;  ///< empty when idle
  std::string action;   ///< "editing", "idle"
  std::int64_t stamp_ns = 0;
};

idl::ActivityMsg ToMsg(const Activity& activity);
Activity FromMsg(const idl::ActivityMsg& msg);

}  // namespace jig::dds
