// A hostile client against the real frogger-server process over real gRPC on 127.0.0.1 (label
// integration). Every case is something a learning pipeline's garbage could send; after each one
// the same server must still answer health and a normal Refine. Cases (issue 12):
//   1. RegisterRobot whose link mesh is a PLY with a face index out of range (once a SIGSEGV);
//   2. meshes that refer to server files (glTF buffer uris absolute / file:// / ../, in .gltf
//      and .glb, and an OBJ mtllib): refused or ignored, and the answer is the same whether the
//      file exists or not;
//   3. a RefineStream with one poisoned candidate among good ones: only that one fails;
//   4. Generate with time_limit 1e10 / 1e300 (once OK and empty after 0 s);
//   5. --cache-mb 1 and an 80k-triangle mesh: RESOURCE_EXHAUSTED stating the budget (once OK,
//      then NOT_FOUND forever);
// and NaN / ±inf / huge values in every numeric field, wrong lengths, unknown ids, malformed
// URDFs, hand specs and mesh bytes of every supported format, and a 65 MiB message; also
// (memory and cancellation): a message inside a RefineStream that is not valid protobuf, a
// mesh whose upload fits --cache-mb but whose built model does not, a scene that does not fit
// next to its model, scenes of several poses under a budget that holds one, and a large
// registration whose deadline passes (the server stops building and goes on serving).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>

#include "frogger/client/client.hpp"
#include "frogger/v1/frogger.grpc.pb.h"
#include "health_check.grpc.pb.h"
#include "server_process.hpp"

namespace {

namespace v1 = frogger::v1;
using frogger::testing::ServerProcess;
using Clock = std::chrono::steady_clock;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<std::string> server_args(const std::string& cache_mb = "512") {
  return {"--address", "127.0.0.1:0", "--metrics-address", "off", "--threads", "2",
          "--log-level", "error", "--cache-mb", cache_mb, "--drain-timeout", "5"};
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string describe(const grpc::Status& status) {
  return std::to_string(static_cast<int>(status.error_code())) + " " + status.error_message();
}

// CPU seconds the process `pid` has used (user + system), from /proc.
double cpu_seconds(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  std::getline(stat, text);  // one line
  const std::size_t close = text.rfind(')');  // the command name may hold spaces
  if (close == std::string::npos) return -1.0;
  std::istringstream fields(text.substr(close + 2));
  std::string field;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

// Seconds from `since` until the server is idle: a 200 ms window in which it used at most
// 20 ms of CPU (-1 when it is still busy at `timeout`).
double seconds_until_idle(pid_t pid, Clock::time_point since, std::chrono::seconds timeout) {
  const auto end = Clock::now() + timeout;
  double before = cpu_seconds(pid);
  while (Clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double now = cpu_seconds(pid);
    if (now - before <= 0.02) return std::chrono::duration<double>(Clock::now() - since).count();
    before = now;
  }
  return -1.0;
}

// A RefineStream with raw message bytes (no client-side serialization: garbage goes as is);
// the answers, parsed, and the final status.
struct RawStream {
  grpc::Status status;
  std::vector<v1::RefineStreamResponse> answers;
};

RawStream raw_refine_stream(const std::shared_ptr<grpc::Channel>& channel, const std::vector<std::string>& messages) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(120));
  grpc::CompletionQueue queue;
  const auto wait = [&queue](std::intptr_t tag) {
    void* got = nullptr;
    bool ok = false;
    EXPECT_TRUE(queue.Next(&got, &ok));
    EXPECT_EQ(reinterpret_cast<std::intptr_t>(got), tag);
    return ok;
  };
  const auto tag = [](std::intptr_t value) { return reinterpret_cast<void*>(value); };
  RawStream result;
  auto call = stub.PrepareCall(&context, "/frogger.v1.GraspService/RefineStream", &queue);
  call->StartCall(tag(1));
  if (wait(1)) {
    for (const std::string& message : messages) {
      grpc::Slice slice(message);
      grpc::ByteBuffer buffer(&slice, 1);
      call->Write(buffer, tag(2));
      if (!wait(2)) break;
    }
    call->WritesDone(tag(3));
    wait(3);
    for (;;) {
      grpc::ByteBuffer buffer;
      call->Read(&buffer, tag(4));
      if (!wait(4)) break;
      std::vector<grpc::Slice> slices;
      EXPECT_TRUE(buffer.Dump(&slices).ok());
      std::string bytes;
      for (const grpc::Slice& slice : slices) bytes.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
      EXPECT_TRUE(result.answers.emplace_back().ParseFromString(bytes));
    }
  }
  call->Finish(&result.status, tag(5));
  wait(5);
  queue.Shutdown();
  void* ignored = nullptr;
  bool ok = false;
  while (queue.Next(&ignored, &ok)) {
  }
  return result;
}

// --- Meshes ------------------------------------------------------------------------------

// A closed UV sphere of radius r: 2 * rings * (segments - 1) triangles, as OBJ text.
std::string uv_sphere_obj(int rings, int segments, double r) {
  std::string text;
  char line[128];
  std::snprintf(line, sizeof line, "v 0 0 %.9g\n", r);
  text += line;
  for (int i = 1; i < rings; ++i) {
    const double theta = std::numbers::pi * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / segments;
      std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", r * std::sin(theta) * std::cos(phi),
                    r * std::sin(theta) * std::sin(phi), r * std::cos(theta));
      text += line;
    }
  }
  std::snprintf(line, sizeof line, "v 0 0 %.9g\n", -r);
  text += line;
  const int bottom = 2 + (rings - 1) * segments;  // 1-based
  auto ring_vertex = [&](int ring, int j) { return 2 + (ring - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    text += "f 1 " + std::to_string(ring_vertex(1, j)) + " " + std::to_string(ring_vertex(1, j + 1)) + "\n";
    text += "f " + std::to_string(bottom) + " " + std::to_string(ring_vertex(rings - 1, j + 1)) + " " +
            std::to_string(ring_vertex(rings - 1, j)) + "\n";
  }
  for (int i = 1; i + 1 < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int a = ring_vertex(i, j), b = ring_vertex(i, j + 1);
      const int c = ring_vertex(i + 1, j), d = ring_vertex(i + 1, j + 1);
      text += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
      text += "f " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(b) + "\n";
    }
  }
  return text;
}

const char* const kCubePly =
    "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 12\nproperty list uchar int vertex_indices\nend_header\n"
    "-0.01 -0.01 -0.01\n0.01 -0.01 -0.01\n0.01 0.01 -0.01\n-0.01 0.01 -0.01\n"
    "-0.01 -0.01 0.01\n0.01 -0.01 0.01\n0.01 0.01 0.01\n-0.01 0.01 0.01\n"
    "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
    "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";

// Observation 1: three vertices and one face whose third index is out of range.
const char* const kBadIndexPly =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n3 0 1 100000\n";

const char* const kCubeObj =
    "v -0.02 -0.02 -0.02\nv 0.02 -0.02 -0.02\nv 0.02 0.02 -0.02\nv -0.02 0.02 -0.02\n"
    "v -0.02 -0.02 0.02\nv 0.02 -0.02 0.02\nv 0.02 0.02 0.02\nv -0.02 0.02 0.02\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
    "f 4 1 5\nf 4 5 8\n";

// A tetrahedron as 4 non-indexed triangles (12 float32 positions, 144 bytes): a buffer that,
// if the server read it from its disk, would register as a valid object.
std::string tetrahedron_buffer() {
  const float p[4][3] = {{0, 0, 0}, {0.05f, 0, 0}, {0, 0.05f, 0}, {0, 0, 0.05f}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string bytes;
  for (const auto& face : faces) {
    for (int corner : face) bytes.append(reinterpret_cast<const char*>(p[corner]), sizeof(p[corner]));
  }
  return bytes;
}

std::string gltf_with_buffer_uri(const std::string& uri, std::size_t byte_length = 144) {
  return R"({"asset":{"version":"2.0"},"buffers":[{"uri":")" + uri + R"(","byteLength":)" +
         std::to_string(byte_length) +
         R"(}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":144}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":12,"type":"VEC3",)"
         R"("min":[0,0,0],"max":[0.05,0.05,0.05]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
         R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
}

std::string base64(const std::string& bytes) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t n = static_cast<std::uint8_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= static_cast<std::uint8_t>(bytes[i + 2]);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

void append_u32(std::string& bytes, std::uint32_t value) {
  bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
}

// A GLB whose JSON chunk is `json` (padded) and which has no binary chunk.
std::string glb_with_json(std::string json) {
  while (json.size() % 4 != 0) json += ' ';
  std::string bytes = "glTF";
  append_u32(bytes, 2);
  append_u32(bytes, static_cast<std::uint32_t>(12 + 8 + json.size()));
  append_u32(bytes, static_cast<std::uint32_t>(json.size()));
  bytes += "JSON";
  bytes += json;
  return bytes;
}

// --- Robots ------------------------------------------------------------------------------

// Two links, a revolute joint, the distal link colliding as the mesh `mesh_name`.
std::string two_link_urdf(const std::string& mesh_name) {
  return R"(<?xml version="1.0"?>
<robot name="adversary">
  <link name="base"><collision><geometry><box size="0.05 0.05 0.05"/></geometry></collision></link>
  <joint name="j" type="revolute">
    <parent link="base"/><child link="tip"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="tip"><collision><geometry><mesh filename=")" + mesh_name + R"("/></geometry></collision></link>
</robot>)";
}

const char* const kTwoLinkSpec = R"({
  "name": "adversary", "base": "fixed",
  "fingertips": [{"name": "tip", "link": "tip", "contact_point": [0, 0, 0.01], "radius": 0.01}],
  "palm": {"link": "base", "origin": [0, 0, 0.03], "normal": [0, 0, 1], "finger_direction": [1, 0, 0]}
})";

// A chain of `links` links (refused beyond the size limits, quickly).
std::string chain_urdf(int links) {
  std::string text = "<robot name=\"chain\">\n<link name=\"l0\"/>\n";
  for (int i = 1; i < links; ++i) {
    text += "<link name=\"l" + std::to_string(i) + "\"><collision><geometry><sphere radius=\"0.01\"/>"
            "</geometry></collision></link>\n<joint name=\"j" + std::to_string(i) +
            "\" type=\"fixed\"><parent link=\"l" + std::to_string(i - 1) + "\"/><child link=\"l" +
            std::to_string(i) + "\"/></joint>\n";
  }
  return text + "</robot>\n";
}

// --- The fixture ---------------------------------------------------------------------------

class AdversarialServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    server_ = new ServerProcess(server_args());
    ASSERT_FALSE(server_->target().empty()) << "frogger-server did not start";
    grpc::ChannelArguments args;
    args.SetMaxReceiveMessageSize(-1);
    args.SetMaxSendMessageSize(-1);
    channel_ = grpc::CreateCustomChannel(server_->target(), grpc::InsecureChannelCredentials(), args);
    stub_ = v1::GraspService::NewStub(channel_);
    health_ = grpc::health::v1::Health::NewStub(channel_);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    v1::GetRobotRequest request;
    request.set_robot_id("allegro_rh");
    ASSERT_TRUE(stub_->GetRobot(&context, request, &allegro_).ok());
  }
  static void TearDownTestSuite() {
    EXPECT_EQ(server_->terminate(std::chrono::seconds(20)), 0) << "the server did not exit cleanly";
    stub_.reset();
    health_.reset();
    channel_.reset();
    delete server_;
    server_ = nullptr;
  }

  static std::unique_ptr<grpc::ClientContext> context(int seconds = 60) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(seconds));
    return c;
  }

  static v1::RefineOptions fast_options() {
    v1::RefineOptions options;
    options.set_max_evaluations(15);
    return options;
  }

  // The nominal configuration, the palm lifted off the object.
  static v1::Candidate good_candidate(double lift = 0.0) {
    v1::Candidate candidate;
    for (int i = 0; i < allegro_.nominal_q_size(); ++i) {
      candidate.mutable_q()->add_values(allegro_.nominal_q(i));
    }
    candidate.mutable_q()->set_values(2, 0.12 + lift);
    return candidate;
  }

  static v1::RefineRequest good_refine() {
    v1::RefineRequest request;
    request.set_robot_id("allegro_rh");
    request.set_object_id("sphere");
    *request.mutable_options() = fast_options();
    *request.add_candidates() = good_candidate();
    return request;
  }

  // The server is alive and well: health SERVING and a normal Refine with a real result.
  static void expect_alive(const std::string& after) {
    ASSERT_EQ(waitpid(server_->pid(), nullptr, WNOHANG), 0) << "the server died after: " << after;
    grpc::health::v1::HealthCheckResponse health;
    auto c1 = context(10);
    const grpc::Status health_status = health_->Check(c1.get(), grpc::health::v1::HealthCheckRequest(), &health);
    ASSERT_TRUE(health_status.ok()) << "health after " << after << ": " << describe(health_status);
    EXPECT_EQ(health.status(), grpc::health::v1::HealthCheckResponse::SERVING) << after;
    v1::RefineResponse response;
    auto c2 = context();
    const grpc::Status status = stub_->Refine(c2.get(), good_refine(), &response);
    ASSERT_TRUE(status.ok()) << "Refine after " << after << ": " << describe(status);
    ASSERT_EQ(response.results_size(), 1) << after;
    EXPECT_FALSE(response.results(0).has_error()) << after << ": " << response.results(0).error().message();
    EXPECT_EQ(response.results(0).q_size(), allegro_.coordinate_names_size()) << after;
  }

  static grpc::Status register_object(const std::string& data, const std::string& format,
                                      v1::RegisterObjectResponse* response = nullptr) {
    v1::RegisterObjectRequest request;
    request.mutable_mesh()->set_data(data);
    request.mutable_mesh()->set_format(format);
    v1::RegisterObjectResponse ignored;
    auto c = context();
    return stub_->RegisterObject(c.get(), request, response != nullptr ? response : &ignored);
  }

  static grpc::Status register_robot(const std::string& urdf, const std::string& spec,
                                     const std::vector<std::pair<std::string, std::string>>& meshes,
                                     v1::RegisterRobotResponse* response = nullptr) {
    v1::RegisterRobotRequest request;
    request.set_urdf(urdf);
    request.set_hand_spec(spec);
    for (const auto& [name, data] : meshes) {
      v1::MeshFile* file = request.add_meshes();
      file->set_filename(name);
      file->set_data(data);
    }
    v1::RegisterRobotResponse ignored;
    auto c = context();
    return stub_->RegisterRobot(c.get(), request, response != nullptr ? response : &ignored);
  }

  static inline ServerProcess* server_ = nullptr;
  static inline std::shared_ptr<grpc::Channel> channel_;
  static inline std::unique_ptr<v1::GraspService::Stub> stub_;
  static inline std::unique_ptr<grpc::health::v1::Health::Stub> health_;
  static inline v1::RobotInfo allegro_;
};

// Observation 1.
TEST_F(AdversarialServer, RobotMeshWithAFaceIndexOutOfRangeIsInvalidArgument) {
  const grpc::Status bad = register_robot(two_link_urdf("bad.ply"), kTwoLinkSpec, {{"bad.ply", kBadIndexPly}});
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << describe(bad);
  EXPECT_NE(bad.error_message().find("bad.ply"), std::string::npos) << bad.error_message();
  expect_alive("a robot PLY with a face index out of range");
  // The same robot with a sound mesh registers (the robot path works at all).
  v1::RegisterRobotResponse response;
  const grpc::Status good =
      register_robot(two_link_urdf("cube.ply"), kTwoLinkSpec, {{"cube.ply", kCubePly}}, &response);
  EXPECT_TRUE(good.ok()) << describe(good);
  // Every supported format's garbage as a robot mesh.
  for (const std::string format : {"obj", "stl", "ply", "off", "gltf", "glb", "dae", "fbx", ""}) {
    const std::string name = format.empty() ? std::string("noext") : "m." + format;
    const grpc::Status status =
        register_robot(two_link_urdf(name), kTwoLinkSpec, {{name, "\x01\x02garbage\xff" + format}});
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << format << ": " << describe(status);
  }
  expect_alive("garbage robot meshes");
}

// Observation 2: the answer never depends on the server's file system.
TEST_F(AdversarialServer, MeshesCannotReadServerFilesNorTellWhetherTheyExist) {
  const std::filesystem::path secret = std::filesystem::temp_directory_path() / "frogger_adversarial_secret.bin";
  std::ofstream(secret, std::ios::binary) << tetrahedron_buffer();
  const std::string missing = (std::filesystem::temp_directory_path() / "frogger_adversarial_missing.bin").string();
  std::filesystem::remove(missing);
  std::string up;
  for (int i = 0; i < 24; ++i) up += "../";
  const std::vector<std::pair<std::string, std::string>> variants{
      {secret.string(), missing},
      {"file://" + secret.string(), "file://" + missing},
      {up + secret.relative_path().string(), up + std::filesystem::path(missing).relative_path().string()},
  };
  for (const auto& [existing, absent] : variants) {
    for (const bool binary : {false, true}) {
      auto bytes_for = [&](const std::string& uri) {
        return binary ? glb_with_json(gltf_with_buffer_uri(uri)) : gltf_with_buffer_uri(uri);
      };
      const std::string format = binary ? "glb" : "gltf";
      const grpc::Status a = register_object(bytes_for(existing), format);
      const grpc::Status b = register_object(bytes_for(absent), format);
      EXPECT_EQ(a.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << existing << ": " << describe(a);
      EXPECT_EQ(b.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << absent << ": " << describe(b);
      // Same text once the uri itself is blanked out: existence is not revealed.
      EXPECT_EQ(replaced(a.error_message(), existing, "<uri>"), replaced(b.error_message(), absent, "<uri>"));
      expect_alive("a " + format + " buffer uri " + existing);
    }
  }
  // The same buffer embedded as a data: URI is fine (the positive control for the above).
  v1::RegisterObjectResponse embedded;
  const grpc::Status ok = register_object(
      gltf_with_buffer_uri("data:application/octet-stream;base64," + base64(tetrahedron_buffer())), "gltf", &embedded);
  EXPECT_TRUE(ok.ok()) << describe(ok);
  // An OBJ's mtllib is not followed: existing and missing files give the same registration.
  v1::RegisterObjectResponse with_existing;
  v1::RegisterObjectResponse with_missing;
  const grpc::Status s1 = register_object("mtllib " + secret.string() + "\n" + kCubeObj, "obj", &with_existing);
  const grpc::Status s2 = register_object("mtllib " + missing + "\n" + kCubeObj, "obj", &with_missing);
  ASSERT_TRUE(s1.ok()) << describe(s1);
  ASSERT_TRUE(s2.ok()) << describe(s2);
  EXPECT_EQ(with_existing.object().report().SerializeAsString(), with_missing.object().report().SerializeAsString());
  std::filesystem::remove(secret);
  expect_alive("external references");
}

// Observation 3.
TEST_F(AdversarialServer, OnePoisonedCandidateInAStreamFailsAloneAndTheStreamGoesOn) {
  auto c = context(120);
  auto stream = stub_->RefineStream(c.get());
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id("allegro_rh");
  setup.mutable_setup()->set_object_id("sphere");
  *setup.mutable_setup()->mutable_options() = fast_options();
  ASSERT_TRUE(stream->Write(setup));
  constexpr int kCount = 8;
  constexpr int kPoisoned = 2;
  for (int i = 0; i < kCount; ++i) {
    v1::RefineStreamRequest message;
    *message.mutable_candidate() = good_candidate(0.001 * i);
    if (i == kPoisoned) message.mutable_candidate()->mutable_q()->set_values(3, 1e200);
    ASSERT_TRUE(stream->Write(message));
  }
  stream->WritesDone();
  std::vector<v1::RefineStreamResponse> answers(kCount);
  std::vector<bool> seen(kCount, false);
  v1::RefineStreamResponse answer;
  int received = 0;
  while (stream->Read(&answer)) {
    ASSERT_LT(answer.candidate_index(), static_cast<std::uint32_t>(kCount));
    EXPECT_FALSE(seen[answer.candidate_index()]) << "answered twice: " << answer.candidate_index();
    seen[answer.candidate_index()] = true;
    answers[answer.candidate_index()] = answer;
    ++received;
  }
  const grpc::Status status = stream->Finish();
  EXPECT_TRUE(status.ok()) << describe(status);
  ASSERT_EQ(received, kCount);
  for (int i = 0; i < kCount; ++i) {
    if (i == kPoisoned) {
      ASSERT_TRUE(answers[i].has_error()) << "the poisoned candidate got a result";
      EXPECT_EQ(answers[i].error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
      EXPECT_NE(answers[i].error().message().find("q[3]"), std::string::npos) << answers[i].error().message();
      continue;
    }
    ASSERT_TRUE(answers[i].has_result()) << "candidate " << i << ": " << answers[i].error().message();
    EXPECT_NE(answers[i].result().nlopt_status_name(), "NLOPT_FORCED_STOP") << "candidate " << i;
    EXPECT_EQ(answers[i].result().q_size(), allegro_.coordinate_names_size());
  }
  expect_alive("a poisoned stream candidate");
}

// A message that is not valid protobuf inside a RefineStream is that message's error (its
// index, INVALID_ARGUMENT saying it did not parse) and the stream goes on; it used to end the
// stream with OK as if the client had finished. As the first message, it ends the stream with
// INVALID_ARGUMENT naming the setup.
TEST_F(AdversarialServer, AnUnparseableMessageInAStreamFailsAloneAndTheStreamGoesOn) {
  v1::RefineStreamRequest setup;
  setup.mutable_setup()->set_robot_id("allegro_rh");
  setup.mutable_setup()->set_object_id("sphere");
  *setup.mutable_setup()->mutable_options() = fast_options();
  v1::RefineStreamRequest candidate;
  *candidate.mutable_candidate() = good_candidate();
  const std::string garbage("\xff\xff\xff\xff", 4);  // a truncated field tag
  v1::RefineStreamRequest probe;
  ASSERT_FALSE(probe.ParseFromString(garbage));
  const RawStream stream = raw_refine_stream(
      channel_, {setup.SerializeAsString(), candidate.SerializeAsString(), garbage, candidate.SerializeAsString()});
  EXPECT_TRUE(stream.status.ok()) << describe(stream.status);
  ASSERT_EQ(stream.answers.size(), 3u);
  std::vector<bool> seen(3, false);
  for (const v1::RefineStreamResponse& answer : stream.answers) {
    ASSERT_LT(answer.candidate_index(), 3u);
    EXPECT_FALSE(seen[answer.candidate_index()]) << "answered twice: " << answer.candidate_index();
    seen[answer.candidate_index()] = true;
    if (answer.candidate_index() == 1) {
      ASSERT_TRUE(answer.has_error()) << "the unparseable message got a result";
      EXPECT_EQ(answer.error().code(), static_cast<int>(grpc::StatusCode::INVALID_ARGUMENT));
      EXPECT_NE(answer.error().message().find("not a valid protobuf"), std::string::npos) << answer.error().message();
    } else {
      ASSERT_TRUE(answer.has_result()) << answer.candidate_index() << ": " << answer.error().message();
      EXPECT_EQ(answer.result().q_size(), allegro_.coordinate_names_size());
    }
  }

  const RawStream first = raw_refine_stream(channel_, {garbage, candidate.SerializeAsString()});
  EXPECT_EQ(first.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << describe(first.status);
  EXPECT_NE(first.status.error_message().find("setup"), std::string::npos) << first.status.error_message();
  EXPECT_TRUE(first.answers.empty());
  // No message at all is still a clean, empty stream.
  const RawStream empty = raw_refine_stream(channel_, {});
  EXPECT_TRUE(empty.status.ok()) << describe(empty.status);
  EXPECT_TRUE(empty.answers.empty());
  expect_alive("unparseable stream messages");
}

// Observation 4: never OK-and-empty; the duration is refused before any time conversion.
TEST_F(AdversarialServer, GenerateTimeLimitsOutOfRangeAreInvalidArgument) {
  for (const double limit : {1e10, 1e300, kInf, kNaN, -1.0, 0.0, 86401.0}) {
    v1::GenerateRequest request;
    request.set_robot_id("allegro_rh");
    request.set_object_id("sphere");
    *request.mutable_options() = fast_options();
    request.set_num_grasps(1);
    request.set_time_limit(limit);
    auto c = context(30);
    auto reader = stub_->Generate(c.get(), request);
    v1::GenerateResponse response;
    int grasps = 0;
    while (reader->Read(&response)) ++grasps;
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << limit << ": " << describe(status);
    EXPECT_NE(status.error_message().find("time_limit"), std::string::npos) << status.error_message();
    EXPECT_EQ(grasps, 0);
  }
  for (auto set : std::vector<std::function<void(v1::RefineOptions&)>>{
           [](v1::RefineOptions& o) { o.set_trial_time_limit(1e300); },
           [](v1::RefineOptions& o) { o.set_solve_time_limit(1e10); }}) {
    v1::GenerateRequest request;
    request.set_robot_id("allegro_rh");
    request.set_object_id("sphere");
    *request.mutable_options() = fast_options();
    set(*request.mutable_options());
    request.set_num_grasps(1);
    request.set_time_limit(1.0);
    auto c = context(30);
    auto reader = stub_->Generate(c.get(), request);
    v1::GenerateResponse response;
    while (reader->Read(&response)) {
    }
    const grpc::Status status = reader->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << describe(status);
  }
  expect_alive("huge time limits");
}

// NaN, ±inf and huge values in every numeric field of a Refine (and the primitive and mesh
// fields of RegisterObject): INVALID_ARGUMENT naming the field.
TEST_F(AdversarialServer, NonFiniteAndHugeNumbersInEveryFieldAreInvalidArgument) {
  using Edit = std::function<void(v1::RefineRequest&, double)>;
  const std::vector<std::pair<std::string, Edit>> fields{
      {"object_pose.position.x", [](v1::RefineRequest& r, double v) { r.mutable_object_pose()->mutable_position()->set_x(v); }},
      {"object_pose.position.z", [](v1::RefineRequest& r, double v) { r.mutable_object_pose()->mutable_position()->set_z(v); }},
      {"object_pose.orientation.w", [](v1::RefineRequest& r, double v) { r.mutable_object_pose()->mutable_orientation()->set_w(v); }},
      {"object_pose.orientation.y", [](v1::RefineRequest& r, double v) {
         r.mutable_object_pose()->mutable_orientation()->set_w(1.0);
         r.mutable_object_pose()->mutable_orientation()->set_y(v);
       }},
      {"options.friction_coefficient", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_friction_coefficient(v); }},
      {"options.min_normalized_min_weight", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_min_normalized_min_weight(v); }},
      {"options.min_distance", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_min_distance(v); }},
      {"options.fingertip_penetration", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_fingertip_penetration(v); }},
      {"options.xtol_rel", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_xtol_rel(v); }},
      {"options.xtol_abs", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_xtol_abs(v); }},
      {"options.solve_time_limit", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_solve_time_limit(v); }},
      {"options.trial_time_limit", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_trial_time_limit(v); }},
      {"options.edge_margin", [](v1::RefineRequest& r, double v) { r.mutable_options()->set_edge_margin(v); }},
      {"options.tolerances.joint_limits", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_joint_limits(v); }},
      {"options.tolerances.surface", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_surface(v); }},
      {"options.tolerances.collision", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_collision(v); }},
      {"options.tolerances.min_weight", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_min_weight(v); }},
      {"options.tolerances.coupling", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_coupling(v); }},
      {"options.tolerances.force_closure", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_force_closure(v); }},
      {"options.tolerances.edge_margin", [](v1::RefineRequest& r, double v) { r.mutable_options()->mutable_tolerances()->set_edge_margin(v); }},
      {"candidates[0].q[0]", [](v1::RefineRequest& r, double v) { r.mutable_candidates(0)->mutable_q()->set_values(0, v); }},
      {"candidates[0].q[3]", [](v1::RefineRequest& r, double v) { r.mutable_candidates(0)->mutable_q()->set_values(3, v); }},
      {"candidates[0].q[21]", [](v1::RefineRequest& r, double v) { r.mutable_candidates(0)->mutable_q()->set_values(21, v); }},
      {"candidates[0].named.base_pose.position.y", [](v1::RefineRequest& r, double v) {
         v1::NamedConfiguration* named = r.mutable_candidates(0)->mutable_named();
         named->mutable_base_pose()->mutable_position()->set_y(v);
       }},
      {"candidates[0].named.joints[0].position", [](v1::RefineRequest& r, double v) {
         v1::NamedConfiguration* named = r.mutable_candidates(0)->mutable_named();
         named->mutable_base_pose()->mutable_position()->set_z(0.12);
         v1::JointPosition* joint = named->add_joints();
         joint->set_name(allegro_.coordinate_names(6));
         joint->set_position(v);
       }},
  };
  for (const auto& [field, edit] : fields) {
    for (const double value : {kNaN, kInf, -kInf, 1e200, -1e300}) {
      v1::RefineRequest request = good_refine();
      edit(request, value);
      v1::RefineResponse response;
      auto c = context();
      const grpc::Status status = stub_->Refine(c.get(), request, &response);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << " = " << value << ": " << describe(status);
      EXPECT_NE(status.error_message().find(field), std::string::npos) << field << ": " << status.error_message();
    }
  }
  expect_alive("non-finite and huge Refine fields");

  using PrimitiveEdit = std::function<void(v1::Primitive&, double)>;
  const std::vector<std::pair<std::string, PrimitiveEdit>> primitives{
      {"primitive.sphere.radius", [](v1::Primitive& p, double v) { p.mutable_sphere()->set_radius(v); }},
      {"primitive.box.size", [](v1::Primitive& p, double v) {
         p.mutable_box()->mutable_size()->set_x(0.05);
         p.mutable_box()->mutable_size()->set_y(v);
         p.mutable_box()->mutable_size()->set_z(0.05);
       }},
      {"primitive.cylinder.length", [](v1::Primitive& p, double v) {
         p.mutable_cylinder()->set_radius(0.02);
         p.mutable_cylinder()->set_length(v);
       }},
      {"primitive.capsule.radius", [](v1::Primitive& p, double v) {
         p.mutable_capsule()->set_radius(v);
         p.mutable_capsule()->set_length(0.05);
       }},
      {"primitive.ellipsoid.semi_axes", [](v1::Primitive& p, double v) {
         p.mutable_ellipsoid()->mutable_semi_axes()->set_x(v);
         p.mutable_ellipsoid()->mutable_semi_axes()->set_y(0.02);
         p.mutable_ellipsoid()->mutable_semi_axes()->set_z(0.02);
       }},
  };
  for (const auto& [field, edit] : primitives) {
    for (const double value : {kNaN, kInf, 1e300, 0.0, -1.0, 1e-300}) {
      v1::RegisterObjectRequest request;
      edit(*request.mutable_primitive(), value);
      v1::RegisterObjectResponse response;
      auto c = context();
      const grpc::Status status = stub_->RegisterObject(c.get(), request, &response);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << field << " = " << value << ": " << describe(status);
      EXPECT_NE(status.error_message().find(field), std::string::npos) << status.error_message();
    }
  }
  for (const double scale : {kNaN, kInf, 1e300, 0.0, -1.0, 1e-300}) {
    v1::RegisterObjectRequest request;
    request.mutable_mesh()->set_data(kCubeObj);
    request.mutable_mesh()->set_format("obj");
    request.mutable_mesh()->set_scale(scale);
    v1::RegisterObjectResponse response;
    auto c = context();
    const grpc::Status status = stub_->RegisterObject(c.get(), request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << scale << ": " << describe(status);
    EXPECT_NE(status.error_message().find("mesh.scale"), std::string::npos) << status.error_message();
  }
  // Mesh coordinates themselves: non-finite or absurdly far.
  for (const std::string coordinate : {"nan", "inf", "1e300", "-1e30"}) {
    const grpc::Status status = register_object(replaced(kCubeObj, "0.02 0.02 0.02", coordinate + " 0.02 0.02"), "obj");
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << coordinate << ": " << describe(status);
  }
  expect_alive("non-finite and huge RegisterObject fields");
}

TEST_F(AdversarialServer, WrongLengthsUnknownIdsAndMalformedStreamsAreRefusedCleanly) {
  for (const int length : {0, 21, 23, 1000}) {
    v1::RefineRequest request = good_refine();
    request.mutable_candidates(0)->mutable_q()->mutable_values()->Resize(length, 0.0);
    v1::RefineResponse response;
    auto c = context();
    const grpc::Status status = stub_->Refine(c.get(), request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << length << ": " << describe(status);
    EXPECT_NE(status.error_message().find("candidates[0].q"), std::string::npos) << status.error_message();
  }
  {
    v1::RefineRequest request = good_refine();
    request.clear_candidates();
    v1::RefineResponse response;
    auto c = context();
    EXPECT_EQ(stub_->Refine(c.get(), request, &response).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  for (const auto& [robot, object, code] :
       std::vector<std::tuple<std::string, std::string, grpc::StatusCode>>{
           {"no_such_robot", "sphere", grpc::StatusCode::NOT_FOUND},
           {"allegro_rh", "sha256:0000", grpc::StatusCode::NOT_FOUND},
           {"", "sphere", grpc::StatusCode::INVALID_ARGUMENT},
           {"allegro_rh", "", grpc::StatusCode::INVALID_ARGUMENT},
           {std::string(100000, 'x'), "sphere", grpc::StatusCode::INVALID_ARGUMENT}}) {
    v1::RefineRequest request = good_refine();
    request.set_robot_id(robot);
    request.set_object_id(object);
    v1::RefineResponse response;
    auto c = context();
    EXPECT_EQ(stub_->Refine(c.get(), request, &response).error_code(), code) << robot.substr(0, 20) << "/" << object;
    v1::EvaluateRequest evaluate;
    evaluate.set_robot_id(robot);
    evaluate.set_object_id(object);
    *evaluate.add_grasps() = good_candidate();
    v1::EvaluateResponse evaluated;
    auto c2 = context();
    EXPECT_EQ(stub_->Evaluate(c2.get(), evaluate, &evaluated).error_code(), code) << robot.substr(0, 20);
  }
  {
    v1::GetObjectRequest request;
    request.set_object_id("sha256:ffff");
    v1::ObjectInfo info;
    auto c = context();
    EXPECT_EQ(stub_->GetObject(c.get(), request, &info).error_code(), grpc::StatusCode::NOT_FOUND);
  }
  // A stream that starts with a candidate; a stream with a second setup and a short candidate
  // among good ones (answered in band, the others get results).
  {
    auto c = context();
    auto stream = stub_->RefineStream(c.get());
    v1::RefineStreamRequest message;
    *message.mutable_candidate() = good_candidate();
    stream->Write(message);
    stream->WritesDone();
    v1::RefineStreamResponse answer;
    while (stream->Read(&answer)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }
  {
    auto c = context(120);
    auto stream = stub_->RefineStream(c.get());
    v1::RefineStreamRequest setup;
    setup.mutable_setup()->set_robot_id("allegro_rh");
    setup.mutable_setup()->set_object_id("sphere");
    *setup.mutable_setup()->mutable_options() = fast_options();
    ASSERT_TRUE(stream->Write(setup));
    v1::RefineStreamRequest good;
    *good.mutable_candidate() = good_candidate();
    v1::RefineStreamRequest short_q = good;
    short_q.mutable_candidate()->mutable_q()->mutable_values()->RemoveLast();
    v1::RefineStreamRequest nan_q = good;
    nan_q.mutable_candidate()->mutable_q()->set_values(7, kNaN);
    for (const v1::RefineStreamRequest* m : {&good, &setup, &short_q, &good, &nan_q, &good}) ASSERT_TRUE(stream->Write(*m));
    stream->WritesDone();
    std::vector<int> kinds(6, -1);  // 1 result, 0 error
    v1::RefineStreamResponse answer;
    while (stream->Read(&answer)) {
      ASSERT_LT(answer.candidate_index(), 6u);
      kinds[answer.candidate_index()] = answer.has_result() ? 1 : 0;
    }
    EXPECT_TRUE(stream->Finish().ok());
    EXPECT_EQ(kinds, (std::vector<int>{1, 0, 0, 1, 0, 1}));
  }
  expect_alive("wrong lengths, unknown ids, malformed streams");
}

TEST_F(AdversarialServer, MalformedUrdfsAndHandSpecsAreRefusedQuickly) {
  const std::string urdf = two_link_urdf("cube.ply");
  const std::vector<std::pair<std::string, std::string>> mesh{{"cube.ply", kCubePly}};
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 5000; ++i) deep += "<a>";
  for (int i = 0; i < 5000; ++i) deep += "</a>";
  deep += "</robot>";
  const std::vector<std::pair<std::string, std::string>> urdfs{
      {"garbage", "\x01\x02\x03 not xml"},
      {"truncated", urdf.substr(0, urdf.size() / 2)},
      {"deeply nested", deep},
      {"no links", "<robot name=\"r\"/>"},
      {"a loop", replaced(urdf, "<child link=\"tip\"/>", "<child link=\"base\"/>")},
      {"a NaN origin", replaced(urdf, "xyz=\"0 0 0.1\"", "xyz=\"0 nan 0.1\"")},
      {"a huge origin", replaced(urdf, "xyz=\"0 0 0.1\"", "xyz=\"0 1e300 0.1\"")},
      {"huge limits", replaced(urdf, "lower=\"-1\"", "lower=\"-1e300\"")},
      {"a zero axis", replaced(urdf, "xyz=\"0 1 0\"", "xyz=\"0 0 0\"")},
      {"a huge mesh scale", replaced(urdf, "filename=\"cube.ply\"", "filename=\"cube.ply\" scale=\"1e300 1 1\"")},
      {"a missing mesh", replaced(urdf, "cube.ply", "absent.ply")},
      {"a 100 kB unknown link name (echoed into the message)",
       replaced(urdf, "<parent link=\"base\"/>", "<parent link=\"" + std::string(100000, 'n') + "\"/>")},
      {"100000 links", chain_urdf(100000)},
      {"300 links", chain_urdf(300)},
  };
  for (const auto& [what, text] : urdfs) {
    const auto start = Clock::now();
    const grpc::Status status = register_robot(text, kTwoLinkSpec, mesh);
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << what << ": " << describe(status);
    EXPECT_LT(seconds, 10.0) << what;  // a generous bound: refusals do no quadratic work
  }
  expect_alive("malformed URDFs");
  std::string deep_json;
  for (int i = 0; i < 200000; ++i) deep_json += '[';
  for (int i = 0; i < 200000; ++i) deep_json += ']';
  const std::vector<std::pair<std::string, std::string>> specs{
      {"not JSON", "{\"name\": "},
      {"deep nesting", deep_json},
      {"a NaN radius", replaced(kTwoLinkSpec, "\"radius\": 0.01", "\"radius\": NaN")},
      {"a huge radius", replaced(kTwoLinkSpec, "\"radius\": 0.01", "\"radius\": 1e300")},
      {"a huge contact point", replaced(kTwoLinkSpec, "[0, 0, 0.01]", "[0, 0, 1e300]")},
      {"an unknown link", replaced(kTwoLinkSpec, "\"link\": \"tip\"", "\"link\": \"nowhere\"")},
      {"2 MiB", std::string(2 << 20, ' ') + kTwoLinkSpec},
  };
  for (const auto& [what, text] : specs) {
    const grpc::Status status = register_robot(urdf, text, mesh);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << what << ": " << describe(status);
  }
  expect_alive("malformed hand specs");
}

TEST_F(AdversarialServer, MalformedMeshBytesOfEveryFormatAreInvalidArgument) {
  std::mt19937_64 rng(12);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(rng());
  std::string binary_stl_lie(84, '\0');  // header + a count of 1e9 triangles, no data
  const std::uint32_t lie = 1'000'000'000;
  std::memcpy(binary_stl_lie.data() + 80, &lie, sizeof lie);
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {"obj", "noise", noise},
      {"obj", "faces out of range", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999\n"},
      {"obj", "negative indices", "v 0 0 0\nf -5 -6 -7\n"},
      {"stl", "noise", noise},
      {"stl", "binary count lie", binary_stl_lie},
      {"stl", "truncated ascii", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"},
      {"ply", "noise", noise},
      {"ply", "face index out of range", kBadIndexPly},
      {"ply", "4e9 faces declared", replaced(kBadIndexPly, "element face 1", "element face 4000000000")},
      {"ply", "4e9 vertices declared", replaced(kBadIndexPly, "element vertex 3", "element vertex 4000000000")},
      {"ply", "binary truncated", "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n\x01\x02"},
      {"off", "noise", noise},
      {"off", "4e9 faces declared", "OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"},
      {"off", "index out of range", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"},
      {"gltf", "noise", noise},
      {"gltf", "not an object", "[1, 2, 3]"},
      {"gltf", "deep nesting", std::string(100000, '[') + std::string(100000, ']')},
      {"gltf", "byteLength beyond the upload", gltf_with_buffer_uri("data:application/octet-stream;base64,AAAA", 1u << 30)},
      {"gltf", "accessor count lie", replaced(gltf_with_buffer_uri("data:application/octet-stream;base64," +
                                                                   base64(tetrahedron_buffer())),
                                              "\"count\":12", "\"count\":4000000000")},
      {"glb", "noise", noise},
      {"glb", "chunk type lie", replaced(glb_with_json("{}"), "JSON", "JSOM")},
      {"glb", "JSON chunk past the end", glb_with_json("{}").substr(0, 18)},
      {"dae", "unsupported format", "<COLLADA/>"},
      {"fbx", "unsupported format", noise},
      {"", "no format", kCubeObj},
      {"../../etc/passwd", "a path as format", kCubeObj},
  };
  for (const auto& [format, what, bytes] : cases) {
    const grpc::Status status = register_object(bytes, format);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << format << " " << what << ": " << describe(status);
    // The same bytes as a convex piece of a good mesh.
    v1::RegisterObjectRequest request;
    request.mutable_mesh()->set_data(kCubeObj);
    request.mutable_mesh()->set_format("obj");
    v1::MeshSource* piece = request.add_convex_pieces();
    piece->set_data(bytes);
    piece->set_format(format);
    v1::RegisterObjectResponse response;
    auto c = context();
    const grpc::Status piece_status = stub_->RegisterObject(c.get(), request, &response);
    EXPECT_EQ(piece_status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << "piece " << format << " " << what;
  }
  expect_alive("malformed mesh bytes");
}

TEST_F(AdversarialServer, MessagesBeyondTheLimitAreRefusedAndTheServerGoesOn) {
  v1::RegisterObjectRequest request;
  request.mutable_mesh()->set_data(std::string((65u << 20), 'v'));
  request.mutable_mesh()->set_format("obj");
  v1::RegisterObjectResponse response;
  auto c = context();
  const grpc::Status status = stub_->RegisterObject(c.get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << describe(status);
  expect_alive("a 65 MiB message");
}

// The C++ client library: an exception from the user's refine_stream callback reaches the
// caller unchanged (it used to unwind past a joinable std::thread: std::terminate).
TEST_F(AdversarialServer, AClientCallbackThatThrowsPropagatesCleanly) {
  struct CallbackFailure {};
  frogger::ClientOptions options;
  options.target = server_->target();
  options.connect_timeout = std::chrono::milliseconds(10000);
  frogger::Client client(options);
  v1::RefineSetup setup;
  setup.set_robot_id("allegro_rh");
  setup.set_object_id("sphere");
  *setup.mutable_options() = fast_options();
  const std::vector<v1::Candidate> candidates(6, good_candidate());
  int calls = 0;
  EXPECT_THROW(client.refine_stream(setup, candidates, 2,
                                    [&](const v1::RefineStreamResponse&) {
                                      ++calls;
                                      throw CallbackFailure{};
                                    }),
               CallbackFailure);
  EXPECT_EQ(calls, 1);
  expect_alive("a client callback that throws");
}

// The C++ client library's refine_stream from a source: candidates are drawn lazily (never more
// than the window ahead of the answers), every one is answered, and a source that throws ends
// the stream with its exception rethrown to the caller (not std::terminate).
TEST_F(AdversarialServer, AClientStreamFromASourceIsLazyAndASourceThatThrowsPropagates) {
  struct SourceFailure {};
  frogger::ClientOptions options;
  options.target = server_->target();
  options.connect_timeout = std::chrono::milliseconds(10000);
  frogger::Client client(options);
  v1::RefineSetup setup;
  setup.set_robot_id("allegro_rh");
  setup.set_object_id("sphere");
  *setup.mutable_options() = fast_options();
  std::atomic<int> drawn{0};
  std::atomic<int> answers{0};
  std::atomic<int> most_ahead{0};
  std::set<std::uint32_t> indices;
  client.refine_stream(
      setup,
      [&](v1::Candidate& candidate) {
        if (drawn == 5) return false;
        most_ahead = std::max(most_ahead.load(), drawn - answers);
        candidate = good_candidate();
        ++drawn;
        return true;
      },
      2,
      [&](const v1::RefineStreamResponse& answer) {
        ++answers;
        indices.insert(answer.candidate_index());
        EXPECT_FALSE(answer.has_error()) << answer.error().message();
      });
  EXPECT_EQ(answers.load(), 5);
  EXPECT_EQ(indices, (std::set<std::uint32_t>{0, 1, 2, 3, 4}));
  EXPECT_LE(most_ahead.load(), 2);

  int received = 0;
  int calls = 0;
  EXPECT_THROW(client.refine_stream(
                   setup,
                   [&](v1::Candidate& candidate) {
                     if (++calls == 3) throw SourceFailure{};
                     candidate = good_candidate();
                     return true;
                   },
                   1, [&](const v1::RefineStreamResponse&) { ++received; }),
               SourceFailure);
  EXPECT_EQ(calls, 3);
  EXPECT_LE(received, 2);
  expect_alive("a client source that throws");
}

// The C++ client's register_robot_files reads the URDF's <mesh> references as XML: a
// commented-out <mesh> of a missing file is not a reference (a text scan tried to upload it), a
// single-quoted filename after a '>' inside another attribute is one, malformed XML is refused.
TEST_F(AdversarialServer, AClientReadsUrdfMeshReferencesAsXml) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::temp_directory_path() / ("frogger_urdf_xml_" + std::to_string(::getpid()));
  fs::create_directories(folder / "meshes");
  const fs::path assets = fs::path(FROGGER_ASSETS_DIR) / "robots" / "allegro_rh";
  std::ifstream in(assets / "allegro_rh.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string palm = "<link name=\"algr_rh_palm\">";
  const std::size_t at = urdf.find(palm);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, palm.size(),
               "<!-- <mesh filename=\"meshes/no_such_mesh.stl\"/> -->\n" + palm +
                   "\n<visual name='a>b'><geometry><mesh filename='package://allegro/meshes/box.obj'/>"
                   "</geometry></visual>");
  std::ofstream(folder / "hand.urdf") << urdf;
  std::ofstream(folder / "meshes" / "box.obj") << kCubeObj;
  frogger::ClientOptions options;
  options.target = server_->target();
  options.connect_timeout = std::chrono::milliseconds(10000);
  frogger::Client client(options);
  std::string id;
  EXPECT_NO_THROW(id = client.register_robot_files((folder / "hand.urdf").string(),
                                                   (assets / "allegro_rh.hand.json").string()));
  EXPECT_EQ(id.rfind("sha256:", 0), 0u) << id;
  std::ofstream(folder / "broken.urdf") << "<robot name='r'><link name='a'></robot>";
  try {
    client.register_robot_files((folder / "broken.urdf").string(), (assets / "allegro_rh.hand.json").string());
    ADD_FAILURE() << "a malformed URDF was accepted";
  } catch (const frogger::ClientError& error) {
    EXPECT_EQ(error.code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(std::string(error.what()).find("not well-formed XML"), std::string::npos) << error.what();
  }
  fs::remove_all(folder);
  expect_alive("a URDF with commented-out and quoted mesh references");
}

// Observation 5: a model larger than the whole budget is refused at registration.
TEST(AdversarialServerBudget, AModelLargerThanTheCacheBudgetIsResourceExhausted) {
  ServerProcess server(server_args("1"));
  ASSERT_FALSE(server.target().empty());
  auto stub = v1::GraspService::NewStub(grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
  const std::string big = uv_sphere_obj(201, 200, 0.05);  // 80 000 triangles
  v1::RegisterObjectRequest request;
  request.mutable_mesh()->set_data(big);
  request.mutable_mesh()->set_format("obj");
  v1::RegisterObjectResponse response;
  grpc::ClientContext c1;
  const grpc::Status status = stub->RegisterObject(&c1, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << describe(status);
  EXPECT_NE(status.error_message().find("cache-mb"), std::string::npos) << status.error_message();
  EXPECT_NE(status.error_message().find("1.0 MiB"), std::string::npos) << status.error_message();
  // Larger than the whole budget: retrying cannot help, so no RetryInfo.
  EXPECT_FALSE(frogger::ClientError("RegisterObject", status).retry_delay().has_value());
  // A model that fits registers and stays usable.
  request.mutable_mesh()->set_data(kCubeObj);
  grpc::ClientContext c2;
  const grpc::Status small = stub->RegisterObject(&c2, request, &response);
  ASSERT_TRUE(small.ok()) << describe(small);
  v1::GetObjectRequest get;
  get.set_object_id(response.object_id());
  v1::ObjectInfo info;
  grpc::ClientContext c3;
  EXPECT_TRUE(stub->GetObject(&c3, get, &info).ok());
  EXPECT_EQ(server.terminate(std::chrono::seconds(20)), 0);
}

// A mesh whose upload fits the budget but whose built model does not (with the FCL BVH each
// scene of it builds): refused at registration with RESOURCE_EXHAUSTED stating the budget,
// before the expensive build, and the server goes on.
TEST(AdversarialServerBudget, AMeshWhoseUploadFitsButWhoseBuiltModelDoesNotIsResourceExhausted) {
  ServerProcess server(server_args("8"));
  ASSERT_FALSE(server.target().empty());
  auto stub = v1::GraspService::NewStub(grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
  const std::string mesh = uv_sphere_obj(100, 101, 0.05);  // 20 000 triangles
  ASSERT_LT(mesh.size(), std::size_t{1} << 20);           // the upload: well inside 8 MiB
  v1::RegisterObjectRequest request;
  request.mutable_mesh()->set_data(mesh);
  request.mutable_mesh()->set_format("obj");
  v1::RegisterObjectResponse response;
  grpc::ClientContext c1;
  const grpc::Status status = stub->RegisterObject(&c1, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << describe(status);
  EXPECT_NE(status.error_message().find("--cache-mb: 8.0 MiB"), std::string::npos) << status.error_message();
  EXPECT_NE(status.error_message().find("triangles) with the collision BVH"), std::string::npos) << status.error_message();
  EXPECT_EQ(status.error_message().find("upload"), std::string::npos) << status.error_message();
  // Nothing was kept, and a small model still registers and serves.
  v1::ListModelsResponse models;
  grpc::ClientContext c2;
  ASSERT_TRUE(stub->ListModels(&c2, v1::ListModelsRequest(), &models).ok());
  for (const v1::ObjectInfo& object : models.objects()) EXPECT_TRUE(object.builtin()) << object.object_id();
  request.mutable_mesh()->set_data(kCubeObj);
  grpc::ClientContext c3;
  EXPECT_TRUE(stub->RegisterObject(&c3, request, &response).ok());
  EXPECT_EQ(server.terminate(std::chrono::seconds(20)), 0);
}

// Scenes are charged to the same budget as the models: a scene that cannot fit next to its
// model is RESOURCE_EXHAUSTED naming the budget (not NOT_FOUND, not an OK answer past the
// budget); under a budget with room for one scene, requests at several object poses (one scene
// each) all succeed, each evicting the scene before it.
TEST(AdversarialServerBudget, ScenesAreChargedToTheCacheBudget) {
  const std::string mesh = uv_sphere_obj(100, 101, 0.05);  // 20 000 triangles: ~6 MiB model, ~17 MiB scene
  const auto refine_at = [](v1::GraspService::Stub& stub, const std::string& object_id, double x,
                            const v1::RobotInfo& allegro) {
    v1::RefineRequest request;
    request.set_robot_id("allegro_rh");
    request.set_object_id(object_id);
    request.mutable_options()->set_max_evaluations(5);
    request.mutable_object_pose()->mutable_position()->set_x(x);
    request.mutable_object_pose()->mutable_orientation()->set_w(1.0);
    v1::Candidate* candidate = request.add_candidates();
    for (int i = 0; i < allegro.nominal_q_size(); ++i) candidate->mutable_q()->add_values(allegro.nominal_q(i));
    candidate->mutable_q()->set_values(2, 0.15);
    v1::RefineResponse response;
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    grpc::Status status = stub.Refine(&context, request, &response);
    if (status.ok() && (response.results_size() != 1 || response.results(0).has_error())) {
      status = grpc::Status(grpc::StatusCode::UNKNOWN, response.results_size() == 1 ? response.results(0).error().message() : "no result");
    }
    return status;
  };
  for (const auto& [cache_mb, fits] : {std::pair<std::string, bool>{"20", false}, {"36", true}}) {
    SCOPED_TRACE("--cache-mb " + cache_mb);
    ServerProcess server(server_args(cache_mb));
    ASSERT_FALSE(server.target().empty());
    auto stub = v1::GraspService::NewStub(grpc::CreateChannel(server.target(), grpc::InsecureChannelCredentials()));
    v1::RobotInfo allegro;
    {
      grpc::ClientContext context;
      v1::GetRobotRequest get;
      get.set_robot_id("allegro_rh");
      ASSERT_TRUE(stub->GetRobot(&context, get, &allegro).ok());
    }
    v1::RegisterObjectRequest request;
    request.mutable_mesh()->set_data(mesh);
    request.mutable_mesh()->set_format("obj");
    v1::RegisterObjectResponse registered;
    grpc::ClientContext c1;
    const grpc::Status registration = stub->RegisterObject(&c1, request, &registered);
    ASSERT_TRUE(registration.ok()) << describe(registration);
    if (!fits) {
      const grpc::Status status = refine_at(*stub, registered.object_id(), 0.0, allegro);
      EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << describe(status);
      EXPECT_NE(status.error_message().find("--cache-mb: 20.0 MiB"), std::string::npos) << status.error_message();
      EXPECT_NE(status.error_message().find("scene"), std::string::npos) << status.error_message();
    } else {
      for (int pose = 0; pose < 4; ++pose) {
        const grpc::Status status = refine_at(*stub, registered.object_id(), 0.001 * pose, allegro);
        EXPECT_TRUE(status.ok()) << "pose " << pose << ": " << describe(status);
      }
    }
    // The model stays registered and a built-in scene still serves.
    v1::GetObjectRequest get;
    get.set_object_id(registered.object_id());
    v1::ObjectInfo info;
    grpc::ClientContext c2;
    EXPECT_TRUE(stub->GetObject(&c2, get, &info).ok());
    EXPECT_TRUE(refine_at(*stub, "sphere", 0.0, allegro).ok());
    EXPECT_EQ(server.terminate(std::chrono::seconds(20)), 0);
  }
}

// In-flight registrations can be cancelled: a 400 000-triangle mesh whose deadline passes
// while it builds answers DEADLINE_EXCEEDED, and the server stops building at the next stage
// boundary (parse, counts, model, convex pieces) instead of finishing a build nobody waits
// for: nothing of it is cached, the server goes idle, and it goes on serving.
TEST(AdversarialServerCancel, ARegistrationWhoseDeadlinePassesStopsBuildingAndTheServerGoesOn) {
  ServerProcess server(server_args("2048"));
  ASSERT_FALSE(server.target().empty());
  grpc::ChannelArguments args;
  args.SetMaxSendMessageSize(-1);
  auto stub = v1::GraspService::NewStub(
      grpc::CreateCustomChannel(server.target(), grpc::InsecureChannelCredentials(), args));
  const std::string mesh = uv_sphere_obj(400, 501, 0.05);  // 400 800 triangles, ~17 MB of OBJ
  v1::RegisterObjectRequest request;
  request.mutable_mesh()->set_data(mesh);
  request.mutable_mesh()->set_format("obj");
  v1::RegisterObjectResponse response;
  ASSERT_GT(seconds_until_idle(server.pid(), Clock::now(), std::chrono::seconds(30)), 0.0) << "busy before the test";

  const auto start = Clock::now();
  grpc::ClientContext cancelled;
  cancelled.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(400));
  const grpc::Status status = stub->RegisterObject(&cancelled, request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << describe(status);
  const double idle_after = seconds_until_idle(server.pid(), start, std::chrono::seconds(60));
  ASSERT_GT(idle_after, 0.0) << "the server was still busy a minute after the deadline";

  // The same registration with time to finish: nothing of the cancelled one was cached, so it
  // builds from the start; its time is what the cancelled one would have cost.
  const auto full_start = Clock::now();
  grpc::ClientContext patient;
  patient.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(300));
  const grpc::Status full = stub->RegisterObject(&patient, request, &response);
  const double full_s = std::chrono::duration<double>(Clock::now() - full_start).count();
  ASSERT_TRUE(full.ok()) << describe(full);
  EXPECT_FALSE(response.already_registered());
  // How much of the build the cancellation saves depends on the parse's share of it (the parse
  // stage cannot be interrupted): printed for the record, not asserted (a wall-clock ratio on a
  // loaded 2-core machine is a timing test: 0.80 s vs 5.08 s in one run, 2.01 s vs 2.33 s in
  // another under ctest -j2).
  std::printf("cancelled registration: idle %.2f s after its start; a full build took %.2f s\n", idle_after, full_s);
  EXPECT_EQ(server.terminate(std::chrono::seconds(20)), 0);
}

}  // namespace
