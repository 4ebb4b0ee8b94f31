#pragma once
// distance_proven_at_least: a cheap proof that a mesh object's signed distance at a point is at
// least some bound, without finding the closest point. The sphere-cover query (collision) asks
// "is s(c) − r at least the cutoff?" for many sphere centres c, and most answers are yes: the
// full closest-point search then walks every BVH box nearer than the true distance, while this
// test stops at the first triangle nearer than the bound and otherwise visits only the boxes
// nearer than the bound.
//
// It answers true only when the point is outside by the object's SignGrid (so its signed
// distance is +the unsigned distance, the sign MeshDistanceField itself would use there) and no
// triangle is within `bound` (every triangle's squared distance, computed with the same
// closest-point kernel the field uses, is at least bound²). So whenever it answers true,
// MeshDistanceField::query at p gives a distance d with d >= bound up to the rounding of one
// square root. Primitives, watertight meshes (no grid) and undecided grid cells answer false:
// the caller runs its full query. Thread-safe, no allocation.

#include <Eigen/Core>

#include "object/object_model.hpp"

namespace frogger {

bool distance_proven_at_least(const ObjectModel& object, const Eigen::Vector3d& p_O, double bound);

}  // namespace frogger
