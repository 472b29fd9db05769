#include <jig/core/fixture.h>

namespace jig::core {
namespace {

bool StampEquals(const WriteStamp& a, const WriteStamp& b) {
  return a.generation == b.generation && a.revision == b.revision &&
         a.base_revision == b.base_revision && a.author == b.author && a.session == b.session &&
         a.stamp_ns == b.stamp_ns;
}

bool PoseEquals(const Pose& a, const Pose& b) {
  // Exact: the same coefficients, not the same rotation (q and -q differ here).
  return a.position == b.position && a.orientation.coeffs() == b.orientation.coeffs();
}

bool ParamsEqual(const ParamMap& a, const ParamMap& b) {
  if (a.size() != b.size()) return false;
  for (auto ia = a.begin(), ib = b.begin(); ia != a.end(); ++ia, ++ib) {
    if (ia->first != ib->first || !ParamEquals(ia->second, ib->second)) return false;
  }
  return true;
}

}  // namespace

bool operator==(const Fixture& a, const Fixture& b) {
  return a.name == b.name && a.kind == b.kind && a.parent == b.parent &&
         PoseEquals(a.pose, b.pose) && ParamsEqual(a.params, b.params) && a.deleted == b.deleted &&
         a.auto_named == b.auto_named && StampEquals(a.stamp, b.stamp);
}

}  // namespace jig::core
