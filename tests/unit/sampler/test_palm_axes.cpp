// Palm axis choice: frequencies ∝ box side lengths, a right-handed frame near the box axes.
#include "sampler/palm_axes.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "common/error.hpp"

namespace frogger {
namespace {

Eigen::Matrix3d some_rotation() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
}

TEST(PalmAxes, SpreadAxisFrequenciesAreProportionalToSideLengths) {
  const Eigen::Matrix3d R_WB = some_rotation();
  const Eigen::Vector3d half(0.05, 0.03, 0.02);
  std::mt19937_64 rng(2024);
  constexpr int samples = 20000;
  int spread_counts[3] = {0, 0, 0};
  int finger_given_spread0[3] = {0, 0, 0};
  int positive_spread = 0;
  for (int i = 0; i < samples; ++i) {
    const PalmAxes axes = sample_palm_axes(R_WB, half, 20.0, rng);
    ++spread_counts[axes.spread_box_axis];
    if (axes.spread_box_axis == 0) ++finger_given_spread0[axes.finger_box_axis];
    if (axes.spread().dot(R_WB.col(axes.spread_box_axis)) > 0.0) ++positive_spread;
    ASSERT_NE(axes.spread_box_axis, axes.finger_box_axis);
    ASSERT_EQ(axes.spread_box_axis + axes.finger_box_axis + axes.normal_box_axis, 3);
  }
  EXPECT_NEAR(spread_counts[0] / static_cast<double>(samples), 0.5, 0.02);
  EXPECT_NEAR(spread_counts[1] / static_cast<double>(samples), 0.3, 0.02);
  EXPECT_NEAR(spread_counts[2] / static_cast<double>(samples), 0.2, 0.02);
  // Given s on axis 0, d picks axis 1 with probability 0.03 / (0.03 + 0.02).
  const double given = finger_given_spread0[1] + finger_given_spread0[2];
  EXPECT_NEAR(finger_given_spread0[1] / given, 0.6, 0.03);
  EXPECT_NEAR(positive_spread / static_cast<double>(samples), 0.5, 0.02);
}

TEST(PalmAxes, FrameIsRightHandedOrthonormalAndNearTheBoxAxes) {
  const Eigen::Matrix3d R_WB = some_rotation();
  const Eigen::Vector3d half(0.04, 0.03, 0.01);
  std::mt19937_64 rng(7);
  double mean_alignment = 0.0;
  constexpr int samples = 2000;
  for (int i = 0; i < samples; ++i) {
    const PalmAxes axes = sample_palm_axes(R_WB, half, 20.0, rng);
    const Eigen::Matrix3d& R = axes.R_WP;
    ASSERT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    ASSERT_NEAR(R.determinant(), 1.0, 1e-12);
    ASSERT_LT((axes.normal().cross(axes.finger_direction()) - axes.spread()).norm(), 1e-12);
    mean_alignment += std::abs(axes.spread().dot(R_WB.col(axes.spread_box_axis)));
    // d is the chosen axis orthogonalized against s: still close to it.
    EXPECT_GT(std::abs(axes.finger_direction().dot(R_WB.col(axes.finger_box_axis))), 0.5);
  }
  // |cos| of vMF(κ = 20) noise averages coth 20 − 1/20 = 0.95.
  EXPECT_NEAR(mean_alignment / samples, 0.95, 0.01);
}

TEST(PalmAxes, ZeroLengthAxisIsNeverTheSpreadAxis) {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 500; ++i) {
    const PalmAxes axes =
        sample_palm_axes(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.05, 0.04, 0.0), 20.0, rng);
    EXPECT_NE(axes.spread_box_axis, 2);
  }
  // A point-like box still gives a valid frame.
  const PalmAxes axes =
      sample_palm_axes(Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), 20.0, rng);
  EXPECT_NEAR(axes.R_WP.determinant(), 1.0, 1e-12);
}

TEST(PalmAxes, RejectsBadInputs) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d half(0.05, 0.04, 0.03);
  EXPECT_THROW(sample_palm_axes(2.0 * Eigen::Matrix3d::Identity(), half, 20.0, rng), InputError);
  EXPECT_THROW(sample_palm_axes(-Eigen::Matrix3d::Identity(), half, 20.0, rng), InputError);
  EXPECT_THROW(sample_palm_axes(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.1, -0.1, 0.1), 20.0,
                                rng),
               InputError);
  EXPECT_THROW(sample_palm_axes(Eigen::Matrix3d::Identity(), half, -1.0, rng), InputError);
}

}  // namespace
}  // namespace frogger
