#include <gtest/gtest.h>
#include <jig/client/command_line.h>
#include <support/expect_throw_message.h>

#include <functional>

namespace jig::client {
namespace {

using ::jig::test::ErrorOf;

TEST(CommandLineTest, SplitsWordsKeepingQuotedValuesWhole) {
  CommandLine cmd = CommandLine::Parse(
      "fixture create GraspCylinder G1 pose=\"1 2 3 0 0 0\" radius=0.05  # a comment");
  EXPECT_EQ(cmd.positional, (std::vector<std::string>{"fixture", "create", "GraspCylinder", "G1"}));
  EXPECT_EQ(cmd.options.at("pose"), "1 2 3 0 0 0");
  EXPECT_EQ(cmd.options.at("radius"), "0.05");
  EXPECT_EQ(cmd.option_order, (std::vector<std::string>{"pose", "radius"}));
}

TEST(CommandLineTest, ReadsComparisonWords) {
  CommandLine cmd = CommandLine::Parse("wait fixture G1 revision>=3 timeout=2");
  EXPECT_EQ(cmd.options.at("revision>"), "3");
  EXPECT_EQ(cmd.options.at("timeout"), "2");
}

TEST(CommandLineTest, CommentsAndBlankLinesAreEmpty) {
  EXPECT_TRUE(CommandLine::Parse("   # only a comment").empty());
  EXPECT_TRUE(CommandLine::Parse("").empty());
  // '#' inside a word or quotes is not a comment.
  EXPECT_EQ(CommandLine::Parse("fixture set G#1 action=\"a # b\"").options.at("action"), "a # b");
}

TEST(CommandLineTest, RefusesMalformedLines) {
  EXPECT_EQ(ErrorOf([] { CommandLine::Parse("fixture set G1 pose=\"1 2"); }),
            "unterminated quote in: fixture set G1 pose=\"1 2");
  EXPECT_EQ(ErrorOf([] { CommandLine::Parse("fixture set G1 =3"); }),
            "missing name before '=' in '=3'");
  EXPECT_EQ(ErrorOf([] { CommandLine::Parse("fixture set G1 radius=1 radius=2"); }),
            "'radius' is given twice");
}

TEST(CommandLineTest, ParsesSeconds) {
  EXPECT_DOUBLE_EQ(ParseSeconds("timeout", "2.5"), 2.5);
  EXPECT_EQ(ErrorOf([] { ParseSeconds("timeout", "soon"); }),
            "timeout must be a number of seconds >= 0 (got 'soon')");
  EXPECT_EQ(ErrorOf([] { ParseSeconds("sleep", "-1"); }),
            "sleep must be a number of seconds >= 0 (got '-1')");
}

}  // namespace
}  // namespace jig::client
