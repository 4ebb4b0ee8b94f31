// The hardened mesh loader (issue 12): the sealed IO system never touches the file system, the
// format allowlist, external references refused the same way whether the file exists or not,
// declared sizes checked before parsing, index / NaN / range checks, and CLI files read through
// the same sealed path. Robot link meshes (convex_hull_of_mesh) use the same loader.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "common/error.hpp"
#include "object/mesh_loading.hpp"
#include "object/sealed_io_system.hpp"
#include "robot/convex_hull.hpp"

namespace frogger {
namespace {

const char* const kCubeObj =
    "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
    "f 4 1 5\nf 4 5 8\n";

std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(SealedIOSystem, ServesOnlyItsOwnFileAndRecordsEveryOtherName) {
  const std::string data = "abcdef";
  SealedIOSystem io("upload.obj", data.data(), data.size());
  EXPECT_TRUE(io.Exists("upload.obj"));
  for (const char* name : {"/etc/passwd", "../../etc/passwd", "file:///etc/passwd", "/", "."}) {
    EXPECT_FALSE(io.Exists(name)) << name;
    EXPECT_EQ(io.Open(name, "rb"), nullptr) << name;
  }
  EXPECT_EQ(io.Open("upload.obj", "wb"), nullptr);  // read only
  EXPECT_FALSE(io.CreateDirectory("/tmp/frogger_sealed_should_not_exist"));
  EXPECT_FALSE(std::filesystem::exists("/tmp/frogger_sealed_should_not_exist"));
  EXPECT_FALSE(io.DeleteFile("/tmp"));
  EXPECT_EQ(io.refused().front(), "/etc/passwd");

  Assimp::IOStream* stream = io.Open("upload.obj", "rb");
  ASSERT_NE(stream, nullptr);
  char buffer[8] = {};
  EXPECT_EQ(stream->FileSize(), data.size());
  EXPECT_EQ(stream->Read(buffer, 4, 1), 1u);
  EXPECT_EQ(std::string(buffer, 4), "abcd");
  EXPECT_EQ(stream->Read(buffer, 4, 1), 0u);  // only 2 bytes left: no whole element
  EXPECT_EQ(stream->Read(buffer, 0, 5), 0u);  // a zero element size reads nothing
  EXPECT_EQ(stream->Seek(1, aiOrigin_END), aiReturn_SUCCESS);
  EXPECT_EQ(stream->Tell(), data.size() - 1);
  EXPECT_EQ(stream->Seek(100, aiOrigin_SET), aiReturn_FAILURE);
  io.Close(stream);
}

TEST(MeshLoader, TheFormatAllowlistIsEnforced) {
  EXPECT_EQ(supported_mesh_formats(), (std::vector<std::string>{"obj", "stl", "ply", "off", "gltf", "glb"}));
  for (const std::string& format : supported_mesh_formats()) EXPECT_TRUE(is_mesh_format_supported(format)) << format;
  for (const char* format : {"dae", "fbx", "3ds", "x3d", "blend", "3mf", "xml", "", "obj/../../x"}) {
    EXPECT_FALSE(is_mesh_format_supported(format)) << format;
  }
  // A COLLADA document named .obj is read by the OBJ reader only (no content sniffing reaches
  // the COLLADA reader): it has no triangles.
  const std::string collada = "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\"></COLLADA>";
  EXPECT_NE(error_of([&] { read_mesh_bytes(collada, "obj", {}); }).find("mesh bytes (format 'obj')"), std::string::npos);
  EXPECT_NE(error_of([&] { read_mesh_bytes(collada, "dae", {}); }).find("unknown mesh format 'dae'"), std::string::npos);
}

std::string gltf_with_uri(const std::string& uri) {
  return R"({"asset":{"version":"2.0"},"buffers":[{"uri":")" + uri +
         R"(","byteLength":36}],"bufferViews":[{"buffer":0,"byteLength":36}],)"
         R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}],)"
         R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})";
}

TEST(MeshLoader, ExternalReferencesAreRefusedAlikeWhetherOrNotTheFileExists) {
  const auto existing = std::filesystem::temp_directory_path() / "frogger_loader_existing.bin";
  std::ofstream(existing, std::ios::binary) << std::string(36, '\0');
  const std::string missing = (std::filesystem::temp_directory_path() / "frogger_loader_missing.bin").string();
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {existing.string(), missing},
           {"file://" + existing.string(), "file://" + missing},
           {"../../../../../../.." + existing.string(), "../../../../../../.." + missing},
           {existing.filename().string(), "frogger_loader_missing.bin"}}) {
    const std::string ea = error_of([&] { read_mesh_bytes(gltf_with_uri(a), "gltf", {}); });
    const std::string eb = error_of([&] { read_mesh_bytes(gltf_with_uri(b), "gltf", {}); });
    EXPECT_NE(ea.find("external"), std::string::npos) << ea;
    EXPECT_EQ(replaced(ea, a, "<uri>"), replaced(eb, b, "<uri>"));
  }
  // An OBJ's mtllib is ignored, existing or not; the mesh loads the same.
  const TriangleMesh with_existing = read_mesh_bytes("mtllib " + existing.string() + "\n" + kCubeObj, "obj", {});
  const TriangleMesh with_missing = read_mesh_bytes("mtllib " + missing + "\n" + kCubeObj, "obj", {});
  EXPECT_EQ(with_existing.faces.size(), 12u);
  EXPECT_EQ(with_existing.vertices, with_missing.vertices);
  std::filesystem::remove(existing);
}

TEST(MeshLoader, PlyHeaderMustFollowTheGrammar) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string elements =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string good = "ply\nformat ascii 1.0\ncomment made here\n" + elements + "end_header\n" + body;
  EXPECT_EQ(read_mesh_bytes(good, "ply", {}).faces.size(), 1u);
  // CRLF line ends are PLY too.
  std::string crlf;
  for (const char c : good) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  EXPECT_EQ(read_mesh_bytes(crlf, "ply", {}).faces.size(), 1u);
  const auto refused = [&](const std::string& bytes, const std::string& reason) {
    const std::string error = error_of([&] { read_mesh_bytes(bytes, "ply", {}); });
    EXPECT_NE(error.find(reason), std::string::npos) << "expected '" << reason << "', got: " << error;
  };
  refused("plyx\nformat ascii 1.0\n" + elements + "end_header\n" + body, "must start with a line 'ply'");
  refused("ply\nformat ascii 1.0\n" + elements, "no end_header");
  refused("ply\nformat ascii 1.0\n" + elements + body, "unknown keyword '0'");
  refused("ply\nformat ascii 2.0\n" + elements + "end_header\n" + body, "format must be");
  refused("ply\nformat binary_lio le\n" + elements + "end_header\n" + body, "format must be");
  refused("ply\n" + elements + "end_header\n" + body, "'element' before the 'format' line");
  refused("ply\nformat ascii 1.0\nproperty float x\n" + elements + "end_header\n" + body,
          "'property' before any 'element'");
  refused("ply\nformat ascii 1.0\n" + elements + "property quad w\nend_header\n" + body, "a property line is");
  refused("ply\nformat ascii 1.0\n" + elements + "vertices 3\nend_header\n" + body, "unknown keyword 'vertices'");
  refused("ply\nformat ascii 1.0\ncomment \x84\x84\n" + elements + "end_header\n" + body, "not printable ASCII");
  refused("ply\nformat ascii 1.0\nend_header\n" + body, "declares no elements");
  // The header that made assimp's PLY reader loop (a libFuzzer timeout in CI).
  refused(std::string("ply$clr.diffuse\nformat binary_lio le\xa8ply\n\x90\x9cy\nformat ascii 1\n"
                      "element .0v\nelement vererttee"),
          "must start with a line 'ply'");
}

TEST(MeshLoader, DeclaredSizesAreCheckedBeforeParsing) {
  MeshLoadOptions small;
  small.max_triangles = 10;
  small.max_vertices = 30;
  EXPECT_NE(error_of([&] { read_mesh_bytes(kCubeObj, "obj", small); }).find("max_triangles"), std::string::npos);
  const std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  EXPECT_NE(error_of([&] { read_mesh_bytes(ply_header, "ply", {}); }).find("can hold"), std::string::npos);
  EXPECT_NE(error_of([&] { read_mesh_bytes("OFF\n3 4000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "off", {}); })
                .find("can hold"),
            std::string::npos);
  std::string stl(84, '\0');
  const std::uint32_t lie = 1'000'000;
  std::memcpy(stl.data() + 80, &lie, sizeof lie);
  EXPECT_NE(error_of([&] { read_mesh_bytes(stl, "stl", {}); }).find("binary STL declares"), std::string::npos);
  MeshLoadOptions tiny;
  tiny.max_bytes = 16;
  EXPECT_NE(error_of([&] { read_mesh_bytes(kCubeObj, "obj", tiny); }).find("max_bytes"), std::string::npos);
  EXPECT_NE(error_of([&] { read_mesh_bytes(std::string(1000, '[') + std::string(1000, ']'), "gltf", {}); })
                .find("nests deeper"),
            std::string::npos);
}

TEST(MeshLoader, IndicesCoordinatesAndScaleAreChecked) {
  const char* const bad_index_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 100000\n";
  EXPECT_NE(error_of([&] { read_mesh_bytes(bad_index_ply, "ply", {}); }).find("mesh bytes (format 'ply')"),
            std::string::npos);
  EXPECT_NE(error_of([&] { read_mesh_bytes(replaced(kCubeObj, "v 1 1 1", "v 1e30 1 1"), "obj", {}); })
                .find("from the origin"),
            std::string::npos);
  MeshLoadOptions huge_scale;
  huge_scale.scale = 1e5;  // a 2 m cube becomes 200 km
  EXPECT_NE(error_of([&] { read_mesh_bytes(kCubeObj, "obj", huge_scale); }).find("check the scale"), std::string::npos);
  huge_scale.scale = 1e300;
  EXPECT_NE(error_of([&] { read_mesh_bytes(kCubeObj, "obj", huge_scale); }).find("MeshLoadOptions.scale"), std::string::npos);
}

TEST(MeshLoader, RobotLinkMeshesGoThroughTheSameLoader) {
  // Observation 1 of issue 12: once a SIGSEGV inside assimp on this robot path.
  const char* const bad_index_ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 100000\n";
  EXPECT_NE(error_of([&] { convex_hull_of_mesh(bad_index_ply, "meshes/tip.ply", Eigen::Vector3d::Ones()); })
                .find("mesh 'meshes/tip.ply'"),
            std::string::npos);
  EXPECT_NE(error_of([&] { convex_hull_of_mesh(gltf_with_uri("/etc/passwd"), "tip.gltf", Eigen::Vector3d::Ones()); })
                .find("external"),
            std::string::npos);
  EXPECT_NE(error_of([&] { convex_hull_of_mesh(kCubeObj, "tip.dae", Eigen::Vector3d::Ones()); }).find("unknown mesh format"),
            std::string::npos);
  const ConvexHull hull = convex_hull_of_mesh(kCubeObj, "tip.obj", Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(hull.vertices.size(), 8u);
  for (const Eigen::Vector3d& v : hull.vertices) {
    EXPECT_NEAR(std::abs(v.y()), 0.02, 1e-12);
  }
}

TEST(MeshLoader, CliFilesAreReadIntoMemoryAndSealedToo) {
  const auto directory = std::filesystem::temp_directory_path() / "frogger_loader_cli";
  std::filesystem::create_directories(directory);
  std::ofstream(directory / "cube.obj") << "mtllib cube.mtl\n" << kCubeObj;
  // The material file exists next to it, and is still not read (nor needed).
  std::ofstream(directory / "cube.mtl") << "newmtl a\nKd 1 0 0\n";
  const TriangleMesh mesh = read_mesh_file(directory / "cube.obj", {});
  EXPECT_EQ(mesh.faces.size(), 12u);
  std::ofstream(directory / "buffer.bin", std::ios::binary) << std::string(36, '\0');
  std::ofstream(directory / "mesh.gltf") << gltf_with_uri("buffer.bin");
  EXPECT_NE(error_of([&] { read_mesh_file(directory / "mesh.gltf", {}); }).find("external"), std::string::npos);
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace frogger
