#pragma once

#include <jig/core/fixture.h>
#include <jig/core/fixture_kind.h>
#include <jig/core/pose.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jig::core {

/** The merge rule every participant applies to concurrent writes of one fixture.
 *
 * Writes are totally ordered by the tuple
 *   (generation, deleted, revision, author, session)
 * compared lexicographically; the greatest wins. So: a later incarnation of a
 * name (a create after a delete) beats everything before it; within one
 * incarnation a tombstone beats every live write (a stale write never
 * resurrects a deleted fixture); otherwise the higher revision wins, and equal
 * revisions are broken by author name, then by the writer's session id.
 * Because this is a total order on writes and every participant keeps the
 * greatest write it has seen, all copies converge whatever order samples
 * arrive in. Returns <0, 0 or >0 like strcmp. */
int CompareWrites(const Fixture& a, const Fixture& b);

/** True when `a` wins over `b` under CompareWrites. */
inline bool Supersedes(const Fixture& a, const Fixture& b) { return CompareWrites(a, b) > 0; }

/** True when `later` was made directly on top of `earlier` (its base is `earlier`). */
bool IsBasedOn(const Fixture& later, const Fixture& earlier);

/** A participant's identity as an author of writes. */
struct Author {
  std::string name;
  std::uint64_t session = 0;
};

/** What applying a received write did. */
struct ApplyResult {
  enum class Status {
    kApplied,    ///< the write is the new winner
    kDuplicate,  ///< the same write was already held
    kStale,      ///< a write that wins over it is already held; nothing changed
  };
  Status status = Status::kStale;
  /** The winner it replaced, when status is kApplied and one was held. */
  std::optional<Fixture> previous;
  /** Set when the replaced winner was written by the `local` author of
   * FixtureStore::Apply and the new winner was not made on top of it: that
   * local edit lost to a concurrent one. */
  bool local_edit_lost = false;
};

/** The winning version (live or tombstone) of every fixture name a participant
 * has seen, and the edits an operator can make on top of it. Not thread-safe. */
class FixtureStore {
 public:
  explicit FixtureStore(const KindRegistry& kinds = KindRegistry::Builtin());

  /** Keeps `incoming` if it wins over the held version of its name.
   * Does not validate: validate samples from the network first.
   * @param local the author whose lost edits are reported in the result. */
  ApplyResult Apply(const Fixture& incoming, const Author& local = {});

  /** The held version, live or tombstone; nullptr if never seen. */
  const Fixture* Find(const std::string& name) const;
  /** The held version if live; nullptr otherwise. */
  const Fixture* FindLive(const std::string& name) const;
  /** Every held version, tombstones included. */
  const FixtureMap& all() const { return fixtures_; }
  /** Live fixture names, sorted. */
  std::vector<std::string> LiveNames() const;
  std::size_t LiveCount() const;

  /** A text digest of the live state (names, kinds, parents, poses, params,
   * revisions), equal on two stores exactly when their live state is equal. */
  std::string Digest() const;

  const KindRegistry& kinds() const { return kinds_; }

  // ---- Local edits. Each returns the new version to publish (and then Apply);
  // the store itself is not changed. Each throws std::invalid_argument with
  // the reason when the edit is refused.

  /** The first `<kind><N>` (N = 1, 2, ...) not held, live or deleted, and not in `avoid`. */
  std::string NextAutoName(const std::string& kind,
                           const std::vector<std::string>& avoid = {}) const;

  /** A new fixture. An empty `name` picks NextAutoName(kind) and marks it auto_named.
   * @throws std::invalid_argument for an unknown kind, a bad name, a live
   *         fixture of that name ("fixture 'X' already exists"), a bad parent
   *         (see CheckParent) or a bad parameter. */
  Fixture PrepareCreate(const Author& author, const std::string& kind, const std::string& name,
                        const FrameRef& parent, const Pose& pose,
                        const std::map<std::string, std::string>& params) const;

  /** New parameters and/or pose for a live fixture.
   * @throws std::invalid_argument "no fixture named 'X'" or a validation error. */
  Fixture PrepareSet(const Author& author, const std::string& name,
                     const std::map<std::string, std::string>& params,
                     const std::optional<Pose>& pose) const;

  /** A new parent (and optionally a pose relative to it).
   * @throws std::invalid_argument for a missing fixture, or a parent refused by CheckParent. */
  Fixture PrepareAttach(const Author& author, const std::string& name, const FrameRef& parent,
                        const std::optional<Pose>& pose) const;

  /** A tombstone.
   * @throws std::invalid_argument "no fixture named 'X'", or "fixture 'X' is the
   *         parent of B, C: attach or delete them first". */
  Fixture PrepareDelete(const Author& author, const std::string& name) const;

 private:
  Fixture NextVersionOf(const Fixture& current, const Author& author) const;

  const KindRegistry& kinds_;
  FixtureMap fixtures_;
};

}  // namespace jig::core
