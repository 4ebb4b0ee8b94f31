// Independent oracle: every link pose against KDL (kdl_parser on the same URDF text). KDL
// knows nothing of the floating base, so its pose is applied here.

#include <random>

#include <gtest/gtest.h>
#include <kdl/frames.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "robot/base_pose.hpp"
#include "robot/kinematics.hpp"
#include "robot_test_support.hpp"

namespace frogger {
namespace {

TEST(KinematicsKdlOracle, EveryLinkPoseMatchesKdl) {
  std::mt19937 rng(1234);
  for (const test::RobotUnderTest& robot : test::all_test_robots()) {
    SCOPED_TRACE(robot.label);
    const RobotModel& model = *robot.model;
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromString(robot.urdf_text, tree));
    KDL::TreeFkSolverPos_recursive solver(tree);
    // KDL's joint numbering -> our coordinate.
    std::vector<std::pair<unsigned, int>> kdl_to_q;
    for (const auto& [name, element] : tree.getSegments()) {
      const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
      if (joint.getType() == KDL::Joint::None) continue;
      kdl_to_q.emplace_back(GetTreeElementQNr(element), model.coordinate_index(joint.getName()));
    }
    ASSERT_EQ(static_cast<int>(kdl_to_q.size()), model.nq() - model.num_base_coordinates());

    KinematicsData data(model);
    KDL::JntArray q_kdl(tree.getNrOfJoints());
    double worst = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::VectorXd q = test::random_configuration(model, rng);
      if (model.has_floating_base()) data.R_ref = test::random_rotation(rng);
      forward_kinematics(model, data, q);
      for (const auto& [kdl_index, q_index] : kdl_to_q) q_kdl(kdl_index) = q[q_index];
      for (size_t l = 0; l < model.links().size(); ++l) {
        KDL::Frame X_BL;
        ASSERT_GE(solver.JntToCart(q_kdl, X_BL, model.links()[l].name), 0);
        Eigen::Matrix3d R_BL;
        Eigen::Vector3d p_BL;
        for (int r = 0; r < 3; ++r) {
          p_BL[r] = X_BL.p(r);
          for (int c = 0; c < 3; ++c) R_BL(r, c) = X_BL.M(r, c);
        }
        const Eigen::Matrix3d R_WL = data.R_WB * R_BL;
        const Eigen::Vector3d p_WL = data.p_WB + data.R_WB * p_BL;
        worst = std::max({worst, (R_WL - data.R_WL[l]).cwiseAbs().maxCoeff(),
                          (p_WL - data.p_WL[l]).cwiseAbs().maxCoeff()});
      }
    }
    EXPECT_LE(worst, 1e-9) << "worst pose error " << worst;
  }
}

}  // namespace
}  // namespace frogger
