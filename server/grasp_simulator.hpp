#pragma once
// GraspSimulator: Evaluate's physics check on the server (engine/sim, MuJoCo). It keeps the
// simulator geometry of each object (primitive, exact convex pieces or convex hull) cached by
// object id, compiles one MuJoCo scene per grasp and runs simulate_grasp() on the calling
// worker thread. On a server built without MuJoCo available() is false and the service
// answers UNIMPLEMENTED before any job reaches simulate().
//
// Thread-safe. Deterministic: the same grasp and options give the same SimulationResult
// (wall_time aside), the same as `frogger simulate` on that grasp.

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "candidate_solver.hpp"
#include "frogger/v1/frogger.pb.h"

namespace frogger::server {

class GraspSimulator {
 public:
  GraspSimulator();
  ~GraspSimulator();
  GraspSimulator(const GraspSimulator&) = delete;
  GraspSimulator& operator=(const GraspSimulator&) = delete;

  /// True when this server was built with MuJoCo (FROGGER_WITH_MUJOCO).
  static bool available();
  /// True when it can also draw pictures (MuJoCo, OSMesa and libpng: engine/sim's renderer).
  static bool can_render();

  /// Throws InputError naming the field ("simulation.squeeze_depth: ...") unless every set
  /// option is finite and in range. Only meaningful when available().
  static void check_options(const frogger::v1::SimulationOptions& options, const std::string& field);

  /// The physics check of job's grasp at q (canonical order, base chart R_ref). Polls
  /// `should_stop` during the simulation and returns false when it asked to stop (the result
  /// is then incomplete). InputError when MuJoCo rejects the scene.
  bool simulate(const CandidateJob& job, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref,
                const std::function<bool()>& should_stop, frogger::v1::SimulationResult* result);

  /// The picture of job's grasp at q (chart R_ref) with the contacts p_OC / inward normals n_O
  /// (3 × n, object frame) marked, as `frogger render` draws a saved grasp; job.picture and
  /// job.simulation must be set. One picture is drawn at a time (one software OpenGL context).
  /// InputError when MuJoCo rejects the scene; std::runtime_error without can_render().
  Picture render(const CandidateJob& job, const Eigen::VectorXd& q, const Eigen::Matrix3d& R_ref,
                 const Eigen::Matrix3Xd& p_OC, const Eigen::Matrix3Xd& n_O);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace frogger::server
