#pragma once

// Helpers shared by the benchmark programs: re-executing this program as a
// child role, timing, statistics and files.

#include <jig/core/subprocess.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace jig::bench {

/** Wall clock, ns since the epoch (the clock FixtureSession stamps writes with). */
std::int64_t NowNs();

/** Resident set size of this process in KiB (VmRSS), 0 if unreadable. */
long RssKb();

/** `value` rounded to `digits` decimals (as a JSON figure shows it: 12.3, not 12.300000000000001).
 */
double RoundTo(double value, int digits);

/** A session id for a benchmark's fixture session: random, and different per process. */
std::uint64_t RandomSession();

/** Polls `ready` every `poll` until it holds.
 * @throws std::runtime_error "timed out waiting for WHAT" after `timeout`. */
template <typename Ready>
void WaitFor(const Ready& ready, std::chrono::seconds timeout, const std::string& what,
             std::chrono::milliseconds poll = std::chrono::milliseconds(10)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!ready()) {
    if (std::chrono::steady_clock::now() >= until) {
      throw std::runtime_error("timed out waiting for " + what);
    }
    std::this_thread::sleep_for(poll);
  }
}

/** Value quantile `q` in [0, 1] of `values` (linear interpolation); 0 if empty. */
double Quantile(std::vector<double> values, double q);

/** 64-bit FNV-1a of `text` as 16 hex digits. */
std::string HashHex(const std::string& text);

void WriteFile(const std::string& path, const std::string& text);
/** Contents of `path`; empty if it cannot be read. */
std::string ReadFile(const std::string& path);
/** Writes to `path` + ".tmp" and renames, so a reader never sees half a file. */
void WriteFileAtomic(const std::string& path, const std::string& text);
bool FileExists(const std::string& path);
/** The last `max_chars` characters of `path`. */
std::string Tail(const std::string& path, std::size_t max_chars = 2000);

/** A fresh folder under $TMPDIR (or /tmp), removed with its contents on destruction unless kept. */
class TempDir {
 public:
  /** @throws std::runtime_error if it cannot be created. */
  explicit TempDir(const std::string& prefix);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  void Keep() { keep_ = true; }

 private:
  std::string path_;
  bool keep_ = false;
};

/** This program run again (via /proc/self/exe) with `args`, stdout and stderr
 * appended to `log`. Killed (SIGKILL) and reaped on destruction if still running. */
class Child {
 public:
  /** @throws std::runtime_error if it cannot be started. */
  Child(const std::string& name, const std::vector<std::string>& args, const std::string& log);

  /** Exit code, 128 + signal, or nullopt if still running after `timeout`. */
  std::optional<int> Wait(std::chrono::milliseconds timeout) { return process_.Wait(timeout); }
  void Kill() { process_.Kill(); }
  const std::string& name() const { return name_; }
  const std::string& log() const { return process_.log(); }

 private:
  std::string name_;
  core::Subprocess process_;
};

/** Waits for every child, killing all of them once `deadline` passes.
 * @return "" if all exited 0, else which failed and the tail of its log. */
std::string WaitAll(std::vector<Child*> children, std::chrono::steady_clock::time_point deadline);

/** In a child role: dies with the parent (PR_SET_PDEATHSIG), so no child outlives a killed run. */
void DieWithParent();

/** The main of a benchmark that runs itself again in child roles: parses `argv`
 * into `app` (exit 0 after --help, 2 after bad input); then, when `role()` is
 * empty, runs `parent` with interrupts caught, else `child` dying with its parent.
 * An exception ends it with status 1 and "APP ROLE: what" on stderr. */
int RunBenchmark(CLI::App& app, int argc, char** argv, const std::function<std::string()>& role,
                 const std::function<int()>& parent, const std::function<int()>& child);

/** Runs `main(argc, argv)`; an exception ends it with status 2 and "NAME: what" on
 * stderr (a benchmark's options and inputs are what throws). */
int RunMain(const char* name, int (*main)(int, char**), int argc, char** argv);

/** RunBenchmark for a benchmark whose options are an `Options`, declared on the
 * app `name` by `add_options`; `role`, `parent` and `child` read the parsed options. */
template <typename Options>
int RunBenchmark(int argc, char** argv, const char* name, const char* description,
                 void (*add_options)(CLI::App&, Options&),
                 const std::function<std::string(const Options&)>& role,
                 const std::function<int(const Options&)>& parent,
                 const std::function<int(const Options&)>& child) {
  Options options;
  CLI::App app(description, name);
  add_options(app, options);
  return RunBenchmark(
      app, argc, argv, [&] { return role(options); }, [&] { return parent(options); },
      [&] { return child(options); });
}

/** Installs SIGINT/SIGTERM handlers that set Interrupted(). */
void CatchInterrupts();
bool Interrupted();

/** Runs `command` (through the shell) to its end: the last line of its standard output
 * that is a JSON object (a program's summary), or a null value if none was. Its other
 * lines go to standard error, as the run's progress.
 * @throws std::runtime_error if the command cannot be started. */
nlohmann::ordered_json LastJsonObjectOf(const std::string& command);

}  // namespace jig::bench
