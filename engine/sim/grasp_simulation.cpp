#include "sim/grasp_simulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <memory>

#include "sim/base_trajectory.hpp"
#include "sim/grasp_controller.hpp"
#include "sim/squeeze.hpp"

namespace frogger {
namespace {

constexpr double kPi = 3.14159265358979323846;

double rotation_angle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

// Deepest hand–object penetration among data's current contacts (m, ≥ 0).
double deepest_hand_object_penetration(const SimScene& scene, const mjData& data) {
  const mjModel& model = scene.model();
  double deepest = 0.0;
  for (int k = 0; k < data.ncon; ++k) {
    const mjContact& contact = data.contact[k];
    const int b1 = model.geom_bodyid[contact.geom1];
    const int b2 = model.geom_bodyid[contact.geom2];
    const int object = scene.object_body();
    if ((b1 == object && scene.is_robot_body(b2)) || (b2 == object && scene.is_robot_body(b1))) {
      deepest = std::max(deepest, -contact.dist);
    }
  }
  return deepest;
}

}  // namespace

Eigen::VectorXd fingertip_overlaps(const SimScene& scene, const mjData& data) {
  const mjModel& model = scene.model();
  const RobotModel& robot = *scene.spec().robot;
  Eigen::VectorXd depth = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(robot.fingertips().size()));
  for (Eigen::Index i = 0; i < depth.size(); ++i) {
    const int tip_body = scene.robot_bodies()[static_cast<size_t>(robot.fingertips()[static_cast<size_t>(i)].link)];
    for (int k = 0; k < data.ncon; ++k) {
      const int b1 = model.geom_bodyid[data.contact[k].geom1];
      const int b2 = model.geom_bodyid[data.contact[k].geom2];
      if ((b1 == tip_body && b2 == scene.object_body()) || (b2 == tip_body && b1 == scene.object_body())) {
        depth[i] = std::max(depth[i], -data.contact[k].dist);
      }
    }
  }
  return depth;
}

void retract_initial_overlap(const SimScene& scene, mjData& data) {
  const SimSceneSpec& spec = scene.spec();
  constexpr int kPasses = 4;           // the linearization refined
  constexpr double kClearance = 1e-4;  // m, beyond the measured overlap
  Eigen::VectorXd q = spec.q;
  for (int pass = 0; pass < kPasses; ++pass) {
    mj_forward(&scene.model(), &data);
    const Eigen::VectorXd overlap = fingertip_overlaps(scene, data);
    if (overlap.maxCoeff() <= 0.0) break;
    const Eigen::VectorXd depths = (overlap.array() > 0.0).select(-(overlap.array() + kClearance), 0.0);
    q = squeeze_configuration(*spec.robot, q, spec.R_ref, *spec.object, spec.X_WO, depths);
    scene.set_configuration(data, q, spec.R_ref);
  }
  mj_forward(&scene.model(), &data);
}

namespace {

// One simulated episode on its own mjData. Gravity acts through external forces at centres of
// mass, so the shared model is never modified: on the object always; on the hand links the
// fingers move only under the grasp controller (which compensates it, as the paper's does);
// the servo-squeeze hand is gravity-free (ideally compensated). The base and an arm are held
// by the kinematic base target (perfect arm tracking).
class Episode {
 public:
  Episode(const SimScene& scene, const SimulationStop& should_stop)
      : scene_(scene), model_(scene.model()), data_(scene.make_data()), q_star_(scene.spec().q),
        should_stop_(should_stop) {
    const SimSceneSpec& spec = scene.spec();
    if (spec.options.pickup_controller == PickupController::kGraspController) {
      if (spec.options.controller_retract_initial_overlap) retract_initial_overlap(scene, *data_);
      controller_ = std::make_unique<GraspController>(scene);
      controller_->hold_current_pose(*data_);  // until the grasp has settled
    } else {
      q_squeeze_ = squeeze_configuration(*spec.robot, spec.q, spec.R_ref, *spec.object, spec.X_WO,
                                         spec.options.squeeze_depth_m);
    }
    target0_ = Eigen::Isometry3d::Identity();
    target0_.translation() = Eigen::Map<const Eigen::Vector3d>(data_->mocap_pos + 3 * scene.base_target_mocap());
    const mjtNum* quat = data_->mocap_quat + 4 * scene.base_target_mocap();
    target0_.linear() = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix();
    const PalmFrame& palm = spec.robot->palm();
    pivot_ = scene.palm_pose(*data_) * palm.p_LO;
    object_mass_ = model_.body_mass[scene.object_body()];
    p_OCom_ = Eigen::Map<const Eigen::Vector3d>(model_.body_ipos + 3 * scene.object_body());
  }

  mjData& data() { return *data_; }
  double time() const { return data_->time; }

  // Servo targets between q* and q_squeeze (fraction 0..1); the grasp controller's force ramp.
  void set_squeeze(double fraction) {
    if (controller_) {
      ramp_ = fraction;
      return;
    }
    for (int c = 0; c < static_cast<int>(q_star_.size()); ++c) {
      const int a = scene_.coordinate_actuator(c);
      if (a >= 0) data_->ctrl[a] = q_star_[c] + fraction * (q_squeeze_[c] - q_star_[c]);
    }
  }

  void set_gravity(const Eigen::Vector3d& g) {
    mjtNum* force = data_->xfrc_applied + 6 * scene_.object_body();
    for (int i = 0; i < 3; ++i) force[i] = object_mass_ * g[i];
    gravity_ = g;
    if (controller_ && scene_.spec().options.controller_hand_gravity) {
      for (int b : controller_->hand_bodies()) {
        for (int i = 0; i < 3; ++i) data_->xfrc_applied[6 * b + i] = model_.body_mass[b] * g[i];
      }
    }
  }

  // Base target displaced by δp and turned by δθ (rotation vector) about the palm origin.
  void set_base_offset(const Eigen::Vector3d& dp, const Eigen::Vector3d& dtheta) {
    const double angle = dtheta.norm();
    const Eigen::Matrix3d dR =
        angle > 0.0 ? Eigen::AngleAxisd(angle, dtheta / angle).toRotationMatrix() : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d p = dR * (target0_.translation() - pivot_) + pivot_ + dp;
    const Eigen::Quaterniond q(dR * target0_.linear());
    mjtNum* pos = data_->mocap_pos + 3 * scene_.base_target_mocap();
    mjtNum* quat = data_->mocap_quat + 4 * scene_.base_target_mocap();
    for (int i = 0; i < 3; ++i) pos[i] = p[i];
    quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
  }

  // One step; false when MuJoCo diverged.
  bool step() {
    if (controller_) {
      update_base_acceleration();
      // The controller reads the state after mj_step1's kinematics and velocities.
      mj_step1(&model_, data_.get());
      controller_->control(*data_, gravity_, scene_.spec().options.controller_hand_gravity, ramp_);
      mj_step2(&model_, data_.get());
    } else {
      mj_step(&model_, data_.get());
    }
    if (data_->warning[mjWARN_BADQACC].number > 0) return false;
    for (int i = 0; i < model_.nq; ++i) {
      if (!std::isfinite(data_->qpos[i])) return false;
    }
    return true;
  }

  // The base target's acceleration from its last three poses (second differences of the
  // commanded trajectory, centred one step back), for the controller's feed-forward.
  void update_base_acceleration() {
    const mjtNum* pos = data_->mocap_pos + 3 * scene_.base_target_mocap();
    const mjtNum* quat = data_->mocap_quat + 4 * scene_.base_target_mocap();
    const Eigen::Vector3d p(pos[0], pos[1], pos[2]);
    const Eigen::Matrix3d R = Eigen::Quaterniond(quat[0], quat[1], quat[2], quat[3]).toRotationMatrix();
    if (history_ == 0) p_hist_[0] = p_hist_[1] = p, R_hist_[0] = R_hist_[1] = R;
    const double dt = model_.opt.timestep;
    const Eigen::AngleAxisd turn_now(R * R_hist_[1].transpose()), turn_before(R_hist_[1] * R_hist_[0].transpose());
    const Eigen::Vector3d omega_now = turn_now.angle() * turn_now.axis() / dt;
    const Eigen::Vector3d omega_before = turn_before.angle() * turn_before.axis() / dt;
    if (history_ >= 2) {
      controller_->set_base_acceleration((p - 2.0 * p_hist_[1] + p_hist_[0]) / (dt * dt),
                                         (omega_now - omega_before) / dt);
    }
    p_hist_[0] = p_hist_[1], p_hist_[1] = p;
    R_hist_[0] = R_hist_[1], R_hist_[1] = R;
    history_ = std::min(history_ + 1, 2);
  }

  // Runs for `duration` seconds calling `before(t_phase)` ahead of each step and `after()` after
  // it; stops early when `after` returns false. Returns false when MuJoCo diverged.
  template <typename Before, typename After>
  bool run(double duration, Before before, After after) {
    const double dt = model_.opt.timestep;
    const int steps = static_cast<int>(std::ceil(duration / dt - 1e-9));
    for (int k = 0; k < steps; ++k) {
      // A caller's deadline or cancellation, polled every 64 steps (~0.1 s of simulated time).
      if (should_stop_ && k % 64 == 0 && should_stop_()) throw SimulationCancelled();
      before(k * dt);
      if (!step()) {
        unstable_ = true;
        return false;
      }
      if (!after()) return true;
    }
    return true;
  }

  void squeeze_and_settle() {
    const SimOptions& o = scene_.spec().options;
    set_gravity(Eigen::Vector3d::Zero());
    run(o.squeeze_time_s, [&](double t) { set_squeeze(smooth_step(t / o.squeeze_time_s)); }, [] { return true; });
    set_squeeze(1.0);
    run(o.settle_time_s, [](double) {}, [] { return true; });
    if (controller_) controller_->hold_current_pose(*data_);
  }

  // Deepest hand–object penetration among MuJoCo's current contacts (m, ≥ 0).
  double penetration() const { return deepest_hand_object_penetration(scene_, *data_); }

  bool unstable() const { return unstable_; }

  // Diagnostics of the controller's last step (zeros under the servo squeeze).
  void record_controller(ShakyPickupResult& result) const {
    if (!controller_) return;
    const Eigen::Matrix<double, 6, 1> r = controller_->wrench_residual();
    result.max_force_residual_n = std::max(result.max_force_residual_n, r.head<3>().norm());
    result.max_torque_residual_n_m = std::max(result.max_torque_residual_n_m, r.tail<3>().norm());
    result.max_torque_excess_n_m = std::max(result.max_torque_excess_n_m, controller_->last_qp().torque_excess);
  }

  // Robot bodies other than the fingertips' distal links touching the object.
  int other_links_in_contact() const {
    const RobotModel& robot = *scene_.spec().robot;
    std::vector<int> touching;
    for (int k = 0; k < data_->ncon; ++k) {
      const int b1 = model_.geom_bodyid[data_->contact[k].geom1];
      const int b2 = model_.geom_bodyid[data_->contact[k].geom2];
      const int object = scene_.object_body();
      const int other = b1 == object ? b2 : (b2 == object ? b1 : -1);
      if (other < 0 || !scene_.is_robot_body(other)) continue;
      bool tip = false;
      for (const Fingertip& t : robot.fingertips()) tip = tip || scene_.robot_bodies()[static_cast<size_t>(t.link)] == other;
      if (!tip && std::find(touching.begin(), touching.end(), other) == touching.end()) touching.push_back(other);
    }
    return static_cast<int>(touching.size());
  }

  int fingertips_in_contact() const {
    const RobotModel& robot = *scene_.spec().robot;
    int count = 0;
    for (const Fingertip& tip : robot.fingertips()) {
      const int tip_body = scene_.robot_bodies()[static_cast<size_t>(tip.link)];
      for (int k = 0; k < data_->ncon; ++k) {
        const int b1 = model_.geom_bodyid[data_->contact[k].geom1];
        const int b2 = model_.geom_bodyid[data_->contact[k].geom2];
        if ((b1 == tip_body && b2 == scene_.object_body()) || (b2 == tip_body && b1 == scene_.object_body())) {
          ++count;
          break;
        }
      }
    }
    return count;
  }

  Eigen::Isometry3d object_in_palm() const { return scene_.palm_pose(*data_).inverse() * scene_.object_pose(*data_); }
  Eigen::Matrix3d palm_rotation() const { return scene_.palm_pose(*data_).linear(); }
  /// The object's centre of mass in the world (not its body frame, the mesh's origin, which
  /// for a scan can lie far from the object: turning about the COM would read as a drift).
  Eigen::Vector3d object_position() const { return scene_.object_pose(*data_) * p_OCom_; }
  /// The centre of mass in the object's frame.
  const Eigen::Vector3d& p_OCom() const { return p_OCom_; }

 private:
  const SimScene& scene_;
  const mjModel& model_;
  MjDataPtr data_;
  Eigen::VectorXd q_star_, q_squeeze_;
  const SimulationStop& should_stop_;
  Eigen::Isometry3d target0_;
  Eigen::Vector3d pivot_;
  double object_mass_ = 0.0;
  Eigen::Vector3d p_OCom_ = Eigen::Vector3d::Zero();
  bool unstable_ = false;
  std::unique_ptr<GraspController> controller_;
  Eigen::Vector3d gravity_ = Eigen::Vector3d::Zero();
  double ramp_ = 0.0;
  std::array<Eigen::Vector3d, 2> p_hist_;
  std::array<Eigen::Matrix3d, 2> R_hist_;
  int history_ = 0;
};

ShakyPickupResult shaky_pickup(const SimScene& scene, const SimulationStop& should_stop, int& fingertips_in_contact,
                               int& other_links_in_contact, double& squeeze_drift, double& initial_penetration,
                               double& penetration, double& simulated_time) {
  const SimOptions& o = scene.spec().options;
  Episode episode(scene, should_stop);
  const Eigen::Vector3d p_start = episode.object_position();
  {
    // The contacts at q* before any step, on separate data (the episode's stays untouched).
    MjDataPtr at_start = scene.make_data();
    mj_forward(&scene.model(), at_start.get());
    initial_penetration = deepest_hand_object_penetration(scene, *at_start);
  }
  const Eigen::Vector3d down(0.0, 0.0, -o.gravity);
  if (o.paper_start) {
    // The paper's start: the controller at full force from q* with full gravity, no closing.
    episode.set_squeeze(1.0);
    episode.set_gravity(down);
  } else {
    episode.squeeze_and_settle();
  }
  ShakyPickupResult result;
  result.min_fingertips_in_contact = static_cast<int>(scene.spec().robot->fingertips().size());
  fingertips_in_contact = episode.fingertips_in_contact();
  other_links_in_contact = episode.other_links_in_contact();
  penetration = episode.penetration();
  squeeze_drift = (episode.object_position() - p_start).norm();
  if (episode.unstable()) {
    result.failed_phase = "unstable";
    result.failure_time_s = episode.time();
    result.min_fingertips_in_contact = fingertips_in_contact;
    simulated_time = episode.time();
    return result;
  }
  const Eigen::Isometry3d X_PO_ref = episode.object_in_palm();

  // Phase name for reports; the monitor stops the phase at the first threshold crossing.
  std::string phase;
  bool failed = false;
  const auto monitor = [&] {
    const Eigen::Isometry3d X_PO = episode.object_in_palm();
    // The centre of mass's deviation from where the palm carries it (world frame), and the
    // object's rotation relative to the palm.
    const Eigen::Vector3d deviation =
        episode.palm_rotation() * (X_PO * episode.p_OCom() - X_PO_ref * episode.p_OCom());
    const double translation = o.max_translation_vertical_only ? std::abs(deviation.z()) : deviation.norm();
    const double rotation = rotation_angle(X_PO_ref.linear().transpose() * X_PO.linear());
    result.max_translation_m = std::max(result.max_translation_m, translation);
    result.max_rotation_rad = std::max(result.max_rotation_rad, rotation);
    result.min_fingertips_in_contact = std::min(result.min_fingertips_in_contact, episode.fingertips_in_contact());
    episode.record_controller(result);
    if (translation > o.max_translation_m || rotation > o.max_rotation_rad) {
      failed = true;
      result.failed_phase = phase;
      result.failure_time_s = episode.time();
      return false;
    }
    return true;
  };

  // Per-axis phases of the shake: the only randomness, drawn from the seed.
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * kPi);
  std::array<double, 6> phases{};
  for (double& p : phases) p = uniform(rng);

  // The base's offset at time t after the lift began (t < 0: before it): the lift profile plus
  // the shake (base_trajectory.hpp), through the speed limit when one is set.
  const BaseTrajectory trajectory(o, phases);
  BaseSpeedLimiter limiter(o.base_speed_limit_m_s, o.timestep_s);
  BaseTrackingFilter tracking(o.base_tracking_frequency_hz, o.base_tracking_damping_ratio, o.timestep_s);
  const bool filtered = o.base_speed_limit_m_s > 0.0 || o.base_tracking_frequency_hz > 0.0;
  const auto base_offset = [&](double t) {
    const BaseOffset b = trajectory.at(t);
    episode.set_base_offset(filtered ? tracking.step(limiter.step(b.dp)) : b.dp, b.dtheta);
  };
  // Before the lift the base stays exactly where it is, unless the knots' spline, the speed
  // limit or the tracking lag can move it then.
  const bool move_before_lift = o.base_trajectory_knots > 0 || filtered;
  const double shake_end = o.shake_start_s + o.shake_time_s;

  struct Phase {
    const char* name;
    double duration;
    double lift_offset;  // time since the lift began at the phase's start (< 0: before the lift)
  };
  // The hold lasts at least until the shake has ended.
  const double hold = std::max(o.hold_time_s, shake_end - o.lift_time_s);
  const double still = o.gravity_ramp_s + o.rest_time_s;
  std::vector<Phase> phases_list = {{"gravity", o.gravity_ramp_s, -still},
                                    {"rest", o.rest_time_s, -o.rest_time_s},
                                    {"lift", o.lift_time_s, 0.0},
                                    {"hold", hold, o.lift_time_s}};
  if (o.paper_start) {  // full gravity from the start: one still period
    phases_list.erase(phases_list.begin());
    phases_list.front() = {"rest", still, -still};
  }
  for (const Phase& p : phases_list) {
    const auto before = [&](double t) {
      const double t_lift = p.lift_offset + t;
      if (std::string_view(p.name) == "gravity") {
        episode.set_gravity(smooth_step(t / o.gravity_ramp_s) * down);
      } else {
        episode.set_gravity(down);
      }
      if (t_lift < 0.0) {
        if (move_before_lift) base_offset(t_lift);
        return;
      }
      phase = trajectory.shake_on(t_lift) ? std::string(p.name) + "+shake" : std::string(p.name);
      base_offset(t_lift);
    };
    phase = p.name;
    if (!episode.run(p.duration, before, monitor)) {
      result.failed_phase = "unstable";
      result.failure_time_s = episode.time();
      failed = true;
      break;
    }
    if (failed) break;
  }
  result.success = !failed;
  simulated_time = episode.time();
  return result;
}

GravityEpisodeResult gravity_episode(const SimScene& scene, const SimulationStop& should_stop,
                                     const Eigen::Vector3d& direction, double& simulated_time) {
  const SimOptions& o = scene.spec().options;
  Episode episode(scene, should_stop);
  episode.squeeze_and_settle();
  GravityEpisodeResult result;
  result.direction = direction;
  if (episode.unstable()) {
    simulated_time += episode.time();
    return result;
  }
  const Eigen::Vector3d p_ref = episode.object_position();
  bool failed = false;
  const bool ok = episode.run(
      o.gravity_test_time_s,
      [&](double t) { episode.set_gravity(smooth_step(t / o.gravity_ramp_s) * o.gravity * direction); },
      [&] {
        result.max_drift_m = std::max(result.max_drift_m, (episode.object_position() - p_ref).norm());
        failed = result.max_drift_m > o.gravity_test_max_drift_m;
        return !failed;
      });
  result.success = ok && !failed;
  simulated_time += episode.time();
  return result;
}

}  // namespace

void squeeze_and_settle(const SimScene& scene, mjData& data) {
  const SimulationStop never;
  Episode episode(scene, never);
  episode.squeeze_and_settle();
  mj_copyData(&data, &scene.model(), &episode.data());
}

GraspSimulationResult simulate_grasp(const SimScene& scene, const SimulationStop& should_stop) {
  const auto start = std::chrono::steady_clock::now();
  const SimOptions& o = scene.spec().options;
  GraspSimulationResult result;
  result.warnings = scene.spec().object_geometry.warnings;
  double time = 0.0;
  result.shaky_pickup = shaky_pickup(scene, should_stop, result.fingertips_in_contact, result.other_links_in_contact,
                                     result.squeeze_drift_m, result.initial_penetration_m, result.penetration_m, time);
  result.simulated_time_s = time;
  if (o.run_gravity_test) {
    for (int axis = 0; axis < 3; ++axis) {
      for (double sign : {1.0, -1.0}) {
        Eigen::Vector3d direction = Eigen::Vector3d::Zero();
        direction[axis] = sign;
        result.gravity_episodes.push_back(gravity_episode(scene, should_stop, direction, result.simulated_time_s));
        result.gravity_successes += result.gravity_episodes.back().success ? 1 : 0;
      }
    }
    result.gravity_success = result.gravity_successes == 6;
  }
  if (result.shaky_pickup.failed_phase == "unstable") result.warnings.push_back("simulation unstable (MuJoCo diverged)");
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace frogger
