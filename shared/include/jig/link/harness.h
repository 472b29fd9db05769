#pragma once

#include <jig/link/delay_line.h>
#include <jig/link/profile.h>
#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace jig::link {

/** What delays and drops packets: tc netem where the kernel has it, else jig's
 * delay line (TUN devices). Rate is always tc tbf. */
enum class Shaper { kAuto, kNetem, kDelayLine };

/** `auto`, `netem`, `delay-line`. @throws std::invalid_argument for anything else. */
Shaper ParseShaper(const std::string& text);
std::string ShaperName(Shaper shaper);

/** `--gateway`'s value: `on` (true) or `off` (false).
 * @throws std::invalid_argument "--gateway must be on or off (got 'X')" for anything else. */
bool ParseGateway(const std::string& text);

struct HarnessOptions {
  LinkProfile profile;
  Shaper shaper = Shaper::kAuto;
  /** Names the namespaces jig-TAG-robot and jig-TAG-operator: 1-8 lowercase letters and
   * digits; empty: this process' id. */
  std::string tag;
  /** Called (from the harness' thread) after every change of the link's state. */
  std::function<void(const LinkState&)> on_change;
  /** The link gateway: the path of jig-bridge, started once per side (its only
   * participant on the link) with every process of the side on the side's own domain,
   * loopback only. Empty: no gateway, every process's own participant crosses the link. */
  std::string bridge;
  /** The domain the bridges relay (every process's --domain). */
  int domain = 0;
  /** Each bridge's output goes to DIR/bridge-robot.log and DIR/bridge-operator.log;
   * empty: to this process' own. */
  std::string bridge_log_dir;
};

/** Says why namespaces cannot be made here ("" when they can: root, `ip` and `tc`). */
std::string NamespacesUnavailable();

/** An experiment link: the robot side in one network namespace, the operator side in
 * another, joined by a veth pair whose two directions are shaped below every
 * process (rate by tc tbf at the sender, delay and loss by netem or by the delay
 * line at the receiver). Everything it creates is removed by its destructor, and by
 * the constructor when it throws. */
class LinkHarness {
 public:
  /** @throws std::invalid_argument for a bad tag or profile,
   *  std::runtime_error naming what the system refused (permission, a missing tool). */
  explicit LinkHarness(const HarnessOptions& options);
  ~LinkHarness();
  LinkHarness(const LinkHarness&) = delete;
  LinkHarness& operator=(const LinkHarness&) = delete;

  const std::string& ns(Side side) const;
  const std::string& address(Side side) const;
  /** The shaper in use (never kAuto) and why it was chosen. */
  Shaper shaper() const { return shaper_; }
  const std::string& shaper_reason() const { return shaper_reason_; }
  const LinkProfile& profile() const { return profile_; }
  /** The state now, and when it last changed (the start counts as a change). */
  LinkState state() const;
  std::chrono::steady_clock::time_point changed_at() const;

  /** The environment a process on `side` needs: JIG_DDS_INTERFACES, JIG_DDS_PEERS
   * (both ends' addresses; with a gateway, loopback only), JIG_LINK_* (profile,
   * namespaces, addresses, shaper, JIG_LINK_GATEWAY=1 with a gateway). */
  std::map<std::string, std::string> Environment(Side side) const;

  /** `args` prefixed so they run inside `side`'s namespace. */
  std::vector<std::string> Command(Side side, const std::vector<std::string>& args) const;

  /** True when each side's jig-bridge crosses the link (HarnessOptions::bridge). */
  bool gateway() const { return !bridge_.empty(); }
  /** The domain the two bridges meet on (across the link). */
  int link_domain() const { return link_domain_; }

  /** Counters of the delay line for packets towards `side` (zero under netem). */
  DelayLineCounters Delivered(Side side) const;

 private:
  void Apply(const LinkState& state, bool first);
  void Remove();
  void Alternate();
  void StartBridges(const HarnessOptions& options);
  void StopBridges();

  LinkProfile profile_;
  std::string tag_;
  std::string ns_[2];
  std::string address_[2];
  std::string veth_[2];
  std::string tun_[2];
  Shaper shaper_ = Shaper::kAuto;
  std::string shaper_reason_;
  std::function<void(const LinkState&)> on_change_;
  std::unique_ptr<DelayLine> delay_line_;
  std::vector<std::string> created_;  // namespaces, to delete
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::size_t state_index_ = 0;
  std::chrono::steady_clock::time_point changed_at_;
  std::thread alternator_;
  std::string bridge_;
  int link_domain_ = 0;
  std::vector<pid_t> bridges_;
};

/** The domain two bridges meet on across the link for a side's `domain`: another id, so
 * that a bridge's two participants never share a domain's ports. */
int LinkDomainFor(int domain);

/** Runs a tool (`ip`, `tc`, ...) and returns its exit status; its stdout and stderr
 * go to `*output` when given. */
int RunTool(const std::vector<std::string>& args, std::string* output = nullptr);

/** Starts `args` with `env` added to this process' environment and every signal
 * unblocked; in a process group of its own when `own_group`. Returns its id.
 * @throws std::runtime_error when it cannot fork. */
pid_t Spawn(const std::vector<std::string>& args, const std::map<std::string, std::string>& env,
            bool own_group);

/** A socket of `type` (SOCK_DGRAM, SOCK_STREAM) made inside network namespace `ns`; it
 * stays there when the calling thread does not. -1 (errno set) when it cannot be made. */
int SocketInNamespace(const std::string& ns, int type);

/** Removes the namespaces (jig-TAG-robot, jig-TAG-operator) of harnesses whose process
 * (TAG a process id) is gone; returns their names. */
std::vector<std::string> RemoveStaleNamespaces();

}  // namespace jig::link
