#include <jig/core/clock.h>
#include <jig/core/fixture_store.h>
#include <jig/core/frames.h>

#include <chrono>
#include <sstream>
#include <stdexcept>
#include <tuple>

namespace jig::core {
namespace {

template <typename T>
int Cmp(const T& a, const T& b) {
  return a < b ? -1 : (b < a ? 1 : 0);
}

}  // namespace

int CompareWrites(const Fixture& a, const Fixture& b) {
  if (int c = Cmp(a.stamp.generation, b.stamp.generation)) return c;
  if (int c = Cmp(a.deleted, b.deleted)) return c;
  if (int c = Cmp(a.stamp.revision, b.stamp.revision)) return c;
  if (int c = a.stamp.author.compare(b.stamp.author)) return c < 0 ? -1 : 1;
  return Cmp(a.stamp.session, b.stamp.session);
}

bool IsBasedOn(const Fixture& later, const Fixture& earlier) {
  return later.stamp.base_revision == earlier.stamp.revision &&
         later.stamp.base_author == earlier.stamp.author &&
         later.stamp.base_session == earlier.stamp.session;
}

FixtureStore::FixtureStore(const KindRegistry& kinds) : kinds_(kinds) {}

ApplyResult FixtureStore::Apply(const Fixture& incoming, const Author& local) {
  ApplyResult result;
  auto it = fixtures_.find(incoming.name);
  if (it == fixtures_.end()) {
    fixtures_.emplace(incoming.name, incoming);
    result.status = ApplyResult::Status::kApplied;
    return result;
  }
  const int order = CompareWrites(incoming, it->second);
  if (order < 0) {
    result.status = ApplyResult::Status::kStale;
    return result;
  }
  if (order == 0) {
    result.status = ApplyResult::Status::kDuplicate;
    return result;
  }
  const Fixture& held = it->second;
  // A local edit lost when a write that was not made on top of it replaces it.
  // A write whose base is newer than the local edit was made by someone who had
  // already seen at least that revision, so it is a normal later edit.
  const bool held_is_local =
      !local.name.empty() && held.stamp.author == local.name && held.stamp.session == local.session;
  if (held_is_local && !IsBasedOn(incoming, held)) {
    const bool newer_base = incoming.stamp.generation == held.stamp.generation &&
                            incoming.stamp.base_revision > held.stamp.revision;
    result.local_edit_lost = !newer_base;
  }
  result.previous = held;
  it->second = incoming;
  result.status = ApplyResult::Status::kApplied;
  return result;
}

const Fixture* FixtureStore::Find(const std::string& name) const {
  auto it = fixtures_.find(name);
  return it == fixtures_.end() ? nullptr : &it->second;
}

const Fixture* FixtureStore::FindLive(const std::string& name) const {
  const Fixture* f = Find(name);
  return (f && !f->deleted) ? f : nullptr;
}

std::vector<std::string> FixtureStore::LiveNames() const {
  std::vector<std::string> names;
  for (const auto& [name, f] : fixtures_) {
    if (!f.deleted) names.push_back(name);
  }
  return names;
}

std::size_t FixtureStore::LiveCount() const {
  std::size_t n = 0;
  for (const auto& entry : fixtures_) n += entry.second.deleted ? 0 : 1;
  return n;
}

std::string FixtureStore::Digest() const {
  std::ostringstream out;
  for (const auto& [name, f] : fixtures_) {
    if (f.deleted) continue;
    out << name << '|' << f.kind << '|' << f.parent.ToString() << '|' << f.pose.ToString() << '|'
        << f.stamp.generation << '.' << f.stamp.revision << '.' << f.stamp.author << '.'
        << f.stamp.session;
    for (const auto& [pname, value] : f.params) out << '|' << pname << '=' << FormatParam(value);
    out << '\n';
  }
  return out.str();
}

std::string FixtureStore::NextAutoName(const std::string& kind,
                                       const std::vector<std::string>& avoid) const {
  for (int n = 1;; ++n) {
    std::string candidate = kind + std::to_string(n);
    if (fixtures_.count(candidate)) continue;
    bool avoided = false;
    for (const auto& a : avoid) avoided = avoided || a == candidate;
    if (!avoided) return candidate;
  }
}

Fixture FixtureStore::NextVersionOf(const Fixture& current, const Author& author) const {
  Fixture next = current;
  next.stamp.base_revision = current.stamp.revision;
  next.stamp.base_author = current.stamp.author;
  next.stamp.base_session = current.stamp.session;
  next.stamp.revision = current.stamp.revision + 1;
  next.stamp.author = author.name;
  next.stamp.session = author.session;
  next.stamp.stamp_ns = core::WallClockNs();
  return next;
}

Fixture FixtureStore::PrepareCreate(const Author& author, const std::string& kind,
                                    const std::string& name, const FrameRef& parent,
                                    const Pose& pose,
                                    const std::map<std::string, std::string>& params) const {
  kinds_.Get(kind);  // refuses an unknown kind before anything else
  Fixture f;
  f.kind = kind;
  if (name.empty()) {
    f.name = NextAutoName(kind);
    f.auto_named = true;
  } else {
    CheckName(name);
    f.name = name;
  }
  const Fixture* held = Find(f.name);
  if (held && !held->deleted) {
    throw std::invalid_argument("fixture '" + f.name + "' already exists");
  }
  CheckParent(f.name, parent, fixtures_);
  f.parent = parent;
  f.pose = pose;
  kinds_.ApplyParams(f, params);
  if (held) {
    // Re-creating a deleted name starts a new incarnation that beats its tombstone.
    f = [&] {
      Fixture next = NextVersionOf(*held, author);
      next.kind = f.kind;
      next.parent = f.parent;
      next.pose = f.pose;
      next.params = f.params;
      next.auto_named = f.auto_named;
      next.deleted = false;
      next.stamp.generation = held->stamp.generation + 1;
      return next;
    }();
  } else {
    f.stamp.generation = 1;
    f.stamp.revision = 1;
    f.stamp.author = author.name;
    f.stamp.session = author.session;
    f.stamp.stamp_ns = core::WallClockNs();
  }
  return f;
}

Fixture FixtureStore::PrepareSet(const Author& author, const std::string& name,
                                 const std::map<std::string, std::string>& params,
                                 const std::optional<Pose>& pose) const {
  const Fixture* held = FindLive(name);
  if (!held) throw std::invalid_argument("no fixture named '" + name + "'");
  Fixture next = NextVersionOf(*held, author);
  if (pose) next.pose = *pose;
  kinds_.ApplyParams(next, params);
  return next;
}

Fixture FixtureStore::PrepareAttach(const Author& author, const std::string& name,
                                    const FrameRef& parent, const std::optional<Pose>& pose) const {
  const Fixture* held = FindLive(name);
  if (!held) throw std::invalid_argument("no fixture named '" + name + "'");
  CheckParent(name, parent, fixtures_);
  Fixture next = NextVersionOf(*held, author);
  next.parent = parent;
  if (pose) next.pose = *pose;
  kinds_.Validate(next);
  return next;
}

Fixture FixtureStore::PrepareDelete(const Author& author, const std::string& name) const {
  const Fixture* held = FindLive(name);
  if (!held) throw std::invalid_argument("no fixture named '" + name + "'");
  std::string children;
  for (const auto& [other, f] : fixtures_) {
    if (!f.deleted && f.parent.kind == FrameRef::Kind::kFixture && f.parent.name == name) {
      children += (children.empty() ? "" : ", ") + other;
    }
  }
  if (!children.empty()) {
    throw std::invalid_argument("fixture '" + name + "' is the parent of " + children +
                                ": attach or delete them first");
  }
  Fixture next = NextVersionOf(*held, author);
  next.deleted = true;
  return next;
}

}  // namespace jig::core
