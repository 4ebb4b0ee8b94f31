#include "metrics/force_closure_residual.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"

namespace frogger {

ForceClosureResidual::ForceClosureResidual(const FrictionPyramid& pyramid, int num_contacts)
    : num_contacts_(num_contacts),
      qp_(3 * std::max(num_contacts, 1), std::max(num_contacts, 1) * (pyramid.num_sides() + 1)) {
  if (num_contacts < 1) {
    throw InputError("ForceClosureResidual: field 'num_contacts' must be >= 1, got " +
                     std::to_string(num_contacts));
  }
  const int ns = pyramid.num_sides();
  const int rows_per_contact = ns + 1;
  A_.setZero(num_contacts * rows_per_contact, 3 * num_contacts);
  b_.setZero(num_contacts * rows_per_contact);
  const double face_offset = pyramid.mu() * std::cos(std::numbers::pi / ns);
  for (int i = 0; i < num_contacts; ++i) {
    for (int k = 0; k < ns; ++k) {
      const double angle = 2.0 * std::numbers::pi * k / ns;
      A_.block<1, 3>(i * rows_per_contact + k, 3 * i) << std::cos(angle), std::sin(angle),
          -face_offset;
    }
    // -f_z <= -1: at least unit normal force, which keeps f = 0 out of the feasible set.
    A_(i * rows_per_contact + ns, 3 * i + 2) = -1.0;
    b_[i * rows_per_contact + ns] = -1.0;
  }
  Q_.resize(3 * num_contacts, 3 * num_contacts);
  zero_linear_.setZero(3 * num_contacts);
  f0_.setZero(3 * num_contacts);
  for (int i = 0; i < num_contacts; ++i) f0_[3 * i + 2] = 1.0;  // pyramid axis: always feasible
  result_.f.resize(3 * num_contacts);
  result_.dh_dG.resize(6, 3 * num_contacts);
}

const ForceClosureResidualResult& ForceClosureResidual::evaluate(const GraspMapData& grasp) {
  if (grasp.num_contacts() != num_contacts_) {
    throw InputError("ForceClosureResidual::evaluate: grasp has " +
                     std::to_string(grasp.num_contacts()) + " contacts, workspace expects " +
                     std::to_string(num_contacts_));
  }
  // QP objective 1/2 f^T Q f with Q = 2 (G^T G + reg I), so that the value is f^T H f.
  Q_.noalias() = 2.0 * grasp.G.transpose() * grasp.G;
  Q_.diagonal().array() += 2.0 * kForceClosureRegularization;
  const DenseQpResult& qp = qp_.solve(Q_, zero_linear_, A_, b_, f0_);
  result_.status = qp.status;
  result_.iterations = qp.iterations;
  result_.f = qp.x;
  result_.h = qp.objective;
  result_.dh_dG.noalias() = 2.0 * (grasp.G * result_.f) * result_.f.transpose();
  return result_;
}

}  // namespace frogger
