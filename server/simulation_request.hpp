#pragma once
// What Evaluate's physics check needs besides the grasp (EvaluateRequest.simulation): the
// validated options, and which object it is, for the cache of its simulator geometry.

#include <cstdint>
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

/// What Render draws besides the grasp (RenderRequest's size options, validated). A render job
/// also carries a SimulationRequest (default options) for the object's simulator geometry.
struct PictureRequest {
  int view_width = 480;  ///< pixels per view, in [16, 1024]
  int view_height = 360;
  int columns = 2;        ///< views per row, in [1, 4]
  bool squeezed = false;  ///< after the simulated squeeze and settle
};

/// A rendered picture: PNG bytes and the whole image's size.
struct Picture {
  std::string png;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

}  // namespace frogger::server
