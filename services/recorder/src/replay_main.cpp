// jig-replay: plays a recording of jig-recorder back onto a domain, timed as
// recorded, so that clients joining it see the session as it happened.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/recorder/replayer.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

namespace {

std::atomic<bool> g_stop{false};

// One line rewritten in place on a terminal; elsewhere a line every few seconds.
class ProgressLine {
 public:
  ProgressLine() : tty_(isatty(STDERR_FILENO) == 1) {}
  void Show(const jig::recorder::ReplayProgress& p, bool done) {
    const auto now = std::chrono::steady_clock::now();
    const auto period = tty_ ? std::chrono::milliseconds(200) : std::chrono::milliseconds(5000);
    if (!done && now - last_ < period) return;
    last_ = now;
    const std::string text =
        fmt::format("jig-replay: {} / {} s, {} samples written", jig::core::FormatFixed(p.at_s, 1),
                    jig::core::FormatFixed(p.end_s, 1), p.written);
    if (tty_) {
      std::cerr << "\r" << text << "\033[K" << (done ? "\n" : "") << std::flush;
    } else {
      std::cerr << text << "\n";
    }
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string path;
  bool hold = false;
  jig::recorder::ReplayOptions options;
  CLI::App app(
      "Plays a recording of jig-recorder back onto DDS domain N: the same topics, types and keys,\n"
      "timed as recorded, so that clients joining it see the session as it happened. Meant for a\n"
      "domain without a robot: recorded executor commands and plan requests are played too.",
      "jig-replay");
  app.add_option("file", path, "the recording")->type_name("FILE")->required();
  jig::core::AddDomainOption(app, &domain);
  app.add_option_function<std::string>(
         "--speed",
         [&](const std::string& t) {
           options.speed = jig::core::ParseNumberIn(t, "--speed", 0.01, 1000);
         },
         "playback speed, 0.01..1000 (default 1: as recorded)")
      ->type_name("X");
  app.add_option_function<std::string>(
         "--from",
         [&](const std::string& t) {
           options.from_s = jig::core::ParseNumberIn(t, "--from", 0, 1e6);
         },
         "start S seconds into the recording (the durable state before S is played at once)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--to",
         [&](const std::string& t) { options.to_s = jig::core::ParseNumberIn(t, "--to", 0, 1e6); },
         "stop S seconds into the recording")
      ->type_name("S");
  app.add_flag("--hold", hold,
               "after the end, keep serving the last state to clients that join, until Ctrl-C");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  std::unique_ptr<jig::recorder::RecordingReader> recording;
  try {
    recording = std::make_unique<jig::recorder::RecordingReader>(path);
    jig::recorder::CheckReplayOptions(options, recording->summary());
  } catch (const std::exception& e) {
    std::cerr << "jig-replay: " << e.what() << "\n";
    return 2;
  }
  jig::core::StopOnSignals(&g_stop);
  try {
    const auto& summary = recording->summary();
    std::cout << "jig-replay: " << path << ": " << summary.samples << " samples, "
              << jig::core::FormatFixed(static_cast<double>(summary.duration_ns) * 1e-9, 1)
              << " s, recorded " << summary.created_utc << " on domain " << summary.domain
              << "; playing onto domain " << domain << " at x"
              << jig::core::FormatNumber(options.speed) << std::endl;
    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-replay"));
    jig::recorder::Replayer replayer(participant, *recording);
    ProgressLine line;
    const bool finished =
        replayer.Run(options, &g_stop, [&](const auto& p) { line.Show(p, p.at_s >= p.end_s); });
    if (!finished) {
      std::cout << "jig-replay: stopped" << std::endl;
    } else if (hold) {
      std::cout << "jig-replay: done; holding the last state until Ctrl-C" << std::endl;
      while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } else {
      std::cout << "jig-replay: done" << std::endl;
    }
    if (!replayer.Flush(std::chrono::milliseconds(2000))) {
      std::cerr << "jig-replay: not every reader acknowledged the last samples before leaving\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-replay: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
