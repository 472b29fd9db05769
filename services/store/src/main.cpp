// jig-store: keeps every fixture of a domain durably, so fixtures outlive their
// authors and survive restarts. It keeps copies; it never decides between edits
// (every participant merges by the same rule).
#include <jig/core/cli.h>
#include <jig/dds/fixture_session.h>
#include <jig/dds/participant.h>
#include <jig/store/fixture_db.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

std::atomic<bool> g_stop{false};

void Log(bool quiet, const jig::dds::SessionEvent& e) {
  if (e.type == jig::dds::SessionEvent::Type::kDropped) {
    std::cerr << "jig-store: dropped an invalid sample of " << e.fixture << " from " << e.author
              << ": " << e.detail << "\n";
  } else if (!quiet && e.type != jig::dds::SessionEvent::Type::kActivity) {
    std::cout << "jig-store: " << jig::dds::EventTypeName(e.type) << " " << e.fixture << " r"
              << e.revision << " by " << e.author << std::endl;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int domain = -1;
  std::string db_path;
  bool quiet = false;
  CLI::App app(
      "Keeps every fixture shared on DDS domain N in a SQLite file, and serves them to\n"
      "operators who join later, also after every operator quit or the store restarted.",
      "jig-store");
  jig::core::AddDomainOption(app, &domain);
  app.add_option("--db", db_path,
                 "the SQLite file (default: jig-store-<N>.db in the current folder)")
      ->type_name("FILE");
  app.add_flag("--quiet", quiet, "print only errors");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  if (db_path.empty()) db_path = "jig-store-" + std::to_string(domain) + ".db";

  jig::core::StopOnSignals(&g_stop);
  try {
    jig::store::FixtureDb db(db_path);
    std::vector<std::string> errors;
    std::vector<jig::core::Fixture> stored = db.LoadAll(&errors);
    for (const auto& e : errors) std::cerr << "jig-store: skipped " << e << "\n";

    jig::dds::Participant participant(jig::dds::ParticipantOptions::FromEnv(domain, "jig-store"));
    std::mutex db_mutex;
    jig::dds::FixtureSession session(participant, {"jig-store", jig::dds::NewSessionId()},
                                     [quiet](const jig::dds::SessionEvent& e) { Log(quiet, e); });
    // Every new winner goes to disk before anything else sees this store's copy.
    session.SetOnApplied([&db, &db_mutex](const jig::core::Fixture& f) {
      std::lock_guard<std::mutex> lock(db_mutex);
      try {
        db.Put(f);
      } catch (const std::exception& e) {
        std::cerr << "jig-store: " << e.what() << "\n";
      }
    });
    for (const auto& f : stored) session.Inject(f);
    if (!quiet) {
      std::cout << "jig-store: domain " << domain << ", " << db_path << ", " << stored.size()
                << " fixtures loaded" << std::endl;
    }
    std::cout << "jig-store: ready" << std::endl;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!session.Flush(std::chrono::milliseconds(2000))) {
      std::cerr << "jig-store: not every reader acknowledged the last fixtures before leaving\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "jig-store: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
