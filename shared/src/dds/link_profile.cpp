#include <fmt/format.h>
#include <jig/dds/link_profile.h>

#include <stdexcept>

namespace jig::dds {

const std::vector<LinkProfile>& LinkProfiles() {
  static const std::vector<LinkProfile> kProfiles = {
      {"local", 0, 0, 100},
      {"drc-good", 1e6, 0.1, 50},
      {"drc-bad", 1e5, 1.0, 5},
      {"teleprogramming", 1e4, 10.0, 0.5},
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
  throw std::invalid_argument(fmt::format("--link must be {} (got '{}')", names, name));
}

}  // namespace jig::dds
