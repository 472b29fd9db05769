#pragma once

#include <jig/core/fixture_store.h>
#include <jig/core/frames.h>
#include <jig/dds/activity_conversion.h>
#include <jig/dds/endpoint.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/dds/participant.h>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace jig::dds {

/** Something that happened to the shared fixtures, as one participant saw it. */
struct SessionEvent {
  enum class Type {
    kCreated,       ///< a remote create was applied
    kUpdated,       ///< a remote edit was applied
    kDeleted,       ///< a remote delete was applied
    kConflictLost,  ///< a local edit lost to a concurrent one (fixture, author = winner)
    kRenamed,       ///< a local auto-named create collided and was re-created as `detail`
    kDropped,       ///< an invalid sample was dropped (detail = reason)
    kActivity,      ///< an operator started or stopped editing (author, fixture, detail = action)
    /** Received edits made a parent cycle (core::ParentCycle): fixture = the one undone,
     * author and revision = its undone write, detail = the cycle, who made it and the rule. */
    kParentCycle,
  };
  Type type = Type::kUpdated;
  std::string fixture;
  std::string author;
  std::uint64_t revision = 0;
  std::uint64_t lost_revision = 0;  ///< kConflictLost: the revision of the local edit that lost
  std::string detail;
  std::int64_t applied_ns = 0;  ///< wall clock when applied here
  std::int64_t written_ns = 0;  ///< wall clock of the write (the author's commit)
};

const char* EventTypeName(SessionEvent::Type type);

/** A random 64-bit session id for an author of fixtures (each process its own). */
std::uint64_t NewSessionId();

/** The DDS partition a fixtures writer of session `session` publishes in, and the
 * partition patterns its reader subscribes to: every writer's partition but its
 * own, so a session's writer does not also send each edit to its own reader; and
 * `jig.foreign.*`, where writers of DDS implementations whose partition patterns know only
 * `*` and `?` (Cyclone DDS) write. */
std::string FixturesWriterPartition(std::uint64_t session);
std::vector<std::string> FixturesReaderPartitions(std::uint64_t session);

/** The fixtures shared on one DDS domain, as seen and edited by one author.
 *
 * Local edits are validated, published and applied here; received samples are
 * validated (invalid ones are dropped with a kDropped event) and merged by
 * core::CompareWrites. When a new reader matches, this session re-publishes the
 * versions its writer does not hold yet, so a late joiner gets every fixture
 * from whoever is still running.
 *
 * Every received version that wins is checked for a parent cycle (concurrent attaches
 * by different operators); each replica tells its operator (kParentCycle), and the
 * session whose edit the rule of core::ParentCycle undoes writes the fix: the fixture
 * back under the parent and at the pose it had before that edit (to the world, at its
 * world pose then, if that parent would close a cycle again). Thread-safe. */
class FixtureSession {
 public:
  using EventHandler = std::function<void(const SessionEvent&)>;

  /** @param on_event called from a middleware or worker thread; must not block long.
   * @throws std::runtime_error when the DDS entities cannot be created. */
  FixtureSession(Participant& participant, core::Author author, EventHandler on_event);
  ~FixtureSession();
  FixtureSession(const FixtureSession&) = delete;
  FixtureSession& operator=(const FixtureSession&) = delete;

  const core::Author& author() const { return author_; }

  // ---- Local edits: each validates, publishes and applies, and returns the
  // committed version. @throws std::invalid_argument when refused (nothing is
  // published then), std::runtime_error when the middleware refuses the write.
  core::Fixture Create(const std::string& kind, const std::string& name,
                       const core::FrameRef& parent, const core::Pose& pose,
                       const std::map<std::string, std::string>& params);
  core::Fixture Set(const std::string& name, const std::map<std::string, std::string>& params,
                    const std::optional<core::Pose>& pose);
  core::Fixture Attach(const std::string& name, const core::FrameRef& parent,
                       const std::optional<core::Pose>& pose);
  core::Fixture Delete(const std::string& name);

  /** Publishes and applies an already-built version as is (the store's reload,
   * relays). Received-sample validation applies. @return false if dropped. */
  bool Inject(const core::Fixture& fixture);

  /** Publishes this author's activity (fixture empty = idle). */
  void PublishActivity(const std::string& fixture, const std::string& action);

  // ---- Reads.
  std::optional<core::Fixture> Get(const std::string& name) const;  ///< live only
  std::vector<core::Fixture> Live() const;
  std::vector<core::Fixture> All() const;  ///< tombstones included
  std::string Digest() const;
  std::map<std::string, Activity> Activities() const;
  /** Runs `read` on the store under the session's lock. */
  void Read(const std::function<void(const core::FixtureStore&)>& read) const;

  /** Waits until a version (live or deleted) of every name in `names` is known
   * here, or `timeout` passes; true if all are. Empty names are skipped. */
  bool WaitForNames(const std::vector<std::string>& names, std::chrono::milliseconds timeout) const;

  /** Waits until `done(store)` holds or `timeout` passes; true if it holds. */
  bool WaitUntil(const std::function<bool(const core::FixtureStore&)>& done,
                 std::chrono::milliseconds timeout) const;

  /** Waits until every matched reader acknowledged every write; true if they did within `timeout`.
   */
  bool Flush(std::chrono::milliseconds timeout) const;

  /** Number of matched readers of the fixtures topic: the other participants'
   * (a session's writer does not match its own reader). */
  int MatchedReaders() const;

  /** Called for every version that becomes the winner (local or remote), one call at a
   * time and under none of the session's other locks; at once for every version that won
   * before it was set. */
  void SetOnApplied(std::function<void(const core::Fixture&)> on_applied);

 private:
  class ReaderListener;
  class WriterListener;
  class ActivityListener;

  void StopWorker();
  core::Fixture Commit(core::Fixture version);  // caller holds publish_mutex_
  // The version `prepare` makes from the store (under the lock), committed.
  core::Fixture PrepareAndCommit(
      const std::function<core::Fixture(const core::FixtureStore&)>& prepare);
  static bool IsCreateCollision(const core::Fixture& lost, const core::Fixture& winner);
  void RenameLater(const core::Fixture& mine, const std::string& taken);
  // The parent cycle `name` (just applied) is in, told; undone later if the edit is ours.
  void CheckCycle(const std::string& name);
  void UndoLater(const core::ParentCycle& cycle);
  void Publish(const core::Fixture& version);
  void Publish(const core::Fixture& version, idl::FixtureMsg msg);
  void OnSamples();
  void OnActivity();
  void RelayMissing();
  // The fixtures reader's match status changed: `count` writers matched now, `writer` the
  // last one that came or went. True when some went.
  bool WriterMatched(const eprosima::fastdds::dds::InstanceHandle_t& writer, int count);
  void Post(std::function<void()> task);
  void WorkerLoop();
  void Emit(const std::vector<SessionEvent>& events);

  Participant& participant_;
  core::Author author_;
  EventHandler on_event_;
  void Applied(const core::Fixture& version);
  std::mutex applied_mutex_;  // guards on_applied_ and serialises its calls
  std::function<void(const core::Fixture&)> on_applied_;

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  core::FixtureStore store_;
  std::map<std::string, Activity> activities_;
  // What this session's writer last wrote per instance (author/session/revision),
  // so a relay writes only what its history lacks.
  std::map<std::string, std::tuple<std::uint32_t, std::uint64_t, std::string, std::uint64_t, bool>>
      written_;
  // Which writer delivered each fixture's winning version, and the writers seen to go: one
  // not gone keeps that version in its history for late joiners, so only what a vanished
  // writer delivered needs relaying. Without this every session re-published every peer's
  // fixture on each match, and N sessions' histories each held all F fixtures: N * N * F
  // samples for the next joiner. (Gone, not matched: a sample can arrive before its
  // writer's match is reported.)
  std::map<std::string, eprosima::fastdds::dds::InstanceHandle_t> delivered_by_;
  std::set<eprosima::fastdds::dds::InstanceHandle_t> gone_writers_;
  bool relay_all_ = false;  // several writers went at once: which ones is not known
  int matched_writers_ = 0;

  // Before each of this session's attaches: the version it replaced and its world pose
  // then (when it resolved without a robot), by name, with the revision the attach wrote.
  struct BeforeAttach {
    std::uint64_t revision = 0;
    core::Fixture previous;
    std::optional<core::Pose> world;
  };
  std::map<std::string, BeforeAttach> before_attach_;
  // The cycles already reported, by the write they undo (name, author, session, revision):
  // a commit and a received sample that close the same cycle at once both find it.
  std::set<std::tuple<std::string, std::string, std::uint64_t, std::uint64_t>> cycles_told_;

  std::mutex publish_mutex_;  // serialises writes so history order matches commit order

  std::mutex tasks_mutex_;
  std::condition_variable tasks_cv_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::thread worker_;

  std::unique_ptr<ReaderListener> reader_listener_;
  std::unique_ptr<WriterListener> writer_listener_;
  std::unique_ptr<ActivityListener> activity_listener_;
  // Destroyed in reverse order: readers and writers before their publisher and
  // subscriber and the listeners (the destructor closes the readers first).
  PublisherPtr fixtures_publisher_;
  SubscriberPtr fixtures_subscriber_;
  Writer writer_;
  Reader reader_;
  Writer activity_writer_;
  Reader activity_reader_;
};

}  // namespace jig::dds
