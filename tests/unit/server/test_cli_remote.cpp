// The `frogger` CLI's remote mode against the real frogger-server: refine --server (a batch),
// generate --server (the Generate RPC), evaluate --server (the Evaluate RPC, which must agree
// with the in-process check of the same file), and its exit statuses. Label: integration.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "run_command.hpp"

#include "server_process.hpp"

namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using frogger::testing::ServerProcess;

using frogger::test::RunResult;

RunResult run(const std::string& arguments) {
  return frogger::test::run_command(std::string(FROGGER_CLI_BINARY) + " " + arguments);
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream stream(path);
  return nlohmann::json::parse(stream);
}

fs::path temp_path(const std::string& name) { return fs::path(::testing::TempDir()) / name; }

class CliRemote : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess({"--address", "127.0.0.1:0", "--metrics-address", "off", "--threads", "2",
                                 "--log-level", "error", "--drain-timeout", "10"});
  }
  static void TearDownTestSuite() {
    // A crash or a hang on shutdown is a bug: the server must exit 0 after SIGTERM.
    EXPECT_EQ(server_->terminate(std::chrono::seconds(20)), 0);
    delete server_;
    server_ = nullptr;
  }
  static std::string server() { return " --server " + server_->target(); }
  static ServerProcess* server_;
};
ServerProcess* CliRemote::server_ = nullptr;

TEST_F(CliRemote, RefineBatchThenEvaluateRemotelyAgreesWithInProcess) {
  ASSERT_FALSE(server_->target().empty());
  const fs::path refined = temp_path("cli_remote_refined.json");
  const RunResult r = run("refine --robot allegro_rh --object box --n 4 --seed 1 --json " + refined.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("summary: feasible"));
  const nlohmann::json batch = read_json(refined);
  ASSERT_EQ(batch["results"].size(), 4u);
  EXPECT_EQ(batch["mode"], "refine");
  int feasible = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(batch["results"][i]["candidate_index"].get<int>(), static_cast<int>(i));
    EXPECT_EQ(batch["results"][i]["q"].size(), 22u);
    feasible += batch["results"][i]["feasible"].get<bool>() ? 1 : 0;
  }
  EXPECT_GE(feasible, 1) << r.output;

  const fs::path remote = temp_path("cli_remote_eval_remote.json");
  const fs::path local = temp_path("cli_remote_eval_local.json");
  const RunResult e_remote = run("evaluate " + refined.string() + " --json " + remote.string() + server());
  ASSERT_EQ(e_remote.exit_status, 0) << e_remote.output;
  EXPECT_THAT(e_remote.output, HasSubstr("on the server"));
  const RunResult e_local = run("evaluate " + refined.string() + " --json " + local.string());
  ASSERT_EQ(e_local.exit_status, 0) << e_local.output;
  const nlohmann::json a = read_json(remote)["evaluations"];
  const nlohmann::json b = read_json(local)["evaluations"];
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    // The server's own verdict in the batch, its Evaluate, and the in-process check agree.
    EXPECT_EQ(a[i]["feasible"], batch["results"][i]["feasible"]);
    EXPECT_EQ(a[i]["feasible"], b[i]["feasible"]);
    EXPECT_NEAR(a[i]["normalized_min_weight"].get<double>(), b[i]["l_norm"].get<double>(), 1e-9);
    EXPECT_NEAR(a[i]["normalized_min_weight"].get<double>(),
                batch["results"][i]["normalized_min_weight"].get<double>(), 1e-9);
  }
  fs::remove(refined);
  fs::remove(remote);
  fs::remove(local);
}

#ifdef FROGGER_WITH_SIM
// simulate --server runs the physics check in the server's Evaluate; on a grasp file saved
// in-process (base rotation in its own chart) it must give exactly the in-process outcome, and
// the non-convex l_bracket collides as its convex pieces in both.
TEST_F(CliRemote, SimulateOnTheServerEqualsInProcess) {
  ASSERT_FALSE(server_->target().empty());
  const fs::path refined = temp_path("cli_remote_sim_refined.json");
  const RunResult r = run("refine --robot allegro_rh --object l_bracket --n 2 --seed 1 --json " + refined.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const fs::path local = temp_path("cli_remote_sim_local.json");
  const fs::path remote = temp_path("cli_remote_sim_remote.json");
  const RunResult s_local = run("simulate " + refined.string() + " --all --no-gravity-test --seed 3 --json " + local.string());
  ASSERT_EQ(s_local.exit_status, 0) << s_local.output;
  const RunResult s_remote =
      run("simulate " + refined.string() + " --all --no-gravity-test --seed 3 --json " + remote.string() + server());
  ASSERT_EQ(s_remote.exit_status, 0) << s_remote.output;
  EXPECT_THAT(s_remote.output, HasSubstr("on the server"));
  nlohmann::json a = read_json(local), b = read_json(remote);
  EXPECT_EQ(a["object_geometry"], "convex_pieces");
  EXPECT_EQ(b["object_geometry"], "convex_pieces");
  ASSERT_EQ(a["simulations"].size(), 2u);
  ASSERT_EQ(b["simulations"].size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    a["simulations"][i].erase("wall_time_s");
    b["simulations"][i].erase("wall_time_s");
    EXPECT_EQ(a["simulations"][i], b["simulations"][i]) << "trial " << i;
  }
  EXPECT_EQ(a["summary"], b["summary"]);
}

// An axis-aligned box [lo, hi] as an OBJ file (outward triangles).
void write_box_obj(const fs::path& path, const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
  std::ofstream out(path);
  for (int i = 0; i < 8; ++i) {
    out << "v " << ((i & 1) ? hi[0] : lo[0]) << " " << ((i & 2) ? hi[1] : lo[1]) << " " << ((i & 4) ? hi[2] : lo[2])
        << "\n";
  }
  out << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\nf 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\n"
         "f 2 4 8\nf 2 8 6\n";
}

// A mesh file with a collisions/ directory beside it (the ../shared/ycb layout): the CLI sends
// the pieces with the mesh, so the server's physics check collides the same pieces as the
// in-process one and the outcomes are identical.
TEST_F(CliRemote, MeshWithCollisionsDirectorySimulatesTheSameRemotely) {
  ASSERT_FALSE(server_->target().empty());
  const fs::path dir = temp_path("cli_remote_bracket");
  fs::create_directories(dir / "collisions");
  fs::copy_file(fs::path(FROGGER_ASSETS_DIR) / "objects" / "l_bracket.obj", dir / "bracket.obj",
                fs::copy_options::overwrite_existing);
  // The bracket's two boxes (builtin_objects: legs 80 x 60 mm, 12 mm thick, 32 mm wide, centred).
  write_box_obj(dir / "collisions" / "a.obj", {-0.04, -0.016, -0.03}, {0.04, 0.016, -0.018});
  write_box_obj(dir / "collisions" / "b.obj", {-0.04, -0.016, -0.018}, {-0.028, 0.016, 0.03});
  const fs::path refined = temp_path("cli_remote_bracket_refined.json");
  const RunResult r =
      run("refine --robot allegro_rh --object " + (dir / "bracket.obj").string() + " --n 2 --seed 2 --json " + refined.string());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const fs::path local = temp_path("cli_remote_bracket_local.json");
  const fs::path remote = temp_path("cli_remote_bracket_remote.json");
  ASSERT_EQ(run("simulate " + refined.string() + " --all --no-gravity-test --json " + local.string()).exit_status, 0);
  const RunResult s_remote =
      run("simulate " + refined.string() + " --all --no-gravity-test --json " + remote.string() + server());
  ASSERT_EQ(s_remote.exit_status, 0) << s_remote.output;
  nlohmann::json a = read_json(local), b = read_json(remote);
  EXPECT_EQ(a["object_geometry"], "convex_pieces");
  EXPECT_EQ(b["object_geometry"], "convex_pieces");
  ASSERT_EQ(a["simulations"].size(), b["simulations"].size());
  for (size_t i = 0; i < a["simulations"].size(); ++i) {
    a["simulations"][i].erase("wall_time_s");
    b["simulations"][i].erase("wall_time_s");
    EXPECT_EQ(a["simulations"][i], b["simulations"][i]) << "trial " << i;
  }
}
#endif

TEST_F(CliRemote, GenerateStreamsTheRequestedFeasibleGrasps) {
  const fs::path out = temp_path("cli_remote_generate.json");
  const RunResult r =
      run("generate --robot allegro_rh --object analytic_sphere --n 2 --seed 0 --time-limit 30 --json " +
          out.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const nlohmann::json doc = read_json(out);
  EXPECT_EQ(doc["mode"], "generate");
  ASSERT_EQ(doc["results"].size(), 2u) << r.output;
  for (const nlohmann::json& result : doc["results"]) {
    EXPECT_TRUE(result["feasible"].get<bool>());
    EXPECT_GE(result["normalized_min_weight"].get<double>(), 0.3 - 1e-5);
  }
  fs::remove(out);
}

TEST_F(CliRemote, MaxSolvesReachesTheServerOrIsRefused) {
  const fs::path out = temp_path("cli_remote_max_solves.json");
  RunResult r = run("generate --robot allegro_rh --object analytic_sphere --n 1 --seed 0 --time-limit 30"
                    " --max-solves 1 --json " + out.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const nlohmann::json doc = read_json(out);
  ASSERT_EQ(doc["results"].size(), 1u) << r.output;
  EXPECT_EQ(doc["results"][0]["solves"].get<int>(), 1);  // a trial stopped after one solve
  fs::remove(out);
  // A remote refine makes one solve per candidate: the option is refused, never dropped.
  r = run("refine --robot allegro_rh --object box --n 1 --max-solves 3" + server());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--max-solves"));
}

TEST_F(CliRemote, ServerAndInputErrorsHaveTheirExitStatus) {
  RunResult r = run("refine --robot allegro_rh --object no_such_object --n 1" + server());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--object"));
  r = run("refine --robot /no/such/robot.hand.json --object box --n 1" + server());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  // Nothing listens on port 1: a server error after the connection timeout.
  r = run("refine --robot allegro_rh --object box --n 1 --server 127.0.0.1:1 --connect-timeout 0.5");
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("server error"));
}

// Every RPC from the command line: register (RegisterRobot / RegisterObject) prints the id the
// server gives, models lists (ListModels) and shows one model (GetRobot / GetObject), and render
// --server has the server draw a saved grasp (Render) without MuJoCo in the client.
TEST_F(CliRemote, RegisterModelsAndRenderReachTheirRpcs) {
  ASSERT_FALSE(server_->target().empty());
  const fs::path registered = temp_path("cli_remote_registered.json");
  RunResult r = run("register --object box:0.05,0.04,0.03 --json " + registered.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string object_id = read_json(registered)["object_id"].get<std::string>();
  EXPECT_THAT(object_id, ::testing::StartsWith("sha256:"));
  EXPECT_THAT(r.output, HasSubstr("object " + object_id));
  // Content-addressed: the same primitive again is the same id.
  r = run("register --object box:0.05,0.04,0.03 --json " + registered.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_EQ(read_json(registered)["object_id"].get<std::string>(), object_id);

  const fs::path urdf = fs::path(FROGGER_ASSETS_DIR) / "robots" / "allegro_rh" / "allegro_rh.urdf";
  const fs::path hand = fs::path(FROGGER_ASSETS_DIR) / "robots" / "allegro_rh" / "allegro_rh.hand.json";
  r = run("register --urdf " + urdf.string() + " --hand " + hand.string() + " --json " + registered.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const std::string robot_id = read_json(registered)["robot_id"].get<std::string>();
  EXPECT_EQ(read_json(registered)["robot"]["coordinate_names"].size(), 22u);

  const fs::path listed = temp_path("cli_remote_models.json");
  r = run("models --json " + listed.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(object_id));
  EXPECT_THAT(r.output, HasSubstr("allegro_rh"));
  bool listed_object = false;
  const nlohmann::json models = read_json(listed);
  for (const auto& object : models["objects"]) listed_object |= object["object_id"] == object_id;
  EXPECT_TRUE(listed_object);
  r = run("models --object " + object_id + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"object_id\": \"" + object_id + "\""));
  r = run("models --robot " + robot_id + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("base_rz"));
  // Unknown ids and bad usage have their exit statuses.
  r = run("models --object sha256:" + std::string(64, '0') + server());
  EXPECT_EQ(r.exit_status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("NOT_FOUND"));
  r = run("register" + server());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("give exactly one"));

  const fs::path refined = temp_path("cli_remote_render_refined.json");
  r = run("refine --robot allegro_rh --object box --n 1 --seed 1 --json " + refined.string() + server());
  ASSERT_EQ(r.exit_status, 0) << r.output;
  const fs::path png = temp_path("cli_remote_render.png");
  r = run("render " + refined.string() + " --png " + png.string() + " --width 64 --height 48 --columns 4" + server());
#ifdef FROGGER_WITH_RENDER
  ASSERT_EQ(r.exit_status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("drawn by"));
  std::string bytes(static_cast<std::size_t>(fs::file_size(png)), '\0');
  std::ifstream(png, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // IHDR width: four views of 64 px in one row.
  const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[i])); };
  EXPECT_EQ((byte(16) << 24) | (byte(17) << 16) | (byte(18) << 8) | byte(19), 256u);
#else
  EXPECT_EQ(r.exit_status, 1) << r.output;  // the server answers UNIMPLEMENTED
  EXPECT_THAT(r.output, HasSubstr("UNIMPLEMENTED"));
#endif
  r = run("render " + refined.string() + " --glb x.glb --png " + png.string() + server());
  EXPECT_EQ(r.exit_status, 2) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--glb"));
  fs::remove(registered);
  fs::remove(listed);
  fs::remove(refined);
  fs::remove(png);
}

}  // namespace
