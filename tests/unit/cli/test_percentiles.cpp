#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "percentiles.hpp"

namespace frogger::cli {
namespace {

TEST(Percentiles, MatchesNumpyLinearDefinitionOnKnownValues) {
  // numpy.percentile([1, 2, 3, 4], [0, 25, 50, 75, 100]) = [1, 1.75, 2.5, 3.25, 4]
  const std::vector<double> values{4.0, 1.0, 3.0, 2.0};
  EXPECT_DOUBLE_EQ(percentile(values, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(values, 0.25), 1.75);
  EXPECT_DOUBLE_EQ(percentile(values, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile(values, 0.75), 3.25);
  EXPECT_DOUBLE_EQ(percentile(values, 1.0), 4.0);
  // Odd count: the median is the middle element.
  EXPECT_DOUBLE_EQ(percentile({5.0, 1.0, 9.0}, 0.5), 5.0);
  EXPECT_DOUBLE_EQ(percentile({7.0}, 0.3), 7.0);
}

// Oracle: the fraction of values below the interpolated percentile, counted by brute force,
// brackets p, and the value lies between the two neighbouring order statistics.
TEST(Percentiles, AgreesWithBruteForceRankBracketOnRandomData) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-5.0, 5.0);
  for (int round = 0; round < 50; ++round) {
    std::vector<double> values(1 + round % 17);
    for (double& v : values) v = uniform(rng);
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (double p : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
      const double lo = sorted[static_cast<std::size_t>(std::floor(h))];
      const double hi = sorted[static_cast<std::size_t>(std::ceil(h))];
      const double value = percentile(values, p);
      EXPECT_GE(value, lo);
      EXPECT_LE(value, hi);
      const double expected = lo + (h - std::floor(h)) * (hi - lo);
      EXPECT_NEAR(value, expected, 1e-12);
    }
  }
}

TEST(Percentiles, IgnoresNanAndReportsEmptyAsNan) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_DOUBLE_EQ(percentile({nan, 2.0, nan, 4.0}, 0.5), 3.0);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  EXPECT_TRUE(std::isnan(percentile({nan}, 0.5)));
  const Quartiles q = quartiles({nan, 1.0, 2.0, 3.0, 4.0, 5.0});
  EXPECT_EQ(q.count, 5);
  EXPECT_DOUBLE_EQ(q.median, 3.0);
  EXPECT_DOUBLE_EQ(q.q1, 2.0);
  EXPECT_DOUBLE_EQ(q.q3, 4.0);
  const Quartiles none = quartiles({});
  EXPECT_EQ(none.count, 0);
  EXPECT_TRUE(std::isnan(none.median));
}

TEST(Percentiles, InfiniteValuesAtExactRanksStayExact) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(percentile({1.0, inf, inf}, 1.0), inf);
  EXPECT_EQ(percentile({1.0, inf, inf}, 0.5), inf);
}

TEST(Percentiles, RejectsProbabilityOutsideUnitInterval) {
  EXPECT_THROW(percentile({1.0}, -0.1), InputError);
  EXPECT_THROW(percentile({1.0}, 1.5), InputError);
  EXPECT_THROW(percentile({1.0}, std::numeric_limits<double>::quiet_NaN()), InputError);
}

}  // namespace
}  // namespace frogger::cli
