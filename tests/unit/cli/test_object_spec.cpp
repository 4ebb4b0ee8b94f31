#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/mesh_loading.hpp"
#include "object_spec.hpp"
#include "robot_spec.hpp"

namespace frogger::cli {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(PrimitiveSpec, ParsesEveryShapeWithItsDimensions) {
  const Primitive sphere = parse_primitive_spec("sphere:0.04", "--object");
  EXPECT_EQ(sphere.shape, PrimitiveShape::kSphere);
  EXPECT_DOUBLE_EQ(sphere.radius, 0.04);
  const Primitive box = parse_primitive_spec("box:0.06,0.04,0.1", "--object");
  EXPECT_EQ(box.shape, PrimitiveShape::kBox);
  EXPECT_TRUE(box.size.isApprox(Eigen::Vector3d(0.06, 0.04, 0.1)));
  const Primitive cylinder = parse_primitive_spec("cylinder:0.03,0.1", "--object");
  EXPECT_EQ(cylinder.shape, PrimitiveShape::kCylinder);
  EXPECT_DOUBLE_EQ(cylinder.radius, 0.03);
  EXPECT_DOUBLE_EQ(cylinder.length, 0.1);
  const Primitive capsule = parse_primitive_spec("capsule:0.02,0.05", "--object");
  EXPECT_EQ(capsule.shape, PrimitiveShape::kCapsule);
  EXPECT_DOUBLE_EQ(capsule.length, 0.05);
  const Primitive ellipsoid = parse_primitive_spec("ellipsoid:0.05,0.03,0.02", "--object");
  EXPECT_EQ(ellipsoid.shape, PrimitiveShape::kEllipsoid);
  EXPECT_TRUE(ellipsoid.semi_axes.isApprox(Eigen::Vector3d(0.05, 0.03, 0.02)));
}

TEST(PrimitiveSpec, RejectsMalformedSpecsNamingTheOption) {
  for (const std::string spec : {"sphere:", "sphere:-0.1", "sphere:0", "sphere:abc", "sphere:0.1x",
                                 "box:0.1,0.2", "box:0.1,0.2,0.3,0.4", "cylinder:0.1,", "sphere:nan",
                                 "sphere:inf", "torus:0.1"}) {
    SCOPED_TRACE(spec);
    EXPECT_THAT(error_of([&] { parse_primitive_spec(spec, "--object"); }), HasSubstr("--object"));
  }
  EXPECT_FALSE(looks_like_primitive_spec("torus:0.1"));
  EXPECT_FALSE(looks_like_primitive_spec("sphere"));
  EXPECT_TRUE(looks_like_primitive_spec("sphere:x"));
}

TEST(ObjectSpec, LoadsPrimitivesScaledAndAnalytic) {
  const auto object = load_object_spec("sphere:0.04", 0.5, "--object");
  ASSERT_NE(object->primitive(), nullptr);
  EXPECT_DOUBLE_EQ(object->primitive()->radius, 0.02);
  // Exact SDF of the analytic sphere.
  EXPECT_NEAR(object->signed_distance(Eigen::Vector3d(0.05, 0.0, 0.0)), 0.03, 1e-12);
}

TEST(ObjectSpec, LoadsBuiltinObjectsByName) {
  const auto analytic = load_object_spec("analytic_box", 1.0, "--object");
  ASSERT_NE(analytic->primitive(), nullptr);
  const auto mesh = load_object_spec("box", 1.0, "--object");
  EXPECT_EQ(mesh->primitive(), nullptr);
  // A scaled builtin mesh: half the box (60 x 50 x 90 mm) has its faces at half the distance.
  const auto half = load_object_spec("box", 0.5, "--object");
  EXPECT_NEAR(half->signed_distance(Eigen::Vector3d(0.1, 0.0, 0.0)), 0.1 - 0.015, 1e-6);
  EXPECT_THAT(error_of([] { load_object_spec("analytic_box", 2.0, "--object"); }), HasSubstr("--scale"));
}

TEST(ObjectSpec, LoadsMeshFiles) {
  const std::filesystem::path path = std::filesystem::path(::testing::TempDir()) / "cli_object_spec_box.obj";
  {
    std::ofstream file(path);
    file << to_obj_text(builtin_object_mesh("box"), "test box");
  }
  const auto object = load_object_spec(path.string(), 1.0, "--object");
  EXPECT_NEAR(object->signed_distance(Eigen::Vector3d(0.1, 0.0, 0.0)), 0.1 - 0.03, 1e-6);
  std::filesystem::remove(path);
}

TEST(ObjectSpec, UnknownNamesAndMissingFilesNameTheOptionAndTheChoices) {
  const std::string missing = error_of([] { load_object_spec("/nonexistent/thing.obj", 1.0, "--object"); });
  EXPECT_THAT(missing, HasSubstr("--object"));
  EXPECT_THAT(missing, HasSubstr("/nonexistent/thing.obj"));
  EXPECT_THAT(missing, HasSubstr("analytic_sphere"));  // lists the builtin names
  EXPECT_THAT(error_of([] { load_object_spec("", 1.0, "--object"); }), HasSubstr("--object"));
  EXPECT_THAT(error_of([] { load_object_spec("sphere:0.1", 0.0, "--object"); }), HasSubstr("--scale"));
}

TEST(RobotSpec, LoadsBuiltinsAndHandSpecPathsAndNamesTheOption) {
  const RobotModelPtr by_name = load_robot_spec("allegro_rh", "--robot");
  EXPECT_EQ(by_name->nq(), 22);
  const std::string spec_path = std::string(FROGGER_ASSETS_DIR) + "/robots/allegro_rh/allegro_rh.hand.json";
  const RobotModelPtr by_path = load_robot_spec(spec_path, "--robot");
  EXPECT_EQ(by_path->coordinate_names(), by_name->coordinate_names());
  EXPECT_THAT(error_of([] { load_robot_spec("no_such_robot", "--robot"); }), HasSubstr("--robot"));
  EXPECT_THAT(error_of([] { load_robot_spec("no_such_robot", "--robot"); }), HasSubstr("allegro_rh"));
}

}  // namespace
}  // namespace frogger::cli
