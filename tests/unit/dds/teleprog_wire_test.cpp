#include <gtest/gtest.h>
#include <jig/dds/teleprog_wire.h>

namespace jig::dds {
namespace {

// The closing lines of a jig-executor --teleprog run across the acoustic link, as it
// prints them (main.cpp and TeleprogServer::AckText).
constexpr const char* kSiteLog =
    "jig-executor: ready\n"
    "jig-executor: command 25 failed: contact after 20.2 mm along -Z of the task frame\n"
    "jig-executor: 61 commands delivered, 1 of them again, 40 run\n"
    "jig-executor: 61 acknowledgements in 40 of 50 site reports (1014 bytes added to the "
    "actual samples), 2 failure reports at once (136 bytes)\n"
    "jig-executor: wire bytes: jig/teleprog_acks tx 328 rx 0; jig/teleprog_actual tx 7020 rx "
    "0; jig/teleprog_commands tx 0 rx 3924; jig/teleprog_control tx 276 rx 592;\n"
    "jig-executor: truth: Hole1 empty, Hole2 empty, Hole3 bolt in (0.0 mm out); socket "
    "carrying a bolt\n";

TEST(TeleprogWireTest, TheSitesClosingLinesGiveWhatAcknowledgementsCostOnTheWire) {
  const TeleprogSiteWire w = ParseTeleprogSiteLog(kSiteLog);
  EXPECT_EQ(w.failure_report_wire_bytes, 328u);  // datagrams, not the 136 B of payload
  EXPECT_EQ(w.ack_bytes_in_samples, 1014u);
  EXPECT_EQ(w.command_control_wire_bytes, 0u);
  // (3924 + 328 + 1014) / 60: the figure docs/teleprogramming.md gives for this run.
  EXPECT_DOUBLE_EQ(TeleprogBytesPerCommand(3924, w, 60), 5266.0 / 60);
}

TEST(TeleprogWireTest, ASiteThatSaidNothingCostsNothingAndNoCommandsGiveZero) {
  const TeleprogSiteWire w = ParseTeleprogSiteLog("jig-executor: ready\n");
  EXPECT_EQ(w.failure_report_wire_bytes, 0u);
  EXPECT_EQ(w.ack_bytes_in_samples, 0u);
  EXPECT_EQ(w.command_control_wire_bytes, 0u);
  EXPECT_DOUBLE_EQ(TeleprogBytesPerCommand(3924, w, 60), 3924.0 / 60);
  EXPECT_DOUBLE_EQ(TeleprogBytesPerCommand(3924, w, 0), 0.0);
}

TEST(TeleprogWireTest, HeartbeatsOfTheCommandsTopicCountAsTheCommands) {
  const TeleprogSiteWire w =
      ParseTeleprogSiteLog("jig-executor: wire bytes: jig/teleprog_commands tx 552 rx 7448;\n");
  EXPECT_EQ(w.command_control_wire_bytes, 552u);
  EXPECT_EQ(w.failure_report_wire_bytes, 0u);
  EXPECT_DOUBLE_EQ(TeleprogBytesPerCommand(7448, w, 40), 8000.0 / 40);
}

}  // namespace
}  // namespace jig::dds
