#include "collision/object_geometry.hpp"

#include <algorithm>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include "common/error.hpp"

namespace frogger {

std::shared_ptr<fcl::CollisionGeometryd> make_object_geometry(const ObjectModel& object) {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  if (const Primitive* primitive = object.primitive()) {
    switch (primitive->shape) {
      case PrimitiveShape::kSphere:
        geometry = std::make_shared<fcl::Sphered>(primitive->radius);
        break;
      case PrimitiveShape::kBox:
        geometry = std::make_shared<fcl::Boxd>(primitive->size);
        break;
      case PrimitiveShape::kCylinder:
        geometry = std::make_shared<fcl::Cylinderd>(primitive->radius, primitive->length);
        break;
      case PrimitiveShape::kCapsule:
        // FCL's lz is the segment length between the hemisphere centres, like ours.
        geometry = std::make_shared<fcl::Capsuled>(primitive->radius, primitive->length);
        break;
      case PrimitiveShape::kEllipsoid:
        geometry = std::make_shared<fcl::Ellipsoidd>(primitive->semi_axes);
        break;
    }
  } else {
    const TriangleMesh& mesh = object.mesh();
    require(!mesh.faces.empty(), "object '" + object.name() + "': mesh has no triangles");
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(mesh.faces.size());
    for (const Eigen::Vector3i& f : mesh.faces) {
      triangles.emplace_back(static_cast<std::size_t>(f[0]), static_cast<std::size_t>(f[1]),
                             static_cast<std::size_t>(f[2]));
    }
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
    bvh->addSubModel(mesh.vertices, triangles);
    bvh->endModel();
    geometry = bvh;
  }
  require(geometry != nullptr, "object '" + object.name() + "': unsupported primitive");
  geometry->computeLocalAABB();
  return geometry;
}

std::size_t object_geometry_bytes(const fcl::CollisionGeometryd& geometry) {
  using Bvh = fcl::BVHModel<fcl::OBBRSSd>;
  const auto* bvh = dynamic_cast<const Bvh*>(&geometry);
  if (bvh == nullptr) return 256;  // an FCL primitive: the shape object, its AABB and vtable
  const auto tris = static_cast<std::size_t>(std::max(bvh->num_tris, 0));
  const auto verts = static_cast<std::size_t>(std::max(bvh->num_vertices, 0));
  const auto bvs = static_cast<std::size_t>(std::max(bvh->getNumBVs(), 0));
  // primitive_indices has one entry per triangle; BV splitter and fitter are small objects.
  return sizeof(Bvh) + verts * sizeof(fcl::Vector3d) + tris * (sizeof(fcl::Triangle) + sizeof(unsigned int)) +
         bvs * sizeof(fcl::BVNode<fcl::OBBRSSd>) + 512;
}

}  // namespace frogger
