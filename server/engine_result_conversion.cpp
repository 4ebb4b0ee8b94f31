#include "engine_result_conversion.hpp"

#include <algorithm>

#include <Eigen/Geometry>

#include "proto_conversions.hpp"

namespace frogger::server {

namespace v1 = frogger::v1;

namespace {
void fill_vector3(const Eigen::Vector3d& value, v1::Vector3* out) {
  out->set_x(value.x());
  out->set_y(value.y());
  out->set_z(value.z());
}
}  // namespace



void fill_evaluation(const RobotModel& robot, const GraspEvaluation& e, v1::GraspResult* result) {
  result->set_feasible(e.feasible);
  result->set_first_violated(e.first_violated);
  v1::ConstraintViolations* v = result->mutable_violations();
  v->set_joint_limits(e.violations.joint_limits);
  v->set_surface(e.violations.surface);
  v->set_collision(e.violations.collision);
  v->set_min_weight(e.violations.min_weight);
  v->set_coupling(e.violations.coupling);
  v->set_force_closure(e.violations.force_closure);
  v->set_edge_margin(e.violations.edge_margin);
  result->set_normalized_min_weight(e.normalized_min_weight);
  result->set_force_closure_residual(e.force_closure_residual);
  result->set_epsilon(e.epsilon);
  result->set_epsilon_status(to_string(e.epsilon_status));
  const auto& tips = robot.fingertips();
  for (Eigen::Index i = 0; i < e.contact_points_O.cols(); ++i) {
    v1::Contact* contact = result->add_contacts();
    if (static_cast<std::size_t>(i) < tips.size()) {
      contact->set_fingertip(tips[static_cast<std::size_t>(i)].name);
    }
    fill_vector3(e.contact_points_O.col(i), contact->mutable_p_oc());
    if (i < e.contact_normals_O.cols()) fill_vector3(e.contact_normals_O.col(i), contact->mutable_n_o());
    if (i < e.surface_distances.size()) contact->set_signed_distance(e.surface_distances[i]);
  }
}

void fill_refine_result(const RobotModel& robot, const RefineResult& refined,
                        v1::GraspResult* result) {
  const Eigen::VectorXd q = absolute_q(robot, refined.q, refined.R_ref);
  result->mutable_q()->Assign(q.data(), q.data() + q.size());
  const Eigen::VectorXd q0 = absolute_q(robot, refined.q0, refined.R_ref);
  result->mutable_initial_q()->Assign(q0.data(), q0.data() + q0.size());
  fill_pose(refined.base, result->mutable_base_pose());
  fill_evaluation(robot, refined.evaluation, result);
  result->set_nlopt_status(refined.nlopt_status);
  result->set_nlopt_status_name(refined.nlopt_status_name);
  result->set_error_message(refined.error_message);
  result->set_function_evaluations(static_cast<std::uint32_t>(std::max(0, refined.evaluations)));
  result->set_point_evaluations(static_cast<std::uint32_t>(std::max(0, refined.point_evaluations)));
  result->set_lp_failures(static_cast<std::uint32_t>(std::max(0, refined.lp_failures)));
  result->set_solve_time(refined.solve_time_s);
  result->set_validation_time(refined.validation_time_s);
  result->set_iterations(static_cast<std::uint32_t>(std::max(0, refined.iterations)));
  v1::SolveProfile* profile = result->mutable_profile();
  profile->set_constraint_evaluations(static_cast<std::uint32_t>(std::max(0, refined.constraint_evaluations)));
  const SolveTimings& t = refined.timings;
  profile->set_setup_time(t.setup_s);
  profile->set_kinematics_time(t.kinematics_s);
  profile->set_sdf_time(t.sdf_s);
  profile->set_metric_time(t.metric_s);
  profile->set_collision_time(t.collision_s);
  profile->set_callback_time(t.callbacks_s);
  profile->set_nlopt_time(t.nlopt_s);
}

}  // namespace frogger::server
