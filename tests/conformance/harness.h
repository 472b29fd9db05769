#pragma once

// Process-level helpers for the multi-process tests: start real executables,
// feed them scripts, read their JSON lines, and always stop them.

#include <jig/core/subprocess.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace jig::testing {

using Json = nlohmann::json;

/** The DDS domain of this test: JIG_TEST_DOMAIN (set per test by CTest). */
int TestDomain();

/** A fresh folder for this test's files under the build tree. */
std::string TestDir(const std::string& name);

/** Path of a built executable. */
std::string Bin(const std::string& name);

/** One started child process (stdout and stderr appended to its log); killed
 * (SIGKILL) on destruction if still running. */
using Process = core::Subprocess;

/** Writes `text` to `path`. */
void WriteFile(const std::string& path, const std::string& text);
std::string ReadFile(const std::string& path);

/** Waits until `path` contains `needle`; false on timeout. */
bool WaitForText(const std::string& path, const std::string& needle,
                 std::chrono::milliseconds timeout);

/** Starts `jig --operator NAME --domain D --json --script DIR/NAME.jig` with `script`;
 * its output goes to DIR/NAME.log. */
Process StartClient(const std::string& dir, const std::string& name, const std::string& script,
                    const std::string& log_suffix = "");

/** The JSON objects of a log, one a line (the lines that are not JSON are left out). */
std::vector<Json> JsonLines(const std::string& log);

/** The value of `key` of a JSON object: a string as it is, any other value in its
 * JSON form ("true", "4", "0.5"); "" if absent. */
std::string Field(const Json& object, const std::string& key);

/** The objects of a log whose "type" is "result" and "command" is `command`, or
 * whose "type" is "event" and "event" is `event`. */
std::vector<Json> Results(const std::string& log, const std::string& command);
std::vector<Json> Events(const std::string& log, const std::string& event);

/** Waits until `log` has a successful result of `command`; false on timeout. */
bool WaitForResult(const std::string& log, const std::string& command,
                   std::chrono::milliseconds timeout);

/** The "name" of each element of the array `object[key]` (fixtures, objects, plans' ids...). */
std::vector<std::string> Names(const Json& object, const std::string& key,
                               const std::string& name = "name");

}  // namespace jig::testing
