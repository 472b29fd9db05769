// Teleprogramming at the master station: teleprogram start/stop/status/move/wait,
// history, rewind, step back|forward, show, override, resume and conservativeness.
#include <fmt/format.h>
#include <jig/client/client.h>
#include <jig/core/text.h>
#include <jig/teleprog/cause_table.h>

#include <cmath>
#include <stdexcept>

#include "teleprog_session.h"

namespace jig::client {
namespace {

using teleprog::HistoryEntry;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// A time of the station's clock, null until it happened.
Json Time(double s) { return std::isnan(s) ? Json(nullptr) : Json(s); }

std::string Millimetres(const Eigen::Vector3d& v) {
  return fmt::format("({:.1f} {:.1f} {:.1f}) mm", v.x() * 1000, v.y() * 1000, v.z() * 1000);
}

Json EntryJson(const HistoryEntry& e) {
  Json o = {{"id", e.command.id},
            {"seq", e.command.seq},
            {"type", teleprog::CommandTypeName(e.command.type)},
            {"frame", e.command.frame.ToString()},
            {"status", teleprog::StatusName(e.status)},
            {"verification", e.command.verification},
            {"overridden", e.overridden},
            {"search", e.search},
            {"generated_s", e.generated_s},
            {"sent_s", Time(e.sent_s)},
            {"received_s", Time(e.received_s)},
            {"done_s", Time(e.done_s)},
            {"commanded", Vec(e.commanded)},
            {"actual", e.actual ? Vec(*e.actual) : Json(nullptr)}};
  if (e.actual) o["error_mm"] = (*e.actual - e.commanded).norm() * 1000;
  if (e.failure) {
    o["detection"] = e.failure->detection.Text();
    o["direction"] = e.failure->detection.DirectionText();
    o["state"] = teleprog::BehaviourStateName(e.failure->state);
    o["cause"] = teleprog::CauseText(e.failure->cause);
    o["before"] = Vec(e.failure->before);
    o["after"] = Vec(e.failure->after);
  }
  return o;
}

std::string EntryText(const HistoryEntry& e) {
  std::string text =
      fmt::format("#{} {} {}: commanded {}", e.command.id, teleprog::StatusName(e.status),
                  teleprog::Describe(e.command), Millimetres(e.commanded));
  if (e.actual) text += ", actual " + Millimetres(*e.actual);
  if (e.failure) {
    text += fmt::format("; {} while {}; likely: {}", e.failure->detection.Text(),
                        teleprog::BehaviourStateName(e.failure->state),
                        teleprog::CauseText(e.failure->cause));
  }
  return text;
}

std::uint32_t CommandId(const std::string& word) {
  const long long id = core::ParseInteger(word, "command id");
  if (id < 1 || id > 0xffffffffLL) {
    throw std::invalid_argument("command id must be a positive integer (got '" + word + "')");
  }
  return static_cast<std::uint32_t>(id);
}

void Words(const std::vector<std::string>& words, std::size_t min, std::size_t max,
           const std::string& usage) {
  if (words.size() < min || words.size() > max) throw std::invalid_argument("usage: " + usage);
}

}  // namespace

TeleprogSession& Client::Teleprog() {
  if (!teleprog_) teleprog_ = std::make_unique<TeleprogSession>(*participant_, printer_);
  return *teleprog_;
}

bool Client::TeleprogramStart(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf(call.name);
  if (cmd.positional.size() != 2) throw std::invalid_argument("usage: " + usage);
  for (const auto& key : cmd.option_order) {
    if (key != "conservativeness" && key != "timeout" && key != "mode") {
      throw std::invalid_argument("unknown option '" + key + "' (usage: " + usage + ")");
    }
  }
  bool move_and_wait = false;
  if (cmd.options.count("mode")) {
    const std::string& mode = cmd.options["mode"];
    if (mode != "teleprogram" && mode != "move-and-wait") {
      throw std::invalid_argument("mode must be teleprogram or move-and-wait (got '" + mode + "')");
    }
    move_and_wait = mode == "move-and-wait";
  }
  TeleprogSession& session = Teleprog();
  if (cmd.options.count("conservativeness")) {
    session.SetConservativeness(
        static_cast<int>(core::ParseInteger(cmd.options["conservativeness"], "conservativeness")));
  }
  const double matched_s = session.Start(call.Timeout(60), move_and_wait);
  printer_.Result(call.name, true,
                  fmt::format("{} started: the remote site answered after {:.1f} s, "
                              "conservativeness {}",
                              move_and_wait ? "move-and-wait" : "teleprogramming", matched_s,
                              session.conservativeness()),
                  {{"matched_s", matched_s},
                   {"mode", move_and_wait ? "move-and-wait" : "teleprogram"},
                   {"conservativeness", session.conservativeness()},
                   {"discovery", dds::DiscoveryName(participant_->discovery())}},
                  "");
  return true;
}

bool Client::TeleprogramConnect(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf(call.name);
  if (cmd.positional.size() != 2) throw std::invalid_argument("usage: " + usage);
  for (const auto& key : cmd.option_order) {
    if (key != "timeout") {
      throw std::invalid_argument("unknown option '" + key + "' (usage: " + usage + ")");
    }
  }
  const double matched_s = Teleprog().Connect(call.Timeout(60));
  printer_.Result(
      call.name, true, fmt::format("the remote site answered after {:.1f} s", matched_s),
      {{"matched_s", matched_s}, {"discovery", dds::DiscoveryName(participant_->discovery())}}, "");
  return true;
}

bool Client::TeleprogramStop(Call& call) {
  Words(call.words, 2, 2, UsageOf(call.name));
  Teleprog().Stop();
  printer_.Result(call.name, true, "teleprogramming stopped", Json::object(), "");
  return true;
}

bool Client::TeleprogramStatus(Call& call) {
  Words(call.words, 2, 2, UsageOf(call.name));
  const TeleprogTally t = Teleprog().Tally();
  const double per_command = t.sent ? static_cast<double>(t.payload) / t.sent : 0;
  const double wire_per_command =
      t.commands ? static_cast<double>(t.command_wire_bytes) / t.commands : 0;
  printer_.Result(
      call.name, true,
      fmt::format("{}: {} commands ({} sent in {} samples, {} of them again, {:.1f} B of "
                  "payload each{}), {} errors reported{}",
                  t.done      ? "done"
                  : t.running ? "running"
                              : "stopped",
                  t.commands, t.sent, t.batches, t.resends, per_command,
                  t.command_wire_bytes
                      ? fmt::format(", {:.1f} B on the wire per command", wire_per_command)
                      : "",
                  t.errors_detected, t.recovering ? ", recovering" : ""),
      {{"running", t.running},
       {"done", t.done},
       {"recovering", t.recovering},
       {"commands", t.commands},
       {"sent", t.sent},
       {"payload_bytes", t.payload},
       {"resends", t.resends},
       {"batches", t.batches},
       {"command_wire_bytes", t.command_wire_bytes},
       {"control_wire_bytes", t.control_wire_bytes},
       {"mode", t.move_and_wait ? "move-and-wait" : "teleprogram"},
       {"errors_detected", t.errors_detected},
       {"acks", t.acks},
       {"samples", t.samples},
       {"elapsed_s", t.elapsed_s}},
      "");
  return true;
}

bool Client::TeleprogramMove(Call& call) {
  const std::string usage = UsageOf(call.name);
  Words(call.words, 6, 6, usage);
  Eigen::Vector3d offset;
  for (int i = 0; i < 3; ++i) offset[i] = core::ParseNumber(call.words[3 + i], "offset");
  const Eigen::Vector3d p = Teleprog().MoveFixture(call.words[2], offset);
  printer_.Result(call.name, true,
                  fmt::format("{} moved by {} to ({:.4f} {:.4f} {:.4f})", call.words[2],
                              Millimetres(offset), p.x(), p.y(), p.z()),
                  {{"fixture", call.words[2]}, {"offset", Vec(offset)}, {"position", Vec(p)}}, "");
  return true;
}

bool Client::TeleprogramSearch(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf(call.name);
  if (cmd.positional.size() != 3) throw std::invalid_argument("usage: " + usage);
  teleprog::SearchOptions options;
  for (const auto& key : cmd.option_order) {
    if (key == "radius") {
      options.radius_m = core::ParseNumber(cmd.options[key], "radius");
    } else if (key == "step") {
      options.step_m = core::ParseNumber(cmd.options[key], "step");
    } else if (key != "timeout") {
      throw std::invalid_argument("unknown option '" + key + "' (usage: " + usage + ")");
    }
  }
  const auto found = Teleprog().Search(cmd.positional[2], options, call.Timeout(120));
  printer_.Result(call.name, true,
                  fmt::format("tap {} of {} found {}: moved by {} to ({:.4f} {:.4f} {:.4f})",
                              found.tap, found.taps, cmd.positional[2], Millimetres(found.offset),
                              found.position.x(), found.position.y(), found.position.z()),
                  {{"fixture", cmd.positional[2]},
                   {"tap", found.tap},
                   {"taps", found.taps},
                   {"offset", Vec(found.offset)},
                   {"position", Vec(found.position)}},
                  "");
  return true;
}

bool Client::TeleprogramWait(Call& call) {
  CommandLine& cmd = call.options();
  const std::string usage = UsageOf(call.name);
  if (cmd.positional.size() != 3 ||
      (cmd.positional[2] != "done" && cmd.positional[2] != "failure")) {
    throw std::invalid_argument("usage: " + usage);
  }
  double seconds = 0;
  const auto timeout = call.Timeout(120, &seconds);
  const std::string what = cmd.positional[2];
  if (!Teleprog().Wait(what, timeout)) {
    throw std::runtime_error(fmt::format("no {} within {} s", what == "done" ? "end" : "failure",
                                         core::FormatFixed(seconds, 1)));
  }
  const TeleprogTally t = Teleprog().Tally();
  Json fields = {{"what", what}, {"elapsed_s", t.elapsed_s}, {"commands", t.commands}};
  if (t.failed) fields["failed"] = *t.failed;
  printer_.Result(call.name, true, what == "done" ? "the task is done" : "a failure was reported",
                  fields, "");
  return true;
}

bool Client::History(Call& call) {
  Words(call.words, 1, 1, UsageOf(call.name));
  const auto history = Teleprog().History();
  Json entries = Json::array();
  std::string text;
  for (const auto& e : history) {
    entries.push_back(EntryJson(e));
    text += (text.empty() ? "" : "\n") + EntryText(e);
  }
  printer_.Result(call.name, true, history.empty() ? "no commands yet" : text,
                  {{"commands", entries}}, "");
  return true;
}

bool Client::Rewind(Call& call) {
  Words(call.words, 1, 2, UsageOf(call.name));
  std::optional<std::uint32_t> id;
  if (call.words.size() == 2) id = CommandId(call.words[1]);
  const auto [target, withdrawn] = Teleprog().Rewind(id);
  printer_.Result(
      call.name, true,
      fmt::format("wound back to command {}: {} later commands withdrawn", target, withdrawn),
      {{"id", target}, {"withdrawn", withdrawn}}, "");
  return true;
}

bool Client::StepThrough(Call& call) {
  Words(call.words, 2, 2, UsageOf(call.name));
  const HistoryEntry e = Teleprog().Step(call.words[1] == "back" ? -1 : 1);
  printer_.Result(call.name, true, EntryText(e), EntryJson(e), "");
  return true;
}

bool Client::ShowCommand(Call& call) {
  Words(call.words, 2, 2, UsageOf(call.name));
  const HistoryEntry e = Teleprog().Show(CommandId(call.words[1]));
  printer_.Result(call.name, true, EntryText(e), EntryJson(e), "");
  return true;
}

bool Client::Override(Call& call) {
  const std::string usage = UsageOf(call.name);
  Words(call.words, 3, 3, usage);
  if (call.words[2] != "success" && call.words[2] != "failure") {
    throw std::invalid_argument("override takes success or failure (got '" + call.words[2] + "')");
  }
  const std::uint32_t id = CommandId(call.words[1]);
  Teleprog().Override(id, call.words[2] == "success");
  printer_.Result(call.name, true, fmt::format("command {} now counts as a {}", id, call.words[2]),
                  {{"id", id}, {"outcome", call.words[2]}}, "");
  return true;
}

bool Client::Conservativeness(Call& call) {
  Words(call.words, 2, 2, UsageOf(call.name));
  const int level = static_cast<int>(core::ParseInteger(call.words[1], "conservativeness"));
  Teleprog().SetConservativeness(level);
  printer_.Result(call.name, true, fmt::format("conservativeness {}", level), {{"level", level}},
                  "");
  return true;
}

bool Client::ResumeCommand(Call& call) {
  if (teleprog_ && teleprog_->Tally().recovering) {
    Words(call.words, 1, 1, UsageOf(call.name));
    const std::uint16_t seq = teleprog_->Resume();
    printer_.Result(call.name, true,
                    fmt::format("teleprogramming resumed: the remote site accepts commands from "
                                "sequence number {} on",
                                seq),
                    {{"seq", seq}}, "");
    return true;
  }
  if (!executor_) throw std::runtime_error("robot commands are not available in this client");
  WaitForExecutor();
  return Supervise(call);
}

}  // namespace jig::client
