#pragma once

#include <jig/core/pose.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>

namespace jig::core {

/** The largest DDS domain id Fast DDS accepts with the default port mapping. */
constexpr int kMaxDomainId = 232;

/** The widest line of any executable's `--help`, in columns. */
constexpr std::size_t kHelpWidth = 100;

/** `text` with every line longer than `width` folded at spaces: the rest of an
 * option's line (two spaces, the option, its description from `column` on) goes
 * on at `column`, the rest of any other line at that line's indentation. A word
 * longer than a line is left whole. */
std::string FoldLines(const std::string& text, std::size_t width, std::size_t column);

/** Parses a domain id.
 * @throws std::invalid_argument "domain id must be an integer in 0..232 (got 'x')". */
int ParseDomain(const std::string& text);

/** The domain from `JIG_DOMAIN` if set (validated like ParseDomain), else `fallback`. */
int DomainFromEnv(int fallback = 0);

/** Parses `argv` into `app` (CLI11), the one way every jig executable reads its
 * options. Returns std::nullopt to go on, or the status to exit with: 0 after
 * `--help` (the help, generated from the option declarations and folded to
 * kHelpWidth, on stdout), 2 after
 * bad input ("NAME: what is wrong" and a hint on stderr). Exceptions thrown by
 * option callbacks (a bad value) count as bad input. */
std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv);

/** Adds `--domain N` to `app`: validated with ParseDomain, taken from `JIG_DOMAIN`
 * when not given; required when `required`, else `*domain` keeps its value. Adds
 * `--security DIR` too (AddSecurityOption): every executable that joins a domain can
 * join a secure one. */
CLI::Option* AddDomainOption(CLI::App& app, int* domain, bool required = true);

/** Checks that `dir` is a directory made by `scripts/pki` and returns its absolute path.
 * @throws std::invalid_argument "--security: 'DIR' is not a jig PKI (no DIR/ca/identity_ca.pem;
 *         make one with scripts/pki)". */
std::string CheckSecurityDir(const std::string& dir);

/** Adds `--security DIR` (default `$JIG_SECURITY`): checked with CheckSecurityDir and
 * put into `JIG_SECURITY` as an absolute path, where every participant of this process
 * and the processes it starts finds it. */
CLI::Option* AddSecurityOption(CLI::App& app);

/** `NAME=POSE` (as `--model-error lever_valve="0 0.01 0 0 0 2deg"` takes it).
 * @throws std::invalid_argument "OPTION needs NAME=\"x y z roll pitch yaw\" (got '...')",
 *         or the pose's own error. */
std::pair<std::string, Pose> ParseNamedPose(const std::string& option, const std::string& text);

/** The directory of the running executable (its siblings are started from there). */
std::string ExecutableDir();

/** SIGINT and SIGTERM set `*flag` (which must outlive the process' use of it). */
void StopOnSignals(std::atomic<bool>* flag);

}  // namespace jig::core
