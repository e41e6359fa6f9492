#include "common/robust_stats.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace bt {
namespace {

// Median of odd and even counts, by hand.
TEST(RobustStatsTest, Median) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(Median({7.0}), 7.0);
}

// FiniteMedian drops NaN and infinities, and has no value without a finite entry.
TEST(RobustStatsTest, FiniteMedianDropsNonFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(FiniteMedian({3.0, nan, 1.0, inf, 2.0}), 2.0);
  EXPECT_EQ(FiniteMedian({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_TRUE(std::isnan(FiniteMedian({nan, -inf})));
  EXPECT_TRUE(std::isnan(FiniteMedian({})));
}

// The MAD scale ignores one wild point: {1, 2, 3, 4, 100} has median 3 and absolute
// deviations {2, 1, 0, 1, 97}, whose median is 1.
TEST(RobustStatsTest, MadScaleIgnoresOutlier) {
  EXPECT_DOUBLE_EQ(MadScale({1.0, 2.0, 3.0, 4.0, 100.0}), 1.482602218505602);
  EXPECT_EQ(MadScale({5.0, 5.0, 5.0}), 0.0);
}

// Student-t 0.975 quantiles against published table values (scipy.stats.t.ppf agrees):
// exact below 11 degrees of freedom, the Cornish–Fisher expansion above.
TEST(RobustStatsTest, StudentT975MatchesTable) {
  EXPECT_NEAR(StudentT975(1), 12.7062047, 1e-6);
  EXPECT_NEAR(StudentT975(5), 2.5705818, 1e-6);
  EXPECT_NEAR(StudentT975(10), 2.2281389, 1e-6);
  constexpr double kExpansionTolerance = 1e-4;  // Four-term A&S 26.7.5 at dof > 10.
  EXPECT_NEAR(StudentT975(11), 2.2009852, kExpansionTolerance);
  EXPECT_NEAR(StudentT975(20), 2.0859634, kExpansionTolerance);
  EXPECT_NEAR(StudentT975(30), 2.0422725, kExpansionTolerance);
  EXPECT_NEAR(StudentT975(60), 2.0002978, kExpansionTolerance);
  EXPECT_NEAR(StudentT975(1000), 1.9623391, kExpansionTolerance);
}

}  // namespace
}  // namespace bt
