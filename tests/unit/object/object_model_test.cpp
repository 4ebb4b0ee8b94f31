// ObjectModel building: mass properties and bounding boxes vs analytic values, file formats,
// bad input, builtin objects, concurrent queries.

#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/scene.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <thread>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/mesh_loading.hpp"
#include "object/object_model.hpp"
#include "object/primitive_mesh.hpp"
#include "test_helpers.hpp"

namespace frogger {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Meshed vs analytic mass properties. The box mesh is exact (1e-9 relative); inscribed round
// meshes with 2 mm edges lose volume O((edge / radius)^2): 0.5 % relative allowed.
TEST(ObjectModel, MassPropertiesOfMeshedPrimitivesMatchAnalytic) {
  const double density = 150.0;
  struct Case {
    Primitive primitive;
    double tolerance;
  };
  for (const Case& c : {Case{Primitive::box(Vector3d(0.06, 0.05, 0.09)), 1e-9},
                        Case{Primitive::sphere(0.035), 5e-3},
                        Case{Primitive::cylinder(0.03, 0.1), 5e-3},
                        Case{Primitive::capsule(0.025, 0.06), 5e-3},
                        Case{Primitive::ellipsoid(Vector3d(0.045, 0.03, 0.025)), 5e-3}}) {
    const auto model = ObjectModel::from_mesh(tessellate(c.primitive, 0.002), "meshed");
    const MassProperties& mass = model->mass_properties();
    const double volume = primitive_volume(c.primitive);
    const Matrix3d inertia = primitive_inertia(c.primitive, density);
    EXPECT_NEAR(mass.volume, volume, c.tolerance * volume) << to_string(c.primitive.shape);
    EXPECT_NEAR(mass.mass, density * volume, c.tolerance * density * volume);
    EXPECT_LT(mass.center_of_mass.norm(), 1e-9) << to_string(c.primitive.shape);
    EXPECT_LE((mass.inertia - inertia).norm(), 2 * c.tolerance * inertia.norm())
        << to_string(c.primitive.shape) << "\n" << mass.inertia << "\nvs\n" << inertia;
    // The analytic model reports the formulas themselves.
    const auto analytic = ObjectModel::from_primitive(c.primitive, density);
    EXPECT_DOUBLE_EQ(analytic->mass_properties().volume, volume);
    EXPECT_EQ(analytic->mass_properties().inertia, inertia);
  }
}

TEST(ObjectModel, MassPropertiesFollowAnOffsetMesh) {
  TriangleMesh mesh = tessellate(Primitive::box(Vector3d(0.02, 0.04, 0.06)), 0.01);
  const Vector3d offset(0.1, -0.2, 0.3);
  for (Vector3d& v : mesh.vertices) v += offset;
  const auto model = ObjectModel::from_mesh(mesh, "offset box");
  EXPECT_LT((model->mass_properties().center_of_mass - offset).norm(), 1e-12);
  const Matrix3d expected = primitive_inertia(Primitive::box(Vector3d(0.02, 0.04, 0.06)), 150.0);
  EXPECT_LE((model->mass_properties().inertia - expected).norm(), 1e-9 * expected.norm());
}

TEST(ObjectModel, OrientedBoxOfARotatedBox) {
  const Vector3d size(0.03, 0.05, 0.11);
  TriangleMesh mesh = tessellate(Primitive::box(size), 0.005);
  const Matrix3d R_OB =
      Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Vector3d p_OB(0.01, -0.02, 0.05);
  for (Vector3d& v : mesh.vertices) v = p_OB + R_OB * v;
  const auto model = ObjectModel::from_mesh(mesh, "rotated box");
  const OrientedBox& box = model->oriented_box();
  EXPECT_LT((box.center - p_OB).norm(), 1e-9);
  EXPECT_NEAR(box.half_extents[0], 0.055, 1e-9);
  EXPECT_NEAR(box.half_extents[1], 0.025, 1e-9);
  EXPECT_NEAR(box.half_extents[2], 0.015, 1e-9);
  // Largest extent first: the box's z, y, x axes up to sign.
  EXPECT_NEAR(std::abs(box.axes.col(0).dot(R_OB.col(2))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(box.axes.col(1).dot(R_OB.col(1))), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(box.axes.col(2).dot(R_OB.col(0))), 1.0, 1e-9);
  EXPECT_NEAR(box.axes.determinant(), 1.0, 1e-9);
  // The axis-aligned box contains every vertex and touches the extremes.
  const AxisAlignedBox& aabb = model->bounding_box();
  for (const Vector3d& v : model->mesh().vertices) {
    EXPECT_TRUE((v.array() >= aabb.lower.array() - 1e-15).all() &&
                (v.array() <= aabb.upper.array() + 1e-15).all());
  }
}

TEST(ObjectModel, ReportCountsMergedAndDegenerate) {
  // A tetrahedron given as a triangle soup (12 corners) plus a collinear sliver.
  const std::vector<Vector3d> corners{{0, 0, 0}, {0.05, 0, 0}, {0, 0.05, 0}, {0, 0, 0.05}};
  const std::vector<Eigen::Vector3i> faces{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  TriangleMesh soup;
  for (const Eigen::Vector3i& f : faces) {
    const int base = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(corners[f[k]]);
    soup.faces.emplace_back(base, base + 1, base + 2);
  }
  const int base = static_cast<int>(soup.vertices.size());
  soup.vertices.insert(soup.vertices.end(), {{0, 0, 0}, {0.025, 0, 0}, {0.05, 0, 0}});
  soup.faces.emplace_back(base, base + 1, base + 2);
  const auto model = ObjectModel::from_mesh(soup, "soup");
  const MeshReport& report = model->report();
  EXPECT_EQ(report.input_vertex_count, 15u);
  EXPECT_EQ(report.input_triangle_count, 5u);
  EXPECT_EQ(report.degenerate_triangles_removed, 1u);
  EXPECT_EQ(report.duplicate_vertices_merged, 10u);  // 15 corners -> 5 distinct positions
  EXPECT_EQ(report.vertex_count, 4u);               // the sliver's midpoint is unused
  EXPECT_EQ(report.triangle_count, 4u);
  EXPECT_TRUE(report.watertight);
  EXPECT_NEAR(model->mass_properties().volume, 0.05 * 0.05 * 0.05 / 6.0, 1e-15);
  EXPECT_LT(model->signed_distance(Vector3d(0.01, 0.01, 0.01)), 0.0);
  EXPECT_GT(model->memory_bytes(), sizeof(ObjectModel));
}

TEST(ObjectModel, InwardOrientedMeshIsFlipped) {
  TriangleMesh mesh = tessellate(Primitive::sphere(0.03), 0.005);
  for (Eigen::Vector3i& f : mesh.faces) std::swap(f[1], f[2]);
  const auto model = ObjectModel::from_mesh(mesh, "inside-out sphere");
  EXPECT_TRUE(model->report().orientation_flipped);
  EXPECT_LT(model->signed_distance(Vector3d::Zero()), -0.029);
  EXPECT_GT(model->mass_properties().volume, 0.0);
}

std::string base64(const std::string& data) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < data.size(); i += 3) {
    std::uint32_t chunk = static_cast<std::uint8_t>(data[i]) << 16;
    if (i + 1 < data.size()) chunk |= static_cast<std::uint8_t>(data[i + 1]) << 8;
    if (i + 2 < data.size()) chunk |= static_cast<std::uint8_t>(data[i + 2]);
    out += kAlphabet[(chunk >> 18) & 63];
    out += kAlphabet[(chunk >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(chunk >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kAlphabet[chunk & 63] : '=';
  }
  return out;
}

// Every format from the same ellipsoid: SDF equal to 1e-6 m (files hold float32 coordinates).
TEST(ObjectModel, SameShapeFromEveryFormat) {
  const TriangleMesh mesh = tessellate(Primitive::ellipsoid(Vector3d(0.04, 0.03, 0.02)), 0.006);
  const std::string obj = to_obj_text(mesh, "ellipsoid");
  std::vector<std::pair<std::string, std::string>> files{{"obj", obj},
                                                         {"stl", test::to_ascii_stl(mesh)},
                                                         {"stl", test::to_binary_stl(mesh)},
                                                         {"ply", test::to_ascii_ply(mesh)},
                                                         {"off", test::to_off(mesh)}};
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFileFromMemory(obj.data(), obj.size(), 0, "obj");
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  for (const char* format : {"glb2", "gltf2", "plyb", "stlb"}) {
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene, format);
    ASSERT_NE(blob, nullptr) << format << ": " << exporter.GetErrorString();
    const std::string extension = std::string(format) == "glb2"    ? "glb"
                                  : std::string(format) == "gltf2" ? "gltf"
                                  : std::string(format) == "plyb"  ? "ply"
                                                                   : "stl";
    std::string bytes(static_cast<const char*>(blob->data), blob->size);
    if (extension == "gltf") {
      // Text glTF keeps its buffer in a second blob: embed it as a data URI so the bytes
      // stand alone, as they must when a client uploads them.
      ASSERT_NE(blob->next, nullptr);
      const std::string buffer(static_cast<const char*>(blob->next->data), blob->next->size);
      const std::string reference = "$blobfile.bin";
      const std::size_t at = bytes.find(reference);
      ASSERT_NE(at, std::string::npos);
      bytes.replace(at, reference.size(), "data:application/octet-stream;base64," + base64(buffer));
    }
    files.emplace_back(extension, bytes);
  }
  const auto reference = ObjectModel::from_mesh(mesh, "reference");
  std::mt19937_64 rng(1);
  std::vector<Vector3d> points;
  for (int i = 0; i < 100; ++i) points.push_back(test::random_point(rng, Vector3d(0.06, 0.05, 0.04)));
  for (const auto& [format, bytes] : files) {
    std::shared_ptr<const ObjectModel> model;
    ASSERT_NO_THROW(model = ObjectModel::from_bytes(bytes, format)) << format;
    EXPECT_TRUE(model->report().watertight) << format;
    EXPECT_EQ(model->report().triangle_count, mesh.faces.size()) << format;
    for (const Vector3d& q : points) {
      EXPECT_NEAR(model->signed_distance(q), reference->signed_distance(q), 1e-6) << format;
    }
  }
  // And through a file on disk, with a unit conversion (the file in millimetres).
  TriangleMesh millimetres = mesh;
  for (Vector3d& v : millimetres.vertices) v *= 1000.0;
  const auto path = std::filesystem::temp_directory_path() / "frogger_object_test_mm.obj";
  std::ofstream(path) << to_obj_text(millimetres, "millimetres");
  MeshLoadOptions options;
  options.scale = 0.001;
  const auto scaled = ObjectModel::from_file(path, options);
  std::filesystem::remove(path);
  for (const Vector3d& q : points) {
    EXPECT_NEAR(scaled->signed_distance(q), reference->signed_distance(q), 1e-6);
  }
}

void expect_input_error(const std::function<void()>& action, const std::string& fragment) {
  try {
    action();
    ADD_FAILURE() << "no InputError (expected one mentioning '" << fragment << "')";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(ObjectModel, BadInputGivesInputErrorWithTheReason) {
  const auto temp = std::filesystem::temp_directory_path();
  expect_input_error([&] { ObjectModel::from_file(temp / "frogger_no_such_file.obj"); },
                     "does not exist");
  const auto empty = temp / "frogger_empty_test.obj";
  std::ofstream(empty).close();
  expect_input_error([&] { ObjectModel::from_file(empty); }, "is empty");
  std::filesystem::remove(empty);
  expect_input_error([&] { ObjectModel::from_bytes("", "obj"); }, "is empty");
  expect_input_error([&] { ObjectModel::from_bytes("v 0 0 0\n", "xyzzy"); }, "unknown mesh format");
  expect_input_error([&] { ObjectModel::from_bytes("v 0 0 0\n", ""); }, "no format");
  expect_input_error([&] { ObjectModel::from_bytes("this is not a mesh", "stl"); }, "stl");
  expect_input_error([&] { ObjectModel::from_bytes("v 0 0 0\nv 1 0 0\n", "obj"); }, "");
  // Non-finite vertices, in a file and directly.
  expect_input_error(
      [&] { ObjectModel::from_bytes("v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", "obj"); },
      "NaN or infinite");
  TriangleMesh nan_mesh = tessellate(Primitive::box(Vector3d::Constant(0.05)), 0.05);
  nan_mesh.vertices[3].y() = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { ObjectModel::from_mesh(nan_mesh, "nan mesh"); }, "vertex 3");
  // Zero area: every triangle collinear; and a closed but flat mesh (two opposite faces).
  expect_input_error(
      [&] { ObjectModel::from_bytes("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 3 2 1\n", "obj"); },
      "no triangle of positive area");
  expect_input_error(
      [&] { ObjectModel::from_bytes("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n", "obj"); },
      "encloses no volume");
  // Too many triangles.
  MeshLoadOptions small;
  small.max_triangles = 100;
  const std::string sphere_obj = to_obj_text(tessellate(Primitive::sphere(0.03), 0.005), "");
  expect_input_error([&] { ObjectModel::from_bytes(sphere_obj, "obj", small); }, "max_triangles");
  expect_input_error([&] { ObjectModel::from_mesh(tessellate(Primitive::sphere(0.03), 0.005), "s", small); },
                     "max_triangles");
  // Options.
  MeshLoadOptions bad;
  bad.scale = 0.0;
  expect_input_error([&] { ObjectModel::from_bytes(sphere_obj, "obj", bad); }, "scale");
  bad.scale = std::numeric_limits<double>::quiet_NaN();
  expect_input_error([&] { ObjectModel::from_bytes(sphere_obj, "obj", bad); }, "scale");
  bad = {};
  bad.density = -1.0;
  expect_input_error([&] { ObjectModel::from_bytes(sphere_obj, "obj", bad); }, "density");
  // Primitives: invalid parameters, even when edited after construction.
  Primitive edited = Primitive::sphere(0.02);
  edited.radius = -0.01;
  expect_input_error([&] { ObjectModel::from_primitive(edited); }, "radius");
  expect_input_error([&] { ObjectModel::from_primitive(Primitive::sphere(0.02), 0.0); }, "density");
  expect_input_error([&] { load_builtin_object("no_such_object"); }, "valid:");
}

TEST(ObjectModel, BuiltinObjectsAreWatertightHandSizedAndMatchTheCommittedFiles) {
  const auto names = builtin_object_names();
  ASSERT_EQ(names.size(), builtin_objects().size());
  for (const BuiltinObjectInfo& info : builtin_objects()) {
    const auto model = load_builtin_object(info.name);
    const Vector3d size = model->bounding_box().upper - model->bounding_box().lower;
    EXPECT_GE(size.maxCoeff(), 0.04) << info.name;
    EXPECT_LE(size.maxCoeff(), 0.125) << info.name;
    EXPECT_GT(model->mass_properties().volume, 0.0) << info.name;
    EXPECT_TRUE(model->report().watertight) << info.name;
    if (info.analytic) {
      EXPECT_NE(model->primitive(), nullptr);
      continue;
    }
    EXPECT_GE(model->report().triangle_count, 1000u) << info.name;
    EXPECT_LE(model->report().triangle_count, 10000u) << info.name;
    EXPECT_TRUE(model->report().warnings.empty()) << info.name;
    const std::filesystem::path file =
        std::filesystem::path(FROGGER_ASSETS_DIR) / "objects" / (info.name + ".obj");
    ASSERT_TRUE(std::filesystem::exists(file)) << file << " (run frogger_generate_objects)";
    const auto from_file = ObjectModel::from_file(file);
    EXPECT_EQ(from_file->report().triangle_count, model->report().triangle_count) << info.name;
    std::mt19937_64 rng(2);
    for (int i = 0; i < 50; ++i) {
      const Vector3d q = test::random_point(rng, Vector3d::Constant(0.08));
      EXPECT_NEAR(from_file->signed_distance(q), model->signed_distance(q), 1e-7) << info.name;
    }
  }
  // The cup is open at the top: a point in its cavity is outside, one in its wall inside.
  const auto cup = load_builtin_object("cup");
  EXPECT_GT(cup->signed_distance(Vector3d(0, 0, 0.05)), 0.03);
  EXPECT_LT(cup->signed_distance(Vector3d(0.038, 0, 0.05)), 0.0);
}

TEST(ObjectModel, ConcurrentQueriesMatchSerialOnes) {
  const auto model = load_builtin_object("cup");
  std::mt19937_64 rng(3);
  std::vector<Vector3d> points;
  for (int i = 0; i < 2000; ++i) points.push_back(test::random_point(rng, Vector3d::Constant(0.08)));
  std::vector<SdfResult> serial(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) model->query(points[i], {}, serial[i]);
  std::vector<std::vector<SdfResult>> parallel(4, std::vector<SdfResult>(points.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = 0; i < points.size(); ++i) model->query(points[i], {}, parallel[t][i]);
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      EXPECT_EQ(parallel[t][i].distance, serial[i].distance);
      EXPECT_EQ(parallel[t][i].hessian, serial[i].hessian);
    }
  }
}

}  // namespace
}  // namespace frogger
