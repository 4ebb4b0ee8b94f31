// PLY and XYZ point-cloud files (client/lib point_cloud_file): values against what was written,
// every PLY encoding, errors naming the line or element, and --cloud / --viewpoint of the CLI.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "frogger/client/point_cloud_file.hpp"
#include "object_spec.hpp"

namespace frogger {
namespace {

template <typename T>
void append(std::string& out, T value, bool big_endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
  out.append(bytes, sizeof(T));
}

void expect_error(const std::string& bytes, const std::string& format, const std::string& needle) {
  try {
    parse_point_cloud(bytes, format, "test." + format);
    ADD_FAILURE() << "no error; expected '" << needle << "'";
  } catch (const PointCloudFileError& error) {
    EXPECT_NE(std::string(error.what()).find(needle), std::string::npos) << error.what();
  }
}

TEST(PointCloudFile, AsciiPlyWithNormals) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nproperty uchar red\n"
      "element face 0\nproperty list uchar int vertex_indices\nend_header\n"
      "0.1 0.2 0.3 0 0 1 255\n-1e-3 2.5 -0.25 1 0 0 7\n";
  const PointCloudData data = parse_point_cloud(ply, "ply", "a.ply", 2.0);
  ASSERT_EQ(data.points.size(), 6u);
  EXPECT_DOUBLE_EQ(data.points[0], 0.2);
  EXPECT_DOUBLE_EQ(data.points[5], -0.5);
  ASSERT_EQ(data.normals.size(), 6u);
  EXPECT_DOUBLE_EQ(data.normals[2], 1.0);  // normals are not scaled
  EXPECT_DOUBLE_EQ(data.normals[3], 1.0);
}

TEST(PointCloudFile, BinaryPlyBothEndiansWithFacesAfterTheVertices) {
  for (const bool big : {false, true}) {
    std::string ply = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                      " 1.0\nelement vertex 3\nproperty double x\nproperty float y\nproperty short z\n"
                      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 3; ++i) {
      append<double>(ply, 0.5 * i, big);
      append<float>(ply, -0.25f * static_cast<float>(i), big);
      append<std::int16_t>(ply, static_cast<std::int16_t>(10 * i), big);
    }
    append<std::uint8_t>(ply, 3, big);
    for (int i = 0; i < 3; ++i) append<std::int32_t>(ply, i, big);
    const PointCloudData data = parse_point_cloud(ply, "ply", "b.ply");
    ASSERT_EQ(data.points.size(), 9u) << big;
    EXPECT_DOUBLE_EQ(data.points[3], 0.5);
    EXPECT_DOUBLE_EQ(data.points[7], -0.5);
    EXPECT_DOUBLE_EQ(data.points[8], 20.0);
    EXPECT_TRUE(data.normals.empty());
    // Cut short: named.
    expect_error(ply.substr(0, ply.size() - 20), "ply", "ends early");
  }
}

TEST(PointCloudFile, XyzTextWithCommentsCommasAndNormals) {
  const PointCloudData plain = parse_point_cloud("# scan\n0 0 0\n\n1,2,3\r\n4\t5 6\n", "xyz", "c.xyz", 0.001);
  ASSERT_EQ(plain.points.size(), 9u);
  EXPECT_DOUBLE_EQ(plain.points[4], 0.002);
  EXPECT_TRUE(plain.normals.empty());
  const PointCloudData with_normals = parse_point_cloud("0 0 0 0 0 1\n1 1 1 1 0 0\n", "xyz", "d.xyz");
  EXPECT_EQ(with_normals.normals.size(), 6u);
}

TEST(PointCloudFile, BadFilesNameTheLineOrTheElement) {
  expect_error("0 0 0\n1 2\n", "xyz", "line 2: expected 3");
  expect_error("0 0 0\n1 2 3 0 0 1\n", "xyz", "line 2: 6 numbers where earlier lines had 3");
  expect_error("0 0 zero\n", "xyz", "line 1: 'zero' is not a number");
  expect_error("# nothing\n", "xyz", "no points");
  expect_error("solid x\n", "ply", "not a PLY file");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n", "ply",
               "lacks x, y or z");
  expect_error("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
               "end_header\n1 2 3\n",
               "ply", "item 1: the file ends early");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n",
               "ply", "no end_header");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "ply",
               "unknown property type 'quad'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 9999999999\nproperty float x\nend_header\n", "ply",
               "more than 4000000 points");
  expect_error("0 0 0\n", "obj", "unknown point-cloud format");
  try {
    parse_point_cloud("0 0 0\n1 1 1\n2 2 2\n", "xyz", "e.xyz", 1.0, 2);
    ADD_FAILURE();
  } catch (const PointCloudFileError& error) {
    EXPECT_NE(std::string(error.what()).find("more than 2 points"), std::string::npos);
  }
}

TEST(PointCloudFile, CloudSpecReconstructsAFileAndNamesBadViewpoints) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("frogger_cloud_" + std::to_string(::getpid()) + ".xyz");
  {
    std::ofstream out(path);
    const int n = 2000;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n;
      const double r = std::sqrt(1.0 - z * z);
      out << 30.0 * r * std::cos(golden * i) << " " << 30.0 * r * std::sin(golden * i) << " " << 30.0 * z << "\n";
    }
  }
  cli::CloudSpec spec;
  spec.path = path.string();
  spec.grid_resolution = 24;
  const auto model = cli::load_cloud_spec(spec, 0.001);  // the file is in mm
  EXPECT_TRUE(model->report().watertight);
  EXPECT_NEAR(model->bounding_box().upper.z(), 0.03, 2e-3);
  EXPECT_NE(cli::describe_reconstruction(*model).find(" of 2000 points used"), std::string::npos)
      << cli::describe_reconstruction(*model);
  EXPECT_THROW(cli::load_cloud_spec(spec, 1.0), InputError);  // 6 cm in "metres": 60 m is too large
  spec.viewpoints = {"0.1,0.2"};
  EXPECT_THROW(cli::parse_viewpoints(spec), InputError);
  spec.viewpoints = {"0.1,0.2,0.3"};
  EXPECT_EQ(cli::parse_viewpoints(spec).at(0).z(), 0.3);
  spec.path = (std::filesystem::temp_directory_path() / "frogger_no_such_cloud.ply").string();
  try {
    cli::load_cloud_spec(spec, 1.0);
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("--cloud"), std::string::npos);
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace frogger
