#pragma once

#include <jig/idl/link.h>
#include <jig/link/link_monitor.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace jig::dds {

/** One end's link statistics as published on `jig/link_stats`. */
struct LinkStatsSample {
  std::string node;          ///< the participant's name: jig-executor, jig:ana
  std::string side;          ///< robot or operator
  std::string profile;       ///< the link profile it is sized for ("local": none)
  std::uint32_t seq = 0;     ///< its probe
  std::int64_t sent_ns = 0;  ///< its probe's stamp (the sender's steady clock)
  std::vector<link::Echo> echoes;
  double rtt_s = -1;
  double rx_bytes_per_s = 0;
  double tx_bytes_per_s = 0;
  std::uint64_t rx_bytes = 0;
  std::uint64_t tx_bytes = 0;
  std::string state = "unknown";
  std::int64_t changed_unix_ns = 0;  ///< 0: no change yet
  std::string change;
  /** Bytes per topic since the start: sent, received. */
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> topics;
};

idl::LinkStatsMsg ToMsg(const LinkStatsSample& sample);
LinkStatsSample FromMsg(const idl::LinkStatsMsg& msg);

}  // namespace jig::dds
