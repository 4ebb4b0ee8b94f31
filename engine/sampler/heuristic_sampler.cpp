#include "sampler/heuristic_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "common/error.hpp"
#include "robot/kinematics_data.hpp"

namespace frogger {
namespace {

template <typename T>
std::shared_ptr<const T> non_null(std::shared_ptr<const T> pointer, const char* message) {
  require(pointer != nullptr, message);
  return pointer;
}

const SamplerOptions& validated(const SamplerOptions& o) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(non_negative(o.kappa), "SamplerOptions.kappa must be finite and >= 0");
  require(non_negative(o.palm_distance), "SamplerOptions.palm_distance must be finite and >= 0");
  require(!o.table_height || std::isfinite(*o.table_height),
          "SamplerOptions.table_height must be finite");
  require(non_negative(o.table_palm_distance),
          "SamplerOptions.table_palm_distance must be finite and >= 0");
  require(non_negative(o.very_short_palm_distance),
          "SamplerOptions.very_short_palm_distance must be finite and >= 0");
  require(non_negative(o.very_short_object_height) && std::isfinite(o.short_object_height) &&
              o.very_short_object_height < o.short_object_height,
          "SamplerOptions: need 0 <= very_short_object_height < short_object_height");
  require(std::isfinite(o.top_approach_min_cos) && o.top_approach_min_cos >= -1.0 &&
              o.top_approach_min_cos < 1.0,
          "SamplerOptions.top_approach_min_cos must be in [-1, 1)");
  require(std::isfinite(o.palm_table_clearance),
          "SamplerOptions.palm_table_clearance must be finite");
  require(o.max_axis_attempts >= 1, "SamplerOptions.max_axis_attempts must be >= 1");
  require(non_negative(o.fingertip_depth), "SamplerOptions.fingertip_depth must be finite and >= 0");
  require(non_negative(o.finger_spread_half_width),
          "SamplerOptions.finger_spread_half_width must be finite and >= 0");
  require(positive(o.grasp_width_scale), "SamplerOptions.grasp_width_scale must be finite and > 0");
  return o;
}

// Half extent of the box along unit direction u (support function of a centred box).
double box_support(const Eigen::Matrix3d& R_WB, const Eigen::Vector3d& half_extents,
                   const Eigen::Vector3d& u) {
  return (R_WB.transpose() * u).cwiseAbs().dot(half_extents);
}

}  // namespace

HeuristicSampler::HeuristicSampler(RobotModelPtr robot, std::shared_ptr<const ObjectModel> object,
                                   const Eigen::Isometry3d& X_WO, const SamplerOptions& options)
    : robot_(non_null(std::move(robot), "HeuristicSampler: robot is null")),
      object_(non_null(std::move(object), "HeuristicSampler: object is null")),
      options_(validated(options)),
      ik_(robot_, options_.ik),
      layout_(compute_hand_layout(*robot_)) {
  const Eigen::Matrix3d R_WO = X_WO.linear();
  require(X_WO.matrix().allFinite() &&
              (R_WO.transpose() * R_WO - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
              R_WO.determinant() > 0.0,
          "HeuristicSampler: X_WO must be finite with a rotation matrix as its linear part");
  const OrientedBox& box = object_->oriented_box();
  p_W_box_center_ = X_WO * box.center;
  R_W_box_ = R_WO * box.axes;
  box_half_extents_ = box.half_extents;
  require(box_half_extents_.allFinite() && box_half_extents_.maxCoeff() > 0.0,
          "HeuristicSampler: object '" + object_->name() + "' has an empty bounding box");

  palm_distance_ = options_.palm_distance;
  object_height_ = std::numeric_limits<double>::quiet_NaN();
  if (options_.table_height) {
    const double table = *options_.table_height;
    double lowest = std::numeric_limits<double>::infinity();
    double highest = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p_OV : object_->mesh().vertices) {
      const double z = (X_WO * p_OV).z();
      lowest = std::min(lowest, z);
      highest = std::max(highest, z);
    }
    require(std::isfinite(lowest), "HeuristicSampler: object '" + object_->name() +
                                       "' has no mesh vertices");
    // 1 mm slack for tessellation and rounding of a resting pose.
    require(lowest >= table - 1e-3,
            "HeuristicSampler: object '" + object_->name() + "' reaches " +
                std::to_string(table - lowest) + " m below the table plane z = " +
                std::to_string(table) + " (X_WO must rest it on or above the table)");
    object_height_ = highest - table;
    const double h = object_height_;
    const double h_short = options_.short_object_height;
    const double h_very_short = options_.very_short_object_height;
    if (h >= h_short) {
      palm_distance_ = options_.table_palm_distance;
    } else if (h <= h_very_short) {
      palm_distance_ = options_.very_short_palm_distance;
    } else {
      const double t = (h_short - h) / (h_short - h_very_short);
      palm_distance_ = (1.0 - t) * options_.table_palm_distance +
                       t * options_.very_short_palm_distance;
    }
    requires_top_approach_ = h < h_short;
  }
}

Eigen::Isometry3d HeuristicSampler::place_palm(const Eigen::Matrix3d& R_WP) const {
  // Back off from the box centre along −n until the palm is palm_distance_ from its surface.
  const Eigen::Vector3d n = R_WP.col(0);
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = R_WP;
  X_WP.translation() =
      p_W_box_center_ - n * (box_support(R_W_box_, box_half_extents_, n) + palm_distance_);
  return X_WP;
}

bool HeuristicSampler::acceptable(const Eigen::Isometry3d& X_WP) const {
  if (!options_.table_height) return true;
  if (X_WP.translation().z() < *options_.table_height + options_.palm_table_clearance) return false;
  return !requires_top_approach_ || -X_WP.linear()(2, 0) >= options_.top_approach_min_cos;
}

PalmAxes HeuristicSampler::top_down_axes(const PalmAxes& drawn) const {
  // n straight down; keep the drawn spread direction's horizontal part (any horizontal axis if
  // it was vertical), d completes the right-handed frame: d = s × n gives d × s = n.
  PalmAxes axes = drawn;
  const Eigen::Vector3d n = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d s = drawn.spread();
  s.z() = 0.0;
  if (s.norm() < 1e-6) s = Eigen::Vector3d::UnitX();
  s.normalize();
  axes.R_WP.col(0) = n;
  axes.R_WP.col(1) = s.cross(n);
  axes.R_WP.col(2) = s;
  return axes;
}

void HeuristicSampler::fingertip_targets(const Eigen::Isometry3d& X_WP,
                                         std::vector<Eigen::Vector3d>& targets) const {
  const Eigen::Vector3d n = X_WP.linear().col(0);
  const Eigen::Vector3d d = X_WP.linear().col(1);
  const Eigen::Vector3d s = X_WP.linear().col(2);
  const double half_width =
      options_.grasp_width_scale * box_support(R_W_box_, box_half_extents_, d);
  const Eigen::Vector3d centre = X_WP.translation() + options_.fingertip_depth * n;
  const auto& tips = robot_->fingertips();
  targets.resize(tips.size());
  targets[static_cast<size_t>(layout_.thumb)] = centre + layout_.thumb_side * half_width * d;
  const size_t fingers = layout_.fingers_by_spread.size();
  for (size_t k = 0; k < fingers; ++k) {
    // Evenly over [−w, +w] along s in nominal order (a single finger sits in the middle).
    const double spread =
        fingers == 1 ? 0.0
                     : options_.finger_spread_half_width *
                           (-1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(fingers - 1));
    targets[static_cast<size_t>(layout_.fingers_by_spread[k])] =
        centre - layout_.thumb_side * half_width * d + spread * s;
  }
  if (options_.table_height) {
    // A target under the table would only drag the hand into it.
    for (size_t i = 0; i < tips.size(); ++i) {
      targets[i].z() = std::max(targets[i].z(), *options_.table_height + tips[i].radius);
    }
  }
}

InitialGuess HeuristicSampler::sample(std::mt19937_64& rng, SamplerWorkspace& workspace) const {
  const RobotModel& m = *robot_;
  require(workspace.ik.J_q.cols() == m.nq() && workspace.ik.kinematics.R_WL.size() == m.links().size(),
          "HeuristicSampler::sample: workspace was built for another robot");
  InitialGuess guess;
  bool accepted = false;
  Eigen::Isometry3d X_WP;
  while (!accepted && guess.axis_attempts < options_.max_axis_attempts) {
    ++guess.axis_attempts;
    guess.palm_axes = sample_palm_axes(R_W_box_, box_half_extents_, options_.kappa, rng);
    X_WP = place_palm(guess.palm_axes.R_WP);
    accepted = acceptable(X_WP);
  }
  if (!accepted) {
    ++guess.axis_attempts;
    guess.palm_axes = top_down_axes(guess.palm_axes);
    X_WP = place_palm(guess.palm_axes.R_WP);
  }
  guess.X_WP_target = X_WP;
  fingertip_targets(X_WP, workspace.targets.p_W_fingertips);
  workspace.targets.X_WP = X_WP;

  guess.q = m.nominal_q();
  if (m.has_floating_base()) {
    const Eigen::Isometry3d X_WB = X_WP * layout_.X_PB;
    guess.base.p_WB = X_WB.translation();
    guess.base.q_WB = Eigen::Quaterniond(X_WB.linear()).normalized();
    set_base_pose(m, workspace.ik.kinematics, guess.base, guess.q);
  }
  guess.ik = ik_.solve(workspace.targets, workspace.ik, guess.q);
  guess.p_W_fingertip_targets = workspace.targets.p_W_fingertips;
  return guess;
}

}  // namespace frogger
