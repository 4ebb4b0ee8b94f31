// The MuJoCo scene against our kinematics: for every builtin robot and random configurations
// (random base pose for floating hands), every link frame and every fingertip contact point
// agree to 1e-6 m — the check of joint ordering, axes, frames and frozen arm joints. Also the
// object body and the scene's error messages.

#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "common/error.hpp"
#include "object/object_model.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"
#include "robot/kinematics_data.hpp"
#include "sim/mjcf_writer.hpp"
#include "sim/sim_scene.hpp"

namespace frogger {
namespace {

Eigen::VectorXd random_configuration(const RobotModel& robot, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Eigen::VectorXd q(robot.nq());
  for (int c = 0; c < robot.nq(); ++c) {
    const bool base = c < robot.num_base_coordinates();
    const double lo = base ? -0.5 : robot.q_lower()[c];
    const double hi = base ? 0.5 : robot.q_upper()[c];
    q[c] = lo + (hi - lo) * unit(rng);
  }
  // Followers of <mimic> joints are independent coordinates in both models; keep them
  // consistent anyway, as a grasp would be.
  for (const CouplingConstraint& coupling : robot.couplings()) {
    const int follower = robot.joint(coupling.follower_joint).q_index;
    const int leader = robot.joint(coupling.leader_joint).q_index;
    q[follower] = coupling.multiplier * q[leader] + coupling.offset;
  }
  return q;
}

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond q(normal(rng), normal(rng), normal(rng), normal(rng));
  return q.normalized().toRotationMatrix();
}

SimSceneSpec sphere_spec(RobotModelPtr robot) {
  SimSceneSpec spec;
  spec.robot = robot;
  spec.object = ObjectModel::from_primitive(Primitive::sphere(0.04));
  spec.object_geometry = object_collision_geometry(*spec.object);
  spec.X_WO.translation() = Eigen::Vector3d(0.3, 0.0, 0.04);
  spec.q = robot->nominal_q();
  spec.table = !robot->has_floating_base();
  return spec;
}

class SceneKinematics : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneKinematics, LinkFramesAndFingertipsMatchOurKinematics) {
  const RobotModelPtr robot = load_builtin_robot(GetParam());
  std::mt19937_64 rng(7);
  KinematicsData kinematics(*robot);
  double worst = 0.0;
  for (int scene_trial = 0; scene_trial < 3; ++scene_trial) {
    SimSceneSpec spec = sphere_spec(robot);
    spec.q = random_configuration(*robot, rng);  // freezes an arm's joints here
    spec.R_ref = random_rotation(rng);
    const SimScene scene(spec);
    MjDataPtr data = scene.make_data();
    for (int trial = 0; trial < 10; ++trial) {
      // New hand joints (and base), the frozen arm joints as the scene has them.
      Eigen::VectorXd q = random_configuration(*robot, rng);
      const std::vector<bool> servo = servo_coordinates(*robot);
      for (int c = robot->num_base_coordinates(); c < robot->nq(); ++c) {
        if (!servo[static_cast<size_t>(c)]) q[c] = spec.q[c];
      }
      const Eigen::Matrix3d R_ref = random_rotation(rng);
      scene.set_configuration(*data, q, R_ref);
      kinematics.R_ref = R_ref;
      forward_kinematics(*robot, kinematics, q);
      for (size_t i = 0; i < robot->fingertips().size(); ++i) {
        const Fingertip& tip = robot->fingertips()[i];
        const Eigen::Vector3d ours = point_position(kinematics, tip.link, tip.p_LC);
        const Eigen::Vector3d theirs = scene.fingertip_position(*data, static_cast<int>(i));
        EXPECT_LT((ours - theirs).norm(), 1e-6) << robot->name() << " fingertip " << tip.name;
        worst = std::max(worst, (ours - theirs).norm());
      }
      for (size_t l = 0; l < robot->links().size(); ++l) {
        const int body = scene.robot_bodies()[l];
        const Eigen::Vector3d p_mj = Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * body);
        const Eigen::Matrix3d R_mj =
            Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * body);
        EXPECT_LT((p_mj - kinematics.p_WL[l]).norm(), 1e-6) << robot->links()[l].name;
        EXPECT_LT((R_mj - kinematics.R_WL[l]).norm(), 1e-6) << robot->links()[l].name;
      }
    }
  }
  EXPECT_LT(worst, 1e-6);
  std::ostringstream text;
  text << std::scientific << worst;
  RecordProperty("worst_fingertip_error_m", text.str());
}

INSTANTIATE_TEST_SUITE_P(BuiltinRobots, SceneKinematics,
                         ::testing::Values("allegro_rh", "fr3_allegro_rh", "barrett_bh280"));

TEST(SimScene, EveryServoJointHasAnActuatorAndTheArmIsFrozen) {
  const RobotModelPtr arm = load_builtin_robot("fr3_allegro_rh");
  const SimScene scene(sphere_spec(arm));
  // 16 hand joints are servos; the 7 arm joints move the palm and are frozen.
  EXPECT_EQ(scene.model().nu, 16);
  EXPECT_EQ(scene.model().njnt, 16 + 2);  // + the free joints of the base and the object
  EXPECT_EQ(carrier_joints(*arm).size(), 7u);
  const RobotModelPtr hand = load_builtin_robot("allegro_rh");
  const SimScene hand_scene(sphere_spec(hand));
  EXPECT_EQ(hand_scene.model().nu, 16);
  EXPECT_TRUE(carrier_joints(*hand).empty());
}

TEST(SimScene, ObjectHasItsMassAt150KgPerCubicMetre) {
  const SimScene scene(sphere_spec(load_builtin_robot("allegro_rh")));
  const double volume = 4.0 / 3.0 * M_PI * 0.04 * 0.04 * 0.04;
  EXPECT_NEAR(scene.model().body_mass[scene.object_body()], 150.0 * volume, 1e-9);
  // I = 2/5 m r² for a solid sphere.
  EXPECT_NEAR(scene.model().body_inertia[3 * scene.object_body()], 0.4 * 150.0 * volume * 0.04 * 0.04, 1e-9);
  MjDataPtr data = scene.make_data();
  EXPECT_LT((scene.object_pose(*data).translation() - Eigen::Vector3d(0.3, 0.0, 0.04)).norm(), 1e-12);
}

// A MuJoCo warning (here raised directly) goes to stderr: nothing is written into the working
// directory, where MuJoCo's default handler would append to MUJOCO_LOG.TXT.
TEST(SimScene, MujocoWarningsWriteNoFileIntoTheWorkingDirectory) {
  const std::filesystem::path before = std::filesystem::current_path();
  const std::filesystem::path directory =
      std::filesystem::temp_directory_path() / ("frogger_mujoco_log_" + std::to_string(::getpid()));
  std::filesystem::create_directories(directory);
  std::filesystem::current_path(directory);
  const SimScene scene(sphere_spec(load_builtin_robot("allegro_rh")));
  mju_warning("frogger test warning");
  const bool log_written = std::filesystem::exists(directory / "MUJOCO_LOG.TXT");
  std::filesystem::current_path(before);
  std::filesystem::remove_all(directory);
  EXPECT_FALSE(log_written);
}

TEST(SimScene, GivenMassPropertiesReplaceTheMeshs) {
  SimSceneSpec spec = sphere_spec(load_builtin_robot("allegro_rh"));
  spec.object_inertial = ObjectInertial{0.03, Eigen::Vector3d(0.01, -0.02, 0.005),
                                        Eigen::Vector3d(1e-5, 2e-5, 2.5e-5).asDiagonal()};
  const SimScene scene(spec);
  const int body = scene.object_body();
  EXPECT_NEAR(scene.model().body_mass[body], 0.03, 1e-12);
  EXPECT_NEAR(scene.model().body_ipos[3 * body + 0], 0.01, 1e-12);
  EXPECT_NEAR(scene.model().body_ipos[3 * body + 1], -0.02, 1e-12);
  EXPECT_NEAR(scene.model().body_ipos[3 * body + 2], 0.005, 1e-12);
  const double trace = scene.model().body_inertia[3 * body] + scene.model().body_inertia[3 * body + 1] +
                       scene.model().body_inertia[3 * body + 2];
  EXPECT_NEAR(trace, 5.5e-5, 1e-12);
  for (const Eigen::Matrix3d& bad : {Eigen::Matrix3d(Eigen::Vector3d(1e-5, 1e-5, 5e-5).asDiagonal()),  // triangle
                                     Eigen::Matrix3d(Eigen::Vector3d(1e-5, -1e-5, 1e-5).asDiagonal())}) {
    spec.object_inertial->I_Cm = bad;
    try {
      const SimScene rejected(spec);
      FAIL() << "accepted an impossible inertia";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("SimSceneSpec.object_inertial.I_Cm"), std::string::npos) << e.what();
    }
  }
  spec.object_inertial->I_Cm = Eigen::Matrix3d::Identity() * 1e-5;
  spec.object_inertial->mass = 0.0;
  EXPECT_THROW(SimScene{spec}, InputError);
}

TEST(SimScene, TableSupportsTheObjectOnlyWhenAsked) {
  SimSceneSpec spec = sphere_spec(load_builtin_robot("fr3_allegro_rh"));
  ASSERT_TRUE(spec.table);
  for (bool contact : {false, true}) {
    SCOPED_TRACE(contact);
    spec.options.object_table_contact = contact;
    const SimScene scene(spec);
    const int table = mj_name2id(&scene.model(), mjOBJ_GEOM, kSimTableGeom);
    ASSERT_GE(table, 0);
    // Object geoms have contype 2: they collide with the table iff its conaffinity has bit 2.
    int object_geom = -1;
    for (int g = 0; g < scene.model().ngeom; ++g) {
      if (scene.model().geom_bodyid[g] == scene.object_body()) object_geom = g;
    }
    ASSERT_GE(object_geom, 0);
    const bool collide = (scene.model().geom_contype[object_geom] & scene.model().geom_conaffinity[table]) != 0 ||
                         (scene.model().geom_contype[table] & scene.model().geom_conaffinity[object_geom]) != 0;
    EXPECT_EQ(collide, contact);
  }
}

TEST(SimScene, BadInputNamesTheField) {
  SimSceneSpec spec = sphere_spec(load_builtin_robot("allegro_rh"));
  spec.q.resize(3);
  try {
    const SimScene scene(spec);
    FAIL() << "accepted a q of the wrong size";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("SimSceneSpec.q"), std::string::npos) << e.what();
  }
  spec = sphere_spec(load_builtin_robot("allegro_rh"));
  spec.options.timestep_s = -1.0;
  EXPECT_THROW(SimScene{spec}, InputError);
  spec = sphere_spec(load_builtin_robot("allegro_rh"));
  spec.object_geometry.kind = ObjectCollisionKind::kConvexHull;
  try {
    const SimScene scene(spec);
    FAIL() << "accepted a hull for a primitive";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("object_geometry"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace frogger
