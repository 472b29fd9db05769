#include <gtest/gtest.h>
#include <jig/core/param.h>
#include <support/expect_throw_message.h>

#include <cmath>

namespace jig::core {
namespace {

TEST(ParamTest, TypeNamesAndTypeOf) {
  EXPECT_STREQ(ParamTypeName(ParamType::kNumber), "number");
  EXPECT_STREQ(ParamTypeName(ParamType::kText), "text");
  EXPECT_STREQ(ParamTypeName(ParamType::kVector), "vector");
  EXPECT_STREQ(ParamTypeName(ParamType::kPoints), "points");
  EXPECT_STREQ(ParamTypeName(ParamType::kLabels), "labels");
  EXPECT_STREQ(ParamTypeName(ParamType::kNumbers), "numbers");
  EXPECT_EQ(TypeOf(ParamValue(1.0)), ParamType::kNumber);
  EXPECT_EQ(TypeOf(ParamValue(std::string("a"))), ParamType::kText);
  EXPECT_EQ(TypeOf(ParamValue(Eigen::Vector3d::Zero().eval())), ParamType::kVector);
  EXPECT_EQ(TypeOf(ParamValue(Points{})), ParamType::kPoints);
  EXPECT_EQ(TypeOf(ParamValue(Labels{})), ParamType::kLabels);
  EXPECT_EQ(TypeOf(ParamValue(std::vector<double>{})), ParamType::kNumbers);
}

TEST(ParamTest, ParsesEveryType) {
  EXPECT_EQ(std::get<double>(ParseParam("r", ParamType::kNumber, " 0.05 ")), 0.05);
  EXPECT_DOUBLE_EQ(std::get<double>(ParseParam("a", ParamType::kNumber, "90deg")), M_PI / 2);
  EXPECT_EQ(std::get<std::string>(ParseParam("g", ParamType::kText, "left")), "left");
  EXPECT_EQ(std::get<Eigen::Vector3d>(ParseParam("d", ParamType::kVector, "0 0 1")),
            Eigen::Vector3d(0, 0, 1));
  const Points points =
      std::get<Points>(ParseParam("p", ParamType::kPoints, "0 0 0; 1 0 0;1 1 0;"));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[2], Eigen::Vector3d(1, 1, 0));
  EXPECT_TRUE(std::get<Points>(ParseParam("p", ParamType::kPoints, " ")).empty());
  const Labels labels =
      std::get<Labels>(ParseParam("l", ParamType::kLabels, "min:0 max:90deg goal:-1.5"));
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels.at("min"), 0);
  EXPECT_DOUBLE_EQ(labels.at("max"), M_PI / 2);
  EXPECT_EQ(labels.at("goal"), -1.5);
  EXPECT_EQ(std::get<std::vector<double>>(ParseParam("n", ParamType::kNumbers, "1 2 3")),
            (std::vector<double>{1, 2, 3}));
  EXPECT_TRUE(std::get<std::vector<double>>(ParseParam("n", ParamType::kNumbers, "")).empty());
}

TEST(ParamTest, RefusesTextThatDoesNotParse) {
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, "abc"),
                       "parameter radius: \"abc\" is not a number");
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, ""),
                       "parameter radius: \"\" is not a number");
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, "1 2"),
                       "parameter radius: \"1 2\" is not a number");
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, "nan"),
                       "parameter radius: \"nan\" is not a finite number");
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, "1e999"),
                       "parameter radius: \"1e999\" is not a finite number");
  EXPECT_THROW_MESSAGE(ParseParam("radius", ParamType::kNumber, "0x10"),
                       "parameter radius: \"0x10\" is not a number");
  EXPECT_THROW_MESSAGE(ParseParam("direction", ParamType::kVector, "0 1"),
                       "parameter direction: expected 3 numbers \"x y z\", got \"0 1\"");
  EXPECT_THROW_MESSAGE(ParseParam("direction", ParamType::kVector, "0 1 z"),
                       "parameter direction: \"z\" is not a number (in \"0 1 z\")");
  EXPECT_THROW_MESSAGE(ParseParam("points", ParamType::kPoints, "0 0 0; 1 1"),
                       "parameter points: point 1 \"1 1\" is not 3 numbers \"x y z\" (in \"0 0 0; "
                       "1 1\")");
  EXPECT_THROW_MESSAGE(ParseParam("points", ParamType::kPoints, "0 0 0;; 1 1 1"),
                       "parameter points: point 1 \"\" is not 3 numbers \"x y z\" (in \"0 0 0;; 1 "
                       "1 1\")");
  EXPECT_THROW_MESSAGE(ParseParam("labels", ParamType::kLabels, "min=0"),
                       "parameter labels: \"min=0\" is not \"label:value\"");
  EXPECT_THROW_MESSAGE(ParseParam("labels", ParamType::kLabels, "1a:0"),
                       "parameter labels: label '1a' in \"1a:0\" is not a valid name");
  EXPECT_THROW_MESSAGE(ParseParam("labels", ParamType::kLabels, "goal:1 goal:2"),
                       "parameter labels: label 'goal' appears twice in \"goal:1 goal:2\"");
  EXPECT_THROW_MESSAGE(ParseParam("labels", ParamType::kLabels, "goal:x"),
                       "parameter labels: \"x\" is not a number (label 'goal')");
  EXPECT_THROW_MESSAGE(ParseParam("arcs", ParamType::kNumbers, "1 inf"),
                       "parameter arcs: \"inf\" is not a finite number (in \"1 inf\")");
}

TEST(ParamTest, FormatReadsBackExactly) {
  const std::vector<std::pair<ParamType, ParamValue>> values{
      {ParamType::kNumber, 0.1},
      {ParamType::kNumber, M_PI / 3},
      {ParamType::kNumber, -1e-300},
      {ParamType::kText, std::string(" spaced text ")},
      {ParamType::kVector, Eigen::Vector3d(1.0 / 3, -2, 1e10)},
      {ParamType::kPoints, Points{Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1, 2, 3)}},
      {ParamType::kPoints, Points{}},
      {ParamType::kLabels, Labels{{"min", -0.7}, {"goal", 2.0 / 3}}},
      {ParamType::kNumbers, std::vector<double>{1, 1.0 / 7, -5}},
      {ParamType::kNumbers, std::vector<double>{}},
  };
  for (const auto& [type, value] : values) {
    const std::string text = FormatParam(value);
    EXPECT_TRUE(ParamEquals(ParseParam("p", type, text), value)) << text;
  }
  EXPECT_EQ(FormatParam(0.1), "0.1");
  EXPECT_EQ(FormatParam(Eigen::Vector3d(0, 0, 1)), "0 0 1");
  EXPECT_EQ(FormatParam(Points{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)}),
            "0 0 0; 1 0 0");
  EXPECT_EQ(FormatParam(Labels{{"min", 0}, {"goal", 1.5}}), "goal:1.5 min:0");
  EXPECT_EQ(FormatParam(std::vector<double>{1, 2}), "1 2");
}

TEST(ParamTest, EqualityIsExactAndTyped) {
  EXPECT_TRUE(ParamEquals(1.0, 1.0));
  EXPECT_FALSE(ParamEquals(1.0, std::nextafter(1.0, 2.0)));
  EXPECT_FALSE(ParamEquals(1.0, std::vector<double>{1.0}));
  EXPECT_FALSE(ParamEquals(Points{Eigen::Vector3d::Zero()}, Points{}));
  EXPECT_FALSE(ParamEquals(Labels{{"a", 1}}, Labels{{"b", 1}}));
  EXPECT_TRUE(ParamEquals(std::string("x"), std::string("x")));
}

}  // namespace
}  // namespace jig::core
