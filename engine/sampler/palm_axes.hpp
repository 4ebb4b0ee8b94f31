#pragma once
// Random palm orientation aligned with an object's oriented box (method.md §8, steps 1–2).
//
// Palm frame P (our convention, shared by the whole sampler): origin at the hand spec's palm
// origin, columns of R_WP = [n d s] with
//   n  palm normal, out of the palm face toward the object (the approach direction),
//   d  finger direction (from the palm toward the finger bases),
//   s  spread axis = n × d, along which the fingers are spread side by side.
// The thumb opposes the other fingers along d, so the box width along d is the grasp width.

#include <random>

#include <Eigen/Core>

namespace frogger {

struct PalmAxes {
  Eigen::Matrix3d R_WP = Eigen::Matrix3d::Identity();  ///< columns n, d, s (world frame)
  int spread_box_axis = 0;  ///< box axis (column of the box rotation) s was aligned with
  int finger_box_axis = 1;  ///< box axis d was aligned with
  int normal_box_axis = 2;  ///< the remaining box axis, roughly ±n

  Eigen::Vector3d normal() const { return R_WP.col(0); }
  Eigen::Vector3d finger_direction() const { return R_WP.col(1); }
  Eigen::Vector3d spread() const { return R_WP.col(2); }
};

/// Samples palm axes for a box with rotation R_WB (columns = box axes in the world) and half
/// extents `half_extents` (m, ≥ 0):
///  1. s: box axis i with probability ∝ its length, random sign, perturbed by vMF(κ);
///  2. d: one of the two other axes ∝ its length, random sign, orthogonalized against s;
///  3. n = d × s (right-handed [n d s]).
/// Zero-length axes are never chosen while a longer one is left (a sphere-like or line-like box
/// falls back to equal weights). InputError for a non-rotation R_WB, negative or non-finite
/// extents, or bad κ.
PalmAxes sample_palm_axes(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& half_extents,
                          double kappa, std::mt19937_64& rng);

}  // namespace frogger
