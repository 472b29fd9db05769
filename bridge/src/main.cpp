// jig-bridge: one side's link gateway. Every process of the side stays on the side's
// own domain (loopback); the bridge alone crosses the link, to the other side's bridge,
// and relays every topic both ways (jig::dds::Bridge).
#include <fmt/format.h>
#include <jig/core/cli.h>
#include <jig/core/text.h>
#include <jig/dds/bridge.h>
#include <jig/dds/link_transport.h>
#include <jig/link/sizing.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <string>
#include <thread>

int main(int argc, char** argv) {
  jig::dds::BridgeOptions options;
  std::string side = "operator";
  std::string discovery = "static";
  double report_s = 0;
  CLI::App app(
      "Relays every jig topic between this side's own domain (loopback, every process of the\n"
      "side at full rate) and the link, where it is its side's only participant: its peer is\n"
      "the other side's jig-bridge, and it is sized for the whole side's share of the link\n"
      "(one flow controller: the e-stop and executor commands first, then fixtures and plans,\n"
      "robot state last and decimated to the profile's rate). jig-link and jig-mission start\n"
      "one per side; stop it with Ctrl-C.",
      "jig-bridge");
  app.add_option_function<std::string>(
         "--domain",
         [&](const std::string& t) { options.local_domain = jig::core::ParseDomain(t); },
         "the side's own domain (every process's --domain)")
      ->required()
      ->type_name("N");
  app.add_option_function<std::string>(
         "--link-domain",
         [&](const std::string& t) { options.link_domain = jig::core::ParseDomain(t); },
         "the domain the two bridges meet on across the link; default " +
             std::to_string(jig::core::kMaxDomainId) + " (" +
             std::to_string(jig::core::kMaxDomainId - 1) + " when --domain is " +
             std::to_string(jig::core::kMaxDomainId) + ")")
      ->type_name("N");
  app.add_option("--side", side, "robot or operator (default operator)")->type_name("SIDE");
  app.add_option("--profile", options.profile,
                 "the link profile: local, drc-good, drc-bad, drc or acoustic (default local)")
      ->type_name("PROFILE");
  app.add_option("--address", options.link_address, "this side's address on the link")
      ->required()
      ->type_name("IP");
  app.add_option("--peer", options.peer_address, "the other side's bridge (its link address)")
      ->required()
      ->type_name("IP");
  app.add_option("--discovery", discovery,
                 "how the bridges learn each other's endpoints: static (listed, nothing\n"
                 "announced across the link; default) or lean (SIMPLE endpoint discovery)")
      ->type_name("KIND");
  app.add_option_function<std::string>(
         "--state-hz",
         [&](const std::string& t) {
           options.state_hz = jig::core::ParseNumberIn(t, "--state-hz", 0.001, 1000);
         },
         "robot state across the link at most this often (default: the profile's rate)")
      ->type_name("HZ");
  app.add_option("--report", report_s,
                 "print what was relayed every S seconds (default: at the end)")
      ->check(CLI::Range(0.1, 86400.0))
      ->type_name("S");
  if (auto status = jig::core::ParseCommandLine(app, argc, argv)) return *status;
  try {
    options.side = jig::link::ParseSide(side);
    options.discovery = jig::dds::ParseDiscovery(discovery);
    if (options.discovery == jig::dds::Discovery::kSimple) {
      throw std::invalid_argument("--discovery must be static or lean (got 'simple')");
    }
    if (!app.get_option("--link-domain")->count()) {
      options.link_domain = options.local_domain == jig::core::kMaxDomainId
                                ? jig::core::kMaxDomainId - 1
                                : jig::core::kMaxDomainId;
    }
    jig::link::FindLinkProfile(options.profile);
  } catch (const std::exception& e) {
    std::cerr << "jig-bridge: " << e.what() << "\nRun 'jig-bridge --help' for the options.\n";
    return 2;
  }
  static std::atomic<bool> stop{false};
  jig::core::StopOnSignals(&stop);
  const auto print = [](jig::dds::Bridge& bridge) {
    // What crossed the link, as the link participant's transport counted it (whole
    // datagrams, IP and UDP headers included).
    if (const jig::dds::LinkCounters* c = bridge.link_participant().link_counters()) {
      std::cout << fmt::format("jig-bridge: link: {} B sent in {} datagrams, {} B received in {}",
                               c->tx_bytes.load() + jig::dds::kIpUdpBytes * c->tx_datagrams.load(),
                               c->tx_datagrams.load(),
                               c->rx_bytes.load() + jig::dds::kIpUdpBytes * c->rx_datagrams.load(),
                               c->rx_datagrams.load())
                << std::endl;
      for (const auto& [topic, b] : c->PerTopic()) {
        std::cout << fmt::format("jig-bridge: link: {}: {} B sent, {} B received", topic, b.wire_tx,
                                 b.wire_rx)
                  << std::endl;
      }
    }
    for (const auto& [topic, c] : bridge.Counts()) {
      if (c.to_link + c.to_local + c.decimated + c.unchanged + c.disposed == 0) continue;
      std::cout << fmt::format(
                       "jig-bridge: {}: {} to the link, {} from it, {} decimated, {} unchanged, {} "
                       "disposed",
                       topic, c.to_link, c.to_local, c.decimated, c.unchanged, c.disposed)
                << std::endl;
    }
  };
  try {
    jig::dds::Bridge bridge(options);
    const auto& s = bridge.link_participant().sizing();
    std::cout << fmt::format(
                     "jig-bridge: {} side, domain {} <-> link domain {} ({} to {}, {}), {} "
                     "discovery, {} B/s out, announcements every {} s, lease {} s",
                     side, options.local_domain, options.link_domain, options.link_address,
                     options.peer_address, options.profile,
                     jig::dds::DiscoveryName(options.discovery), s.flow_bytes_per_s(), s.announce_s,
                     s.lease_s)
              << std::endl;
    std::cout << "jig-bridge: ready" << std::endl;
    auto next = std::chrono::steady_clock::now();
    int matched = 0;
    while (!stop) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const int m = bridge.LinkMatches();
      if (m != matched) {
        std::cout << "jig-bridge: " << m << " link endpoints matched" << std::endl;
        matched = m;
      }
      if (report_s > 0 && std::chrono::steady_clock::now() >= next) {
        next += std::chrono::milliseconds(static_cast<long>(report_s * 1000));
        print(bridge);
      }
    }
    print(bridge);
  } catch (const std::invalid_argument& e) {
    std::cerr << "jig-bridge: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jig-bridge: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
