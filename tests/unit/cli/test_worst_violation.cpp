#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "worst_violation.hpp"

namespace frogger::cli {
namespace {

TEST(WorstViolation, PicksTheLargestRatioToTolerance) {
  const RefineTolerances tolerances;  // surface 5e-4, collision 1e-3, ...
  ConstraintViolations v;
  v.surface = 1e-3;    // 2x its tolerance
  v.collision = 4e-3;  // 4x: larger value and larger ratio
  WorstViolation worst = worst_violation(v, tolerances);
  EXPECT_EQ(worst.group, "collision");
  EXPECT_DOUBLE_EQ(worst.value, 4e-3);
  EXPECT_DOUBLE_EQ(worst.ratio, 4.0);

  v.coupling = 1e-5;  // a small value but 10x its tolerance of 1e-6
  worst = worst_violation(v, tolerances);
  EXPECT_EQ(worst.group, "coupling");
  EXPECT_NEAR(worst.ratio, 10.0, 1e-9);
}

TEST(WorstViolation, NoneWhenSatisfiedAndNanWins) {
  EXPECT_EQ(worst_violation({}, {}).group, "none");
  ConstraintViolations v;
  v.collision = 1.0;
  v.min_weight = std::numeric_limits<double>::quiet_NaN();
  const WorstViolation worst = worst_violation(v, {});
  EXPECT_EQ(worst.group, "min_weight");
  EXPECT_TRUE(std::isinf(worst.ratio));
}

}  // namespace
}  // namespace frogger::cli
