// The Allegro fingertip contact model: the point the FRoGGeR authors' Table I used (their
// recorded setting th_t = π/3, assets/robots/README.md), checked two ways:
//   - from our own files: each contact point lies on the distal link's fingertip sphere (the
//     URDF's sphere collision shape), at θ = π/3 from the very tip toward +x, in both Allegro
//     robots;
//   - against their grasps (when ../shared is present): their refined fingertips lie on our
//     surface, and our largest |s(p_i)| per grasp equals the surf_cons_vio they recorded.

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "documented_skip.hpp"
#include "object/object_model.hpp"
#include "paper_trials.hpp"
#include "refine/grasp_validation.hpp"
#include "robot/builtin_robots.hpp"

namespace frogger {
namespace {

namespace fs = std::filesystem;

// The sphere collision shape of a link (the fingertip's), or nullptr.
const CollisionShape* fingertip_sphere(const Link& link) {
  const CollisionShape* sphere = nullptr;
  for (const CollisionShape& shape : link.collision_shapes) {
    if (shape.type == ShapeType::kSphere) {
      EXPECT_EQ(sphere, nullptr) << link.name << " has more than one sphere";
      sphere = &shape;
    }
  }
  return sphere;
}

TEST(FingertipModel, ContactPointsOnTheTipSphereAtSixtyDegreesFromTheTip) {
  for (const char* name : {"allegro_rh", "fr3_allegro_rh"}) {
    SCOPED_TRACE(name);
    const RobotModelPtr robot = load_builtin_robot(name);
    ASSERT_EQ(robot->fingertips().size(), 4u);
    for (const Fingertip& tip : robot->fingertips()) {
      SCOPED_TRACE(tip.name);
      const CollisionShape* sphere = fingertip_sphere(robot->link(tip.link));
      ASSERT_NE(sphere, nullptr);
      EXPECT_NEAR(tip.radius, sphere->radius, 1e-12);
      const Eigen::Vector3d centre = sphere->X_LG.translation();
      // The sphere sits on the link's z axis (the authors' (0, 0, L)).
      EXPECT_NEAR(centre.x(), 0.0, 1e-12);
      EXPECT_NEAR(centre.y(), 0.0, 1e-12);
      const Eigen::Vector3d offset = tip.p_LC - centre;
      EXPECT_NEAR(offset.norm(), sphere->radius, 1e-12) << "not on the fingertip sphere";
      EXPECT_NEAR(offset.y(), 0.0, 1e-12) << "not in the flexion plane";
      EXPECT_GT(offset.x(), 0.0) << "not on the palm (+x) side";
      // θ from the very tip (+z) toward +x: c = (r sin θ, 0, L + r cos θ).
      EXPECT_NEAR(std::atan2(offset.x(), offset.z()), std::numbers::pi / 3.0, 1e-12);
    }
  }
  // The hand of the arm robot is the floating hand's, contact points included.
  const RobotModelPtr hand = load_builtin_robot("allegro_rh");
  const RobotModelPtr arm = load_builtin_robot("fr3_allegro_rh");
  for (size_t i = 0; i < hand->fingertips().size(); ++i) {
    EXPECT_EQ(hand->fingertips()[i].name, arm->fingertips()[i].name);
    EXPECT_EQ((hand->fingertips()[i].p_LC - arm->fingertips()[i].p_LC).norm(), 0.0);
  }
}

fs::path shared_dir() { return fs::path(FROGGER_SHARED_DIR); }
fs::path trials_path(const std::string& name) {
  return shared_dir() / "reference" / "paper_trials" / (name + ".json");
}

// Our surface check (GraspValidator, θ = π/3 contact points, the object at their X_WO) of their
// converged grasps of `methods` on one object. Every grasp's largest |s(p_i)| must be within our
// tolerance plus `mesh_allowance` (m), and, when `recorded_agreement` (m) is positive, within
// that of the surf_cons_vio they recorded. Returns the number of grasps checked.
int check_their_grasps(const std::string& name, const std::vector<std::string>& methods, double mesh_allowance,
                       double recorded_agreement) {
  const std::string mesh = paper::object_mesh_path((shared_dir() / "ycb").string(), name);
  EXPECT_FALSE(mesh.empty()) << "no mesh of " << name;
  if (mesh.empty()) return 0;
  const RobotModelPtr robot = load_builtin_robot("fr3_allegro_rh");
  const paper::PaperTrials trials = paper::read_paper_trials(trials_path(name).string(), robot->nq());
  const auto object = ObjectModel::from_file(mesh);
  int checked = 0;
  for (const paper::PaperMethod& method : trials.methods) {
    if (std::find(methods.begin(), methods.end(), method.method) == methods.end()) continue;
    EXPECT_NEAR(method.fingertip_theta, std::numbers::pi / 3.0, 1e-12) << "their recorded fingertip angle";
    double lift_m = 0.0;
    const RefineScenePtr scene = paper::paper_scene(robot, object, method, lift_m);
    GraspValidator validator(scene);
    const double tolerance = scene->options().tolerances.surface;
    for (const paper::PaperGrasp& grasp : method.grasps) {
      if (!grasp.converged) continue;
      SCOPED_TRACE(name + " " + method.method + " grasp " + std::to_string(grasp.index));
      const GraspEvaluation e = validator.evaluate(grasp.q, Eigen::Matrix3d::Identity());
      EXPECT_EQ(e.surface_distances.size(), 4);
      EXPECT_LE(e.violations.surface, tolerance + mesh_allowance);
      EXPECT_EQ(e.violations.joint_limits, 0.0);  // their joint order is ours
      if (recorded_agreement > 0.0) {
        EXPECT_TRUE(grasp.their_surface_violation.has_value());
        EXPECT_NEAR(e.violations.surface, grasp.their_surface_violation.value_or(-1.0), recorded_agreement);
      }
      ++checked;
    }
  }
  return checked;
}

TEST(FingertipModel, TheirCrackerBoxGraspsLieOnOurSurface) {
  if (!fs::is_regular_file(trials_path("003_cracker_box"))) {
    GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << trials_path("003_cracker_box");
  }
  // 003_cracker_box has no _clean mesh: ours (the decimated .obj) differs from the authors' by up
  // to 0.13 mm in its bounding box (their lb_O/ub_O), so allow that much beyond the 0.5 mm
  // tolerance (the largest measured is 0.525 mm). With the earlier θ = π/4 point the same grasps
  // were 1.4-2.2 mm off.
  EXPECT_EQ(check_their_grasps("003_cracker_box", {"frogger"}, 1.3e-4, 0.0), 20);
}

TEST(FingertipModel, OurSurfaceDistancesAreTheirsOnTheirMesh) {
  if (!fs::is_regular_file(trials_path("012_strawberry"))) {
    GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << trials_path("012_strawberry");
  }
  // 012_strawberry has the _clean mesh their bounding box and mass match: our |s| is the value
  // their optimizer saw (measured: within 2e-9 m), for both methods' converged grasps.
  EXPECT_EQ(check_their_grasps("012_strawberry", {"frogger", "wu"}, 0.0, 1e-6), 21);
}

}  // namespace
}  // namespace frogger
