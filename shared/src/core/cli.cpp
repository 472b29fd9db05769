#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace jig::core {
namespace {

std::atomic<bool>* g_stop_flag = nullptr;

void OnStopSignal(int) {
  if (g_stop_flag) *g_stop_flag = true;
}

// CLI11's help with every line folded to kHelpWidth: an option's description
// goes on in its column, any other line at its own indentation.
class FoldingFormatter : public CLI::Formatter {
 public:
  // A description is prose: its line breaks were made for a narrower column.
  std::string make_option_desc(const CLI::Option* option) const override {
    std::string text = CLI::Formatter::make_option_desc(option);
    std::replace(text.begin(), text.end(), '\n', ' ');
    return text;
  }
  std::string make_help(const CLI::App* app, std::string name,
                        CLI::AppFormatMode mode) const override {
    return FoldLines(CLI::Formatter::make_help(app, std::move(name), mode), kHelpWidth,
                     get_column_width());
  }
};

}  // namespace

std::string FoldLines(const std::string& text, std::size_t width, std::size_t column) {
  std::string out;
  for (const std::string& line : Split(text, '\n')) {
    std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos) indent = 0;
    // An option's line: the name in the left column, the description from `column`.
    if (indent == 2 && line.size() > column && line[column - 1] == ' ' && line[column] != ' ') {
      indent = column;
    }
    std::string rest = line;
    while (rest.size() > width) {
      const std::size_t cut = rest.rfind(' ', width);
      if (cut == std::string::npos || cut <= indent) break;  // one word longer than the line
      out += rest.substr(0, cut) + "\n";
      const std::size_t next = rest.find_first_not_of(' ', cut);
      rest = std::string(indent, ' ') + (next == std::string::npos ? "" : rest.substr(next));
    }
    out += rest + "\n";
  }
  out.pop_back();  // Split gave one line more than there were newlines
  return out;
}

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
  app.formatter(std::make_shared<FoldingFormatter>());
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
  AddSecurityOption(app);
  return option;
}

std::string CheckSecurityDir(const std::string& dir) {
  std::error_code error;
  const std::filesystem::path path = std::filesystem::absolute(dir, error);
  // The error_code form: a name the file system refuses (longer than NAME_MAX, say) is
  // no PKI either, not a std::filesystem_error out of the option's parser.
  if (dir.empty() || error ||
      !std::filesystem::is_regular_file(path / "ca" / "identity_ca.pem", error)) {
    throw std::invalid_argument("--security: '" + dir + "' is not a jig PKI (no " +
                                (std::filesystem::path(dir) / "ca" / "identity_ca.pem").string() +
                                "; make one with scripts/pki)");
  }
  std::filesystem::path normal = path.lexically_normal();
  if (!normal.has_filename()) normal = normal.parent_path();  // "dir/" is "dir"
  return normal.string();
}

CLI::Option* AddSecurityOption(CLI::App& app) {
  auto* option = app.add_option_function<std::string>(
      "--security",
      [](const std::string& dir) {
        // An empty value (as a parent may pass on) means no security.
        if (dir.empty()) {
          unsetenv("JIG_SECURITY");
        } else {
          setenv("JIG_SECURITY", CheckSecurityDir(dir).c_str(), 1);
        }
      },
      "DDS Security: authenticate with this process' identity in DIR (made by scripts/pki), "
      "encrypt and write only what its permissions allow (default: $JIG_SECURITY)");
  option->envname("JIG_SECURITY")->type_name("DIR");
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
