#pragma once
// Turns a raw triangle soup into the mesh the distance field is built on: joins duplicate
// vertices, drops degenerate triangles and unused vertices, checks watertightness and orients
// the faces outward.

#include <string>

#include "object/mesh_report.hpp"
#include "object/triangle_mesh.hpp"

namespace frogger {

/// Cleans `mesh` in place and fills the counts and watertightness of `report` (warnings are
/// appended). `source` names the mesh in error messages. Throws InputError for non-finite
/// vertices, out-of-range indices or a mesh with no triangle of positive area.
void clean_mesh(TriangleMesh& mesh, const std::string& source, MeshReport& report);

/// Signed volume enclosed by the faces [m^3] (positive for outward orientation of a closed
/// mesh; only indicative when the mesh has holes).
double signed_volume(const TriangleMesh& mesh);

}  // namespace frogger
