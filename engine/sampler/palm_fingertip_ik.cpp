#include "sampler/palm_fingertip_ik.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>

#include "common/error.hpp"
#include "robot/kinematics.hpp"
#include "sampler/palm_frame.hpp"

namespace frogger {
namespace {

constexpr int kPalmRows = 9;  // palm origin (3), palm normal axis (3), finger-direction axis (3)
constexpr int kMaxDampingIncreases = 10;

int residual_rows(const RobotModel& model) {
  return kPalmRows + 3 * static_cast<int>(model.fingertips().size());
}

void validate(const IkOptions& o) {
  require(o.max_iterations >= 1, "IkOptions.max_iterations must be >= 1");
  require(!std::isnan(o.time_limit_s) && o.time_limit_s > 0.0,
          "IkOptions.time_limit_s must be > 0 (+inf disables the cap)");
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  require(positive(o.palm_position_weight), "IkOptions.palm_position_weight must be finite and > 0");
  require(std::isfinite(o.palm_axis_weight) && o.palm_axis_weight >= 0.0,
          "IkOptions.palm_axis_weight must be finite and >= 0");
  require(positive(o.fingertip_weight), "IkOptions.fingertip_weight must be finite and > 0");
  require(positive(o.tolerance), "IkOptions.tolerance must be finite and > 0");
  require(o.palm_first_iterations >= 0, "IkOptions.palm_first_iterations must be >= 0");
  require(o.palm_restarts >= 0, "IkOptions.palm_restarts must be >= 0");
  require(std::isfinite(o.palm_restart_threshold) && o.palm_restart_threshold >= 0.0,
          "IkOptions.palm_restart_threshold must be finite and >= 0");
}

}  // namespace

IkWorkspace::IkWorkspace(const RobotModel& model)
    : kinematics(model),
      J_point(3, model.nq()),
      J_q(residual_rows(model), model.nq()),
      residual(residual_rows(model)),
      residual_trial(residual_rows(model)),
      q_trial(model.nq()) {}

PalmFingertipIk::PalmFingertipIk(RobotModelPtr robot, const IkOptions& options)
    : robot_(std::move(robot)), options_(options) {
  require(robot_ != nullptr, "PalmFingertipIk: robot is null");
  require(!robot_->fingertips().empty(),
          "PalmFingertipIk: robot '" + robot_->name() + "' has no fingertips");
  validate(options_);
  X_LP_ = palm_pose_in_link(robot_->palm());

  const RobotModel& m = *robot_;
  const auto nq = static_cast<size_t>(m.nq());
  // Follower coordinate → (leader coordinate, multiplier, offset).
  std::map<int, std::pair<int, std::pair<double, double>>> follows;
  for (const CouplingConstraint& c : m.couplings()) {
    follows[m.joint(c.follower_joint).q_index] = {m.joint(c.leader_joint).q_index,
                                                  {c.multiplier, c.offset}};
  }
  coordinate_source_.assign(nq, -1);
  coordinate_factor_.assign(nq, 0.0);
  coordinate_offset_.assign(nq, 0.0);
  std::vector<int> z_of_coordinate(nq, -1);
  for (int c = m.num_base_coordinates(); c < m.nq(); ++c) {
    if (follows.contains(c)) continue;
    z_of_coordinate[static_cast<size_t>(c)] = static_cast<int>(free_coordinates_.size());
    free_coordinates_.push_back(c);
  }
  // Resolve chains of followers down to a free root: q_f = factor · z_root + offset.
  for (int c = m.num_base_coordinates(); c < m.nq(); ++c) {
    double factor = 1.0, offset = 0.0;
    int current = c;
    for (size_t depth = 0; follows.contains(current); ++depth) {
      require(depth <= follows.size(),
              "PalmFingertipIk: robot '" + m.name() + "' has cyclic <mimic> couplings");
      const auto& [leader, coefficients] = follows.at(current);
      offset += factor * coefficients.second;
      factor *= coefficients.first;
      current = leader;
    }
    const auto cs = static_cast<size_t>(c);
    coordinate_source_[cs] = z_of_coordinate[static_cast<size_t>(current)];
    coordinate_factor_[cs] = factor;
    coordinate_offset_[cs] = offset;
  }
  // Free joints that move the palm (an arm's joints), with finite limits, for restarts.
  for (const int j : m.link(m.palm().link).supporting_joints) {
    const int c = m.joint(j).q_index;
    if (follows.contains(c) || !std::isfinite(m.q_lower()[c]) || !std::isfinite(m.q_upper()[c])) continue;
    palm_joints_.push_back(c);
  }
  // Free coordinate bounds: its own limits intersected with those its followers imply.
  const auto nz = static_cast<Eigen::Index>(free_coordinates_.size());
  z_lower_.resize(nz);
  z_upper_.resize(nz);
  for (Eigen::Index k = 0; k < nz; ++k) {
    const int c = free_coordinates_[static_cast<size_t>(k)];
    z_lower_[k] = m.q_lower()[c];
    z_upper_[k] = m.q_upper()[c];
  }
  Eigen::VectorXd lower = z_lower_, upper = z_upper_;
  for (int c = m.num_base_coordinates(); c < m.nq(); ++c) {
    const auto cs = static_cast<size_t>(c);
    const double f = coordinate_factor_[cs];
    if (!follows.contains(c) || std::abs(f) < 1e-12) continue;
    double lo = (m.q_lower()[c] - coordinate_offset_[cs]) / f;
    double hi = (m.q_upper()[c] - coordinate_offset_[cs]) / f;
    if (f < 0.0) std::swap(lo, hi);
    const auto k = static_cast<Eigen::Index>(coordinate_source_[cs]);
    lower[k] = std::max(lower[k], lo);
    upper[k] = std::min(upper[k], hi);
  }
  // Where the limits contradict the coupling, keep the leader's own limits.
  for (Eigen::Index k = 0; k < nz; ++k) {
    if (lower[k] <= upper[k]) {
      z_lower_[k] = lower[k];
      z_upper_[k] = upper[k];
    }
  }
}

void PalmFingertipIk::expand(const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> q) const {
  for (int c = robot_->num_base_coordinates(); c < robot_->nq(); ++c) {
    const auto cs = static_cast<size_t>(c);
    q[c] = coordinate_factor_[cs] * z[coordinate_source_[cs]] + coordinate_offset_[cs];
  }
}

void PalmFingertipIk::project_onto_limits_and_couplings(Eigen::Ref<Eigen::VectorXd> q) const {
  require(q.size() == robot_->nq(), "PalmFingertipIk: q has size " + std::to_string(q.size()) +
                                        ", robot '" + robot_->name() + "' has nq = " +
                                        std::to_string(robot_->nq()));
  Eigen::VectorXd z(num_free_coordinates());
  for (Eigen::Index k = 0; k < z.size(); ++k) {
    z[k] = std::clamp(q[free_coordinates_[static_cast<size_t>(k)]], z_lower_[k], z_upper_[k]);
  }
  expand(z, q);
}

double PalmFingertipIk::evaluate_residual(const IkTargets& targets, IkWorkspace& ws,
                                          const Eigen::Ref<const Eigen::VectorXd>& q,
                                          double fingertip_weight, Eigen::VectorXd& residual) const {
  forward_kinematics(*robot_, ws.kinematics, q);
  const Eigen::Isometry3d X_WP = palm_pose_in_world(*robot_, ws.kinematics);
  const Eigen::Matrix3d& R_target = targets.X_WP.linear();
  residual.segment<3>(0) =
      options_.palm_position_weight * (X_WP.translation() - targets.X_WP.translation());
  residual.segment<3>(3) = options_.palm_axis_weight * (X_WP.linear().col(0) - R_target.col(0));
  residual.segment<3>(6) = options_.palm_axis_weight * (X_WP.linear().col(1) - R_target.col(1));
  const auto& tips = robot_->fingertips();
  for (size_t i = 0; i < tips.size(); ++i) {
    const Eigen::Vector3d p = point_position(ws.kinematics, tips[i].link, tips[i].p_LC);
    residual.segment<3>(kPalmRows + 3 * static_cast<Eigen::Index>(i)) =
        fingertip_weight * (p - targets.p_W_fingertips[i]);
  }
  return 0.5 * residual.squaredNorm();
}

void PalmFingertipIk::evaluate_jacobian(IkWorkspace& ws, double fingertip_weight) const {
  const RobotModel& m = *robot_;
  const int palm_link = m.palm().link;
  const Eigen::Vector3d p_LP = X_LP_.translation();
  // ∂(R_WL a)/∂q = J(p_LP + a) − J(p_LP): palm axis derivatives from point Jacobians alone.
  point_jacobian(m, ws.kinematics, palm_link, p_LP, ws.J_point);
  ws.J_q.middleRows<3>(0) = options_.palm_position_weight * ws.J_point;
  ws.J_q.middleRows<3>(3) = -options_.palm_axis_weight * ws.J_point;
  ws.J_q.middleRows<3>(6) = -options_.palm_axis_weight * ws.J_point;
  point_jacobian(m, ws.kinematics, palm_link, p_LP + X_LP_.linear().col(0), ws.J_point);
  ws.J_q.middleRows<3>(3) += options_.palm_axis_weight * ws.J_point;
  point_jacobian(m, ws.kinematics, palm_link, p_LP + X_LP_.linear().col(1), ws.J_point);
  ws.J_q.middleRows<3>(6) += options_.palm_axis_weight * ws.J_point;
  const auto& tips = m.fingertips();
  for (size_t i = 0; i < tips.size(); ++i) {
    point_jacobian(m, ws.kinematics, tips[i].link, tips[i].p_LC, ws.J_point);
    ws.J_q.middleRows<3>(kPalmRows + 3 * static_cast<Eigen::Index>(i)) =
        fingertip_weight * ws.J_point;
  }
  // Chain rule through the coupling elimination: ∂q_c/∂z_k = factor_c when source_c = k.
  ws.J_z.setZero();
  for (int c = m.num_base_coordinates(); c < m.nq(); ++c) {
    const auto cs = static_cast<size_t>(c);
    ws.J_z.col(coordinate_source_[cs]) += coordinate_factor_[cs] * ws.J_q.col(c);
  }
}

double PalmFingertipIk::residual_and_jacobian(const IkTargets& targets, IkWorkspace& ws,
                                              const Eigen::Ref<const Eigen::VectorXd>& q) const {
  require(q.size() == robot_->nq() && ws.J_q.cols() == robot_->nq() &&
              targets.p_W_fingertips.size() == robot_->fingertips().size(),
          "PalmFingertipIk::residual_and_jacobian: sizes do not match robot '" + robot_->name() +
              "'");
  ws.J_z.resize(ws.J_q.rows(), num_free_coordinates());
  const double cost = evaluate_residual(targets, ws, q, options_.fingertip_weight, ws.residual);
  evaluate_jacobian(ws, options_.fingertip_weight);
  return cost;
}

IkReport PalmFingertipIk::solve(const IkTargets& targets, IkWorkspace& ws,
                                Eigen::Ref<Eigen::VectorXd> q) const {
  const RobotModel& m = *robot_;
  require(q.size() == m.nq(), "PalmFingertipIk::solve: q has size " + std::to_string(q.size()) +
                                  ", robot '" + m.name() + "' has nq = " + std::to_string(m.nq()));
  require(q.allFinite(), "PalmFingertipIk::solve: q must be finite");
  require(targets.p_W_fingertips.size() == m.fingertips().size(),
          "PalmFingertipIk::solve: " + std::to_string(targets.p_W_fingertips.size()) +
              " fingertip targets for " + std::to_string(m.fingertips().size()) + " fingertips");
  require(targets.X_WP.matrix().allFinite(), "PalmFingertipIk::solve: palm target must be finite");
  for (const Eigen::Vector3d& p : targets.p_W_fingertips) {
    require(p.allFinite(), "PalmFingertipIk::solve: fingertip targets must be finite");
  }
  require(ws.J_q.cols() == m.nq() && ws.residual.size() == residual_rows(m),
          "PalmFingertipIk::solve: workspace was built for another robot");

  const auto start = std::chrono::steady_clock::now();
  const auto out_of_time = [&] {
    if (!std::isfinite(options_.time_limit_s)) return false;
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    return elapsed.count() > options_.time_limit_s;
  };

  const Eigen::Index nz = num_free_coordinates();
  ws.z.resize(nz);
  ws.z_trial.resize(nz);
  ws.step.resize(nz);
  ws.gradient.resize(nz);
  ws.J_z.resize(ws.J_q.rows(), nz);
  ws.normal_matrix.resize(nz, nz);
  ws.damped_matrix.resize(nz, nz);
  ws.held.resize(nz);
  for (Eigen::Index k = 0; k < nz; ++k) {
    ws.z[k] = std::clamp(q[free_coordinates_[static_cast<size_t>(k)]], z_lower_[k], z_upper_[k]);
  }
  expand(ws.z, q);

  IkReport report;
  // One Levenberg–Marquardt run with the given fingertip weight, at most `budget` accepted steps.
  const auto run_stage = [&](double fingertip_weight, int budget) -> double {
    int steps = 0;
    double cost = evaluate_residual(targets, ws, q, fingertip_weight, ws.residual);
    double damping = -1.0;        // set relative to the first normal matrix
    bool kinematics_at_q = true;  // does ws.kinematics hold the FK of the accepted q?
    while (nz > 0 && steps < budget) {
      if (ws.residual.cwiseAbs().maxCoeff() < options_.tolerance) break;
      if (out_of_time()) {
        report.hit_time_limit = true;
        break;
      }
      if (!kinematics_at_q) forward_kinematics(m, ws.kinematics, q);
      kinematics_at_q = true;
      evaluate_jacobian(ws, fingertip_weight);
      ws.gradient.noalias() = ws.J_z.transpose() * ws.residual;
      ws.normal_matrix.noalias() = ws.J_z.transpose() * ws.J_z;
      if (damping < 0.0) damping = 1e-3 * std::max(ws.normal_matrix.diagonal().maxCoeff(), 1e-12);

      // Coordinates on a limit whose descent direction leaves the box are held fixed this step.
      for (Eigen::Index k = 0; k < nz; ++k) {
        ws.held[k] = (ws.z[k] <= z_lower_[k] && ws.gradient[k] > 0.0) ||
                     (ws.z[k] >= z_upper_[k] && ws.gradient[k] < 0.0);
      }
      bool accepted = false;
      for (int attempt = 0; attempt < kMaxDampingIncreases && !accepted; ++attempt) {
        ws.damped_matrix = ws.normal_matrix;
        ws.damped_matrix.diagonal().array() += damping;
        ws.step = -ws.gradient;
        for (Eigen::Index k = 0; k < nz; ++k) {
          if (!ws.held[k]) continue;
          ws.damped_matrix.row(k).setZero();
          ws.damped_matrix.col(k).setZero();
          ws.damped_matrix(k, k) = 1.0;
          ws.step[k] = 0.0;
        }
        ws.factorization.compute(ws.damped_matrix);
        ws.step = ws.factorization.solve(ws.step);
        ws.z_trial = (ws.z + ws.step).cwiseMax(z_lower_).cwiseMin(z_upper_);
        ws.q_trial = q;
        expand(ws.z_trial, ws.q_trial);
        const double trial_cost =
            evaluate_residual(targets, ws, ws.q_trial, fingertip_weight, ws.residual_trial);
        if (trial_cost < cost) {
          accepted = true;
          cost = trial_cost;
          ws.z.swap(ws.z_trial);
          q = ws.q_trial;
          ws.residual.swap(ws.residual_trial);
          damping = std::max(damping / 3.0, 1e-12);
          kinematics_at_q = true;
        } else {
          kinematics_at_q = false;
          damping *= 4.0;
        }
      }
      if (!accepted) break;  // no damping gives descent: a (bounded) local minimum
      ++steps;
      ++report.iterations;
      if (ws.step.norm() < 1e-12) break;
    }
    return cost;
  };
  // Palm first (fingertips unweighted) so that fingertip targets cannot drag an arm into a poor
  // palm pose; a floating hand's palm is already on target and this stage returns at once.
  const int palm_budget = options_.palm_first_iterations;
  if (palm_budget > 0) {
    double palm_cost = run_stage(0.0, palm_budget);
    // The arm's palm stage can stall in a local minimum at joint limits: restart it from
    // random values of the joints that move the palm (fingers untouched) and keep the best.
    // The restart generator is seeded from the options at every solve, so solve stays a pure
    // function of its inputs.
    if (!palm_joints_.empty() && options_.palm_restarts > 0 &&
        std::sqrt(2.0 * palm_cost) > options_.palm_restart_threshold) {
      std::mt19937_64 restart_rng(options_.restart_seed);
      const Eigen::VectorXd q_start = q;
      Eigen::VectorXd q_best = q;
      for (int r = 0; r < options_.palm_restarts && !report.hit_time_limit; ++r) {
        q = q_start;
        for (const int c : palm_joints_) {
          const double u = static_cast<double>(restart_rng() >> 11) * 0x1.0p-53;
          q[c] = m.q_lower()[c] + u * (m.q_upper()[c] - m.q_lower()[c]);
        }
        for (Eigen::Index k = 0; k < nz; ++k) {
          ws.z[k] = std::clamp(q[free_coordinates_[static_cast<size_t>(k)]], z_lower_[k], z_upper_[k]);
        }
        expand(ws.z, q);
        const double cost = run_stage(0.0, palm_budget);
        if (cost < palm_cost) {
          palm_cost = cost;
          q_best = q;
        }
        if (std::sqrt(2.0 * palm_cost) <= options_.palm_restart_threshold) break;
      }
      q = q_best;
      for (Eigen::Index k = 0; k < nz; ++k) ws.z[k] = q[free_coordinates_[static_cast<size_t>(k)]];
    }
  }
  run_stage(options_.fingertip_weight, options_.max_iterations);

  // Final errors at the returned q.
  forward_kinematics(m, ws.kinematics, q);
  const Eigen::Isometry3d X_WP = palm_pose_in_world(m, ws.kinematics);
  report.palm_position_error = (X_WP.translation() - targets.X_WP.translation()).norm();
  report.palm_angle_error =
      Eigen::AngleAxisd(targets.X_WP.linear().transpose() * X_WP.linear()).angle();
  const auto& tips = m.fingertips();
  for (size_t i = 0; i < tips.size(); ++i) {
    const Eigen::Vector3d p = point_position(ws.kinematics, tips[i].link, tips[i].p_LC);
    report.max_fingertip_error =
        std::max(report.max_fingertip_error, (p - targets.p_W_fingertips[i]).norm());
  }
  return report;
}

}  // namespace frogger
