#pragma once

#include <jig/idl/fact.h>

#include <cstdint>
#include <string>

namespace jig::dds {

/** A world-model fact as one operator set it. */
struct FactSetting {
  std::string name;
  bool holds = false;
  std::string operator_name;
  std::uint64_t session = 0;  ///< the setter's session
  std::int64_t stamp_ns = 0;  ///< wall clock, ns since the epoch

  /** Whether this setting supersedes `other` (a later stamp; the session breaks a tie). */
  bool Newer(const FactSetting& other) const {
    return stamp_ns != other.stamp_ns ? stamp_ns > other.stamp_ns : session > other.session;
  }
};

idl::FactMsg ToMsg(const FactSetting& fact);
FactSetting FromMsg(const idl::FactMsg& msg);

}  // namespace jig::dds
