#pragma once
// Result of one shape-vs-body distance query inside CollisionEvaluator (internal).

#include <limits>

#include <Eigen/Core>

namespace frogger {

/// Signed distance φ between a robot shape A and a body B with witness points, all in W.
/// `normal_defined` is false when the witness points coincide; the evaluator then reuses the
/// pair's last normal.
struct ShapeDistance {
  double phi = std::numeric_limits<double>::infinity();  ///< m, negative when overlapping
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();        ///< on A
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();        ///< on B
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();   ///< unit, from B towards A
  bool normal_defined = false;
  int shape_a = -1;  ///< index into CollisionScene::shapes()
  int shape_b = -1;  ///< same, −1 for object / table
};

}  // namespace frogger
