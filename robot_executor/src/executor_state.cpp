#include <jig/robot_executor/executor_state.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace jig::robot_executor {

namespace {
constexpr int kFormat = 1;
}

std::optional<SavedExecutorState> LoadExecutorState(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (errno == ENOENT) return std::nullopt;
    throw std::invalid_argument(path + ": cannot be read (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  try {
    const nlohmann::json j = nlohmann::json::parse(text.str());
    const int format = j.at("format").get<int>();
    if (format != kFormat) {
      throw std::invalid_argument("format " + std::to_string(format) + ", this executor reads " +
                                  std::to_string(kFormat));
    }
    SavedExecutorState s;
    s.event_count = j.at("event_count").get<std::uint64_t>();
    s.started = j.at("started").get<std::vector<std::string>>();
    s.active = j.at("active").get<std::string>();
    s.simulator = j.at("simulator").dump();
    s.since_ns = j.at("since_ns").get<std::int64_t>();
    s.last_command_ns = j.at("last_command_ns").get<std::map<std::string, std::int64_t>>();
    return s;
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(path + ": not an executor state (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": not an executor state (" + e.what() + ")");
  }
}

void SaveExecutorState(const std::string& path, const SavedExecutorState& state) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["event_count"] = state.event_count;
  j["started"] = state.started;
  j["active"] = state.active;
  j["simulator"] = nlohmann::json::parse(state.simulator);
  j["since_ns"] = state.since_ns;
  j["last_command_ns"] = state.last_command_ns;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << j.dump();
    out.flush();
    if (!out) {
      throw std::runtime_error("cannot write the executor state " + tmp + ": " +
                               std::strerror(errno));
    }
  }
  // A kill -9 keeps what the kernel has (no fsync: a power cut is not this file's concern).
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error("cannot write the executor state " + path + ": " +
                             std::strerror(errno));
  }
}

}  // namespace jig::robot_executor
