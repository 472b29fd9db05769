#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <stdexcept>

namespace jig::core {
namespace {

std::atomic<bool>* g_stop_flag = nullptr;

void OnStopSignal(int) {
  if (g_stop_flag) *g_stop_flag = true;
}

}  // namespace

int ParseDomain(const std::string& text) {
  long long value = -1;
  try {
    value = ParseInteger(text, "domain id");
  } catch (const std::invalid_argument&) {
    value = -1;
  }
  if (value < 0 || value > kMaxDomainId) {
    throw std::invalid_argument("domain id must be an integer in 0.." +
                                std::to_string(kMaxDomainId) + " (got '" + text + "')");
  }
  return static_cast<int>(value);
}

int DomainFromEnv(int fallback) {
  const char* env = std::getenv("JIG_DOMAIN");
  if (env == nullptr || *env == '\0') return fallback;
  return ParseDomain(env);
}

std::optional<int> ParseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
    return std::nullopt;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {
      std::cout << app.help();
      return 0;
    }
    std::cerr << app.get_name() << ": " << e.what() << "\n"
              << "Run '" << app.get_name() << " --help' for the options.\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << app.get_name() << ": " << e.what() << "\n"
              << "Run '" << app.get_name() << " --help' for the options.\n";
    return 2;
  }
}

CLI::Option* AddDomainOption(CLI::App& app, int* domain, bool required) {
  auto* option = app.add_option_function<std::string>(
      "--domain", [domain](const std::string& text) { *domain = ParseDomain(text); },
      "DDS domain id 0.." + std::to_string(kMaxDomainId) + " (default: $JIG_DOMAIN)");
  option->envname("JIG_DOMAIN")->type_name("N");
  if (required) option->required();
  return option;
}

void StopOnSignals(std::atomic<bool>* flag) {
  g_stop_flag = flag;
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::pair<std::string, Pose> ParseNamedPose(const std::string& option, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument(option + " needs OBJECT=\"x y z roll pitch yaw\" (got '" + text +
                                "')");
  }
  return {text.substr(0, eq), Pose::Parse(text.substr(eq + 1))};
}

std::string ExecutableDir() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  const std::string path(buf, static_cast<std::size_t>(n));
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

}  // namespace jig::core
