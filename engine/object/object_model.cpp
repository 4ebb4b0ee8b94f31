#include "object/object_model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "common/error.hpp"
#include "object/mesh_cleaning.hpp"
#include "object/point_cloud_reconstruction.hpp"
#include "object/primitive_mesh.hpp"

namespace frogger {
namespace {

// Edge length of the display/collision tessellation of primitives.
constexpr double kPrimitiveMeshEdge = 0.002;

std::string describe(const Primitive& p) {
  std::ostringstream out;
  out << "primitive " << to_string(p.shape) << " (";
  switch (p.shape) {
    case PrimitiveShape::kSphere: out << "radius " << p.radius; break;
    case PrimitiveShape::kBox: out << "size " << p.size.transpose(); break;
    case PrimitiveShape::kCylinder:
    case PrimitiveShape::kCapsule: out << "radius " << p.radius << ", length " << p.length; break;
    case PrimitiveShape::kEllipsoid: out << "semi-axes " << p.semi_axes.transpose(); break;
  }
  out << " m)";
  return out.str();
}

}  // namespace

std::shared_ptr<const ObjectModel> ObjectModel::from_file(const std::filesystem::path& path,
                                                          const MeshLoadOptions& options) {
  return build_from_soup(read_mesh_file(path, options), "mesh file '" + path.string() + "'",
                         options);
}

std::shared_ptr<const ObjectModel> ObjectModel::from_bytes(std::string_view bytes,
                                                           std::string_view format_hint,
                                                           const MeshLoadOptions& options) {
  return build_from_soup(read_mesh_bytes(bytes, format_hint, options),
                         "mesh bytes (" + normalize_format_hint(format_hint) + ")", options);
}

std::shared_ptr<const ObjectModel> ObjectModel::from_mesh(TriangleMesh mesh, std::string name,
                                                          const MeshLoadOptions& options) {
  validate(options);
  require(mesh.faces.size() <= options.max_triangles,
          name + ": has " + std::to_string(mesh.faces.size()) +
              " triangles, more than max_triangles = " + std::to_string(options.max_triangles));
  for (Eigen::Vector3d& v : mesh.vertices) v *= options.scale;
  return build_from_soup(std::move(mesh), std::move(name), options);
}

std::shared_ptr<ObjectModel> ObjectModel::build_from_soup(TriangleMesh mesh,
                                                                std::string name,
                                                                const MeshLoadOptions& options) {
  std::shared_ptr<ObjectModel> model(new ObjectModel());
  model->name_ = std::move(name);
  clean_mesh(mesh, model->name_, model->report_);
  model->aabb_ = compute_axis_aligned_box(mesh);
  model->obb_ = compute_oriented_box(mesh);
  require(compute_mass_properties(mesh, options.density).volume > 0.0 || !model->report_.watertight,
          model->name_ + ": the closed mesh encloses no volume (flat or zero-area mesh)");
  model->field_ = std::make_unique<const MeshDistanceField>(std::move(mesh), model->report_.watertight);
  model->mean_edge_length_ = model->field_->mean_edge_length();
  // An open surface or a triangle soup: the divergence theorem only where it is trustworthy,
  // else the solid the distance field encloses (never a non-physical inertia).
  const MeshDistanceField& field = *model->field_;
  std::string warning;
  model->mass_ = robust_mass_properties(
      field.mesh(), model->report_.watertight, options.density,
      [&field](const Eigen::Vector3d& p) { return field.signed_distance(p) < 0.0; }, model->aabb_, model->obb_,
      model->name_, warning);
  if (!warning.empty()) model->report_.warnings.push_back(warning);
  return model;
}

std::shared_ptr<const ObjectModel> ObjectModel::from_point_cloud(const PointCloud& cloud,
                                                                 const PointCloudOptions& options,
                                                                 double density, std::string name) {
  if (name.empty()) name = "point cloud (" + std::to_string(cloud.points.size()) + " points)";
  require(std::isfinite(density) && density > 0.0,
          name + ": density must be positive and finite, got " + std::to_string(density));
  PointCloudReport cloud_report;
  std::vector<std::string> warnings;
  TriangleMesh mesh = reconstruct_point_cloud(cloud, options, name, cloud_report, warnings);
  MeshLoadOptions mesh_options;
  mesh_options.density = density;
  // The mesh limit holds for reconstructions too: a cloud whose surface changes sign almost
  // everywhere (noise filling a volume) would otherwise give tens of millions of triangles.
  require(mesh.faces.size() <= mesh_options.max_triangles,
          name + ": the reconstructed surface has " + std::to_string(mesh.faces.size()) +
              " triangles, more than max_triangles = " + std::to_string(mesh_options.max_triangles) +
              " (a cloud that fills a volume rather than sampling a surface, or lower grid_resolution)");
  std::shared_ptr<ObjectModel> model = build_from_soup(std::move(mesh), name, mesh_options);
  // Distance of the reconstruction to the points it was built from (an even stride of at most
  // 20,000 of the input points; outliers included, so a large p95 can mean kept outliers).
  const std::size_t n = cloud.points.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 20000);
  std::vector<double> distances;
  distances.reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride) {
    distances.push_back(std::abs(model->signed_distance(cloud.points[i])));
  }
  auto quantile = [&distances](double q) {
    const auto at = static_cast<std::ptrdiff_t>(q * static_cast<double>(distances.size() - 1));
    std::nth_element(distances.begin(), distances.begin() + at, distances.end());
    return distances[static_cast<std::size_t>(at)];
  };
  cloud_report.distance_median = quantile(0.5);
  cloud_report.distance_p95 = quantile(0.95);
  if (cloud_report.distance_p95 > 3.0 * cloud_report.grid_cell + 3.0 * cloud_report.point_spacing) {
    std::ostringstream out;
    out << name << ": the surface lies far from some points (95th percentile " << cloud_report.distance_p95 * 1e3
        << " mm): noisy points, outliers or inconsistent normals";
    warnings.push_back(out.str());
  }
  for (std::string& w : warnings) model->report_.warnings.push_back(std::move(w));
  model->point_cloud_report_ = cloud_report;
  return model;
}

std::shared_ptr<const ObjectModel> ObjectModel::from_primitive(const Primitive& primitive,
                                                               double density) {
  require(std::isfinite(density) && density > 0.0,
          "from_primitive: density must be positive and finite, got " + std::to_string(density));
  // Re-validate: the fields are public and may have been edited after construction.
  Primitive checked = primitive;
  switch (primitive.shape) {
    case PrimitiveShape::kSphere: checked = Primitive::sphere(primitive.radius); break;
    case PrimitiveShape::kBox: checked = Primitive::box(primitive.size); break;
    case PrimitiveShape::kCylinder: checked = Primitive::cylinder(primitive.radius, primitive.length); break;
    case PrimitiveShape::kCapsule: checked = Primitive::capsule(primitive.radius, primitive.length); break;
    case PrimitiveShape::kEllipsoid: checked = Primitive::ellipsoid(primitive.semi_axes); break;
  }
  std::shared_ptr<ObjectModel> model(new ObjectModel());
  model->name_ = describe(checked);
  model->primitive_ = checked;
  // Tessellate at most ~20k triangles even for large primitives.
  const double extent = primitive_half_extents(checked).maxCoeff();
  model->primitive_mesh_ = tessellate(checked, std::max(kPrimitiveMeshEdge, extent / 40.0));
  const TriangleMesh& mesh = model->primitive_mesh_;
  double total_edge = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) total_edge += (mesh.vertices[f[(k + 1) % 3]] - mesh.vertices[f[k]]).norm();
  }
  model->mean_edge_length_ = total_edge / (3.0 * static_cast<double>(mesh.faces.size()));
  const Eigen::Vector3d half = primitive_half_extents(checked);
  model->aabb_ = {-half, half};
  model->obb_ = {Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(), half};
  // Axes by decreasing extent, as for meshes.
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return half[a] > half[b]; });
  for (int i = 0; i < 3; ++i) {
    model->obb_.axes.col(i) = Eigen::Vector3d::Unit(order[i]);
    model->obb_.half_extents[i] = half[order[i]];
  }
  if (model->obb_.axes.determinant() < 0.0) model->obb_.axes.col(2) *= -1.0;
  model->mass_.volume = primitive_volume(checked);
  model->mass_.density = density;
  model->mass_.mass = density * model->mass_.volume;
  model->mass_.inertia = primitive_inertia(checked, density);
  model->report_.watertight = true;
  model->report_.vertex_count = mesh.vertices.size();
  model->report_.triangle_count = mesh.faces.size();
  model->report_.input_vertex_count = mesh.vertices.size();
  model->report_.input_triangle_count = mesh.faces.size();
  return model;
}

double ObjectModel::signed_distance(const Eigen::Vector3d& p_OQ) const {
  if (field_) return field_->signed_distance(p_OQ);
  return primitive_signed_distance(*primitive_, p_OQ);
}

void ObjectModel::query(const Eigen::Vector3d& p_OQ, const SdfQueryOptions& options,
                        SdfResult& result) const {
  if (field_) {
    field_->query(p_OQ, options, result);
    return;
  }
  query_primitive(*primitive_, p_OQ, options.hessian, result);
  result.triangle = -1;
}

std::size_t ObjectModel::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + name_.capacity();
  bytes += primitive_mesh_.vertices.capacity() * sizeof(Eigen::Vector3d) +
           primitive_mesh_.faces.capacity() * sizeof(Eigen::Vector3i);
  if (field_) bytes += field_->memory_bytes();
  for (const std::string& w : report_.warnings) bytes += sizeof(std::string) + w.capacity();
  return bytes;
}

}  // namespace frogger
