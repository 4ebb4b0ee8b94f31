#include "object/convex_piece_files.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <string>

#include <limits>

#include "common/error.hpp"

namespace frogger {
namespace {

std::string box_text(const AxisAlignedBox& box) {
  std::ostringstream out;
  out.precision(4);
  out << "[" << box.lower.x() << ", " << box.upper.x() << "] x [" << box.lower.y() << ", " << box.upper.y()
      << "] x [" << box.lower.z() << ", " << box.upper.z() << "] m";
  return out.str();
}

AxisAlignedBox box_of(const std::vector<Eigen::Vector3d>& points) {
  AxisAlignedBox box{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                     Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const Eigen::Vector3d& p : points) {
    box.lower = box.lower.cwiseMin(p);
    box.upper = box.upper.cwiseMax(p);
  }
  return box;
}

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


double convex_pieces_box_slack(const AxisAlignedBox& mesh_box) {
  return std::max(2e-3, 0.1 * (mesh_box.upper - mesh_box.lower).maxCoeff());
}

void check_convex_pieces_fit_mesh(const AxisAlignedBox& mesh_box,
                                  const std::vector<std::vector<Eigen::Vector3d>>& pieces,
                                  const std::vector<std::filesystem::path>& files,
                                  const std::filesystem::path& directory) {
  require(pieces.size() == files.size(), "convex pieces: " + std::to_string(pieces.size()) + " pieces but " +
                                             std::to_string(files.size()) + " files in '" + directory.string() + "'");
  const double slack = convex_pieces_box_slack(mesh_box);
  std::ostringstream slack_text;
  slack_text.precision(3);
  slack_text << slack * 1e3;
  const std::string hint = " (mesh bounding box " + box_text(mesh_box) + ", allowed slack " + slack_text.str() +
                           " mm): wrong units or an offset?";
  AxisAlignedBox all{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                     Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    require(!pieces[k].empty(), "convex pieces: '" + files[k].string() + "' has no vertices");
    const AxisAlignedBox box = box_of(pieces[k]);
    const bool inside = (box.lower.array() >= mesh_box.lower.array() - slack).all() &&
                        (box.upper.array() <= mesh_box.upper.array() + slack).all();
    require(inside, "convex pieces: '" + files[k].string() + "' spans " + box_text(box) +
                        ", outside the mesh's bounding box" + hint);
    all.lower = all.lower.cwiseMin(box.lower);
    all.upper = all.upper.cwiseMax(box.upper);
  }
  require(!pieces.empty(), "convex pieces: no piece in '" + directory.string() + "'");
  const bool covers = (all.lower.array() <= mesh_box.lower.array() + slack).all() &&
                      (all.upper.array() >= mesh_box.upper.array() - slack).all();
  require(covers, "convex pieces: the pieces in '" + directory.string() + "' span only " + box_text(all) +
                      ", short of the mesh's bounding box" + hint);
}

}  // namespace frogger
