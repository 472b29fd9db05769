#include <gtest/gtest.h>
#include <jig/core/cli.h>
#include <support/expect_throw_message.h>

#include <string>

namespace jig::core {
namespace {

TEST(FoldLinesTest, ShortLinesStayAsTheyAre) {
  EXPECT_EQ(FoldLines("Usage: x [OPTIONS]\n\nOptions:\n  -h  help\n", 40, 10),
            "Usage: x [OPTIONS]\n\nOptions:\n  -h  help\n");
}

TEST(FoldLinesTest, AnOptionsDescriptionGoesOnInItsColumn) {
  //                     column 10 v
  const std::string line = "  --a N   one two three four five six";
  EXPECT_EQ(FoldLines(line, 24, 10), "  --a N   one two three\n          four five six");
}

TEST(FoldLinesTest, OtherLinesGoOnAtTheirIndentation) {
  EXPECT_EQ(FoldLines("Runs the robot on the simulator", 16, 30),
            "Runs the robot\non the simulator");
  EXPECT_EQ(FoldLines("    aaa bbb ccc ddd", 12, 30), "    aaa bbb\n    ccc ddd");
}

TEST(FoldLinesTest, AWordLongerThanTheLineStaysWhole) {
  EXPECT_EQ(FoldLines("  abcdefghijklmnop", 8, 30), "  abcdefghijklmnop");
}

TEST(FoldLinesTest, HelpIsFoldedToTheWidth) {
  CLI::App app(
      "A description that is long enough to need folding at a hundred columns, "
      "which is the widest any jig help line may be.",
      "x");
  app.add_option("--value",
                 "a value whose description goes well past the hundredth column of "
                 "the terminal, so it is folded into its column");
  const char* argv[] = {"x", "--help"};
  testing::internal::CaptureStdout();
  EXPECT_EQ(ParseCommandLine(app, 2, const_cast<char**>(argv)), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  std::size_t longest = 0, start = 0;
  for (std::size_t end; (end = help.find('\n', start)) != std::string::npos; start = end + 1) {
    longest = std::max(longest, end - start);
  }
  EXPECT_LE(longest, kHelpWidth) << help;
  EXPECT_NE(
      help.find("\n  --value                     a value whose description goes well past the "
                "hundredth column of the\n" +
                std::string(30, ' ') + "terminal, so it is folded into its column\n"),
      std::string::npos)
      << help;
}

// Found by the security fuzz target: a name longer than the file system takes made
// std::filesystem throw its own error out of the --security option's parser.
TEST(CheckSecurityDirTest, ANameTooLongForTheFileSystemIsNoPki) {
  const std::string dir(300, 'a');
  EXPECT_THROW_MESSAGE(CheckSecurityDir(dir),
                       "--security: '" + dir + "' is not a jig PKI (no " + dir +
                           "/ca/identity_ca.pem; make one with scripts/pki)");
  EXPECT_THROW_MESSAGE(CheckSecurityDir(""),
                       "--security: '' is not a jig PKI (no ca/identity_ca.pem; make one with "
                       "scripts/pki)");
}

}  // namespace
}  // namespace jig::core
