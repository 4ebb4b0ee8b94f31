// End to end: `frogger refine --json` on a sphere, then `frogger simulate` (every grasp held)
// and `frogger render --png --glb` (a PNG of the expected size, a GLB), the real executable.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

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
  ASSERT_EQ(run(frogger + " simulate " + result + " --no-gravity-test --json " + sim), 0);
  nlohmann::json document = nlohmann::json::parse(std::ifstream(sim));
  ASSERT_EQ(document["simulations"].size(), 2u);
  EXPECT_EQ(document["summary"]["shaky_pickup_successes"].get<int>(), 2);
  EXPECT_EQ(document["options"]["object_density"].get<double>(), 150.0);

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
