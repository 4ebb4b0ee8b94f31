// Sign on the raw YCB scans (not watertight) from ../shared/ycb, compared with the watertight
// reconstructions (_clean) where present. Skipped when ../shared is absent.

#include <gtest/gtest.h>

#include "documented_skip.hpp"

#include <filesystem>
#include <random>

#include "object/object_model.hpp"

namespace frogger {
namespace {

namespace fs = std::filesystem;

fs::path ycb_dir() { return fs::path(FROGGER_SHARED_DIR) / "ycb"; }

TEST(YcbSign, RawScansAgreeWithCleanMeshesAwayFromTheSurface) {
  if (!fs::is_directory(ycb_dir())) GTEST_SKIP() << FROGGER_SKIP_SHARED_ABSENT << " no " << ycb_dir();
  int objects = 0;
  for (const auto& entry : fs::directory_iterator(ycb_dir())) {
    const std::string name = entry.path().filename().string();
    const fs::path raw_path = entry.path() / (name + ".obj");
    const fs::path clean_path = entry.path() / (name + "_clean.obj");
    if (!fs::exists(raw_path)) continue;
    const auto raw = ObjectModel::from_file(raw_path);
    ++objects;
    // Far outside: beyond the bounding box.
    const AxisAlignedBox& box = raw->bounding_box();
    const Eigen::Vector3d centre = 0.5 * (box.lower + box.upper);
    const double diagonal = (box.upper - box.lower).norm();
    EXPECT_GT(raw->signed_distance(centre + Eigen::Vector3d(diagonal, 0, 0)), 0.0) << name;
    EXPECT_GT(raw->signed_distance(box.upper + Eigen::Vector3d::Constant(0.01)), 0.0) << name;
    if (!fs::exists(clean_path)) {
      // No reference: the centre of mass of a convex-ish scan is inside.
      if (name != "065-c_cups") {
        EXPECT_LT(raw->signed_distance(raw->mass_properties().center_of_mass), 0.0) << name;
      }
      continue;
    }
    const auto clean = ObjectModel::from_file(clean_path);
    EXPECT_TRUE(clean->report().watertight) << name;
    // Points at least 3 mm from both surfaces must get the same sign.
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    int compared = 0;
    int agreed = 0;
    int inside = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d q =
          box.lower.array() +
          (box.upper - box.lower).array() * Eigen::Array3d(unit(rng), unit(rng), unit(rng));
      const double s_clean = clean->signed_distance(q);
      const double s_raw = raw->signed_distance(q);
      if (std::abs(s_clean) < 0.003 || std::abs(s_raw) < 0.003) continue;
      ++compared;
      agreed += (s_clean < 0) == (s_raw < 0);
      inside += s_clean < 0;
    }
    EXPECT_GT(compared, 50) << name;
    EXPECT_GT(inside, 5) << name;
    EXPECT_GE(agreed, compared * 97 / 100) << name << ": " << agreed << " of " << compared;
    EXPECT_LT(raw->signed_distance(clean->mass_properties().center_of_mass), 0.0) << name;
  }
  EXPECT_GT(objects, 0);
}

}  // namespace
}  // namespace frogger
