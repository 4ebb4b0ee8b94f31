#include "object/mesh_loading.hpp"

#include <assimp/BaseImporter.h>
#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "common/error.hpp"
#include "object/mesh_size_precheck.hpp"
#include "object/sealed_io_system.hpp"

namespace frogger {
namespace {

// Validation makes assimp reject inconsistent scenes (bad indices) that a malformed file can
// produce. No aiProcess_Triangulate: Debian's assimp keeps internal asserts that abort the
// process on some corrupt files inside that step, so polygons are fanned here instead.
constexpr unsigned kImportFlags = aiProcess_ValidateDataStructure;

// The name the one in-memory file has inside the sealed IO system.
constexpr const char* kUploadName = "frogger-upload";

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

struct SceneCounts {
  std::size_t vertices = 0;
  std::size_t triangles = 0;
};

// Checks each mesh's arrays and indices (whatever assimp's validation let through) and counts
// what each node instance contributes, to refuse oversized scenes before copying.
void count_node(const aiScene& scene, const aiNode& node, int depth, const std::string& source,
                SceneCounts& counts) {
  require(depth < 256, source + ": mesh scene graph is nested too deeply");
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    if (node.mMeshes == nullptr || node.mMeshes[i] >= scene.mNumMeshes) continue;
    const aiMesh* part = scene.mMeshes[node.mMeshes[i]];
    require(part != nullptr, source + ": a mesh of the scene is missing");
    require(part->mNumVertices == 0 || part->mVertices != nullptr,
            source + ": a mesh has a vertex count but no vertices");
    require(part->mNumFaces == 0 || part->mFaces != nullptr,
            source + ": a mesh has a face count but no faces");
    counts.vertices += part->mNumVertices;
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      require(face.mNumIndices == 0 || face.mIndices != nullptr,
              source + ": face " + std::to_string(f) + " has no indices");
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        require(face.mIndices[k] < part->mNumVertices,
                source + ": face " + std::to_string(f) + " refers to vertex " +
                    std::to_string(face.mIndices[k]) + ", the mesh has " +
                    std::to_string(part->mNumVertices));
      }
      if (face.mNumIndices >= 3) counts.triangles += face.mNumIndices - 2;
    }
  }
  require(node.mNumChildren == 0 || node.mChildren != nullptr,
          source + ": a scene node has a child count but no children");
  for (unsigned i = 0; i < node.mNumChildren; ++i) {
    require(node.mChildren[i] != nullptr, source + ": a scene node has a missing child");
    count_node(scene, *node.mChildren[i], depth + 1, source, counts);
  }
}

void append_node(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_parent,
                 double scale, const std::string& source, TriangleMesh& mesh) {
  const Eigen::Matrix4d X_node = X_parent * to_eigen(node.mTransformation);
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    if (node.mMeshes == nullptr || node.mMeshes[i] >= scene.mNumMeshes) continue;
    const aiMesh& part = *scene.mMeshes[node.mMeshes[i]];
    const auto base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D& p = part.mVertices[v];
      const Eigen::Vector4d local(p.x, p.y, p.z, 1.0);
      const Eigen::Vector3d p_O = scale * (X_node * local).head<3>();
      const std::string vertex = source + ": vertex " + std::to_string(mesh.vertices.size());
      require(p_O.allFinite(), vertex + " is NaN or infinite (after transforms and scale)");
      require(p_O.cwiseAbs().maxCoeff() <= kMaxMeshCoordinate,
              vertex + " lies more than " + std::to_string(static_cast<int>(kMaxMeshCoordinate)) +
                  " m from the origin (after transforms and scale): check the scale");
      mesh.vertices.push_back(p_O);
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
    append_node(scene, *node.mChildren[i], X_node, scale, source, mesh);
  }
}

std::string refusal_note(const SealedIOSystem& io) {
  std::string names;
  for (const std::string& name : io.refused()) {
    if (name == kUploadName || name.rfind(std::string(kUploadName) + ".", 0) == 0) continue;
    names += (names.empty() ? "'" : ", '") + name + "'";
  }
  if (names.empty()) return {};
  return " (it refers to other files: " + names +
         "; external references are refused, files are never read for a mesh: embed the data, "
         "e.g. GLB or data: URIs)";
}

TriangleMesh scene_to_mesh(const aiScene* scene, const Assimp::Importer& importer,
                           const SealedIOSystem& io, const std::string& source,
                           const MeshLoadOptions& options) {
  if (scene == nullptr) {
    std::string reason = importer.GetErrorString();
    if (reason.size() > 300) reason = reason.substr(0, 300) + "...";
    throw InputError(source + ": could not be parsed: " + reason + refusal_note(io));
  }
  require(scene->mRootNode != nullptr && scene->mNumMeshes > 0 && scene->mMeshes != nullptr,
          source + ": contains no mesh");
  SceneCounts counts;
  count_node(*scene, *scene->mRootNode, 0, source, counts);
  require(counts.triangles > 0, source + ": contains no triangles");
  require(counts.triangles <= options.max_triangles,
          source + ": has " + std::to_string(counts.triangles) +
              " triangles, more than max_triangles = " + std::to_string(options.max_triangles));
  require(counts.vertices <= options.max_vertices,
          source + ": has " + std::to_string(counts.vertices) +
              " vertices, more than max_vertices = " + std::to_string(options.max_vertices));
  TriangleMesh mesh;
  mesh.vertices.reserve(counts.vertices);
  mesh.faces.reserve(counts.triangles);
  append_node(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), options.scale, source, mesh);
  require(!mesh.faces.empty(), source + ": contains no triangles");
  return mesh;
}

void require_supported(const std::string& format, const std::string& source) {
  std::string allowed;
  for (const std::string& f : supported_mesh_formats()) allowed += (allowed.empty() ? "" : ", ") + f;
  require(!format.empty(), source + ": no format given (expected a file extension: " + allowed + ")");
  require(is_mesh_format_supported(format),
          source + ": unknown mesh format '" + format.substr(0, 32) + "' (supported: " + allowed +
              ")");
}

// Leaves the importer only the loaders that claim `format`, so that signature-based detection
// cannot hand the bytes to a reader outside the allowlist.
void keep_only_loaders_for(Assimp::Importer& importer, const std::string& format) {
  std::vector<Assimp::BaseImporter*> others;
  for (std::size_t i = 0; i < importer.GetImporterCount(); ++i) {
    Assimp::BaseImporter* loader = importer.GetImporter(i);
    if (loader == nullptr) continue;
    std::set<std::string> extensions;
    loader->GetExtensionList(extensions);
    if (!extensions.contains(format)) others.push_back(loader);
  }
  for (Assimp::BaseImporter* loader : others) {
    // Unregistering hands the loader back to us (the importer deletes only its own list).
    if (importer.UnregisterLoader(loader) == aiReturn_SUCCESS) delete loader;
  }
}

TriangleMesh load_sealed(std::string_view bytes, const std::string& format,
                         const std::string& source, const MeshLoadOptions& options) {
  require(!bytes.empty(), source + ": is empty");
  require(bytes.size() <= options.max_bytes,
          source + ": has " + std::to_string(bytes.size()) + " bytes, more than max_bytes = " +
              std::to_string(options.max_bytes));
  require_supported(format, source);
  precheck_mesh_size(bytes, format, source, {options.max_vertices, options.max_triangles});
  Assimp::Importer importer;
  keep_only_loaders_for(importer, format);
  const std::string name = std::string(kUploadName) + "." + format;
  // The importer owns (and deletes) its IO system; `io` stays valid while `importer` lives.
  auto* io = new SealedIOSystem(name, bytes.data(), bytes.size());
  importer.SetIOHandler(io);
  const aiScene* scene = importer.ReadFile(name, kImportFlags);
  return scene_to_mesh(scene, importer, *io, source, options);
}

}  // namespace

void validate(const MeshLoadOptions& options) {
  require(std::isfinite(options.scale) && options.scale >= 1e-6 && options.scale <= 1e6,
          "MeshLoadOptions.scale must be finite and in [1e-6, 1e6], got " +
              std::to_string(options.scale));
  require(options.max_triangles > 0, "MeshLoadOptions.max_triangles must be positive");
  require(options.max_vertices > 0 && options.max_vertices <= 100'000'000,
          "MeshLoadOptions.max_vertices must be in [1, 1e8]");
  require(options.max_bytes > 0, "MeshLoadOptions.max_bytes must be positive");
  require(std::isfinite(options.density) && options.density > 0.0 && options.density <= 1e5,
          "MeshLoadOptions.density must be finite and in (0, 1e5] kg/m^3, got " +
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

const std::vector<std::string>& supported_mesh_formats() {
  static const std::vector<std::string> formats{"obj", "stl", "ply", "off", "gltf", "glb"};
  return formats;
}

bool is_mesh_format_supported(std::string_view format) {
  const auto& allowed = supported_mesh_formats();
  if (std::find(allowed.begin(), allowed.end(), format) == allowed.end()) return false;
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
  require(size <= options.max_bytes, source + ": has " + std::to_string(size) +
                                         " bytes, more than max_bytes = " +
                                         std::to_string(options.max_bytes));
  require_supported(normalize_format_hint(path.extension().string()), source);
  std::ifstream stream(path, std::ios::binary);
  require(stream.good(), source + ": cannot be opened for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  stream.read(bytes.data(), static_cast<std::streamsize>(size));
  require(static_cast<std::uintmax_t>(stream.gcount()) == size, source + ": could not be read whole");
  return load_sealed(bytes, normalize_format_hint(path.extension().string()), source, options);
}

TriangleMesh read_mesh_bytes(std::string_view bytes, std::string_view format_hint,
                             const MeshLoadOptions& options, std::string_view what) {
  validate(options);
  const std::string format = normalize_format_hint(format_hint);
  const std::string source =
      what.empty() ? "mesh bytes (format '" + format.substr(0, 16) + "')" : std::string(what);
  return load_sealed(bytes, format, source, options);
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
