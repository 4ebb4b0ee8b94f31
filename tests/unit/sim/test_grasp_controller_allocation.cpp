// The grasp controller's control step allocates nothing of its own: every buffer of the
// controller and of GraspForceQp is sized once (and error messages are built only on failure).
// The one allocation left is DenseActiveSetQp's (engine/metrics): its objective value
// `x.dot(Q * x)` evaluates Q x into a temporary, once per solve, and the two-pass QP solves at
// most twice. Counted with replaced malloc/calloc/realloc (this test binary only).

#include <atomic>
#include <cstddef>

#include <gtest/gtest.h>

#include "object/object_model.hpp"
#include "robot/builtin_robots.hpp"
#include "sim/grasp_controller.hpp"
#include "sim/object_collision.hpp"
#include "sim/sim_scene.hpp"

#include "documented_skip.hpp"
#include "sphere_off_hand_spec.hpp"

// AddressSanitizer owns malloc: a replacement that forwards to glibc would hand ASan memory it
// did not allocate. Counting is off there and the test skips with the documented marker.
#if defined(__SANITIZE_ADDRESS__)
#define FROGGER_COUNTING_MALLOC 0
#else
#define FROGGER_COUNTING_MALLOC 1
#endif

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

#if FROGGER_COUNTING_MALLOC
// Every heap allocation of the process goes through malloc, calloc or realloc (operator new,
// Eigen and MuJoCo included): these replace glibc's for this test binary and count.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
}

extern "C" void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
#endif

namespace frogger {
namespace {

TEST(GraspControllerAllocation, ControlStepAllocatesOnlyTheQpObjectiveTemporary) {
  if (!FROGGER_COUNTING_MALLOC) GTEST_SKIP() << FROGGER_SKIP_SANITIZER << " allocation counting is off under AddressSanitizer";
  const SimScene scene(test::sphere_off_hand_spec());
  MjDataPtr data = scene.make_data();
  GraspController controller(scene);
  const Eigen::Vector3d g(0.0, 0.0, -9.81);
  for (int k = 0; k < 3; ++k) {  // warm up (MuJoCo's and Eigen's first-use work)
    mj_step1(&scene.model(), data.get());
    controller.control(*data, g, true, 1.0);
    mj_step2(&scene.model(), data.get());
  }
  mj_step1(&scene.model(), data.get());
  const long before = g_allocations.load();
  controller.control(*data, g, true, 1.0);
  const long allocations = g_allocations.load() - before;
  EXPECT_LE(allocations, 2);
  EXPECT_EQ(controller.last_qp().status, QpStatus::kOptimal);
  EXPECT_GE(controller.last_qp().f[2], controller.min_normal_force() - 1e-9);  // f_n ≥ f_min
}

}  // namespace
}  // namespace frogger
