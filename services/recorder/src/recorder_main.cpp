// jig-recorder: records every jig topic of a domain into one SQLite file, until
// SIGINT or SIGTERM.
#include <jig/core/cli.h>
#include <jig/recorder/recorded_topics.h>
#include <jig/recorder/recorder.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

namespace {
std::atomic<bool> g_stop{false};
}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string out;
  CLI::App app(
      "Records every jig topic of DDS domain N, each sample with its time and as serialised, into\n"
      "one SQLite file, until SIGINT or SIGTERM; jig-replay plays it back.",
      "jig-recorder");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--out", out, "the recording to write (never overwritten)")
      ->type_name("FILE")
      ->required();
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;

  jig::core::StopOnSignals(&g_stop);
  std::unique_ptr<jig::recorder::RecordingWriter> file;
  try {
    file = std::make_unique<jig::recorder::RecordingWriter>(out, domain);
  } catch (const jig::recorder::RecordingError& e) {
    std::cerr << "jig-recorder: " << e.what() << "\n";
    return 2;
  }
  try {
    jig::dds::Participant participant(
        jig::dds::ParticipantOptions::FromEnv(domain, "jig-recorder"));
    jig::recorder::Recorder recorder(participant, *file);
    std::cout << "jig-recorder: recording " << jig::recorder::RecordedTopics().size()
              << " topics of domain " << domain << " to " << out << std::endl;
    std::cout << "jig-recorder: ready" << std::endl;
    while (!g_stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!recorder.error().empty()) break;
    }
    recorder.Stop();
    std::cout << "jig-recorder: " << file->count() << " samples recorded in " << out << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "jig-recorder: " << e.what() << "\n";
    if (file)
      std::cerr << "jig-recorder: " << file->count() << " samples committed in " << out << "\n";
    return 3;
  }
  return 0;
}
