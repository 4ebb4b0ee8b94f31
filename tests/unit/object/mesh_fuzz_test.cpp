// Fuzzed mesh bytes (fixed seed): truncations, random bytes and byte flips of valid OBJ, STL
// (ASCII and binary) and PLY files. Each case must give a clean InputError or a model that passes
// its invariants, checked case by case.

#include <gtest/gtest.h>

#include <cmath>
#include <exception>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "object/mesh_loading.hpp"
#include "object/object_model.hpp"
#include "object/primitive_mesh.hpp"
#include "test_helpers.hpp"

namespace frogger {
namespace {

// What one fuzzed file gave.
enum class Outcome { kModel, kInputError };

// Loads one fuzzed file and checks what it must give: a clean InputError with a message, or a
// model that passes its invariants (triangles, a finite box, finite signed distances, positive
// outside the box, a unit gradient). Anything else (another exception type, a NaN, a broken
// box) fails this case, named by `label`.
Outcome load_and_check(const std::string& bytes, const std::string& format, const std::string& label) {
  SCOPED_TRACE(label);
  std::shared_ptr<const ObjectModel> model;
  try {
    model = ObjectModel::from_bytes(bytes, format);
  } catch (const InputError& e) {
    EXPECT_GT(std::string(e.what()).size(), 10u) << e.what();
    return Outcome::kInputError;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return Outcome::kInputError;
  }
  EXPECT_GT(model->report().triangle_count, 0u);
  const AxisAlignedBox& box = model->bounding_box();
  EXPECT_TRUE(box.lower.allFinite() && box.upper.allFinite());
  EXPECT_TRUE((box.lower.array() <= box.upper.array()).all());
  const Eigen::Vector3d centre = 0.5 * (box.lower + box.upper);
  const double diagonal = (box.upper - box.lower).norm();
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(0.01, 0.02, 0.03), centre,
                                   Eigen::Vector3d(box.upper + Eigen::Vector3d::Constant(0.01 + diagonal))}) {
    SdfResult r;
    model->query(q, SdfQueryOptions{}, r);
    EXPECT_TRUE(std::isfinite(r.distance)) << q.transpose();
    EXPECT_NEAR(r.gradient.norm(), 1.0, 1e-6) << q.transpose();
    EXPECT_TRUE(r.closest_point.allFinite()) << q.transpose();
  }
  // Beyond the bounding box every point is outside, at least its distance to the box away.
  EXPECT_GE(model->signed_distance(box.upper + Eigen::Vector3d::Constant(0.01 + diagonal)), 0.01 + diagonal - 1e-9);
  return Outcome::kModel;
}

TEST(MeshFuzz, CorruptFilesGiveInputErrorsOrValidModels) {
  const TriangleMesh mesh = tessellate(Primitive::capsule(0.01, 0.02), 0.006);
  const std::vector<std::pair<std::string, std::string>> seeds{
      {"obj", to_obj_text(mesh, "fuzz seed")},
      {"stl", test::to_ascii_stl(mesh)},
      {"stl", test::to_binary_stl(mesh)},
      {"ply", test::to_ascii_ply(mesh)}};
  std::mt19937_64 rng(20240611);
  int models = 0, input_errors = 0;
  const auto tally = [&](Outcome outcome) { ++(outcome == Outcome::kModel ? models : input_errors); };
  for (std::size_t s = 0; s < seeds.size(); ++s) {
    const auto& [format, valid] = seeds[s];
    const std::string seed_label = format + " seed " + std::to_string(s);
    // The uncorrupted file is a model.
    EXPECT_EQ(load_and_check(valid, format, seed_label), Outcome::kModel);
    std::uniform_int_distribution<std::size_t> position(0, valid.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int i = 0; i < 25; ++i) {  // truncations
      tally(load_and_check(valid.substr(0, position(rng)), format, seed_label + " truncation " + std::to_string(i)));
    }
    for (int i = 0; i < 15; ++i) {  // random bytes
      std::string noise(1 + position(rng) % 4096, '\0');
      for (char& c : noise) c = static_cast<char>(byte(rng));
      tally(load_and_check(noise, format, seed_label + " noise " + std::to_string(i)));
    }
    for (int i = 0; i < 60; ++i) {  // 1..8 byte flips
      std::string corrupt = valid;
      const int flips = 1 + i % 8;
      for (int k = 0; k < flips; ++k) corrupt[position(rng)] = static_cast<char>(byte(rng));
      tally(load_and_check(corrupt, format, seed_label + " flips " + std::to_string(i)));
    }
  }
  // Both outcomes occur (the corpus exercises the error paths and the accepting paths).
  EXPECT_GT(input_errors, 0);
  EXPECT_GT(models, 0);
  // An empty file is never a model.
  for (const auto& [format, valid] : seeds) {
    EXPECT_EQ(load_and_check("", format, format + " empty"), Outcome::kInputError);
  }
}

}  // namespace
}  // namespace frogger
