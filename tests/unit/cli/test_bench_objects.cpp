#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench_objects.hpp"
#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/mesh_loading.hpp"

namespace frogger::bench {
namespace {

namespace fs = std::filesystem;

void write_mesh(const fs::path& path, const std::string& builtin) {
  fs::create_directories(path.parent_path());
  std::ofstream file(path);
  file << to_obj_text(builtin_object_mesh(builtin), "test mesh " + builtin);
}

class BenchObjectsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) /
            ("bench_objects_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(BenchObjectsTest, BuiltinListAcceptsNamesAndPrimitiveSpecsWithCommas) {
  const auto objects = load_bench_objects("builtin:analytic_sphere,box:0.1,0.05,0.02,sphere:0.03", 1.0);
  ASSERT_EQ(objects.size(), 3u);
  EXPECT_EQ(objects[0].name, "analytic_sphere");
  EXPECT_EQ(objects[1].name, "box:0.1,0.05,0.02");
  ASSERT_NE(objects[1].model->primitive(), nullptr);
  EXPECT_TRUE(objects[1].model->primitive()->size.isApprox(Eigen::Vector3d(0.1, 0.05, 0.02)));
  EXPECT_DOUBLE_EQ(objects[2].model->primitive()->radius, 0.03);
}

TEST_F(BenchObjectsTest, AllBuiltinsInOrder) {
  const auto objects = load_bench_objects("builtin", 1.0);
  ASSERT_EQ(objects.size(), builtin_object_names().size());
  for (std::size_t i = 0; i < objects.size(); ++i) EXPECT_EQ(objects[i].name, builtin_object_names()[i]);
}

TEST_F(BenchObjectsTest, YcbLayoutPrefersCleanMeshes) {
  write_mesh(root_ / "b_box" / "b_box.obj", "slab");          // raw only
  write_mesh(root_ / "a_sphere" / "a_sphere.obj", "slab");    // raw ...
  write_mesh(root_ / "a_sphere" / "a_sphere_clean.obj", "sphere");  // ... and clean: clean wins
  fs::create_directories(root_ / "a_sphere" / "collisions");
  fs::create_directories(root_ / "empty_dir");  // no mesh: ignored
  const auto objects = load_bench_objects(root_.string(), 1.0);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "a_sphere");
  EXPECT_THAT(objects[0].source, ::testing::EndsWith("a_sphere_clean.obj"));
  // The sphere mesh (radius 35 mm): the origin is 35 mm deep.
  EXPECT_NEAR(objects[0].model->signed_distance(Eigen::Vector3d::Zero()), -0.035, 1e-3);
  EXPECT_EQ(objects[1].name, "b_box");
}

TEST_F(BenchObjectsTest, FlatDirectoryOfMeshesAndScale) {
  write_mesh(root_ / "sphere.obj", "sphere");
  write_mesh(root_ / "box.obj", "box");
  { std::ofstream(root_ / "notes.txt") << "not a mesh"; }
  const auto objects = load_bench_objects(root_.string(), 2.0);
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "box");
  EXPECT_EQ(objects[1].name, "sphere");
  EXPECT_NEAR(objects[1].model->signed_distance(Eigen::Vector3d::Zero()), -0.070, 2e-3);
}

TEST_F(BenchObjectsTest, BadArgumentsNameTheOption) {
  EXPECT_THROW(load_bench_objects("", 1.0), InputError);
  EXPECT_THROW(load_bench_objects("builtin:", 1.0), InputError);
  EXPECT_THROW(load_bench_objects("builtin:not_an_object", 1.0), InputError);
  EXPECT_THROW(load_bench_objects((root_ / "missing").string(), 1.0), InputError);
  try {
    load_bench_objects(root_.string(), 1.0);  // empty directory
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("--objects"));
  }
}

}  // namespace
}  // namespace frogger::bench
