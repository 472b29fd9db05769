#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/teleprog/station.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace jig::teleprog {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void SetFact(std::vector<std::string>* facts, const std::string& fact, bool holds) {
  auto it = std::lower_bound(facts->begin(), facts->end(), fact);
  const bool present = it != facts->end() && *it == fact;
  if (holds && !present) facts->insert(it, fact);
  if (!holds && present) facts->erase(it);
}

bool Ran(HistoryEntry::Status s) {
  return s == HistoryEntry::Status::kExecuted || s == HistoryEntry::Status::kFailed;
}

}  // namespace

bool ModelState::Holds(const std::string& fact) const {
  return std::binary_search(facts.begin(), facts.end(), fact);
}

HistoryEntry::HistoryEntry() : sent_s(kNaN), received_s(kNaN), done_s(kNaN) {}

const char* StatusName(HistoryEntry::Status status) {
  switch (status) {
    case HistoryEntry::Status::kGenerated:
      return "generated";
    case HistoryEntry::Status::kSent:
      return "sent";
    case HistoryEntry::Status::kReceived:
      return "received";
    case HistoryEntry::Status::kExecuted:
      return "executed";
    case HistoryEntry::Status::kFailed:
      return "failed";
    case HistoryEntry::Status::kWithdrawn:
      return "withdrawn";
  }
  return "unknown";
}

Station::Station(LabelTable labels, StationOptions options)
    : labels_(std::move(labels)),
      options_(options),
      segmenter_(
          &labels_, [this] { return next_id_++; }, options.segmenter) {
  SetConservativeness(options.conservativeness);
}

ModelState Station::StateOf(const HandSample& s) {
  ModelState m;
  m.tool = s.position;
  m.gripper_closed = s.gripper_closed;
  m.tool_on = s.tool_on;
  m.facts = s.facts;
  return m;
}

void Station::Start(const HandSample& first) {
  segmenter_.Start(first);
  model_ = StateOf(first);
  last_sample_ = first;
}

std::vector<Command> Station::Record(const HandSample& sample) {
  std::vector<Command> out;
  if (!segmenter_.started()) Start(sample);
  model_ = StateOf(sample);
  last_sample_ = sample;
  if (recovering_) return out;
  for (const Segment& s : segmenter_.Add(sample)) Append(s, &out);
  return out;
}

std::vector<Command> Station::Flush(double t_s) {
  std::vector<Command> out;
  if (recovering_) return out;
  for (Segment s : segmenter_.Flush()) {
    s.end.t_s = std::max(s.end.t_s, t_s);
    Append(s, &out);
  }
  return out;
}

Command Station::Add(Command command, double t_s) {
  command.id = next_id_;
  Validate(command);
  if (!labels_.Has(command.frame)) {
    throw std::invalid_argument(fmt::format("command {}: no label '{}' (known: {})", command.id,
                                            command.frame.ToString(), core::Join(labels_.Names())));
  }
  if (recovering_) {
    throw std::invalid_argument(fmt::format(
        "command {}: the station is recovering from the failure of command {}; resume first",
        command.id, *failed_));
  }
  ++next_id_;
  Segment s;
  s.command = command;
  s.start = last_sample_;
  s.end = last_sample_;
  s.start.t_s = s.end.t_s = t_s;
  std::vector<Command> out;
  Append(s, &out);
  return out.front();
}

void Station::Append(const Segment& segment, std::vector<Command>* out) {
  HistoryEntry e;
  e.command = segment.command;
  e.command.seq = next_seq_++;
  Validate(e.command);
  e.generated_s = segment.end.t_s;
  e.commanded = segment.end.position;
  e.before = StateOf(segment.start);
  e.after = StateOf(segment.end);
  e.changes = segment.changes;
  if (e.command.frame.kind == LabelRef::Kind::kFixture) last_fixture_ = e.command.frame;
  out->push_back(e.command);
  history_.push_back(std::move(e));
  InsertVerification(segment, out);
}

void Station::InsertVerification(const Segment& segment, std::vector<Command>* out) {
  if (segment.command.type == CommandType::kToolOn && options_.conservativeness > 0) {
    for (const auto& [fact, holds] : segment.changes) {
      if (fact != kSocketHasBolt) continue;
      if (holds || options_.conservativeness >= 2) tap_due_ = holds ? 1 : 2;
    }
    return;
  }
  // The tap comes once the socket has been lifted off the hole (the first free move
  // after the wrench): dragged sideways, a bolt still in its hole would jam.
  if (tap_due_ == 0 || segment.command.type != CommandType::kMoveTo) return;
  const bool unscrewed = tap_due_ == 1;
  tap_due_ = 0;
  if (last_fixture_.kind != LabelRef::Kind::kFixture || !labels_.Has(last_fixture_)) return;
  // A tap beside the hole: a bolt in the socket touches the box top sooner by its
  // length, an empty socket later; either way a wrong guess shows at once.
  Command tap;
  tap.id = next_id_++;
  tap.type = CommandType::kTap;
  tap.frame = last_fixture_;
  tap.target = options_.tap_offset;
  tap.direction = -Eigen::Vector3d::UnitZ();
  const double reach = options_.tap_offset.z() - (unscrewed ? options_.bolt_length_m : 0.0);
  tap.contact =
      Range{std::max(0.0, reach - options_.tap_tolerance_m), reach + options_.tap_tolerance_m};
  tap.expect.contact = Expectations::Contact::kMake;
  for (auto& r : tap.expect.force) {
    r = Range{-options_.segmenter.contact_force_n, options_.segmenter.contact_force_n};
  }
  tap.expect.duration_s = options_.tap_s;
  tap.verification = true;
  HistoryEntry e;
  e.command = tap;
  e.command.seq = next_seq_++;
  Validate(e.command);
  e.generated_s = segment.end.t_s;
  e.commanded = labels_.ToWorld(tap.frame, tap.target);
  e.before = StateOf(segment.end);
  e.after = StateOf(segment.end);
  e.changes.clear();
  out->push_back(e.command);
  history_.push_back(std::move(e));
}

HistoryEntry* Station::Lookup(std::uint32_t id) {
  for (auto& e : history_) {
    if (e.command.id == id) return &e;
  }
  return nullptr;
}

const HistoryEntry& Station::Find(std::uint32_t id) const {
  for (const auto& e : history_) {
    if (e.command.id == id) return e;
  }
  if (history_.empty()) {
    throw std::invalid_argument(fmt::format("no command {} in the history (it is empty)", id));
  }
  throw std::invalid_argument(fmt::format("no command {} in the history (commands {} to {})", id,
                                          history_.front().command.id, history_.back().command.id));
}

void Station::MarkSent(std::uint32_t id, double t_s) {
  HistoryEntry* e = Lookup(id);
  if (e == nullptr) return;
  if (e->status == HistoryEntry::Status::kGenerated) e->status = HistoryEntry::Status::kSent;
  if (std::isnan(e->sent_s)) e->sent_s = t_s;
}

bool Station::OnAck(const Ack& ack, double t_s) {
  HistoryEntry* e = Lookup(ack.id);
  if (e == nullptr) return false;
  using S = HistoryEntry::Status;
  switch (ack.status) {
    case Ack::Status::kReceived:
      if (std::isnan(e->received_s)) e->received_s = t_s;
      if (e->status == S::kGenerated || e->status == S::kSent) e->status = S::kReceived;
      return false;
    case Ack::Status::kExecuted:
      if (std::isnan(e->received_s)) e->received_s = t_s;
      e->done_s = t_s;
      e->actual = ack.actual;
      if (e->status != S::kWithdrawn && !e->overridden) e->status = S::kExecuted;
      return false;
    case Ack::Status::kWithdrawn:
      if (!Ran(e->status)) e->status = S::kWithdrawn;
      return false;
    case Ack::Status::kFailed:
      break;
  }
  if (std::isnan(e->received_s)) e->received_s = t_s;
  e->done_s = t_s;
  e->actual = ack.after;
  e->failure = ack;
  e->status = S::kFailed;
  recovering_ = true;
  failed_ = ack.id;
  Rewind(ack.id);
  return true;
}

std::size_t Station::Rewind(std::uint32_t id) {
  Find(id);
  std::size_t index = 0;
  while (history_[index].command.id != id) ++index;
  for (std::size_t j = index + 1; j < history_.size(); ++j) {
    if (Ran(history_[j].status)) {
      throw std::invalid_argument(
          fmt::format("cannot wind back to command {}: command {} after it already ran on the "
                      "robot",
                      id, history_[j].command.id));
    }
  }
  std::size_t withdrawn = 0;
  for (std::size_t j = index + 1; j < history_.size(); ++j) {
    HistoryEntry& e = history_[j];
    labels_.RemoveContact(e.command.id);
    if (e.status != HistoryEntry::Status::kWithdrawn) {
      e.status = HistoryEntry::Status::kWithdrawn;
      ++withdrawn;
    }
  }
  HistoryEntry& target = history_[index];
  // The failed command's contact (if the model made one) did not happen either.
  if (target.status != HistoryEntry::Status::kExecuted) labels_.RemoveContact(id);
  model_ = target.before;
  last_sample_.position = model_.tool;
  last_sample_.gripper_closed = model_.gripper_closed;
  last_sample_.tool_on = false;
  last_sample_.contact = false;
  last_sample_.facts = model_.facts;
  recovering_ = true;
  if (!failed_) failed_ = id;
  cursor_ = index;
  return withdrawn;
}

std::uint32_t Station::RewindTarget() const {
  if (failed_) return *failed_;
  if (history_.empty()) throw std::invalid_argument("no command in the history");
  return history_.back().command.id;
}

const HistoryEntry& Station::Step(int delta) {
  if (history_.empty()) throw std::invalid_argument("no command in the history");
  const long long next = static_cast<long long>(cursor_) + delta;
  cursor_ = static_cast<std::size_t>(
      std::clamp<long long>(next, 0, static_cast<long long>(history_.size()) - 1));
  return history_[cursor_];
}

void Station::Override(std::uint32_t id, bool success) {
  Find(id);
  HistoryEntry& e = *Lookup(id);
  if (e.status == HistoryEntry::Status::kWithdrawn) {
    throw std::invalid_argument(fmt::format("command {} was withdrawn: it never ran", id));
  }
  for (const auto& [fact, holds] : e.changes) {
    SetFact(&model_.facts, fact, success ? holds : e.before.Holds(fact));
  }
  last_sample_.facts = model_.facts;
  e.status = success ? HistoryEntry::Status::kExecuted : HistoryEntry::Status::kFailed;
  e.overridden = true;
}

std::vector<Command> Station::Search(const std::string& name, const SearchOptions& o, double t_s) {
  if (!recovering_) {
    throw std::invalid_argument("search: nothing to recover from (no failure was reported)");
  }
  const LabelRef frame = LabelRef::Fixture(name);
  if (!labels_.Has(frame)) {
    throw std::invalid_argument(
        fmt::format("search: no fixture '{}' (known: {})", name, core::Join(labels_.Names())));
  }
  if (!(o.radius_m > 0) || !(o.step_m > 0) || o.step_m > o.radius_m) {
    throw std::invalid_argument(
        fmt::format("search: radius {} m and step {} m must be positive, the step at most the "
                    "radius",
                    core::FormatNumber(o.radius_m), core::FormatNumber(o.step_m)));
  }
  // The grid's points within the radius, nearest first (then by angle, for a fixed order);
  // the feature itself is where the failed insertion was.
  std::vector<Eigen::Vector2d> points;
  const int n = static_cast<int>(std::floor(o.radius_m / o.step_m + 1e-9));
  for (int i = -n; i <= n; ++i) {
    for (int j = -n; j <= n; ++j) {
      const Eigen::Vector2d p(i * o.step_m, j * o.step_m);
      if ((i != 0 || j != 0) && p.norm() <= o.radius_m + 1e-9) points.push_back(p);
    }
  }
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double da = a.norm(), db = b.norm();
    if (std::abs(da - db) > 1e-9) return da < db;
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  });
  const double depth = o.height_m - options_.bolt_length_m;
  std::vector<Command> out;
  std::vector<HistoryEntry> entries;
  std::uint32_t id = next_id_;
  std::uint16_t seq = next_seq_;
  for (const auto& p : points) {
    Command tap;
    tap.id = id++;
    tap.seq = seq++;
    tap.type = CommandType::kTap;
    tap.frame = frame;
    tap.target = {p.x(), p.y(), o.height_m};
    tap.direction = -Eigen::Vector3d::UnitZ();
    tap.contact = Range{std::max(0.0, depth - o.tolerance_m), depth + o.tolerance_m};
    tap.expect.contact = Expectations::Contact::kMake;
    for (auto& r : tap.expect.force) {
      r = Range{-options_.segmenter.contact_force_n, options_.segmenter.contact_force_n};
    }
    tap.expect.duration_s = o.tap_s;
    tap.verification = true;
    Validate(tap);
    HistoryEntry e;
    e.command = tap;
    e.search = true;
    e.generated_s = t_s;
    e.commanded = labels_.ToWorld(frame, tap.target);
    e.before = model_;
    e.after = model_;
    entries.push_back(std::move(e));
    out.push_back(tap);
  }
  next_id_ = id;
  next_seq_ = seq;
  for (auto& e : entries) history_.push_back(std::move(e));
  return out;
}

std::uint16_t Station::Resume(double t_s) {
  recovering_ = false;
  tap_due_ = 0;
  failed_.reset();
  last_sample_.t_s = t_s;
  segmenter_.Start(last_sample_);
  return next_seq_;
}

void Station::SetConservativeness(int level) {
  if (level < 0 || level > 2) {
    throw std::invalid_argument(fmt::format("conservativeness must be 0, 1 or 2 (got {})", level));
  }
  options_.conservativeness = level;
}

void Station::MoveFixture(const std::string& name, const Eigen::Isometry3d& frame) {
  labels_.SetFixture(name, frame);
}

std::size_t Station::in_flight() const {
  std::size_t n = 0;
  for (const auto& e : history_) {
    if (e.status == HistoryEntry::Status::kSent || e.status == HistoryEntry::Status::kReceived) {
      ++n;
    }
  }
  return n;
}

}  // namespace jig::teleprog
