#include "refine/grasp_validation.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "common/error.hpp"
#include "refine/edge_margin.hpp"
#include "refine/grasp_problem.hpp"
#include "robot/kinematics.hpp"

namespace frogger {

void require_valid_configuration(const RobotModel& robot, const Eigen::Ref<const Eigen::VectorXd>& q,
                                 const std::string& field) {
  require(q.size() == robot.nq(), field + " has size " + std::to_string(q.size()) + ", robot '" +
                                      robot.name() + "' has nq = " + std::to_string(robot.nq()));
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    require(std::isfinite(q[j]), field + "[" + std::to_string(j) + "] (" +
                                     robot.coordinate_names()[static_cast<size_t>(j)] +
                                     ") is not finite");
  }
}

GraspValidator::GraspValidator(RefineScenePtr scene)
    : scene_(std::move(scene)),
      kinematics_(scene_->robot()),
      collision_(scene_->collision_scene()),
      lp_(scene_->num_wrenches()),
      force_closure_(scene_->pyramid(), scene_->num_contacts()) {}

GraspEvaluation GraspValidator::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q,
                                         const Eigen::Matrix3d& R_ref) {
  const RobotModel& robot = scene_->robot();
  const ObjectModel& object = scene_->object();
  const RefineOptions& options = scene_->options();
  const RefineTolerances& tol = options.tolerances;
  require_valid_configuration(robot, q, "q");
  kinematics_.R_ref = R_ref;
  forward_kinematics(robot, kinematics_, q);

  GraspEvaluation out;
  ConstraintViolations& v = out.violations;
  v.joint_limits = std::max(0.0, std::max((robot.q_lower() - q).maxCoeff(),
                                          (q - robot.q_upper()).maxCoeff()));
  if (robot.coupling_A().rows() > 0) {
    v.coupling = (robot.coupling_A() * q + robot.coupling_b()).cwiseAbs().maxCoeff();
  }

  // Contacts: fresh SDF queries (no Hessian needed). The normal is the field the solver used.
  const int nc = scene_->num_contacts();
  out.contact_points_O.resize(3, nc);
  out.contact_normals_O.resize(3, nc);
  out.surface_distances.resize(nc);
  SdfQueryOptions query_options;
  // kSmooth is queried again only for its smooth normal field; no Hessian is used here.
  query_options.hessian =
      options.hessian_method == HessianMethod::kSmooth ? HessianMethod::kSmooth : HessianMethod::kNone;
  SdfResult sdf;
  const double r = options.edge_margin;
  if (r > 0.0) out.edge_margins.resize(nc);
  for (int i = 0; i < nc; ++i) {
    const Fingertip& tip = robot.fingertips()[static_cast<size_t>(i)];
    const Eigen::Vector3d p_OC = scene_->X_OW() * point_position(kinematics_, tip.link, tip.p_LC);
    out.surface_distances[i] = object.signed_distance(p_OC);
    object.query(p_OC, query_options, sdf);
    const Eigen::Vector3d& field = sdf.smooth_gradient;  // == gradient unless kSmooth on a mesh
    out.contact_points_O.col(i) = p_OC;
    out.contact_normals_O.col(i) =
        field.norm() > 1e-12 ? Eigen::Vector3d(-field.normalized()) : Eigen::Vector3d(-Eigen::Vector3d::UnitZ());
    // Edge margin on the solver's definition: the ball along the exact gradient.
    if (r > 0.0) out.edge_margins[i] = edge_margin_value(object, p_OC, edge_ball_normal(sdf), r);
  }
  if (r > 0.0) v.edge_margin = std::max(0.0, out.edge_margins.maxCoeff());
  v.surface = out.surface_distances.cwiseAbs().maxCoeff();

  // Metrics on a cold LP, so nothing depends on the solver's warm-start history.
  // Torques about the scene's reference point, as the solver took them.
  const Eigen::Matrix3Xd p_RC = out.contact_points_O.colwise() - scene_->p_OR();
  compute_wrench_matrix(scene_->pyramid(), p_RC, out.contact_normals_O, /*with_derivatives=*/false, wrench_);
  lp_.clear_warm_start();
  const MinWeightResult& lp = lp_.solve(wrench_.W, /*warm_start=*/false);
  out.normalized_min_weight =
      lp.status == LpStatus::kOptimal ? scene_->num_wrenches() * lp.l : kFailedNormalizedMinWeight;
  out.force_closure_residual = force_closure_.evaluate(wrench_.grasp).h;
  const EpsilonResult epsilon = ferrari_canny_epsilon(wrench_.W);
  out.epsilon = epsilon.epsilon;
  out.epsilon_status = epsilon.status;
  if (options.method == RefineMethod::kFrogger) {
    v.min_weight = std::max(0.0, options.min_normalized_min_weight - out.normalized_min_weight);
  } else {
    v.force_closure = std::abs(out.force_closure_residual);
  }

  // Collisions on the exact geometry.
  const auto& pairs = scene_->collision_scene()->pairs();
  out.collision_distances.resize(static_cast<Eigen::Index>(pairs.size()));
  collision_.exact_signed_distances(kinematics_, out.collision_distances);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double violation =
        pairs[k].required_distance - out.collision_distances[static_cast<Eigen::Index>(k)];
    if (violation > v.collision) {
      v.collision = violation;
      out.worst_collision_pair = static_cast<int>(k);
    }
  }

  const std::pair<const char*, bool> checks[] = {
      {"joint_limits", v.joint_limits <= tol.joint_limits},
      {"coupling", v.coupling <= tol.coupling},
      {"surface", v.surface <= tol.surface},
      {"min_weight", v.min_weight <= tol.min_weight},
      {"force_closure", v.force_closure <= tol.force_closure},
      {"collision", v.collision <= tol.collision},
      {"edge_margin", v.edge_margin <= tol.edge_margin},
  };
  out.feasible = true;
  for (const auto& [name, ok] : checks) {
    if (!ok && out.feasible) {
      out.feasible = false;
      out.first_violated = name;
    }
  }
  return out;
}

}  // namespace frogger
