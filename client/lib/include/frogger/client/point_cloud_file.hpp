#pragma once
// Point-cloud files for RegisterObject's point_cloud source: PLY (ascii, binary_little_endian
// or binary_big_endian; the "vertex" element's x, y, z and, when all present, nx, ny, nz, of
// any numeric type; faces and other elements are ignored) and XYZ text (one point per line:
// "x y z" or "x y z nx ny nz", separated by spaces, tabs or commas; blank lines and lines
// starting with '#' are skipped). Errors throw PointCloudFileError naming the file and what is
// wrong (line, element, property). No gRPC: the command line's in-process mode uses it too.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace frogger {

class PointCloudFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct PointCloudData {
  std::vector<double> points;   ///< x, y, z per point (the file's units times `scale`)
  std::vector<double> normals;  ///< empty, or nx, ny, nz per point
};

/// Reads a .ply or .xyz (also .txt, .pts: XYZ text) file; `scale` multiplies the coordinates
/// (0.001 for a file in mm). At most `max_points` points.
PointCloudData read_point_cloud_file(const std::string& path, double scale = 1.0,
                                     std::size_t max_points = 4'000'000);

/// The same from a file's bytes; `format` is "ply" or "xyz"; `name` appears in messages.
PointCloudData parse_point_cloud(std::string_view bytes, std::string_view format, const std::string& name,
                                 double scale = 1.0, std::size_t max_points = 4'000'000);

}  // namespace frogger
