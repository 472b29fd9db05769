#include <fcntl.h>
#include <fmt/format.h>
#include <jig/link/delay_line.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>

namespace jig::link {

namespace {

// Bytes a direction may hold: beyond it (an hour of a fast link's traffic) the
// line drops, as a router's full buffer would.
constexpr std::size_t kMaxQueuedBytes = 64u << 20;
constexpr std::size_t kMaxPacket = 65536;

std::string Errno(const std::string& what) {
  return fmt::format("{}: {}", what, std::strerror(errno));
}

}  // namespace

int DelayLine::OpenTun(const std::string& netns, const std::string& name) {
  if (name.size() >= IFNAMSIZ) {
    throw std::invalid_argument(fmt::format("TUN device name too long (got '{}')", name));
  }
  int fd = -1;
  std::string error;
  // A thread of its own enters the namespace, so this process' threads stay where they are;
  // the device and its descriptor stay in the namespace after the thread ends.
  std::thread([&] {
    const std::string path = "/run/netns/" + netns;
    const int ns = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (ns < 0) {
      error = Errno("cannot open network namespace " + path);
      return;
    }
    if (setns(ns, CLONE_NEWNET) != 0) {
      error = Errno("cannot enter network namespace " + netns);
      close(ns);
      return;
    }
    close(ns);
    fd = open("/dev/net/tun", O_RDWR | O_CLOEXEC | O_NONBLOCK);
    if (fd < 0) {
      error = Errno("cannot open /dev/net/tun");
      return;
    }
    ifreq ifr{};
    ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
    std::strncpy(ifr.ifr_name, name.c_str(), IFNAMSIZ - 1);
    if (ioctl(fd, TUNSETIFF, &ifr) != 0) {
      error = Errno("cannot create TUN device " + name);
      close(fd);
      fd = -1;
    }
  }).join();
  if (fd < 0) throw std::runtime_error(error);
  return fd;
}

DelayLine::DelayLine(std::vector<int> fds, const LinkState& state, unsigned seed)
    : fds_(std::move(fds)),
      state_(state),
      queues_(fds_.size()),
      queued_bytes_(fds_.size(), 0),
      counters_(fds_.size()),
      seed_(seed == 0 ? std::random_device{}() : seed) {
  if (pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0) {
    for (int fd : fds_) close(fd);
    throw std::runtime_error(Errno("cannot create a pipe"));
  }
  thread_ = std::thread([this] { Run(); });
}

DelayLine::~DelayLine() {
  stop_ = true;
  const char byte = 0;
  (void)!write(wake_[1], &byte, 1);
  thread_.join();
  for (int fd : fds_) close(fd);
  close(wake_[0]);
  close(wake_[1]);
}

void DelayLine::Set(const LinkState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  state_ = state;
}

DelayLineCounters DelayLine::counters(std::size_t direction) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return counters_.at(direction);
}

void DelayLine::Run() {
  std::mt19937 random(seed_);
  std::uniform_real_distribution<double> uniform(0, 1);
  std::vector<pollfd> polls(fds_.size() + 1);
  std::vector<std::uint8_t> buffer(kMaxPacket);
  while (!stop_) {
    // Sleep until a packet arrives or the earliest held one is due.
    int timeout_ms = -1;
    const auto now = std::chrono::steady_clock::now();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& q : queues_) {
        if (q.empty()) continue;
        const auto wait = std::chrono::ceil<std::chrono::milliseconds>(q.front().release - now);
        const int ms = static_cast<int>(std::max<long long>(0, wait.count()));
        timeout_ms = timeout_ms < 0 ? ms : std::min(timeout_ms, ms);
      }
    }
    for (std::size_t i = 0; i < fds_.size(); ++i) polls[i] = {fds_[i], POLLIN, 0};
    polls.back() = {wake_[0], POLLIN, 0};
    if (poll(polls.data(), polls.size(), timeout_ms) < 0 && errno != EINTR) break;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto arrived = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < fds_.size(); ++i) {
      if (!(polls[i].revents & POLLIN)) continue;
      for (;;) {
        const ssize_t n = read(fds_[i], buffer.data(), buffer.size());
        if (n <= 0) break;
        auto& q = queues_[i];
        if (uniform(random) < state_.loss ||
            queued_bytes_[i] + static_cast<std::size_t>(n) > kMaxQueuedBytes) {
          ++counters_[i].dropped;
          continue;
        }
        auto release = arrived + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(state_.delay_s));
        // A link whose delay just fell keeps its order: nothing overtakes a held packet.
        if (!q.empty() && q.back().release > release) release = q.back().release;
        q.push_back({release, std::vector<std::uint8_t>(buffer.begin(), buffer.begin() + n)});
        queued_bytes_[i] += static_cast<std::size_t>(n);
      }
    }
    for (std::size_t i = 0; i < fds_.size(); ++i) {
      auto& q = queues_[i];
      while (!q.empty() && q.front().release <= arrived) {
        const auto& data = q.front().data;
        if (write(fds_[i], data.data(), data.size()) == static_cast<ssize_t>(data.size())) {
          ++counters_[i].packets;
          counters_[i].bytes += data.size();
        } else {
          ++counters_[i].dropped;
        }
        queued_bytes_[i] -= data.size();
        q.pop_front();
      }
    }
  }
}

}  // namespace jig::link
