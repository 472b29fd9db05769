#pragma once

#include <jig/core/frame_ref.h>
#include <jig/core/param.h>
#include <jig/core/pose.h>

#include <cstdint>
#include <map>
#include <string>

namespace jig::core {

/** Who wrote a version of a fixture, and from which version.
 *
 * The order used to merge concurrent writes (see fixture_store.h) reads these
 * fields only. */
struct WriteStamp {
  std::uint32_t generation =
      0;  ///< incarnation of the name: a create after a delete starts a new one
  std::uint64_t revision = 0;  ///< 1 for a create, base_revision + 1 for every later write
  std::uint64_t base_revision =
      0;                           ///< the revision this write was made from (0 for a first create)
  std::string base_author;         ///< author of the version this write was made from
  std::uint64_t base_session = 0;  ///< session of the version this write was made from
  std::string author;              ///< operator name
  std::uint64_t session = 0;       ///< random id of the writing process; last tie-breaker
  std::int64_t stamp_ns = 0;       ///< wall-clock commit time (ns since the epoch); not ordered on
};

/** One version of a named spatial object shared among operators.
 *
 * `params` holds every parameter of the kind once validated (defaults filled).
 * A deleted fixture is a tombstone: name, kind and stamp are kept, the rest is
 * meaningless. */
struct Fixture {
  std::string name;
  std::string kind;
  FrameRef parent;
  Pose pose;  ///< relative to `parent`
  ParamMap params;
  bool deleted = false;
  bool auto_named = false;  ///< the name was chosen by the client, which may rename on collision
  WriteStamp stamp;
};

/** Fixtures by name (live ones and tombstones, as a store holds them). */
using FixtureMap = std::map<std::string, Fixture>;

/** Exact equality of content and stamp. */
bool operator==(const Fixture& a, const Fixture& b);
inline bool operator!=(const Fixture& a, const Fixture& b) { return !(a == b); }

}  // namespace jig::core
