// Heap use of evaluate() in steady state, counted by replacing the global operator new (test
// binary only). Our own code allocates nothing; FCL 0.7 does inside fcl::distance / collide
// (a few blocks per convex query), which is measured and bounded here. Mesh objects use no FCL
// call in evaluate() (sphere covers against the SDF).

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include "collision/collision_evaluator.hpp"
#include "collision/collision_scene.hpp"
#include "collision_test_support.hpp"
#include "object/builtin_objects.hpp"
#include "robot/builtin_robots.hpp"
#include "robot/kinematics.hpp"

namespace {
std::atomic<long> allocations{0};
}  // namespace

// Under AddressSanitizer the runtime owns operator new (shared libraries bind to its versions),
// so the counting replacement is left out and the tests skip.
#if defined(__SANITIZE_ADDRESS__)
#define FROGGER_COUNTING_NEW 0
#else
#define FROGGER_COUNTING_NEW 1

// The replacement pair is malloc/free on both sides; GCC's inliner cannot see that through
// gtest's factories and warns about a mismatch.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
#endif

namespace frogger {
namespace {

long allocations_during_evaluate(const RobotModelPtr& robot,
                                 std::shared_ptr<const ObjectModel> object, bool table,
                                 const Eigen::Isometry3d& X_WO, int* active_pairs) {
  CollisionSettings settings;
  settings.table = table;
  auto scene = std::make_shared<CollisionScene>(robot, object, X_WO, settings);
  CollisionEvaluator evaluator(scene);
  KinematicsData kin(*robot);
  std::mt19937 rng(3);
  std::vector<Eigen::VectorXd> configurations;
  for (int i = 0; i < 6; ++i) {
    if (object && robot->has_floating_base()) {
      configurations.push_back(
          test::configuration_near_object(*robot, *object, kin, rng,
                                          i % static_cast<int>(robot->fingertips().size()),
                                          0.002 * (i - 2)));
    } else {
      Eigen::VectorXd q = robot->nominal_q();
      if (q.size() > 1) q[1] += 0.2 * i;  // arm pitching towards the table
      configurations.push_back(q);
    }
  }
  Eigen::VectorXd g(scene->num_constraints());
  Eigen::MatrixXd dg(scene->num_constraints(), robot->nq());
  for (const Eigen::VectorXd& q : configurations) {  // warm-up: first-use buffers
    forward_kinematics(*robot, kin, q);
    evaluator.evaluate(kin, g, &dg);
  }
  *active_pairs = 0;
  const long before = allocations.load();
  for (int repeat = 0; repeat < 3; ++repeat) {
    for (const Eigen::VectorXd& q : configurations) {
      forward_kinematics(*robot, kin, q);
      evaluator.evaluate(kin, g, &dg);
      for (const PairWitness& w : evaluator.witnesses()) *active_pairs += w.active ? 1 : 0;
    }
  }
  return allocations.load() - before;
}

TEST(CollisionAllocation, OwnPathsDoNotAllocate) {
  if (!FROGGER_COUNTING_NEW) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " operator new is the sanitizer's";
  // Sphere vs object (SDF) and link vs table (support point): no FCL call, no allocation.
  const RobotModelPtr robot = test::single_link_robot(test::sphere_xml(0.02));
  int active = 0;
  const long count = allocations_during_evaluate(robot, load_builtin_object("analytic_sphere"), true,
                                                 Eigen::Isometry3d::Identity(), &active);
  EXPECT_GT(active, 0);
  EXPECT_EQ(count, 0);
}

TEST(CollisionAllocation, MeshObjectSphereCoversDoNotAllocate) {
  if (!FROGGER_COUNTING_NEW) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " operator new is the sanitizer's";
  // A box and a capsule against a mesh object: the sphere-cover path calls no FCL routine.
  const RobotModelPtr robot =
      test::single_link_robot(test::box_xml(0.03) + test::capsule_xml(0.01, 0.04, "0.5 0 0"));
  int active = 0;
  const long count = allocations_during_evaluate(robot, load_builtin_object("box"), false,
                                                 Eigen::Isometry3d::Identity(), &active);
  EXPECT_GT(active, 0);
  EXPECT_EQ(count, 0);
}

TEST(CollisionAllocation, FclAllocationsPerActivePairAreBounded) {
  if (!FROGGER_COUNTING_NEW) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " operator new is the sanitizer's";
  const RobotModelPtr hand = load_builtin_robot("allegro_rh");
  struct Case {
    const char* name;
    std::shared_ptr<const ObjectModel> object;
    double max_per_active_pair;
  };
  for (const Case& c : {Case{"analytic_sphere", load_builtin_object("analytic_sphere"), 8.0},
                        Case{"analytic_box", load_builtin_object("analytic_box"), 8.0},
                        Case{"mesh_box", load_builtin_object("box"), 8.0}}) {
    int active = 0;
    const long count =
        allocations_during_evaluate(hand, c.object, false, Eigen::Isometry3d::Identity(), &active);
    ASSERT_GT(active, 0) << c.name;
    const double per_pair = static_cast<double>(count) / active;
    EXPECT_LE(per_pair, c.max_per_active_pair) << c.name;
    std::printf("%s: %ld operator new calls in 18 evaluations, %d active pairs (%.1f per pair)\n",
                c.name, count, active, per_pair);
  }
}

}  // namespace
}  // namespace frogger
