// End to end: `frogger refine --json` on a sphere, then `frogger simulate` (feasible grasps hold,
// the same grasps pulled back do not)
// and `frogger render --png --glb` (a PNG of the expected size, a GLB), the real executable.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

int run(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

TEST(SimCli, RefineSimulateRender) {
  const fs::path dir = fs::temp_directory_path() / "frogger_test_sim_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string frogger = FROGGER_CLI_BINARY;
  const std::string result = (dir / "sphere.json").string();
  ASSERT_EQ(run(frogger + " refine --robot allegro_rh --object sphere:0.04 --n 2 --seed 0 --json " + result), 0);
  const std::string sim = (dir / "sim.json").string();
  ASSERT_EQ(run(frogger + " simulate " + result + " --all --no-gravity-test --json " + sim), 0);
  const nlohmann::json document = nlohmann::json::parse(std::ifstream(sim));
  ASSERT_EQ(document["simulations"].size(), 2u);
  EXPECT_EQ(document["options"]["object_density"].get<double>(), 150.0);
  // The summary counts the trials that held.
  int held = 0;
  for (const nlohmann::json& s : document["simulations"]) held += s["shaky_pickup"]["success"].get<bool>() ? 1 : 0;
  EXPECT_EQ(document["summary"]["shaky_pickup_successes"].get<int>(), held);
  // The property, not a count tied to the seed: a feasible refined grasp on the sphere holds
  // (its fingertips touch, the object stays within the thresholds) ...
  const nlohmann::json refined = nlohmann::json::parse(std::ifstream(result));
  ASSERT_EQ(refined["trials"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    SCOPED_TRACE("trial " + std::to_string(i));
    const nlohmann::json& s = document["simulations"][i];
    if (!refined["trials"][i]["feasible"].get<bool>()) continue;
    EXPECT_TRUE(s["shaky_pickup"]["success"].get<bool>()) << s.dump();
    EXPECT_GE(s["fingertips_in_contact"].get<int>(), 2) << s.dump();
  }
  ASSERT_GE(held, 1) << "no grasp held: the pulled-back check below would be vacuous";
  // ... and the same grasp pulled 5 cm back from the object (the hand's base moved radially
  // away from the sphere's centre, the fingers unchanged) cannot lift it.
  nlohmann::json pulled = refined;
  for (nlohmann::json& trial : pulled["trials"]) {
    Eigen::Vector3d p(trial["q"][0].get<double>(), trial["q"][1].get<double>(), trial["q"][2].get<double>());
    p += 0.05 * p.normalized();
    for (int k = 0; k < 3; ++k) trial["q"][k] = p[k];
  }
  const std::string pulled_path = (dir / "pulled.json").string();
  std::ofstream(pulled_path) << pulled.dump();
  const std::string pulled_sim = (dir / "pulled_sim.json").string();
  ASSERT_EQ(run(frogger + " simulate " + pulled_path + " --all --no-gravity-test --json " + pulled_sim), 0);
  const nlohmann::json pulled_document = nlohmann::json::parse(std::ifstream(pulled_sim));
  ASSERT_EQ(pulled_document["simulations"].size(), 2u);
  for (const nlohmann::json& s : pulled_document["simulations"]) {
    EXPECT_FALSE(s["shaky_pickup"]["success"].get<bool>()) << s.dump();
  }
  EXPECT_EQ(pulled_document["summary"]["shaky_pickup_successes"].get<int>(), 0);

  const fs::path png = dir / "grasp.png";
  const fs::path glb = dir / "grasp.glb";
  ASSERT_EQ(run(frogger + " render " + result + " --png " + png.string() + " --glb " + glb.string() +
                " --width 200 --height 150 --columns 2"),
            0);
  ASSERT_TRUE(fs::exists(png));
  unsigned char header[24] = {};
  std::ifstream(png, std::ios::binary).read(reinterpret_cast<char*>(header), sizeof header);
  EXPECT_EQ(header[1], 'P');
  EXPECT_EQ((header[16] << 24) | (header[17] << 16) | (header[18] << 8) | header[19], 400);  // 2 × 200
  EXPECT_EQ((header[20] << 24) | (header[21] << 16) | (header[22] << 8) | header[23], 300);  // 2 × 150
  EXPECT_GT(fs::file_size(png), 2000u);
  EXPECT_GT(fs::file_size(glb), 10000u);
  // Bad input: exit status 2.
  EXPECT_EQ(WEXITSTATUS(run(frogger + " simulate " + result + " --trial 99")), 2);
  fs::remove_all(dir);
}

}  // namespace
