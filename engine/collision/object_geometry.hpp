#pragma once
// The object's FCL geometry, built once per scene and shared read-only.

#include <cstddef>
#include <memory>

#include <fcl/geometry/collision_geometry.h>

#include "object/object_model.hpp"

namespace frogger {

/// In the object frame O: the native FCL shape of an analytic primitive (Sphere, Box, Cylinder,
/// Capsule, Ellipsoid), otherwise a BVHModel<OBBRSS> of ObjectModel::mesh() (OBBRSS: FCL's
/// BVH that supports distance queries against convex shapes). Local AABB computed.
std::shared_ptr<fcl::CollisionGeometryd> make_object_geometry(const ObjectModel& object);

/// Resident bytes of a geometry made by make_object_geometry: for a BVHModel<OBBRSS> its
/// vertex, triangle, primitive-index and BV-node arrays (FCL allocates them to the exact counts
/// in endModel) plus the model object; for a primitive the shape object.
std::size_t object_geometry_bytes(const fcl::CollisionGeometryd& geometry);

}  // namespace frogger
