#pragma once

#include <jig/teleprog/command.h>
#include <jig/teleprog/report.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

namespace jig::teleprog {

/** How the station sends commands over a link that loses some of them. */
struct OutboxOptions {
  /** s a command may wait for others to share its sample (0: it goes at once). */
  double hold_s = 0;
  /** Commands that go at once together, held or not. */
  std::size_t batch = 5;
  /** s after its last sending that a command nobody said arrived is sent again. */
  double resend_s = 2;
  /** s after its last sending that a command that arrived but whose end nobody said is
   * sent again (the site answers a duplicate with its last status). */
  double done_resend_s = 6;
  /** s of the link's round trip: a copy sent less long ago cannot have been answered, so a
   * later command's end says nothing of it. */
  double rtt_s = 0;
  /** s a command may take beyond half the round trip to reach the site (its transmission
   * and the queues it and the report wait in). With `rtt_s`, a report received at t was
   * made at t - rtt_s / 2: one made later than a command's sending + rtt_s / 2 + this
   * margin that does not say it arrived means it was lost (a report without receipts says
   * nothing arrived in its last two periods). 0: no such inference (the resend timers
   * only). */
  double arrival_margin_s = 0;
};

/** The station's commands between being made and their last acknowledgement. Commands
 * are held a little so that several share a sample; one whose arrival (or end) is not
 * reported in time is sent again, as is one that was lost (a command sent after it
 * arrived) or whose end record was lost (a later command in the site's sequence ended
 * before it). The remote site is idempotent by id, so a resend never moves the robot
 * twice. */
class Outbox {
 public:
  explicit Outbox(OutboxOptions options = {});

  /** Adds `command` to be sent, made at `t_s`. */
  void Add(const Command& command, double t_s);
  /** What to send now, in id order: the held commands once `batch` of them wait or the
   * oldest waited `hold_s` (all of them when `flush`), and the resends due. */
  std::vector<Command> Due(double t_s, bool flush = false);
  /** A site report: the commands it says arrived. Returns their ids (newly arrived). A
   * command sent before one the report says arrived, and within the report's reach, was
   * lost (the link delivers in order): it is due again at once. So is one the report,
   * made late enough (`arrival_margin_s`), does not say arrived. */
  std::vector<std::uint32_t> OnReport(const SiteReport& report, double t_s);
  /** An acknowledgement past received: the command is done with (and any command of an
   * earlier sequence number not done with, and not sent again within a round trip, has
   * lost its record: it is due again).
   * Returns whether it is new (false: a repeat, or an id not in the outbox). */
  bool OnAck(const Ack& ack, double t_s);
  /** Drops `id` (withdrawn by the station: it never needs to arrive). */
  void Forget(std::uint32_t id);

  /** Commands not done with. */
  std::size_t pending() const { return entries_.size(); }
  /** Commands held, not sent yet. */
  std::size_t held() const;
  /** Sendings of a command already sent. */
  std::size_t resends() const { return resends_; }
  const OutboxOptions& options() const { return options_; }

 private:
  struct Entry {
    Command command;
    double made_s = 0;
    double sent_s = -1;        // the last sending; <0: held
    double first_sent_s = -1;  // the first sending
    bool arrived = false;
    bool lost = false;  // the command or its end record was lost: due again at once
  };
  OutboxOptions options_;
  std::map<std::uint32_t, Entry> entries_;
  std::map<std::uint32_t, Ack::Status> done_;
  std::size_t resends_ = 0;
};

}  // namespace jig::teleprog
