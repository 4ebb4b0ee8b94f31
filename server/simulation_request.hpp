#pragma once
// What Evaluate's physics check needs besides the grasp (EvaluateRequest.simulation): the
// validated options, and which object it is, for the cache of its simulator geometry.

#include <memory>
#include <string>
#include <vector>

#include "frogger/v1/frogger.pb.h"
#include "object/primitive_mesh.hpp"

namespace frogger::server {

struct SimulationRequest {
  frogger::v1::SimulationOptions options;  ///< checked by GraspSimulator::check_options()
  std::string object_id;                   ///< the registry id: key of the geometry cache
  /// The object's convex pieces (registered with the mesh, or a non-convex built-in's); empty:
  /// the object collides as its primitive or its convex hull.
  /// Shared with the registry's entry: no copy per request. Never null.
  std::shared_ptr<const std::vector<ConvexPiece>> object_pieces;
};

}  // namespace frogger::server
