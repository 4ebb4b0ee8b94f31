#include "object/convex_piece_files.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "common/error.hpp"

namespace frogger {
namespace {

bool is_piece_file(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".off";
}

}  // namespace

std::filesystem::path find_convex_pieces_directory(const std::filesystem::path& mesh_path) {
  std::error_code error;
  const std::filesystem::path directory = mesh_path.parent_path() / "collisions";
  if (!std::filesystem::is_directory(directory, error)) return {};
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.is_regular_file() && is_piece_file(entry.path())) return directory;
  }
  return {};
}

std::vector<std::filesystem::path> convex_piece_files(const std::filesystem::path& directory) {
  std::error_code error;
  require(std::filesystem::is_directory(directory, error),
          "convex pieces: '" + directory.string() + "' is not a directory");
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.is_regular_file() && is_piece_file(entry.path())) files.push_back(entry.path());
  }
  require(!files.empty(), "convex pieces: no mesh file in '" + directory.string() + "'");
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace frogger
