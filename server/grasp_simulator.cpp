#include "grasp_simulator.hpp"

#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "common/error.hpp"

#ifdef FROGGER_WITH_SIM
#include "sim/grasp_simulation.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_scene.hpp"
#endif
#ifdef FROGGER_WITH_RENDER
#include "sim/grasp_renderer.hpp"
#endif

namespace frogger::server {

namespace v1 = frogger::v1;

#ifdef FROGGER_WITH_SIM
namespace {

// A set option within [lo, hi] (finite), named by its API path.
double in_range(double value, double lo, double hi, const std::string& field) {
  require(std::isfinite(value) && value >= lo && value <= hi,
          field + ": must be finite and in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " +
              std::to_string(value) + ")");
  return value;
}

// The engine's options from the API's; unset fields keep SimOptions' (the README's) defaults.
// The upper bounds keep one request's simulated time and stiffness sane for a shared server.
SimOptions to_sim_options(const v1::SimulationOptions& o, const std::string& f) {
  SimOptions s;
  s.seed = o.seed();
  constexpr double kTiny = 1e-9;
  if (o.has_friction_coefficient()) s.friction_coefficient = in_range(o.friction_coefficient(), kTiny, 10.0, f + ".friction_coefficient");
  if (o.has_squeeze_depth()) s.squeeze_depth_m = in_range(o.squeeze_depth(), 0.0, 0.02, f + ".squeeze_depth");
  if (o.has_joint_stiffness()) s.joint_stiffness = in_range(o.joint_stiffness(), kTiny, 1e3, f + ".joint_stiffness");
  if (o.has_joint_damping()) s.joint_damping = in_range(o.joint_damping(), 0.0, 1e2, f + ".joint_damping");
  if (o.has_joint_torque_limit()) s.joint_torque_limit = in_range(o.joint_torque_limit(), kTiny, 1e3, f + ".joint_torque_limit");
  if (o.has_object_density()) s.object_density = in_range(o.object_density(), 1.0, 1e5, f + ".object_density");
  if (o.has_lift_height()) s.lift_height_m = in_range(o.lift_height(), 0.0, 1.0, f + ".lift_height");
  if (o.has_shake_translation()) s.shake_translation_m = in_range(o.shake_translation(), 0.0, 0.1, f + ".shake_translation");
  if (o.has_shake_rotation()) s.shake_rotation_rad = in_range(o.shake_rotation(), 0.0, 1.0, f + ".shake_rotation");
  if (o.has_shake_frequency()) {
    const double hz = in_range(o.shake_frequency(), 0.1, 20.0, f + ".shake_frequency");
    s.shake_frequencies_hz = {hz, hz, hz};  // one frequency on all three axes
  }
  if (o.has_max_translation()) s.max_translation_m = in_range(o.max_translation(), kTiny, 1.0, f + ".max_translation");
  if (o.has_max_rotation()) s.max_rotation_rad = in_range(o.max_rotation(), kTiny, 3.2, f + ".max_rotation");
  if (o.has_gravity_test()) s.run_gravity_test = o.gravity_test();
  if (o.has_gravity_test_max_drift()) {
    s.gravity_test_max_drift_m = in_range(o.gravity_test_max_drift(), kTiny, 1.0, f + ".gravity_test_max_drift");
  }
  if (o.has_contact_dimension()) {
    const int d = o.contact_dimension();
    require(d == 1 || d == 3 || d == 4 || d == 6,
            f + ".contact_dimension: must be 1, 3, 4 or 6 (got " + std::to_string(d) + ")");
    s.contact_dimension = d;
  }
  if (o.has_pickup_controller()) s.pickup_controller = parse_pickup_controller(o.pickup_controller(), f + ".pickup_controller");
  validate_sim_options(s);  // the engine's own check, should the two ever disagree
  return s;
}

void fill_result(const GraspSimulationResult& r, ObjectCollisionKind geometry, v1::SimulationResult* out) {
  const ShakyPickupResult& s = r.shaky_pickup;
  out->set_shaky_pickup_success(s.success);
  out->set_max_translation(s.max_translation_m);
  out->set_max_rotation(s.max_rotation_rad);
  out->set_failed_phase(s.failed_phase);
  out->set_failure_time(s.failure_time_s);
  out->set_gravity_success(r.gravity_success);
  out->set_gravity_successes(static_cast<std::uint32_t>(r.gravity_successes));
  for (const GravityEpisodeResult& e : r.gravity_episodes) {
    v1::GravityEpisode* episode = out->add_gravity_episodes();
    episode->mutable_direction()->set_x(e.direction.x());
    episode->mutable_direction()->set_y(e.direction.y());
    episode->mutable_direction()->set_z(e.direction.z());
    episode->set_success(e.success);
    episode->set_max_drift(e.max_drift_m);
  }
  out->set_fingertips_in_contact(static_cast<std::uint32_t>(std::max(0, r.fingertips_in_contact)));
  out->set_squeeze_drift(r.squeeze_drift_m);
  out->set_penetration(r.penetration_m);
  out->set_initial_penetration(r.initial_penetration_m);
  out->set_other_links_in_contact(static_cast<std::uint32_t>(std::max(0, r.other_links_in_contact)));
  out->set_min_fingertips_in_contact(static_cast<std::uint32_t>(std::max(0, s.min_fingertips_in_contact)));
  out->set_max_force_residual(s.max_force_residual_n);
  out->set_max_torque_residual(s.max_torque_residual_n_m);
  out->set_max_torque_excess(s.max_torque_excess_n_m);
  out->set_object_geometry(to_string(geometry));
  for (const std::string& warning : r.warnings) out->add_warnings(warning);
  out->set_simulated_time(r.simulated_time_s);
  out->set_wall_time(r.wall_time_s);
}

}  // namespace

struct GraspSimulator::Impl {
  // The simulator geometry of an object (its hull costs a qhull run on a big mesh): built once
  // per object id. Ids are content hashes, so an entry never goes stale; the map is bounded.
  std::shared_ptr<const ObjectCollisionGeometry> geometry(const CandidateJob& job) {
    const SimulationRequest& request = *job.simulation;
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = geometries.find(request.object_id);
    if (it == geometries.end()) {
      if (geometries.size() >= kMaxObjects) geometries.clear();
      auto built = std::make_shared<const ObjectCollisionGeometry>(
          object_collision_geometry(*job.object, *request.object_pieces));
      it = geometries.emplace(request.object_id, std::move(built)).first;
    }
    return it->second;
  }

  static constexpr std::size_t kMaxObjects = 64;
  std::mutex mutex;
  std::map<std::string, std::shared_ptr<const ObjectCollisionGeometry>> geometries;
  // The scene of job's grasp at q; SimSceneSpec's offscreen size is the picture's view size.
  std::unique_ptr<SimScene> scene(const CandidateJob& job, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref) {
    const std::shared_ptr<const ObjectCollisionGeometry> built = geometry(job);
    SimSceneSpec spec;
    spec.robot = job.robot;
    spec.object = job.object;
    spec.object_geometry = *built;
    spec.X_WO = job.X_WO;
    spec.q = q;
    spec.R_ref = R_ref;
    spec.table = !job.robot->has_floating_base();  // an arm stands on the table, as in the CLI
    spec.options = to_sim_options(job.simulation->options, "simulation");
    if (job.picture != nullptr) {
      spec.offscreen_width = job.picture->view_width;
      spec.offscreen_height = job.picture->view_height;
    }
    const std::lock_guard<std::mutex> lock(compile_mutex);
    return std::make_unique<SimScene>(std::move(spec));
  }

  // MuJoCo's XML compiler is not documented as thread-safe: one scene compiles at a time.
  std::mutex compile_mutex;
  // One OSMesa context (software OpenGL) draws at a time.
  std::mutex render_mutex;
};

GraspSimulator::GraspSimulator() : impl_(std::make_unique<Impl>()) {}
GraspSimulator::~GraspSimulator() = default;

bool GraspSimulator::available() { return true; }

void GraspSimulator::check_options(const v1::SimulationOptions& options, const std::string& field) {
  (void)to_sim_options(options, field);
}

bool GraspSimulator::simulate(const CandidateJob& job, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref,
                              const std::function<bool()>& should_stop, v1::SimulationResult* result) {
  require(job.simulation != nullptr, "simulate: the job has no simulation request");
  const std::unique_ptr<SimScene> scene = impl_->scene(job, q, R_ref);
  try {
    fill_result(simulate_grasp(*scene, should_stop), impl_->geometry(job)->kind, result);
  } catch (const SimulationCancelled&) {
    return false;
  }
  return true;
}

#ifdef FROGGER_WITH_RENDER
bool GraspSimulator::can_render() { return true; }

Picture GraspSimulator::render(const CandidateJob& job, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref,
                               const Eigen::Matrix3Xd& p_OC, const Eigen::Matrix3Xd& n_O) {
  require(job.simulation != nullptr && job.picture != nullptr, "render: the job has no picture request");
  const PictureRequest& request = *job.picture;
  const std::unique_ptr<SimScene> scene = impl_->scene(job, q, R_ref);
  MjDataPtr data = scene->make_data();
  if (request.squeezed) squeeze_and_settle(*scene, *data);
  const Eigen::Isometry3d X_WO = request.squeezed ? scene->object_pose(*data) : job.X_WO;
  const Eigen::Matrix3Xd points_W = X_WO * p_OC;
  const Eigen::Matrix3Xd normals_W = X_WO.linear() * n_O;
  RenderOptions options;
  options.view_width = request.view_width;
  options.view_height = request.view_height;
  options.columns = request.columns;
  RgbImage image;
  {
    const std::lock_guard<std::mutex> lock(impl_->render_mutex);
    image = render_grasp(*scene, *data, points_W, normals_W, options);
  }
  Picture picture;
  picture.png = encode_png(image);
  picture.width = static_cast<std::uint32_t>(image.width);
  picture.height = static_cast<std::uint32_t>(image.height);
  return picture;
}
#else
bool GraspSimulator::can_render() { return false; }

Picture GraspSimulator::render(const CandidateJob&, const Eigen::VectorXd&, const Eigen::Matrix3d&,
                               const Eigen::Matrix3Xd&, const Eigen::Matrix3Xd&) {
  throw std::runtime_error("render: this server was built without OSMesa/libpng offscreen rendering");
}
#endif

#else  // built without MuJoCo

struct GraspSimulator::Impl {};

GraspSimulator::GraspSimulator() = default;
GraspSimulator::~GraspSimulator() = default;

bool GraspSimulator::available() { return false; }

void GraspSimulator::check_options(const v1::SimulationOptions&, const std::string& field) {
  throw InputError(field + ": this server was built without MuJoCo (no physics check)");
}

bool GraspSimulator::simulate(const CandidateJob&, const Eigen::VectorXd&, const Eigen::Matrix3d&,
                              const std::function<bool()>&, v1::SimulationResult*) {
  throw InputError("simulation: this server was built without MuJoCo (no physics check)");
}

bool GraspSimulator::can_render() { return false; }

Picture GraspSimulator::render(const CandidateJob&, const Eigen::VectorXd&, const Eigen::Matrix3d&,
                               const Eigen::Matrix3Xd&, const Eigen::Matrix3Xd&) {
  throw std::runtime_error("render: this server was built without MuJoCo (no pictures)");
}

#endif

}  // namespace frogger::server
