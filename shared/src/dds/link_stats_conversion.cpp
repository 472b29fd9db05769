#include <jig/dds/link_stats_conversion.h>

namespace jig::dds {

idl::LinkStatsMsg ToMsg(const LinkStatsSample& s) {
  idl::LinkStatsMsg msg;
  msg.node(s.node);
  msg.side(s.side);
  msg.profile(s.profile);
  msg.seq(s.seq);
  msg.sent_ns(s.sent_ns);
  for (const auto& e : s.echoes) {
    idl::LinkEchoMsg echo;
    echo.node(e.node);
    echo.seq(e.seq);
    echo.sent_ns(e.sent_ns);
    echo.held_ns(e.held_ns);
    msg.echoes().push_back(echo);
  }
  msg.rtt_s(s.rtt_s);
  msg.rx_bytes_per_s(s.rx_bytes_per_s);
  msg.tx_bytes_per_s(s.tx_bytes_per_s);
  msg.rx_bytes(s.rx_bytes);
  msg.tx_bytes(s.tx_bytes);
  msg.state(s.state);
  msg.changed_unix_ns(s.changed_unix_ns);
  msg.change(s.change);
  for (const auto& [topic, bytes] : s.topics) {
    idl::LinkTopicBytesMsg t;
    t.topic(topic);
    t.tx_bytes(bytes.first);
    t.rx_bytes(bytes.second);
    msg.topics().push_back(t);
  }
  return msg;
}

LinkStatsSample FromMsg(const idl::LinkStatsMsg& msg) {
  LinkStatsSample s;
  s.node = msg.node();
  s.side = msg.side();
  s.profile = msg.profile();
  s.seq = msg.seq();
  s.sent_ns = msg.sent_ns();
  for (const auto& e : msg.echoes())
    s.echoes.push_back({e.node(), e.seq(), e.sent_ns(), e.held_ns()});
  s.rtt_s = msg.rtt_s();
  s.rx_bytes_per_s = msg.rx_bytes_per_s();
  s.tx_bytes_per_s = msg.tx_bytes_per_s();
  s.rx_bytes = msg.rx_bytes();
  s.tx_bytes = msg.tx_bytes();
  s.state = msg.state();
  s.changed_unix_ns = msg.changed_unix_ns();
  s.change = msg.change();
  for (const auto& t : msg.topics()) s.topics[t.topic()] = {t.tx_bytes(), t.rx_bytes()};
  return s;
}

}  // namespace jig::dds
