#include "harness.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace jig::testing {

int TestDomain() {
  const char* d = std::getenv("JIG_TEST_DOMAIN");
  if (!d) throw std::runtime_error("JIG_TEST_DOMAIN is not set (run the test through ctest)");
  return std::atoi(d);
}

std::string TestDir(const std::string& name) {
  std::filesystem::path dir = std::filesystem::path(JIG_TEST_WORK_DIR) / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string Bin(const std::string& name) { return std::string(JIG_BIN_DIR) + "/" + name; }

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool WaitForText(const std::string& path, const std::string& needle,
                 std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (ReadFile(path).find(needle) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

Process StartClient(const std::string& dir, const std::string& name, const std::string& script,
                    const std::string& log_suffix) {
  const std::string script_path = dir + "/" + name + log_suffix + ".jig";
  WriteFile(script_path, script);
  return Process({Bin("jig"), "--operator", name, "--domain", std::to_string(TestDomain()),
                  "--json", "--script", script_path},
                 dir + "/" + name + log_suffix + ".log");
}

std::vector<Json> JsonLines(const std::string& log) {
  std::vector<Json> out;
  std::stringstream in(ReadFile(log));
  std::string line;
  while (std::getline(in, line)) {
    Json j = Json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (j.is_object()) out.push_back(std::move(j));
  }
  return out;
}

std::string Field(const Json& object, const std::string& key) {
  const auto it = object.find(key);
  if (it == object.end()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

std::vector<Json> Results(const std::string& log, const std::string& command) {
  std::vector<Json> out;
  for (auto& l : JsonLines(log)) {
    if (Field(l, "type") == "result" && Field(l, "command") == command) out.push_back(std::move(l));
  }
  return out;
}

std::vector<Json> Events(const std::string& log, const std::string& event) {
  std::vector<Json> out;
  for (auto& l : JsonLines(log)) {
    if (Field(l, "type") == "event" && Field(l, "event") == event) out.push_back(std::move(l));
  }
  return out;
}

bool WaitForResult(const std::string& log, const std::string& command,
                   std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    for (const auto& r : Results(log, command)) {
      if (Field(r, "ok") == "true") return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::vector<std::string> Names(const Json& object, const std::string& key,
                               const std::string& name) {
  std::vector<std::string> out;
  const auto it = object.find(key);
  if (it == object.end() || !it->is_array()) return out;
  for (const auto& item : *it) {
    if (item.is_object()) out.push_back(Field(item, name));
  }
  return out;
}

}  // namespace jig::testing
