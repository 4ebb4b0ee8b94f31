#include "sampler/palm_axes.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "common/error.hpp"
#include "sampler/random_draws.hpp"
#include "sampler/von_mises_fisher.hpp"

namespace frogger {
namespace {

// Weights ∝ lengths; all-zero lengths (degenerate box) fall back to a uniform choice.
int choose_axis(const Eigen::VectorXd& lengths, std::mt19937_64& rng) {
  if (lengths.sum() > 0.0) return sample_index_proportional(lengths, rng);
  return sample_index_proportional(Eigen::VectorXd::Ones(lengths.size()), rng);
}

}  // namespace

PalmAxes sample_palm_axes(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& half_extents,
                          double kappa, std::mt19937_64& rng) {
  require(R_WB.allFinite() &&
              (R_WB.transpose() * R_WB - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
              R_WB.determinant() > 0.0,
          "sample_palm_axes: box axes must form a rotation matrix");
  require(half_extents.allFinite() && (half_extents.array() >= 0.0).all(),
          "sample_palm_axes: box half extents must be finite and non-negative");

  PalmAxes axes;
  axes.spread_box_axis = choose_axis(half_extents, rng);
  const Eigen::Vector3d s_mean = random_sign(rng) * R_WB.col(axes.spread_box_axis);
  const Eigen::Vector3d s = sample_von_mises_fisher(s_mean, kappa, rng);

  const int other[2] = {(axes.spread_box_axis + 1) % 3, (axes.spread_box_axis + 2) % 3};
  const Eigen::VectorXd other_lengths =
      Eigen::Vector2d(half_extents[other[0]], half_extents[other[1]]);
  const int pick = choose_axis(other_lengths, rng);
  axes.finger_box_axis = other[pick];
  axes.normal_box_axis = other[1 - pick];

  const Eigen::Vector3d d_mean = random_sign(rng) * R_WB.col(axes.finger_box_axis);
  Eigen::Vector3d d = d_mean - d_mean.dot(s) * s;
  if (d.norm() < 1e-6) {
    // Only when vMF noise turned s onto the chosen axis (probability ~e^{-2κ}): use the third.
    const Eigen::Vector3d fallback = R_WB.col(axes.normal_box_axis);
    d = fallback - fallback.dot(s) * s;
  }
  d.normalize();
  axes.R_WP.col(0) = d.cross(s);
  axes.R_WP.col(1) = d;
  axes.R_WP.col(2) = s;
  return axes;
}

}  // namespace frogger
