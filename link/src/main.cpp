// jig-link: runs processes at both ends of a shaped link. The robot side and the
// operator side are network namespaces joined by a veth pair, shaped below every
// process (discovery included); everything made is removed at the end, also after
// Ctrl-C or a child's crash.
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/link/harness.h>
#include <jig/link/sizing.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace {

using jig::link::Side;

struct Child {
  pid_t pid;
  std::string what;
  std::optional<int> status;
};

int ExitCode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::string Describe(int status) {
  if (WIFSIGNALED(status)) return fmt::format("was killed by {}", strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WEXITSTATUS(status));
}

void Reap(std::vector<Child>& children, bool quiet) {
  for (auto& c : children) {
    if (c.status) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.status = status;
      if (!quiet) std::cerr << "jig-link: " << c.what << " " << Describe(status) << "\n";
    }
  }
}

// SIGTERM to every child's process group, SIGKILL after `grace` to what is left of
// them: a group outlives its first process when a shell started others in it.
void StopAll(std::vector<Child>& children, std::chrono::seconds grace) {
  for (auto& c : children) kill(-c.pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  auto alive = [&] {
    Reap(children, true);
    for (auto& c : children) {
      if (!c.status || kill(-c.pid, 0) == 0) return true;
    }
    return false;
  };
  while (alive() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (auto& c : children) kill(-c.pid, SIGKILL);
  for (auto& c : children) {
    int status = 0;
    if (!c.status && waitpid(c.pid, &status, 0) == c.pid) c.status = status;
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Everything after "--" is the command, left to it unparsed.
  std::vector<std::string> command;
  int own_argc = argc;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--") {
      own_argc = i;
      for (int j = i + 1; j < argc; ++j) command.push_back(argv[j]);
      break;
    }
  }
  CLI::App app(
      "Runs COMMAND on the operator side of a shaped link, and each --robot command on the\n"
      "robot side: two network namespaces joined by a veth pair, shaped in both directions\n"
      "below every process (tc tbf for the rate; tc netem for delay and loss where the kernel\n"
      "has it, else jig's packet delay line on TUN devices). Processes get JIG_DDS_PEERS and\n"
      "JIG_DDS_INTERFACES for their side, and JIG_LINK_* (profile, namespaces, addresses,\n"
      "shaper). Needs root. Everything made is removed at the end, also after Ctrl-C.\n"
      "Exit status: COMMAND's; 2 for bad input; 1 when the link cannot be made.\n\n"
      "Profiles:\n" +
          jig::link::DescribeLinkProfiles(),
      "jig-link");
  app.footer("Usage: jig-link PROFILE [OPTIONS] -- COMMAND [ARGS...]");
  std::string profile_name;
  std::optional<double> period, rate, delay, loss;
  std::vector<std::string> robot_commands;
  jig::link::Shaper shaper = jig::link::Shaper::kAuto;
  std::string tag;
  bool clean = false;
  bool quiet = false;
  std::string profiles_dir;
  bool gateway = false;
  int domain = jig::core::DomainFromEnv(0);
  app.add_option("PROFILE", profile_name, "local, drc-good, drc-bad, drc or acoustic");
  app.add_option_function<std::string>(
         "--period",
         [&](const std::string& t) { period = jig::core::ParseNumberIn(t, "--period", 1, 86400); },
         "seconds each state of an alternating profile (drc) lasts; default 60")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--rate", [&](const std::string& t) { rate = jig::link::ParseRate("--rate", t); },
         "the rate of every state instead of the profile's (bits/s: 100k, 1M; 0: not limited)")
      ->type_name("BPS");
  app.add_option_function<std::string>(
         "--delay",
         [&](const std::string& t) { delay = jig::core::ParseNumberIn(t, "--delay", 0, 3600); },
         "the one-way delay of every state instead of the profile's (seconds)")
      ->type_name("S");
  app.add_option_function<std::string>(
         "--loss",
         [&](const std::string& t) { loss = jig::core::ParseNumberIn(t, "--loss", 0, 1); },
         "the fraction of packets lost instead of the profile's (0..1)")
      ->type_name("F");
  app.add_option_function<std::string>(
         "--shaper", [&](const std::string& t) { shaper = jig::link::ParseShaper(t); },
         "what delays and drops packets: auto (netem where the kernel has it), netem, delay-line")
      ->type_name("KIND");
  app.add_option("--robot", robot_commands,
                 "a shell command to run on the robot side while COMMAND runs; repeatable")
      ->type_name("CMD");
  app.add_option("--tag", tag,
                 "names the namespaces jig-TAG-robot and jig-TAG-operator (default: the process "
                 "id)")
      ->type_name("TAG");
  app.add_option_function<std::string>(
         "--gateway", [&](const std::string& v) { gateway = jig::link::ParseGateway(v); },
         "on: one jig-bridge per side is its only participant across the link, every process\n"
         "of a side on the side's own loopback and --domain (default off: every process's\n"
         "own participant crosses)")
      ->type_name("on|off");
  app.add_option_function<std::string>(
         "--domain", [&](const std::string& v) { domain = jig::core::ParseDomain(v); },
         "the domain the bridges relay (default: JIG_DOMAIN, else 0)")
      ->type_name("N");
  app.add_flag("--clean", clean,
               "remove namespaces left by jig-link processes that are gone, then exit");
  app.add_flag("--quiet", quiet, "say nothing about the link (errors still go to stderr)");
  app.add_option("--dds-profiles", profiles_dir,
                 "write the Fast DDS XML profiles jig's participants use on each shaped link to\n"
                 "DIR/PROFILE.xml (as shipped in config/dds), then exit")
      ->type_name("DIR");
  if (auto status = jig::core::ParseCommandLine(app, own_argc, argv)) return *status;

  if (clean) {
    if (const std::string why = jig::link::NamespacesUnavailable(); !why.empty()) {
      std::cerr << "jig-link: " << why << "\n";
      return 1;
    }
    for (const auto& ns : jig::link::RemoveStaleNamespaces()) std::cout << "removed " << ns << "\n";
    return 0;
  }
  if (!profiles_dir.empty()) {
    for (const auto& p : jig::link::LinkProfiles()) {
      if (!p.shaped()) continue;
      const std::string path = profiles_dir + "/" + p.name + ".xml";
      std::ofstream out(path);
      out << jig::link::DdsProfilesXml(p);
      if (!out.flush()) {
        std::cerr << "jig-link: cannot write " << path << "\n";
        return 1;
      }
      std::cout << "wrote " << path << "\n";
    }
    return 0;
  }
  jig::link::HarnessOptions options;
  try {
    if (profile_name.empty()) throw std::invalid_argument("PROFILE is required");
    options.profile = jig::link::FindLinkProfile(profile_name);
    if (period) {
      if (!options.profile.alternating()) {
        throw std::invalid_argument(fmt::format(
            "--period applies to an alternating profile (drc); '{}' is steady", profile_name));
      }
      options.profile.period_s = *period;
    }
    for (auto& s : options.profile.states) {
      if (rate) s.rate_bps = *rate;
      if (delay) s.delay_s = *delay;
      if (loss) s.loss = *loss;
    }
    if (command.empty()) throw std::invalid_argument("a COMMAND after -- is required");
  } catch (const std::exception& e) {
    std::cerr << "jig-link: " << e.what() << "\nRun 'jig-link --help' for the options.\n";
    return 2;
  }
  options.shaper = shaper;
  options.tag = tag;
  if (gateway) {
    options.bridge = jig::core::ExecutableDir() + "/jig-bridge";
    options.domain = domain;
  }
  if (!quiet) {
    options.on_change = [](const jig::link::LinkState& s) {
      std::cerr << "jig-link: the link is now " << jig::link::DescribeState(s) << "\n";
    };
  }

  // Signals wait for the loop below, so the link is always taken down.
  sigset_t signals;
  sigemptyset(&signals);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&signals, s);
  sigprocmask(SIG_BLOCK, &signals, nullptr);

  std::optional<jig::link::LinkHarness> harness;
  try {
    harness.emplace(options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "jig-link: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jig-link: " << e.what() << "\n";
    return 1;
  }
  if (!quiet) {
    std::string states;
    for (const auto& s : harness->profile().states) {
      states += (states.empty() ? "" : " / ") + jig::link::DescribeState(s);
    }
    if (harness->profile().alternating()) {
      states += fmt::format(", alternating every {} s", harness->profile().period_s);
    }
    std::cerr << fmt::format(
        "jig-link: {} ({}): robot side {} ({}), operator side {} ({}); delay and loss: {} "
        "({})\n",
        harness->profile().name, states, harness->ns(Side::kRobot), harness->address(Side::kRobot),
        harness->ns(Side::kOperator), harness->address(Side::kOperator),
        harness->profile().shaped() ? jig::link::ShaperName(harness->shaper()) : "nothing",
        harness->shaper_reason());
  }

  std::vector<Child> children;
  int code = 0;
  int caught = 0;
  try {
    for (const auto& c : robot_commands) {
      const pid_t pid = jig::link::Spawn(harness->Command(Side::kRobot, {"sh", "-c", c}),
                                         harness->Environment(Side::kRobot), true);
      children.push_back({pid, "robot command '" + c + "'", std::nullopt});
    }
    // COMMAND gets a process group of its own too, and the terminal with it: Ctrl-C
    // reaches COMMAND, whose end then takes the link down.
    const pid_t pid = jig::link::Spawn(harness->Command(Side::kOperator, command),
                                       harness->Environment(Side::kOperator), true);
    if (isatty(STDIN_FILENO)) {
      signal(SIGTTOU, SIG_IGN);
      tcsetpgrp(STDIN_FILENO, pid);
    }
    children.push_back({pid, "command '" + jig::core::Join(command, " ") + "'", std::nullopt});
    Child* main_child = &children.back();
    const timespec tick{0, 100 * 1000 * 1000};
    while (!main_child->status) {
      const int s = sigtimedwait(&signals, nullptr, &tick);
      if (s > 0) {
        caught = s;
        break;
      }
      Reap(children, quiet);
      main_child = &children.back();
    }
    if (main_child->status) code = ExitCode(*main_child->status);
  } catch (const std::exception& e) {
    std::cerr << "jig-link: " << e.what() << "\n";
    code = 1;
  }
  if (caught) {
    if (!quiet) std::cerr << "jig-link: " << strsignal(caught) << ": stopping\n";
    code = 128 + caught;
  }
  StopAll(children, std::chrono::seconds(5));
  if (isatty(STDIN_FILENO)) tcsetpgrp(STDIN_FILENO, getpgrp());
  harness.reset();
  return code;
}
