#include <jig/teleprog/outbox.h>

#include <algorithm>

namespace jig::teleprog {

Outbox::Outbox(OutboxOptions options) : options_(options) {}

void Outbox::Add(const Command& command, double t_s) {
  Entry e;
  e.command = command;
  e.made_s = t_s;
  entries_[command.id] = e;
}

std::size_t Outbox::held() const {
  std::size_t n = 0;
  for (const auto& [id, e] : entries_) n += e.sent_s < 0 ? 1 : 0;
  return n;
}

std::vector<Command> Outbox::Due(double t_s, bool flush) {
  std::vector<Command> out;
  double oldest = t_s;
  std::size_t waiting = 0;
  for (const auto& [id, e] : entries_) {
    if (e.sent_s >= 0) continue;
    ++waiting;
    oldest = std::min(oldest, e.made_s);
  }
  const bool release =
      waiting > 0 && (flush || waiting >= options_.batch || t_s - oldest >= options_.hold_s);
  for (auto& [id, e] : entries_) {
    bool due = false;
    if (e.sent_s < 0) {
      due = release;
    } else if (e.lost) {
      due = true;
    } else {
      due = t_s - e.sent_s >= (e.arrived ? options_.done_resend_s : options_.resend_s);
    }
    if (!due) continue;
    if (e.sent_s >= 0) ++resends_;
    if (e.sent_s < 0) e.first_sent_s = t_s;
    e.sent_s = t_s;
    e.lost = false;
    out.push_back(e.command);
  }
  return out;
}

std::vector<std::uint32_t> Outbox::OnReport(const SiteReport& report, double t_s) {
  std::vector<std::uint32_t> arrived;
  // The latest sending the report says arrived: a command's first (a later copy of it may
  // still be on its way).
  double latest_arrived = -1;
  for (auto& [id, e] : entries_) {
    if (e.sent_s < 0 || !report.Received(id)) continue;
    latest_arrived = std::max(latest_arrived, e.first_sent_s);
    if (e.arrived) continue;
    e.arrived = true;
    arrived.push_back(id);
  }
  // The link delivers in order: a command sent before one that arrived, and that the
  // report can speak of (its id not below the received mask's reach), was lost. It goes
  // again now instead of a round trip and more later.
  for (auto& [id, e] : entries_) {
    if (e.arrived || e.sent_s < 0 || e.sent_s >= latest_arrived) continue;
    if (id < report.received_top && report.received_top - id > 16) continue;
    e.lost = true;
  }
  // A report made after a command must have arrived, and silent of it, means the command
  // was lost: this finds a lost last sample (nothing sent after it to reveal the gap) a
  // round trip and a report period after its sending instead of at the resend timer.
  if (options_.arrival_margin_s > 0 && options_.rtt_s > 0) {
    const double made_s = t_s - options_.rtt_s / 2;
    for (auto& [id, e] : entries_) {
      if (e.arrived || e.lost || e.sent_s < 0) continue;
      if (made_s < e.sent_s + options_.rtt_s / 2 + options_.arrival_margin_s) continue;
      // A report with receipts speaks only of the 16 ids below its top (and the top).
      if (report.has_acks && id < report.received_top && report.received_top - id > 16) continue;
      e.lost = true;
    }
  }
  return arrived;
}

bool Outbox::OnAck(const Ack& ack, double t_s) {
  if (ack.status == Ack::Status::kReceived) return false;
  const auto seen = done_.find(ack.id);
  if (seen != done_.end() && seen->second == ack.status) return false;
  const auto it = entries_.find(ack.id);
  if (it == entries_.end() && seen == done_.end()) return false;
  done_[ack.id] = ack.status;
  if (it == entries_.end()) return true;  // another end of one done with (cannot happen twice)
  const std::uint16_t seq = it->second.command.seq;
  entries_.erase(it);
  // The site runs commands in sequence order: an earlier one that arrived and has not
  // ended lost its record (a withdrawal ends those after a failure, and reports them).
  // One sent again less than a round trip ago is on its way to be answered: every later
  // end until then would send it yet again.
  if (ack.status == Ack::Status::kExecuted) {
    for (auto& [id, e] : entries_) {
      if (e.arrived && e.sent_s >= 0 && static_cast<std::int16_t>(e.command.seq - seq) < 0 &&
          t_s - e.sent_s >= options_.rtt_s) {
        e.lost = true;
      }
    }
  }
  return true;
}

void Outbox::Forget(std::uint32_t id) { entries_.erase(id); }

}  // namespace jig::teleprog
