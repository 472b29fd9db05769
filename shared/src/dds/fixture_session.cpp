#include <fmt/format.h>
#include <jig/core/clock.h>
#include <jig/core/text.h>
#include <jig/dds/fixture_conversion.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/topics.h>
#include <jig/idl/activityPubSubTypes.h>
#include <jig/idl/fixturePubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <iostream>
#include <random>
#include <stdexcept>

namespace jig::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Received samples are checked beyond what the kind registry checks: the stamp
// must be one a conforming writer can produce.
void ValidateReceived(const core::Fixture& f, const core::KindRegistry& kinds) {
  if (f.stamp.author.empty()) throw std::invalid_argument("sample has no author");
  if (f.stamp.generation == 0 || f.stamp.revision == 0) {
    throw std::invalid_argument("sample has generation " + std::to_string(f.stamp.generation) +
                                " and revision " + std::to_string(f.stamp.revision) +
                                " (both must be >= 1)");
  }
  if (f.stamp.base_revision >= f.stamp.revision) {
    throw std::invalid_argument("sample revision " + std::to_string(f.stamp.revision) +
                                " is not above its base revision " +
                                std::to_string(f.stamp.base_revision));
  }
  kinds.Validate(f);
}

}  // namespace

std::uint64_t NewSessionId() {
  std::random_device rd;
  return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
}

std::string FixturesWriterPartition(std::uint64_t session) {
  return fmt::format("jig.{:016x}", session);
}

std::vector<std::string> FixturesReaderPartitions(std::uint64_t session) {
  // Names that differ from ours in at least one of the 16 hex digits: one
  // fnmatch pattern per digit position.
  const std::string own = FixturesWriterPartition(session).substr(4);
  std::vector<std::string> patterns;
  for (std::size_t i = 0; i < own.size(); ++i) {
    patterns.push_back("jig." + std::string(i, '?') + "[!" + own[i] + "]*");
  }
  // Other DDS implementations (Cyclone DDS) match partitions with `*` and `?` only, so a
  // bracket pattern never matches their writers: they write in jig.foreign.<anything>.
  patterns.push_back("jig.foreign.*");
  return patterns;
}

const char* EventTypeName(SessionEvent::Type type) {
  switch (type) {
    case SessionEvent::Type::kCreated:
      return "created";
    case SessionEvent::Type::kUpdated:
      return "updated";
    case SessionEvent::Type::kDeleted:
      return "deleted";
    case SessionEvent::Type::kConflictLost:
      return "conflict";
    case SessionEvent::Type::kRenamed:
      return "renamed";
    case SessionEvent::Type::kDropped:
      return "dropped";
    case SessionEvent::Type::kActivity:
      return "activity";
    case SessionEvent::Type::kParentCycle:
      return "parent_cycle";
  }
  return "unknown";
}

class FixtureSession::ReaderListener : public DataReaderListener {
 public:
  explicit ReaderListener(FixtureSession* session) : session_(session) {}
  // A writer that vanished (a client killed mid-edit) may have reached some
  // peers and not others: every survivor re-publishes what it holds, and the
  // merge rule makes them agree again.
  void on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& status) override {
    try {
      if (session_->WriterMatched(status.last_publication_handle, status.current_count)) {
        session_->Post([s = session_] { s->RelayMissing(); });
      }
    } catch (...) {
    }
  }
  void on_data_available(DataReader*) override {
    try {
      session_->OnSamples();
    } catch (const std::exception& e) {
      std::cerr << "jig: error while reading fixtures: " << e.what() << '\n';
    } catch (...) {
      std::cerr << "jig: unknown error while reading fixtures\n";
    }
  }

 private:
  FixtureSession* session_;
};

class FixtureSession::WriterListener : public DataWriterListener {
 public:
  explicit WriterListener(FixtureSession* session) : session_(session) {}
  void on_publication_matched(DataWriter*, const PublicationMatchedStatus& status) override {
    try {
      matched_ = status.current_count;
      if (status.current_count_change > 0) session_->Post([s = session_] { s->RelayMissing(); });
    } catch (...) {
    }
  }
  int matched() const { return matched_; }

 private:
  FixtureSession* session_;
  std::atomic<int> matched_{0};
};

class FixtureSession::ActivityListener : public DataReaderListener {
 public:
  explicit ActivityListener(FixtureSession* session) : session_(session) {}
  void on_data_available(DataReader*) override {
    try {
      session_->OnActivity();
    } catch (...) {
    }
  }

 private:
  FixtureSession* session_;
};

FixtureSession::FixtureSession(Participant& participant, core::Author author, EventHandler on_event)
    : participant_(participant), author_(std::move(author)), on_event_(std::move(on_event)) {
  core::CheckName(author_.name);
  reader_listener_ = std::make_unique<ReaderListener>(this);
  writer_listener_ = std::make_unique<WriterListener>(this);
  activity_listener_ = std::make_unique<ActivityListener>(this);

  Topic* fixtures =
      participant_.GetTopic(kFixturesTopic, TypeSupport(new idl::FixtureMsgPubSubType()));
  Topic* activity =
      participant_.GetTopic(kActivityTopic, TypeSupport(new idl::ActivityMsgPubSubType()));
  PublisherQos pub_qos = PUBLISHER_QOS_DEFAULT;
  pub_qos.partition().push_back(FixturesWriterPartition(author_.session).c_str());
  SubscriberQos sub_qos = SUBSCRIBER_QOS_DEFAULT;
  for (const auto& p : FixturesReaderPartitions(author_.session))
    sub_qos.partition().push_back(p.c_str());
  fixtures_publisher_ = participant_.CreatePublisher(pub_qos);
  fixtures_subscriber_ = participant_.CreateSubscriber(sub_qos);
  writer_.Open(participant_, fixtures, FixturesWriterQos(), "fixtures", writer_listener_.get(),
               StatusMask::publication_matched(), fixtures_publisher_.get());
  activity_writer_.Open(participant_, activity, ActivityWriterQos(), "activity");
  reader_.Open(participant_, fixtures, FixturesReaderQos(), reader_listener_.get(),
               StatusMask::data_available() << StatusMask::subscription_matched(), "fixtures",
               fixtures_subscriber_.get());
  activity_reader_.Open(participant_, activity, ActivityReaderQos(), activity_listener_.get(),
                        StatusMask::data_available(), "activity");
  // Writers matched while the reader was created, before its listener was set, were not
  // reported to it: count them, or the first of them to go looks like no change.
  SubscriptionMatchedStatus matched;
  if (reader_->get_subscription_matched_status(matched) == ReturnCode_t::RETCODE_OK) {
    std::lock_guard<std::mutex> lock(mutex_);
    matched_writers_ = std::max(matched_writers_, matched.current_count);
  }
  // Last, so a refused entity above leaves no thread to join; tasks posted
  // meanwhile wait in the queue.
  worker_ = std::thread([this] { WorkerLoop(); });
}

FixtureSession::~FixtureSession() {
  // Readers first, so no callback runs into a half-destroyed session.
  reader_.Close();
  activity_reader_.Close();
  StopWorker();
}

void FixtureSession::StopWorker() {
  {
    std::lock_guard<std::mutex> lock(tasks_mutex_);
    stopping_ = true;
  }
  tasks_cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void FixtureSession::Post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(tasks_mutex_);
    if (stopping_) return;
    tasks_.push_back(std::move(task));
  }
  tasks_cv_.notify_one();
}

void FixtureSession::WorkerLoop() {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(tasks_mutex_);
      tasks_cv_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (stopping_) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    try {
      task();
    } catch (const std::exception& e) {
      std::cerr << "jig: background task failed: " << e.what() << '\n';
    }
  }
}

void FixtureSession::Emit(const std::vector<SessionEvent>& events) {
  if (!on_event_) return;
  for (const auto& event : events) {
    try {
      on_event_(event);
    } catch (...) {
    }
  }
}

void FixtureSession::Publish(const core::Fixture& version) { Publish(version, ToMsg(version)); }

void FixtureSession::Publish(const core::Fixture& version, idl::FixtureMsg msg) {
  writer_.Write(&msg, "fixture '" + version.name + "'");
  std::lock_guard<std::mutex> lock(mutex_);
  written_[version.name] = {version.stamp.generation, version.stamp.revision, version.stamp.author,
                            version.stamp.session, version.deleted};
}

// The caller holds publish_mutex_.
core::Fixture FixtureSession::Commit(core::Fixture version) {
  // The commit time is when the validated edit is handed to the middleware.
  version.stamp.stamp_ns = core::WallClockNs();
  // Keep exactly what every receiver decodes, so all copies are bit-identical.
  idl::FixtureMsg msg = ToMsg(version);
  version = FromMsg(msg);
  Publish(version, std::move(msg));
  core::ApplyResult result;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result = store_.Apply(version, author_);
  }
  changed_.notify_all();
  if (result.status == core::ApplyResult::Status::kApplied) Applied(version);
  // A peer's attach that arrived between preparing this edit and applying it can close
  // a cycle with it.
  if (result.status == core::ApplyResult::Status::kApplied && !version.deleted &&
      version.parent.kind == core::FrameRef::Kind::kFixture) {
    CheckCycle(version.name);
  }
  if (result.status == core::ApplyResult::Status::kStale) {
    // A concurrent write arrived between preparing and applying this edit.
    std::optional<core::Fixture> winner = Get(version.name);
    SessionEvent event;
    event.type = SessionEvent::Type::kConflictLost;
    event.fixture = version.name;
    event.author = winner ? winner->stamp.author : std::string();
    event.revision = winner ? winner->stamp.revision : 0;
    event.lost_revision = version.stamp.revision;
    event.applied_ns = core::WallClockNs();
    Emit({event});
    if (winner && IsCreateCollision(version, *winner)) RenameLater(version, version.name);
  }
  return version;
}

core::Fixture FixtureSession::PrepareAndCommit(
    const std::function<core::Fixture(const core::FixtureStore&)>& prepare) {
  // A refused writer says so before the edit is even looked at.
  writer_.CheckMayWrite();
  std::lock_guard<std::mutex> commit(publish_mutex_);
  core::Fixture version;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    version = prepare(store_);
  }
  return Commit(version);
}

core::Fixture FixtureSession::Create(const std::string& kind, const std::string& name,
                                     const core::FrameRef& parent, const core::Pose& pose,
                                     const std::map<std::string, std::string>& params) {
  return PrepareAndCommit([&](const core::FixtureStore& store) {
    return store.PrepareCreate(author_, kind, name, parent, pose, params);
  });
}

core::Fixture FixtureSession::Set(const std::string& name,
                                  const std::map<std::string, std::string>& params,
                                  const std::optional<core::Pose>& pose) {
  return PrepareAndCommit([&](const core::FixtureStore& store) {
    return store.PrepareSet(author_, name, params, pose);
  });
}

core::Fixture FixtureSession::Attach(const std::string& name, const core::FrameRef& parent,
                                     const std::optional<core::Pose>& pose) {
  BeforeAttach before;
  core::Fixture version = PrepareAndCommit([&](const core::FixtureStore& store) {
    core::Fixture next = store.PrepareAttach(author_, name, parent, pose);
    before.previous = *store.FindLive(name);
    try {
      before.world = core::ResolveInWorld(
          name, store.all(), [](const std::string&) { return std::optional<core::Pose>(); });
    } catch (const std::invalid_argument&) {
      // On a robot link: no world pose without the robot's state.
    }
    return next;
  });
  before.revision = version.stamp.revision;
  std::lock_guard<std::mutex> lock(mutex_);
  before_attach_[name] = std::move(before);
  return version;
}

core::Fixture FixtureSession::Delete(const std::string& name) {
  return PrepareAndCommit(
      [&](const core::FixtureStore& store) { return store.PrepareDelete(author_, name); });
}

bool FixtureSession::Inject(const core::Fixture& fixture) {
  try {
    ValidateReceived(fixture, store_.kinds());
  } catch (const std::exception& e) {
    SessionEvent event;
    event.type = SessionEvent::Type::kDropped;
    event.fixture = fixture.name;
    event.author = fixture.stamp.author;
    event.revision = fixture.stamp.revision;
    event.detail = e.what();
    Emit({event});
    return false;
  }
  std::lock_guard<std::mutex> commit(publish_mutex_);
  idl::FixtureMsg msg = ToMsg(fixture);
  core::Fixture version = FromMsg(msg);
  Publish(version, std::move(msg));
  core::ApplyResult result;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result = store_.Apply(version);
  }
  changed_.notify_all();
  if (result.status == core::ApplyResult::Status::kApplied) Applied(version);
  if (result.status == core::ApplyResult::Status::kApplied && !version.deleted &&
      version.parent.kind == core::FrameRef::Kind::kFixture) {
    CheckCycle(version.name);
  }
  return true;
}

void FixtureSession::OnSamples() {
  // A keyed reader hands samples out instance by instance, not in the order
  // they were written: take the whole batch and apply it in source order, so
  // an operator who sees a peer's later fixture (a "ready" marker) also has
  // that peer's earlier ones.
  std::vector<std::pair<idl::FixtureMsg, SampleInfo>> batch(1);
  while (reader_->take_next_sample(&batch.back().first, &batch.back().second) ==
         ReturnCode_t::RETCODE_OK) {
    if (batch.back().second.valid_data) batch.emplace_back();
  }
  batch.pop_back();  // the slot the last take did not fill
  if (batch.size() > 1) {
    std::stable_sort(batch.begin(), batch.end(), [](const auto& a, const auto& b) {
      return a.second.source_timestamp < b.second.source_timestamp;
    });
  }
  bool relay_late = false;
  for (const auto& [msg, info] : batch) {
    // Fast DDS hands this session's own writes to its own reader inside write();
    // Commit and Inject apply them themselves, so skip them before any work.
    if (msg.stamp().session() == author_.session && msg.stamp().author() == author_.name) continue;
    std::vector<SessionEvent> events;
    core::Fixture f;
    try {
      f = FromMsg(msg);
      ValidateReceived(f, store_.kinds());
    } catch (const std::exception& e) {
      SessionEvent event;
      event.type = SessionEvent::Type::kDropped;
      event.fixture = msg.name();
      event.author = msg.stamp().author();
      event.revision = msg.stamp().revision();
      event.detail = e.what();
      event.applied_ns = core::WallClockNs();
      Emit({event});
      continue;
    }
    core::ApplyResult result;
    bool rename = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      result = store_.Apply(f, author_);
      // Two creates of one auto-chosen name: the loser keeps its fixture under a new name.
      rename = result.local_edit_lost && result.previous && IsCreateCollision(*result.previous, f);
    }
    if (result.status != core::ApplyResult::Status::kApplied) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      delivered_by_[f.name] = info.publication_handle;
      // Its writer's going was reported before this sample was read: relay it now.
      if (gone_writers_.count(info.publication_handle) > 0) relay_late = true;
    }
    changed_.notify_all();
    Applied(f);
    SessionEvent event;
    event.fixture = f.name;
    event.author = f.stamp.author;
    event.revision = f.stamp.revision;
    event.applied_ns = core::WallClockNs();
    event.written_ns = f.stamp.stamp_ns;
    if (f.deleted) {
      event.type = SessionEvent::Type::kDeleted;
    } else if (!result.previous || result.previous->deleted) {
      event.type = SessionEvent::Type::kCreated;
    } else {
      event.type = SessionEvent::Type::kUpdated;
    }
    events.push_back(event);
    if (result.local_edit_lost) {
      SessionEvent lost = event;
      lost.type = SessionEvent::Type::kConflictLost;
      lost.lost_revision = result.previous->stamp.revision;
      events.push_back(lost);
    }
    Emit(events);
    if (rename) RenameLater(*result.previous, f.name);
    // Checked here, as it arrives: not first when someone resolves a pose.
    if (!f.deleted && f.parent.kind == core::FrameRef::Kind::kFixture) CheckCycle(f.name);
  }
  if (relay_late) Post([this] { RelayMissing(); });
}

void FixtureSession::CheckCycle(const std::string& name) {
  std::optional<core::ParentCycle> cycle;
  std::vector<std::string> made_by;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cycle = core::FindParentCycle(name, store_.all());
    if (!cycle) return;
    if (!cycles_told_
             .emplace(cycle->undone, cycle->undone_author, cycle->undone_session,
                      cycle->undone_revision)
             .second) {
      return;
    }
    for (const std::string& member : cycle->members) {
      const core::Fixture* f = store_.FindLive(member);
      made_by.push_back(member + " by " + (f ? f->stamp.author : std::string("?")));
    }
  }
  SessionEvent event;
  event.type = SessionEvent::Type::kParentCycle;
  event.fixture = cycle->undone;
  event.author = cycle->undone_author;
  event.revision = cycle->undone_revision;
  event.applied_ns = core::WallClockNs();
  event.detail = "concurrent attaches (" + core::Join(made_by, ", ") + ") made the parent cycle " +
                 cycle->Text() + "; the latest edit by (revision, operator, session) is undone: " +
                 cycle->undone_author + "'s attach of " + cycle->undone + " (r" +
                 std::to_string(cycle->undone_revision) +
                 "), which goes back to the parent it had before";
  Emit({event});
  if (cycle->undone_author == author_.name && cycle->undone_session == author_.session) {
    UndoLater(*cycle);
  }
}

void FixtureSession::UndoLater(const core::ParentCycle& cycle) {
  Post([this, cycle] {
    try {
      std::lock_guard<std::mutex> commit(publish_mutex_);
      core::Fixture version;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        const core::Fixture* held = store_.FindLive(cycle.undone);
        // Already fixed, or written over since: nothing of ours to undo.
        if (!held || held->stamp.author != author_.name || held->stamp.session != author_.session ||
            held->stamp.revision != cycle.undone_revision) {
          return;
        }
        core::FrameRef parent = core::FrameRef::World();
        core::Pose pose = held->pose;
        const auto before = before_attach_.find(cycle.undone);
        if (before != before_attach_.end() && before->second.revision == held->stamp.revision) {
          parent = before->second.previous.parent;
          pose = before->second.previous.pose;
          try {
            core::CheckParent(cycle.undone, parent, store_.all());
          } catch (const std::invalid_argument&) {
            // The old parent would close a cycle now: the world, where it was then.
            parent = core::FrameRef::World();
            if (before->second.world) pose = *before->second.world;
          }
        }
        version = store_.PrepareAttach(author_, cycle.undone, parent, pose);
      }
      Commit(version);
    } catch (const std::exception& e) {
      std::cerr << "jig: could not undo the attach of " << cycle.undone << ": " << e.what() << '\n';
    }
  });
}

bool FixtureSession::IsCreateCollision(const core::Fixture& lost, const core::Fixture& winner) {
  return lost.auto_named && !lost.deleted && !winner.deleted &&
         lost.stamp.generation == winner.stamp.generation &&
         lost.stamp.base_revision == winner.stamp.base_revision &&
         (lost.stamp.base_revision == 0 || lost.stamp.revision == winner.stamp.revision);
}

void FixtureSession::RenameLater(const core::Fixture& mine, const std::string& taken) {
  Post([this, mine, taken] {
    std::string new_name;
    core::Fixture version;
    {
      std::lock_guard<std::mutex> commit(publish_mutex_);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        new_name = store_.NextAutoName(mine.kind, {taken});
        std::map<std::string, std::string> params;
        for (const auto& [k, v] : mine.params) params[k] = core::FormatParam(v);
        version =
            store_.PrepareCreate(author_, mine.kind, new_name, mine.parent, mine.pose, params);
        version.auto_named = true;
      }
      Commit(version);
    }
    SessionEvent renamed;
    renamed.type = SessionEvent::Type::kRenamed;
    renamed.fixture = mine.name;
    renamed.detail = new_name;
    renamed.author = author_.name;
    renamed.revision = version.stamp.revision;
    renamed.applied_ns = core::WallClockNs();
    Emit({renamed});
  });
}

void FixtureSession::RelayMissing() {
  // A session that may not write fixtures has nothing to relay.
  if (!writer_.refusal().empty()) return;
  std::lock_guard<std::mutex> commit(publish_mutex_);
  std::vector<core::Fixture> missing;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, f] : store_.all()) {
      auto it = written_.find(name);
      auto identity = std::make_tuple(f.stamp.generation, f.stamp.revision, f.stamp.author,
                                      f.stamp.session, f.deleted);
      if (it != written_.end() && it->second == identity) continue;
      // Still in the history of the writer that delivered it.
      if (const auto by = delivered_by_.find(name);
          !relay_all_ && by != delivered_by_.end() && gone_writers_.count(by->second) == 0) {
        continue;
      }
      missing.push_back(f);
    }
    relay_all_ = false;
  }
  for (const auto& f : missing) Publish(f);
}

bool FixtureSession::WriterMatched(const InstanceHandle_t& writer, int count) {
  std::lock_guard<std::mutex> lock(mutex_);
  // By the count, not current_count_change, which also holds matches made before the
  // listener was set (and so reports such a writer's going as no change).
  const int went = matched_writers_ - count;
  matched_writers_ = count;
  if (went <= 0) return false;
  gone_writers_.insert(writer);
  // The status names only the last writer that went.
  if (went > 1) relay_all_ = true;
  return true;
}

void FixtureSession::PublishActivity(const std::string& fixture, const std::string& action) {
  // Activity tells others about fixture edits: one who may not edit is refused as such.
  writer_.CheckMayWrite();
  Activity activity{author_.name, fixture, action, core::WallClockNs()};
  idl::ActivityMsg msg = ToMsg(activity);
  activity_writer_.Write(&msg, "activity");
}

void FixtureSession::OnActivity() {
  idl::ActivityMsg msg;
  SampleInfo info;
  while (activity_reader_->take_next_sample(&msg, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    Activity activity = FromMsg(msg);
    if (activity.operator_name == author_.name) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      activities_[activity.operator_name] = activity;
    }
    SessionEvent event;
    event.type = SessionEvent::Type::kActivity;
    event.author = activity.operator_name;
    event.fixture = activity.fixture;
    event.detail = activity.action;
    event.applied_ns = core::WallClockNs();
    event.written_ns = activity.stamp_ns;
    Emit({event});
  }
}

std::optional<core::Fixture> FixtureSession::Get(const std::string& name) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const core::Fixture* f = store_.FindLive(name);
  if (!f) return std::nullopt;
  return *f;
}

std::vector<core::Fixture> FixtureSession::Live() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<core::Fixture> out;
  for (const auto& [name, f] : store_.all()) {
    if (!f.deleted) out.push_back(f);
  }
  return out;
}

std::vector<core::Fixture> FixtureSession::All() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<core::Fixture> out;
  for (const auto& [name, f] : store_.all()) out.push_back(f);
  return out;
}

std::string FixtureSession::Digest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return store_.Digest();
}

std::map<std::string, Activity> FixtureSession::Activities() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return activities_;
}

void FixtureSession::Read(const std::function<void(const core::FixtureStore&)>& read) const {
  std::lock_guard<std::mutex> lock(mutex_);
  read(store_);
}

bool FixtureSession::WaitForNames(const std::vector<std::string>& names,
                                  std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] {
    for (const auto& name : names) {
      if (!name.empty() && store_.all().count(name) == 0) return false;
    }
    return true;
  });
}

bool FixtureSession::WaitUntil(const std::function<bool(const core::FixtureStore&)>& done,
                               std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return done(store_); });
}

bool FixtureSession::Flush(std::chrono::milliseconds timeout) const {
  const auto ms = timeout.count();
  eprosima::fastrtps::Duration_t max_wait(static_cast<std::int32_t>(ms / 1000),
                                          static_cast<std::uint32_t>((ms % 1000) * 1000000));
  return writer_->wait_for_acknowledgments(max_wait) == ReturnCode_t::RETCODE_OK;
}

int FixtureSession::MatchedReaders() const { return writer_listener_->matched(); }

void FixtureSession::SetOnApplied(std::function<void(const core::Fixture&)> on_applied) {
  // The reader has run since the constructor: what it applied before now is handed over
  // too (the store would otherwise never save it), and the handler is set under the lock
  // that the listener thread reads it under.
  std::lock_guard<std::mutex> applied(applied_mutex_);
  on_applied_ = std::move(on_applied);
  if (!on_applied_) return;
  core::FixtureMap winners;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    winners = store_.all();
  }
  for (const auto& [name, fixture] : winners) on_applied_(fixture);
}

void FixtureSession::Applied(const core::Fixture& version) {
  std::lock_guard<std::mutex> applied(applied_mutex_);
  if (on_applied_) on_applied_(version);
}

}  // namespace jig::dds
