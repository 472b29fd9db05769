#include <jig/teleprog/segmenter.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace jig::teleprog {

namespace {

std::vector<std::pair<std::string, bool>> Changes(const HandSample& a, const HandSample& b) {
  std::vector<std::pair<std::string, bool>> out;
  for (const auto& f : b.facts) {
    if (!std::binary_search(a.facts.begin(), a.facts.end(), f)) out.emplace_back(f, true);
  }
  for (const auto& f : a.facts) {
    if (!std::binary_search(b.facts.begin(), b.facts.end(), f)) out.emplace_back(f, false);
  }
  return out;
}

void Bound(Expectations* e, double n) {
  for (auto& r : e->force) r = Range{-n, n};
}

}  // namespace

Segmenter::Segmenter(LabelTable* labels, std::function<std::uint32_t()> next_id,
                     SegmenterOptions options)
    : labels_(labels), next_id_(std::move(next_id)), options_(options) {}

void Segmenter::Start(const HandSample& first) {
  started_ = true;
  has_pending_ = false;
  start_ = first;
  last_ = first;
}

std::uint32_t Segmenter::ContactLabel() const {
  // A contact wound back (its command withdrawn or failed) is no label any more.
  return last_contact_ != 0 && labels_->contacts().count(last_contact_) ? last_contact_ : 0;
}

LabelRef Segmenter::LabelNear(const Eigen::Vector3d& p) const {
  LabelRef best = LabelRef::World();
  double best_d = options_.label_radius_m;
  if (ContactLabel() != 0) {
    const double d = (labels_->contacts().at(last_contact_) - p).norm();
    if (d <= best_d) {
      best = LabelRef::Contact(last_contact_);
      best_d = d;
    }
  }
  for (const auto& [name, frame] : labels_->fixtures()) {
    const double d = (frame.translation() - p).norm();
    if (d < best_d) {
      best = LabelRef::Fixture(name);
      best_d = d;
    }
  }
  return best;
}

Segment Segmenter::Make(CommandType type, const HandSample& start, const HandSample& end) {
  Segment s;
  s.command.type = type;
  s.command.expect.duration_s = std::max(0.05, (end.t_s - start.t_s) * options_.duration_margin);
  s.start = start;
  s.end = end;
  s.changes = Changes(start, end);
  return s;
}

void Segmenter::EmitMotion(std::vector<Segment>* out, const HandSample& end, bool in_contact) {
  if ((end.position - start_.position).norm() < options_.min_motion_m) return;
  Segment s = Make(in_contact ? CommandType::kSlide : CommandType::kMoveTo, start_, end);
  Command& c = s.command;
  c.frame = in_contact && ContactLabel() != 0 ? LabelRef::Contact(last_contact_)
                                              : LabelNear(end.position);
  const Eigen::Isometry3d frame = labels_->Frame(c.frame);
  c.target = frame.inverse() * end.position;
  c.expect.contact = in_contact ? Expectations::Contact::kKeep : Expectations::Contact::kNone;
  Bound(&c.expect, in_contact ? options_.contact_force_n : options_.free_force_n);
  // A free move is held back for one segment: if the motion goes on straight into a
  // contact, it becomes part of the guarded move instead of ending short of the surface.
  Release(out);
  if (in_contact) {
    Issue(std::move(s), out);
  } else {
    pending_ = std::move(s);
    has_pending_ = true;
  }
}

void Segmenter::Release(std::vector<Segment>* out) {
  if (!has_pending_) return;
  has_pending_ = false;
  Issue(std::move(pending_), out);
}

void Segmenter::Issue(Segment s, std::vector<Segment>* out) {
  s.command.id = next_id_();
  out->push_back(std::move(s));
}

std::vector<Segment> Segmenter::Add(const HandSample& s) {
  std::vector<Segment> out;
  if (!started_) {
    Start(s);
    return out;
  }
  if (s.gripper_closed != last_.gripper_closed) {
    EmitMotion(&out, last_, last_.contact);
    Release(&out);
    Segment g =
        Make(s.gripper_closed ? CommandType::kCloseGripper : CommandType::kOpenGripper, last_, s);
    g.command.frame = LabelNear(s.position);
    if (s.gripper_closed) {
      g.command.expect.gripper = Range{std::max(0.0, s.gripper_width - options_.width_tolerance_m),
                                       s.gripper_width + options_.width_tolerance_m};
    }
    g.command.expect.duration_s = std::max(g.command.expect.duration_s, 0.8);
    Issue(std::move(g), &out);
    start_ = s;
  } else if (s.tool_on != last_.tool_on) {
    if (s.tool_on) {
      EmitMotion(&out, last_, last_.contact);
      Release(&out);
      start_ = last_;
    } else {
      // The wrench's whole run is one command, made when it stops: its duration is
      // known only then, and the model runs ahead of the robot anyway.
      Segment t = Make(CommandType::kToolOn, start_, s);
      t.command.frame =
          ContactLabel() != 0 ? LabelRef::Contact(last_contact_) : LabelNear(s.position);
      t.command.expect.contact = Expectations::Contact::kKeep;
      Bound(&t.command.expect, options_.contact_force_n);
      Issue(std::move(t), &out);
      start_ = s;
    }
  } else if (s.tool_on) {
    // The wrench runs where the socket sits; the hand's jitter makes no command.
  } else if (s.contact && !last_.contact) {
    if (has_pending_) {
      const Eigen::Vector3d before = pending_.end.position - pending_.start.position;
      const Eigen::Vector3d after = s.position - start_.position;
      const bool straight = after.norm() < options_.min_motion_m ||
                            before.normalized().dot(after.normalized()) > std::cos(0.35);
      if (straight) {
        // The held move and this stretch are one motion into the contact.
        start_ = pending_.start;
        has_pending_ = false;
      } else {
        Release(&out);
      }
    }
    Segment g = Make(CommandType::kGuardedMove, start_, s);
    Command& c = g.command;
    c.frame = LabelNear(start_.position);
    const Eigen::Isometry3d frame = labels_->Frame(c.frame);
    const Eigen::Vector3d delta = s.position - start_.position;
    const double d = delta.norm();
    Eigen::Vector3d dir = d > 1e-6 ? Eigen::Vector3d(delta / d) : -Eigen::Vector3d::UnitZ();
    c.target = frame.inverse() * start_.position;
    c.direction = (frame.linear().transpose() * dir).normalized();
    c.contact =
        Range{std::max(0.0, d - options_.contact_tolerance_m), d + options_.contact_tolerance_m};
    c.expect.contact = Expectations::Contact::kMake;
    Bound(&c.expect, options_.contact_force_n);
    Issue(std::move(g), &out);
    labels_->SetContact(out.back().command.id, s.position);
    last_contact_ = out.back().command.id;
    start_ = s;
  } else if (!s.contact && last_.contact) {
    EmitMotion(&out, last_, true);
    start_ = last_;
  } else {
    const bool at_rest = (s.position - last_.position).norm() < 1e-5;
    if (s.t_s - start_.t_s >= options_.segment_s || at_rest) {
      EmitMotion(&out, s, s.contact);
      // At rest the motion is over: nothing more can join the held move.
      if (at_rest) Release(&out);
      const bool moved = (s.position - start_.position).norm() >= options_.min_motion_m;
      if (moved || at_rest) start_ = s;
    }
  }
  last_ = s;
  return out;
}

std::vector<Segment> Segmenter::Flush() {
  std::vector<Segment> out;
  // A wrench still running is completed by its stop, not by a flush.
  if (!started_ || last_.tool_on) return out;
  EmitMotion(&out, last_, last_.contact);
  Release(&out);
  start_ = last_;
  return out;
}

}  // namespace jig::teleprog
