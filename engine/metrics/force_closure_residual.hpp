#pragma once
// Baseline force-closure residual of Wu et al. (CoRL 2022), method.md section 7:
//
//     h_fc = min_f  f^T (G^T G + 1e-7 I) f
//            s.t.   per contact i, f_i (contact frame C_i) in the ns-sided pyramid
//                   cos(2 pi k/ns) f_x + sin(2 pi k/ns) f_y - mu cos(pi/ns) f_z <= 0,  k = 0..ns-1,
//                   f_i,z >= 1.
//
// Note the pyramid's FACE normals sit at angles 2 pi k / ns here, whereas FrictionPyramid's
// EDGES do (section 2): both pyramids are inscribed in the same cone, rotated by pi/ns.
// h_fc = 0 (up to the 1e-7 regularization) at force closure. Gradient by the envelope theorem,
// dh/dG = 2 G f* f*^T (the constraints do not depend on G).

#include <Eigen/Core>

#include "metrics/contact_chain_rule.hpp"
#include "metrics/dense_active_set_qp.hpp"
#include "metrics/friction_pyramid.hpp"
#include "metrics/grasp_map.hpp"

namespace frogger {

inline constexpr double kForceClosureRegularization = 1e-7;

struct ForceClosureResidualResult {
  QpStatus status = QpStatus::kIterationLimit;
  double h = 0.0;     ///< h_fc (N^2 for unit-free forces; a residual, not a physical quantity)
  Eigen::VectorXd f;  ///< 3nc optimal contact forces, contact i in frame C_i (rows 3i..3i+2)
  Matrix6X dh_dG;     ///< 6 x 3nc: 2 G f* f*^T
  int iterations = 0;
};

/// Workspace for a fixed contact count; reuse across evaluations. Not thread-safe.
class ForceClosureResidual {
 public:
  ForceClosureResidual(const FrictionPyramid& pyramid, int num_contacts);

  /// Evaluates h_fc for the grasp map in `grasp` (must have num_contacts contacts).
  const ForceClosureResidualResult& evaluate(const GraspMapData& grasp);

  /// Constraint rows A f <= b of the QP (for tests and diagnostics).
  const Eigen::MatrixXd& constraint_matrix() const { return A_; }
  const Eigen::VectorXd& constraint_bound() const { return b_; }

 private:
  int num_contacts_;
  Eigen::MatrixXd A_;
  Eigen::VectorXd b_;
  Eigen::MatrixXd Q_;
  Eigen::VectorXd zero_linear_;
  Eigen::VectorXd f0_;
  DenseActiveSetQp qp_;
  ForceClosureResidualResult result_;
};

}  // namespace frogger
