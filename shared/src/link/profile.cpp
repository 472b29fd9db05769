#include <fmt/format.h>
#include <jig/core/text.h>
#include <jig/link/profile.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jig::link {

namespace {

// fmt writes 100 as "100" (printf's %g would write 1e+02).
std::string Num(double value) { return fmt::format("{}", value); }

constexpr LinkState kDrcGood{1e6, 0.1, 0};
constexpr LinkState kDrcBad{1e5, 1.0, 0};

}  // namespace

bool LinkProfile::shaped() const {
  return std::any_of(states.begin(), states.end(), [](const LinkState& s) {
    return s.rate_bps > 0 || s.delay_s > 0 || s.loss > 0;
  });
}

double LinkProfile::min_rate_bps() const {
  double rate = 0;
  for (const auto& s : states) {
    if (s.rate_bps > 0 && (rate == 0 || s.rate_bps < rate)) rate = s.rate_bps;
  }
  return rate;
}

double LinkProfile::max_delay_s() const {
  double delay = 0;
  for (const auto& s : states) delay = std::max(delay, s.delay_s);
  return delay;
}

const std::vector<LinkProfile>& LinkProfiles() {
  // Robot state rates keep the state to a small share of the slowest state's rate.
  static const std::vector<LinkProfile> kProfiles = {
      {"local", {LinkState{}}, 0, 100, "this host, unshaped"},
      {"drc-good", {kDrcGood}, 0, 50, "the DRC Trials' good link"},
      {"drc-bad", {kDrcBad}, 0, 5, "the DRC Trials' bad link"},
      {"drc", {kDrcGood, kDrcBad}, 60, 5, "the DRC Trials: good and bad alternating"},
      {"acoustic", {LinkState{1e4, 5.0, 0.01}}, 0, 0.5, "an acoustic modem under water"},
  };
  return kProfiles;
}

const LinkProfile& FindLinkProfile(const std::string& name) {
  const auto& profiles = LinkProfiles();
  for (const auto& p : profiles) {
    if (p.name == name) return p;
  }
  std::string names;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    names += (i == 0 ? "" : i + 1 == profiles.size() ? " or " : ", ") + profiles[i].name;
  }
  throw std::invalid_argument(fmt::format("link profile must be {} (got '{}')", names, name));
}

std::string DescribeState(const LinkState& state) {
  if (state.rate_bps <= 0 && state.delay_s <= 0 && state.loss <= 0) return "unshaped";
  std::string rate = "any rate";
  if (state.rate_bps >= 1e6) {
    rate = Num(state.rate_bps / 1e6) + " Mbit/s";
  } else if (state.rate_bps >= 1e3) {
    rate = Num(state.rate_bps / 1e3) + " kbit/s";
  } else if (state.rate_bps > 0) {
    rate = Num(state.rate_bps) + " bit/s";
  }
  std::string text = fmt::format(
      "{}, {} one way", rate,
      state.delay_s >= 1 ? Num(state.delay_s) + " s" : Num(state.delay_s * 1e3) + " ms");
  if (state.loss > 0) text += fmt::format(", {} % loss", Num(state.loss * 100));
  return text;
}

std::string DescribeLinkProfiles() {
  std::string text;
  for (const auto& p : LinkProfiles()) {
    std::string states;
    for (const auto& s : p.states) states += (states.empty() ? "" : " / ") + DescribeState(s);
    if (p.alternating()) states += fmt::format(", alternating every {} s", p.period_s);
    text += fmt::format("  {:<9} {}; robot state {} Hz ({})\n", p.name, states,
                        Num(p.robot_state_hz), p.origin);
  }
  return text;
}

double ParseRate(const std::string& option, const std::string& text) {
  std::string number = text;
  for (const char* unit : {"bit/s", "bps", "bit"}) {
    const std::string u(unit);
    if (number.size() > u.size() && number.compare(number.size() - u.size(), u.size(), u) == 0) {
      number.resize(number.size() - u.size());
      break;
    }
  }
  double scale = 1;
  if (!number.empty()) {
    const char last = number.back();
    if (last == 'k' || last == 'K') scale = 1e3;
    if (last == 'M') scale = 1e6;
    if (last == 'G') scale = 1e9;
    if (scale != 1) number.pop_back();
  }
  double value = 0;
  if (!core::ParseNumberToken(number, false, &value) || !std::isfinite(value)) {
    throw std::invalid_argument(
        fmt::format("{} must be a rate in bits/s such as 100k or 1M (got '{}')", option, text));
  }
  if (value < 0) {
    throw std::invalid_argument(fmt::format("{} must not be negative (got '{}')", option, text));
  }
  return value * scale;
}

}  // namespace jig::link
