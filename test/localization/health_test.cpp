#include "p3dx/localization/health.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace p3dx::localization {
namespace {

TEST(Health, TheWorstCriterionDecides) {
  const ConfidenceParams p;
  EXPECT_EQ(assessConfidence(0.1, 1.0, 1.0, p), Confidence::kLocalized);
  EXPECT_EQ(assessConfidence(p.uncertain_radius + 0.01, 1.0, 1.0, p), Confidence::kUncertain);
  EXPECT_EQ(assessConfidence(0.1, p.uncertain_weight - 0.01, 1.0, p), Confidence::kUncertain);
  EXPECT_EQ(assessConfidence(0.1, p.lost_weight - 0.01, 1.0, p), Confidence::kLost);
  EXPECT_EQ(assessConfidence(0.1, 1.0, p.uncertain_ratio - 0.01, p), Confidence::kUncertain);
  EXPECT_EQ(assessConfidence(0.1, 1.0, p.lost_ratio - 0.01, p), Confidence::kLost);
  EXPECT_EQ(assessConfidence(std::nan(""), 1.0, 1.0, p), Confidence::kUncertain);
  EXPECT_STREQ(confidenceName(Confidence::kLost), "lost");
  EXPECT_STREQ(confidenceName(static_cast<Confidence>(9)), "unknown");
}

TEST(Health, SpeedScalePerConfidence) {
  const SpeedScales s{0.6, 0.2};
  EXPECT_DOUBLE_EQ(speedScale(Confidence::kLocalized, s), 1.0);
  EXPECT_DOUBLE_EQ(speedScale(Confidence::kUncertain, s), 0.6);
  EXPECT_DOUBLE_EQ(speedScale(Confidence::kLost, s), 0.2);
}

TEST(Health, ResetRequestsAreChecked) {
  EXPECT_TRUE(validReset({1.0, 2.0, 0.5}, 0.1, 0.1, 0.0));
  EXPECT_FALSE(validReset({std::nan(""), 2.0, 0.5}, 0.1, 0.1, 0.1));
  EXPECT_FALSE(validReset({1.0, 2.0, INFINITY}, 0.1, 0.1, 0.1));
  EXPECT_FALSE(validReset({1.0, 2.0, 0.5}, -0.1, 0.1, 0.1));
  EXPECT_FALSE(validReset({1.0, 2.0, 0.5}, 0.1, 0.1, std::nan("")));
}

TEST(Health, ValidateNamesTheBadThreshold) {
  ConfidenceParams p;
  p.lost_ratio = 0.9;  // above uncertain_ratio
  try {
    validate(p);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lost_ratio"), std::string::npos) << e.what();
  }
  p = ConfidenceParams{};
  p.uncertain_radius = 0.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = ConfidenceParams{};
  p.uncertain_weight = 1.5;
  EXPECT_THROW(validate(p), std::invalid_argument);
  EXPECT_NO_THROW(validate(ConfidenceParams{}));
}

}  // namespace
}  // namespace p3dx::localization
