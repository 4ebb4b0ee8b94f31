// libFuzzer harness: every mesh that enters the process from a request.
//   1. read_mesh_bytes (RegisterObject's mesh and convex pieces, the CLI's files),
//   2. ObjectModel::from_mesh on what loaded (the object build: cleaning, BVH, SDF, mass),
//   3. convex_hull_of_mesh (a robot link's <mesh>, RegisterRobot's uploaded files).
//
// Input: "<format>\n<file bytes>", the format an extension of 1 to 8 characters [a-z0-9]
// (e.g. "stl\nsolid ..."); anything else is rejected. Only public functions of
// object/mesh_loading.hpp, object/object_model.hpp and robot/convex_hull.hpp are called.
//
// An InputError is the expected answer to bad bytes. Any other exception, a crash, or a
// result that breaks its invariants (checked below) is a finding, and so is opening a file:
// canary files are planted where external references (glTF uri, OBJ mtllib) can point and
// watched (file_canary.hpp). Run it in a throwaway working directory under /tmp, as
// deploy/fuzz.sh does: a loader that follows references reads the files they name.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "common/error.hpp"
#include "file_canary.hpp"
#include "fuzz_check.hpp"
#include "object/mesh_loading.hpp"
#include "object/object_model.hpp"
#include "robot/convex_hull.hpp"

namespace {

using frogger::InputError;

// Small enough that a fuzzer iteration stays fast; the cap itself is part of what is tested.
constexpr std::size_t kMaxTriangles = 20'000;

bool parse_format(std::string_view input, std::string& format, std::string_view& bytes) {
  const std::size_t newline = input.find('\n');
  if (newline == std::string_view::npos || newline == 0 || newline > 8) return false;
  for (std::size_t i = 0; i < newline; ++i) {
    const char c = input[i];
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) return false;
  }
  format.assign(input.substr(0, newline));
  bytes = input.substr(newline + 1);
  return true;
}

void check_soup(const frogger::TriangleMesh& mesh, const frogger::MeshLoadOptions& options) {
  FUZZ_CHECK(!mesh.vertices.empty() && !mesh.faces.empty(), "a loaded mesh has triangles");
  FUZZ_CHECK(mesh.faces.size() <= options.max_triangles, "max_triangles is enforced");
  const auto nv = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& f : mesh.faces) {
    FUZZ_CHECK((f.array() >= 0).all() && (f.array() < nv).all(),
               "every face index < vertex count");
  }
  for (const Eigen::Vector3d& v : mesh.vertices) FUZZ_CHECK(v.allFinite(), "vertices finite");
}

void check_object(const frogger::ObjectModel& model) {
  const frogger::TriangleMesh& mesh = model.mesh();
  FUZZ_CHECK(!mesh.faces.empty(), "a built object has triangles");
  const auto nv = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& f : mesh.faces) {
    FUZZ_CHECK((f.array() >= 0).all() && (f.array() < nv).all(), "cleaned face indices valid");
    FUZZ_CHECK(f[0] != f[1] && f[1] != f[2] && f[0] != f[2], "no degenerate index triple");
  }
  FUZZ_CHECK(model.report().vertex_count == mesh.vertices.size(), "report vertex count");
  FUZZ_CHECK(model.report().triangle_count == mesh.faces.size(), "report triangle count");

  const frogger::AxisAlignedBox& box = model.bounding_box();
  FUZZ_CHECK(box.lower.allFinite() && box.upper.allFinite(), "AABB finite");
  FUZZ_CHECK((box.lower.array() <= box.upper.array()).all(), "AABB lower <= upper");
  const double diagonal = (box.upper - box.lower).norm();
  FUZZ_CHECK(std::isfinite(diagonal), "AABB diagonal finite");
  const double slack = 1e-9 * (1.0 + diagonal);
  for (const Eigen::Vector3d& v : mesh.vertices) {
    FUZZ_CHECK(v.allFinite(), "cleaned vertices finite");
    FUZZ_CHECK((v.array() >= box.lower.array() - slack).all() &&
                   (v.array() <= box.upper.array() + slack).all(),
               "every vertex inside the AABB");
  }
  const frogger::OrientedBox& obb = model.oriented_box();
  FUZZ_CHECK(obb.center.allFinite() && obb.axes.allFinite() && obb.half_extents.allFinite(),
             "OBB finite");
  FUZZ_CHECK((obb.half_extents.array() >= 0.0).all(), "OBB half extents >= 0");
  FUZZ_CHECK((obb.axes.transpose() * obb.axes - Eigen::Matrix3d::Identity()).norm() < 1e-6,
             "OBB axes orthonormal");

  const frogger::MassProperties& mass = model.mass_properties();
  FUZZ_CHECK(std::isfinite(mass.volume), "volume finite");
  if (model.report().watertight) FUZZ_CHECK(mass.volume > 0.0, "a closed mesh has volume");
  FUZZ_CHECK(std::isfinite(model.mean_edge_length()) && model.mean_edge_length() > 0.0,
             "mean edge length finite and > 0");

  // The signed distance: 0 at a vertex, positive far outside, finite everywhere queried.
  const double at_vertex =
      model.signed_distance(mesh.vertices[static_cast<std::size_t>(mesh.faces[0][0])]);
  FUZZ_CHECK(std::abs(at_vertex) <= 1e-6 * (1.0 + diagonal), "distance 0 at a mesh vertex");
  const Eigen::Vector3d far = box.upper + Eigen::Vector3d::Constant(1.0 + diagonal);
  frogger::SdfQueryOptions options;
  frogger::SdfResult result;
  model.query(far, options, result);
  FUZZ_CHECK(std::isfinite(result.distance) && result.distance > 0.0,
             "a point far outside the AABB has a positive distance");
  FUZZ_CHECK(result.closest_point.allFinite() && result.gradient.allFinite(),
             "query outputs finite");
  model.query(0.5 * (box.lower + box.upper), options, result);
  FUZZ_CHECK(std::isfinite(result.distance), "distance at the AABB centre finite");
  FUZZ_CHECK(result.closest_point.allFinite(), "closest point to the AABB centre finite");
  FUZZ_CHECK(result.gradient.allFinite(), "gradient at the AABB centre finite");
  FUZZ_CHECK(result.hessian.allFinite(), "Hessian at the AABB centre finite");
}

void check_hull(const frogger::ConvexHull& hull) {
  FUZZ_CHECK(hull.vertices.size() >= 4 && hull.triangles.size() >= 4, "a hull is a solid");
  const auto nv = static_cast<int>(hull.vertices.size());
  double extent = 0.0;
  for (const Eigen::Vector3d& v : hull.vertices) {
    FUZZ_CHECK(v.allFinite(), "hull vertices finite");
    extent = std::max(extent, v.cwiseAbs().maxCoeff());
  }
  for (const Eigen::Vector3i& t : hull.triangles) {
    FUZZ_CHECK((t.array() >= 0).all() && (t.array() < nv).all(), "hull triangle indices valid");
  }
  // Convexity and orientation: every hull vertex lies behind every face's outward normal.
  if (hull.vertices.size() * hull.triangles.size() > 4'000'000) return;
  const double tolerance = 1e-7 * (1.0 + extent);
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<std::size_t>(t[2])] - a);
    const double length = n.norm();
    if (!(length > 0.0)) continue;  // a sliver face carries no orientation
    for (const Eigen::Vector3d& v : hull.vertices) {
      FUZZ_CHECK(n.dot(v - a) / length <= tolerance,
                 "hull vertex outside a face (hull not convex or face turned inward)");
    }
  }
}

frogger::fuzz::FileCanary& canary() {
  static frogger::fuzz::FileCanary instance;
  return instance;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  frogger::fuzz::plant_mesh_canaries(canary());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string format;
  std::string_view bytes;
  if (!parse_format(std::string_view(reinterpret_cast<const char*>(data), size), format, bytes)) {
    return -1;  // not an input of this harness: keep it out of the corpus
  }

  frogger::MeshLoadOptions options;
  options.max_triangles = kMaxTriangles;
  bool loaded = false;
  frogger::TriangleMesh mesh;
  try {
    mesh = frogger::read_mesh_bytes(bytes, format, options);
    loaded = true;
  } catch (const InputError&) {
  }
  if (loaded) {
    check_soup(mesh, options);
    try {
      const auto model = frogger::ObjectModel::from_mesh(std::move(mesh), "fuzz mesh", options);
      FUZZ_CHECK(model != nullptr, "from_mesh returns a model or throws");
      check_object(*model);
    } catch (const InputError&) {
    }
  }

  try {
    const frogger::ConvexHull hull =
        frogger::convex_hull_of_mesh(std::string(bytes), "link_mesh." + format, Eigen::Vector3d::Ones());
    check_hull(hull);
  } catch (const InputError&) {
  }
  canary().check();
  return 0;
}
