#pragma once
// Self-collision pairs that can never come close: a proof, per robot and cutoff, that two
// links stay at least `cutoff` apart for every configuration inside the joint limits, so their
// collision row is the constant activation_distance − d_min with a zero gradient everywhere
// and the solver need not carry it (CollisionScene::solver_pairs()).
//
// The proof (branch and bound over the joint box):
//  * Each link's geometry is covered by solid balls in its link frame: a sphere shape by
//    itself; any other shape by the bounding spheres of the cells of its local box (box, the
//    cylinder's and capsule's box, the convex hull's vertex box), split into cells of at most
//    kCellSize per axis. Every point of the shape lies in one of its balls.
//  * For a box B of joint intervals, each ball is carried from its link to the pair's lowest
//    common ancestor link C joint by joint: a revolute joint with interval [lo, hi] moves the
//    ball's centre on an arc about the axis, which lies in the ball on the arc's chord as
//    diameter (span ≤ π: every point of the minor arc sees the chord at an angle ≥ 90°) or in
//    the ball of the full circle (span > π); a prismatic joint on a segment, in the ball on it
//    as diameter. The carried ball grows by that ball's radius (rotations and translations keep
//    distances), so it contains the link's geometry for every q in B.
//  * lower_bound(B) = min over the two links' carried balls of ‖c_a − c_b‖ − r_a − r_b ≤ the
//    links' distance at every q in B (a shape pair whose single enclosing balls are already far
//    enough needs none of its cell balls). B is proven when lower_bound(B) ≥ cutoff + kProofMargin;
//    otherwise it is split in two across the joint whose interval width times lever arm is
//    largest, depth first, until every leaf is proven (the pair is far) or the box budget is
//    spent (the pair is kept: unproven is never dropped).
//  * Quick rejection: if the balls at one sampled configuration already come within the cutoff,
//    no subdivision can prove the pair; deterministic samples (the box centre and a fixed
//    sequence) reject most close pairs at once.
// Couplings (mimic joints) are ignored: each coordinate ranges over its own limits, a superset
// of the feasible set. The floating base moves both links alike and does not enter.
// Deterministic and independent of any scene. Cost (CollisionScene runs it once per scene, with
// cutoff = activation_distance): allegro_rh 119 pairs, 19 proven, ~8 ms; fr3_allegro_rh 270
// pairs, 33 proven, ~50–100 ms (wall, loaded 2-core machine).

#include <utility>
#include <vector>

#include "robot/robot_model.hpp"

namespace frogger {

struct SelfPairReachSettings {
  /// Proven pairs stay at least this far apart (m).
  double cutoff = 0.03;
  /// Boxes examined per pair before giving up (the pair is then kept). 100 proves 19 of the 21
  /// pairs of allegro_rh that 1000 proves, at a sixth of the cost (~5–10 ms per robot).
  int max_boxes_per_pair = 100;
  /// Sampled configurations of the quick rejection.
  int num_samples = 64;
  /// Pairs moved by more joints than this get the quick tests and the whole-range box only, no
  /// subdivision: on fr3_allegro_rh (arm to finger chains of up to 11 joints) 6 proves the same
  /// 33 pairs as no limit at half the cost; on allegro_rh the same 19.
  int max_subdivided_joints = 6;
};

/// The same answer for every pair of robot.collision_pairs(), in order: true when the pair is
/// proven to stay at least settings.cutoff apart over the joint limits. Throws InputError for a
/// non-finite or negative cutoff or a non-positive budget.
std::vector<bool> self_pairs_never_within(const RobotModel& robot, const SelfPairReachSettings& settings);

/// One link pair (a ≠ b, both with geometry): the same proof. For tests and diagnostics.
bool link_pair_never_within(const RobotModel& robot, int link_a, int link_b,
                            const SelfPairReachSettings& settings);

}  // namespace frogger
