// Fuzzed mesh bytes (fixed seed): truncations, random bytes and byte flips of valid OBJ, STL
// (ASCII and binary) and PLY files. Each case must give a clean InputError or a valid model.

#include <gtest/gtest.h>

#include <cmath>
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

struct Outcome {
  int models = 0;
  int input_errors = 0;
};

void load_and_check(const std::string& bytes, const std::string& format, Outcome& outcome) {
  try {
    const auto model = ObjectModel::from_bytes(bytes, format);
    ASSERT_GT(model->report().triangle_count, 0u);
    const double s = model->signed_distance(Eigen::Vector3d(0.01, 0.02, 0.03));
    ASSERT_FALSE(std::isnan(s));
    ++outcome.models;
  } catch (const InputError& e) {
    ASSERT_GT(std::string(e.what()).size(), 10u);
    ++outcome.input_errors;
  }
  // Any other exception type propagates and fails the test.
}

TEST(MeshFuzz, CorruptFilesGiveInputErrorsOrValidModels) {
  const TriangleMesh mesh = tessellate(Primitive::capsule(0.01, 0.02), 0.006);
  const std::vector<std::pair<std::string, std::string>> seeds{
      {"obj", to_obj_text(mesh, "fuzz seed")},
      {"stl", test::to_ascii_stl(mesh)},
      {"stl", test::to_binary_stl(mesh)},
      {"ply", test::to_ascii_ply(mesh)}};
  std::mt19937_64 rng(20240611);
  Outcome outcome;
  int cases = 0;
  for (const auto& [format, valid] : seeds) {
    std::uniform_int_distribution<std::size_t> position(0, valid.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int i = 0; i < 25; ++i) {  // truncations
      load_and_check(valid.substr(0, position(rng)), format, outcome);
      ++cases;
    }
    for (int i = 0; i < 15; ++i) {  // random bytes
      std::string noise(1 + position(rng) % 4096, '\0');
      for (char& c : noise) c = static_cast<char>(byte(rng));
      load_and_check(noise, format, outcome);
      ++cases;
    }
    for (int i = 0; i < 60; ++i) {  // 1..8 byte flips
      std::string corrupt = valid;
      const int flips = 1 + i % 8;
      for (int k = 0; k < flips; ++k) corrupt[position(rng)] = static_cast<char>(byte(rng));
      load_and_check(corrupt, format, outcome);
      ++cases;
    }
  }
  EXPECT_EQ(cases, 400);
  EXPECT_EQ(outcome.models + outcome.input_errors, cases);
  EXPECT_GT(outcome.input_errors, 0);
  EXPECT_GT(outcome.models, 0);
}

}  // namespace
}  // namespace frogger
