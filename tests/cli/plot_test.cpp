// The command's plot helpers (tools/grft/plot.hpp): the landscape colour
// range that one extreme cell cannot set, and wrapped titles.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plot.hpp"

namespace grft::cli {
namespace {

TEST(RobustColourRange, OneExtremeCellDoesNotSetTheScale) {
  // 99 cells between 1 and 2 J/m and one at 2.1e6 (the landscape).
  std::vector<double> v;
  for (int i = 0; i < 99; ++i) v.push_back(1.0 + i / 98.0);
  v.push_back(2.1e6);
  v.push_back(std::nan(""));
  const ColourRange r = RobustColourRange(v);
  EXPECT_TRUE(r.clipped);
  EXPECT_GT(r.lo, 1.0);
  EXPECT_LT(r.hi, 2.0);  // the 98 % quantile lies among the ordinary cells
}

TEST(RobustColourRange, AnOrdinaryMapKeepsItsFullRange) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(0.3 + 0.4 * i / 100.0);
  const ColourRange r = RobustColourRange(v);
  EXPECT_FALSE(r.clipped);
  EXPECT_DOUBLE_EQ(r.lo, 0.3);
  EXPECT_DOUBLE_EQ(r.hi, 0.7);
}

TEST(RobustColourRange, FlatAndEmptyMaps) {
  const ColourRange flat = RobustColourRange({2.0, 2.0, 2.0});
  EXPECT_FALSE(flat.clipped);
  EXPECT_LT(flat.lo, flat.hi);
  const ColourRange none = RobustColourRange({std::nan("")});
  EXPECT_FALSE(none.clipped);
  EXPECT_LT(none.lo, none.hi);
}

TEST(WrapTitle, BreaksAtSpacesAndEscapesQuotes) {
  const std::string t = WrapTitle("glass-3mm-lp, time-resolved, robot N = 7, head flat: cost-of-transport, "
                                  "max_joint_angle_deg <= 60, max_rms_torque_Nm <= 0.02", 40);
  std::size_t start = 0, longest = 0;
  while (true) {
    const std::size_t end = t.find("\\n", start);
    longest = std::max(longest, (end == std::string::npos ? t.size() : end) - start);
    if (end == std::string::npos) break;
    start = end + 2;
  }
  EXPECT_LE(longest, 40u);
  EXPECT_NE(t.find("\\n"), std::string::npos);
  EXPECT_EQ(WrapTitle("a \"b\""), "a \\\"b\\\"");
}

}  // namespace
}  // namespace grft::cli
