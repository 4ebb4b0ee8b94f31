#include "object/mesh_loading.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "common/error.hpp"

namespace frogger {
namespace {

// Validation makes assimp reject inconsistent scenes (bad indices) that a malformed file can
// produce. No aiProcess_Triangulate: Debian's assimp keeps internal asserts that abort the
// process on some corrupt files inside that step, so polygons are fanned here instead.
constexpr unsigned kImportFlags = aiProcess_ValidateDataStructure;

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

// Triangles each node instance contributes, to refuse oversized scenes before copying.
std::size_t count_triangles(const aiScene& scene, const aiNode& node, int depth) {
  require(depth < 1000, "mesh scene graph is nested too deeply");
  std::size_t count = 0;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    if (node.mMeshes[i] >= scene.mNumMeshes) continue;
    const aiMesh& part = *scene.mMeshes[node.mMeshes[i]];
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      if (part.mFaces[f].mNumIndices >= 3) count += part.mFaces[f].mNumIndices - 2;
    }
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) {
    count += count_triangles(scene, *node.mChildren[i], depth + 1);
  }
  return count;
}

void append_node(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_parent,
                 double scale, TriangleMesh& mesh) {
  const Eigen::Matrix4d X_node = X_parent * to_eigen(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    if (node.mMeshes[i] >= scene.mNumMeshes) continue;
    const aiMesh& part = *scene.mMeshes[node.mMeshes[i]];
    const auto base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      const Eigen::Vector4d local(p.x, p.y, p.z, 1.0);
      mesh.vertices.push_back(scale * (X_node * local).head<3>());
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      // Points and lines carry no surface; polygons become a fan (exact for convex ones).
      for (unsigned k = 2; k < face.mNumIndices; ++k) {
        mesh.faces.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                base + static_cast<int>(face.mIndices[k - 1]),
                                base + static_cast<int>(face.mIndices[k]));
      }
    }
  }
  for (unsigned i = 0; i < node.mNumChildren; ++i) {
    append_node(scene, *node.mChildren[i], X_node, scale, mesh);
  }
}

TriangleMesh scene_to_mesh(const aiScene* scene, const Assimp::Importer& importer,
                           const std::string& source, const MeshLoadOptions& options) {
  require(scene != nullptr, source + ": could not be parsed: " + importer.GetErrorString());
  require(scene->mRootNode != nullptr && scene->mNumMeshes > 0,
          source + ": contains no mesh");
  const std::size_t triangles = count_triangles(*scene, *scene->mRootNode, 0);
  require(triangles > 0, source + ": contains no triangles");
  require(triangles <= options.max_triangles,
          source + ": has " + std::to_string(triangles) + " triangles, more than max_triangles = " +
              std::to_string(options.max_triangles));
  TriangleMesh mesh;
  mesh.faces.reserve(triangles);
  append_node(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), options.scale, mesh);
  require(!mesh.faces.empty(), source + ": contains no triangles");
  return mesh;
}

void require_supported(const std::string& format, const std::string& source) {
  require(!format.empty(), source + ": no format given (expected a file extension such as obj)");
  require(is_mesh_format_supported(format),
          source + ": unknown mesh format '" + format + "' (assimp has no reader for it)");
}

}  // namespace

void validate(const MeshLoadOptions& options) {
  require(std::isfinite(options.scale) && options.scale > 0.0,
          "MeshLoadOptions.scale must be positive and finite, got " + std::to_string(options.scale));
  require(options.max_triangles > 0, "MeshLoadOptions.max_triangles must be positive");
  require(std::isfinite(options.density) && options.density > 0.0,
          "MeshLoadOptions.density must be positive and finite, got " +
              std::to_string(options.density));
}

std::string normalize_format_hint(std::string_view hint) {
  const std::size_t dot = hint.rfind('.');
  if (dot != std::string_view::npos) hint.remove_prefix(dot + 1);
  std::string format(hint);
  std::transform(format.begin(), format.end(), format.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return format;
}

bool is_mesh_format_supported(std::string_view format) {
  if (format.empty() || format.size() > 16) return false;
  const bool plain = std::all_of(format.begin(), format.end(), [](unsigned char c) {
    return std::isalnum(c) != 0;
  });
  if (!plain) return false;
  const Assimp::Importer importer;
  return importer.IsExtensionSupported("." + std::string(format));
}

TriangleMesh read_mesh_file(const std::filesystem::path& path, const MeshLoadOptions& options) {
  validate(options);
  const std::string source = "mesh file '" + path.string() + "'";
  std::error_code error;
  require(std::filesystem::is_regular_file(path, error), source + ": does not exist or is not a file");
  const auto size = std::filesystem::file_size(path, error);
  require(!error, source + ": cannot be read (" + error.message() + ")");
  require(size > 0, source + ": is empty");
  require(std::ifstream(path, std::ios::binary).good(), source + ": cannot be opened for reading");
  require_supported(normalize_format_hint(path.extension().string()), source);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path.string(), kImportFlags);
  return scene_to_mesh(scene, importer, source, options);
}

TriangleMesh read_mesh_bytes(std::string_view bytes, std::string_view format_hint,
                             const MeshLoadOptions& options) {
  validate(options);
  const std::string format = normalize_format_hint(format_hint);
  const std::string source = "mesh bytes (format '" + format + "')";
  require(!bytes.empty(), source + ": is empty");
  require_supported(format, source);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFileFromMemory(bytes.data(), bytes.size(), kImportFlags, format.c_str());
  return scene_to_mesh(scene, importer, source, options);
}

std::string to_obj_text(const TriangleMesh& mesh, std::string_view comment) {
  std::ostringstream out;
  std::istringstream lines{std::string(comment)};
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  char buffer[96];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    std::snprintf(buffer, sizeof(buffer), "v %.9g %.9g %.9g\n", v.x(), v.y(), v.z());
    out << buffer;
  }
  for (const Eigen::Vector3i& f : mesh.faces) {
    out << "f " << f[0] + 1 << ' ' << f[1] + 1 << ' ' << f[2] + 1 << '\n';
  }
  return out.str();
}

}  // namespace frogger
