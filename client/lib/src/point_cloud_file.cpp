#include "frogger/client/point_cloud_file.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>


namespace frogger {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& reason) {
  throw PointCloudFileError(name + ": " + reason);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t at = 0;
  while (at < line.size()) {
    while (at < line.size() && (std::isspace(static_cast<unsigned char>(line[at])) || line[at] == ',')) ++at;
    const std::size_t start = at;
    while (at < line.size() && !std::isspace(static_cast<unsigned char>(line[at])) && line[at] != ',') ++at;
    if (at > start) fields.push_back(line.substr(start, at - start));
  }
  return fields;
}

bool parse_number(std::string_view text, double& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

// Lines of `bytes` from `at`, one at a time ('\n' or "\r\n").
bool next_line(std::string_view bytes, std::size_t& at, std::string_view& line) {
  if (at >= bytes.size()) return false;
  std::size_t end = bytes.find('\n', at);
  if (end == std::string_view::npos) end = bytes.size();
  line = bytes.substr(at, end - at);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  at = end + 1;
  return true;
}

void push_point(PointCloudData& data, const double* values, bool normals, double scale) {
  for (int i = 0; i < 3; ++i) data.points.push_back(values[i] * scale);
  if (normals) {
    for (int i = 3; i < 6; ++i) data.normals.push_back(values[i]);
  }
}

PointCloudData parse_xyz(std::string_view bytes, const std::string& name, double scale, std::size_t max_points) {
  PointCloudData data;
  std::size_t at = 0;
  std::string_view line;
  std::size_t line_number = 0;
  int columns = 0;
  while (next_line(bytes, at, line)) {
    ++line_number;
    const std::vector<std::string_view> fields = split(line);
    if (fields.empty() || fields[0].front() == '#') continue;
    const int count = static_cast<int>(fields.size());
    if (count != 3 && count != 6) {
      fail(name, "line " + std::to_string(line_number) + ": expected 3 (x y z) or 6 (x y z nx ny nz) numbers, got " +
                     std::to_string(count));
    }
    if (columns == 0) columns = count;
    if (count != columns) {
      fail(name, "line " + std::to_string(line_number) + ": " + std::to_string(count) +
                     " numbers where earlier lines had " + std::to_string(columns));
    }
    double values[6];
    for (int i = 0; i < count; ++i) {
      if (!parse_number(fields[static_cast<std::size_t>(i)], values[i])) {
        fail(name, "line " + std::to_string(line_number) + ": '" + std::string(fields[static_cast<std::size_t>(i)]) +
                       "' is not a number");
      }
    }
    if (data.points.size() / 3 >= max_points) fail(name, "more than " + std::to_string(max_points) + " points");
    push_point(data, values, columns == 6, scale);
  }
  if (data.points.empty()) fail(name, "no points (expected lines of 'x y z')");
  return data;
}

struct PlyProperty {
  std::string name;
  std::string type;  // for lists: the item type
  bool list = false;
  std::string count_type;
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

std::size_t type_size(const std::string& type) {
  if (type == "char" || type == "int8" || type == "uchar" || type == "uint8") return 1;
  if (type == "short" || type == "int16" || type == "ushort" || type == "uint16") return 2;
  if (type == "int" || type == "int32" || type == "uint" || type == "uint32" || type == "float" || type == "float32") {
    return 4;
  }
  if (type == "double" || type == "float64") return 8;
  return 0;
}

template <typename T>
T load(const char* p, bool big_endian) {
  unsigned char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(bytes, bytes + sizeof(T));
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

double read_binary(const char* p, const std::string& type, bool big_endian) {
  if (type == "char" || type == "int8") return static_cast<double>(static_cast<std::int8_t>(*p));
  if (type == "uchar" || type == "uint8") return static_cast<double>(static_cast<std::uint8_t>(*p));
  if (type == "short" || type == "int16") return load<std::int16_t>(p, big_endian);
  if (type == "ushort" || type == "uint16") return load<std::uint16_t>(p, big_endian);
  if (type == "int" || type == "int32") return load<std::int32_t>(p, big_endian);
  if (type == "uint" || type == "uint32") return load<std::uint32_t>(p, big_endian);
  if (type == "float" || type == "float32") return load<float>(p, big_endian);
  return load<double>(p, big_endian);
}

PointCloudData parse_ply(std::string_view bytes, const std::string& name, double scale, std::size_t max_points) {
  std::size_t at = 0;
  std::string_view line;
  if (!next_line(bytes, at, line) || line != "ply") fail(name, "not a PLY file (the first line must be 'ply')");
  std::string format;
  std::vector<PlyElement> elements;
  bool header_ended = false;
  std::size_t line_number = 1;
  while (next_line(bytes, at, line)) {
    ++line_number;
    const std::vector<std::string_view> f = split(line);
    if (f.empty()) continue;
    const std::string where = "header line " + std::to_string(line_number);
    if (f[0] == "end_header") {
      header_ended = true;
      break;
    }
    if (f[0] == "format") {
      if (f.size() < 2) fail(name, where + ": format without a value");
      format = std::string(f[1]);
    } else if (f[0] == "element") {
      if (f.size() != 3) fail(name, where + ": expected 'element <name> <count>'");
      PlyElement element;
      element.name = std::string(f[1]);
      double count = 0.0;
      if (!parse_number(f[2], count) || count < 0 || count != std::floor(count) || count > 1e10) {
        fail(name, where + ": element count '" + std::string(f[2]) + "' is not a non-negative integer");
      }
      element.count = static_cast<std::size_t>(count);
      elements.push_back(element);
    } else if (f[0] == "property") {
      if (elements.empty()) fail(name, where + ": property before any element");
      PlyProperty property;
      if (f.size() == 5 && f[1] == "list") {
        property.list = true;
        property.count_type = std::string(f[2]);
        property.type = std::string(f[3]);
        property.name = std::string(f[4]);
        if (type_size(property.count_type) == 0 || type_size(property.type) == 0) {
          fail(name, where + ": unknown list types");
        }
      } else if (f.size() == 3) {
        property.type = std::string(f[1]);
        property.name = std::string(f[2]);
        if (type_size(property.type) == 0) fail(name, where + ": unknown property type '" + property.type + "'");
      } else {
        fail(name, where + ": expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      elements.back().properties.push_back(property);
    }
    // comment, obj_info and anything else: ignored.
  }
  if (!header_ended) fail(name, "the PLY header has no end_header");
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
    fail(name, "unknown PLY format '" + format + "' (ascii, binary_little_endian or binary_big_endian)");
  }
  const auto vertex = std::find_if(elements.begin(), elements.end(), [](const PlyElement& e) { return e.name == "vertex"; });
  if (vertex == elements.end()) fail(name, "the PLY file has no 'vertex' element");
  if (vertex->count > max_points) {
    fail(name, std::to_string(vertex->count) + " vertices, more than " + std::to_string(max_points) + " points");
  }
  auto column = [&](const char* property) {
    for (std::size_t i = 0; i < vertex->properties.size(); ++i) {
      if (vertex->properties[i].name == property && !vertex->properties[i].list) return static_cast<int>(i);
    }
    return -1;
  };
  const int cx = column("x"), cy = column("y"), cz = column("z");
  if (cx < 0 || cy < 0 || cz < 0) fail(name, "the vertex element lacks x, y or z");
  const int nx = column("nx"), ny = column("ny"), nz = column("nz");
  const bool normals = nx >= 0 && ny >= 0 && nz >= 0;
  const int wanted[6] = {cx, cy, cz, nx, ny, nz};
  PointCloudData data;
  data.points.reserve(3 * vertex->count);
  std::vector<double> row(vertex->properties.size());
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  for (const PlyElement& element : elements) {
    const bool is_vertex = &element == &*vertex;
    // A binary item of no bytes would let a huge count spin without reading the file.
    if (!ascii && element.properties.empty() && element.count > 0) {
      fail(name, "element '" + element.name + "' has items but no properties");
    }
    for (std::size_t item = 0; item < element.count; ++item) {
      const std::string where = "element '" + element.name + "' item " + std::to_string(item);
      if (ascii) {
        if (!next_line(bytes, at, line)) fail(name, where + ": the file ends early");
        if (!is_vertex) continue;
        const std::vector<std::string_view> f = split(line);
        if (f.size() < row.size()) fail(name, where + ": expected " + std::to_string(row.size()) + " values");
        for (std::size_t p = 0; p < row.size(); ++p) {
          if (vertex->properties[p].list) fail(name, where + ": list properties in vertices are not supported");
          if (!parse_number(f[p], row[p])) fail(name, where + ": '" + std::string(f[p]) + "' is not a number");
        }
      } else {
        for (std::size_t p = 0; p < element.properties.size(); ++p) {
          const PlyProperty& property = element.properties[p];
          std::size_t length = type_size(property.type);
          if (property.list) {
            const std::size_t count_size = type_size(property.count_type);
            if (at + count_size > bytes.size()) fail(name, where + ": the file ends early");
            const double count = read_binary(bytes.data() + at, property.count_type, big);
            at += count_size;
            // NaN, fractions and out-of-range counts are refused before the cast.
            if (!(count >= 0 && count <= 1e6 && count == std::floor(count))) fail(name, where + ": bad list length");
            length *= static_cast<std::size_t>(count);
          }
          if (at + length > bytes.size()) fail(name, where + ": the file ends early");
          if (is_vertex && !property.list) row[p] = read_binary(bytes.data() + at, property.type, big);
          at += length;
        }
        if (!is_vertex) continue;
      }
      double values[6];
      for (int i = 0; i < (normals ? 6 : 3); ++i) values[i] = row[static_cast<std::size_t>(wanted[i])];
      push_point(data, values, normals, scale);
    }
    if (is_vertex) break;  // later elements (faces) are not needed
  }
  if (data.points.empty()) fail(name, "the PLY file has no vertices");
  return data;
}

}  // namespace

PointCloudData parse_point_cloud(std::string_view bytes, std::string_view format, const std::string& name,
                                 double scale, std::size_t max_points) {
  if (!std::isfinite(scale) || scale <= 0.0) fail(name, "scale must be positive and finite");
  std::string lower(format);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "ply") return parse_ply(bytes, name, scale, max_points);
  if (lower == "xyz" || lower == "txt" || lower == "pts") return parse_xyz(bytes, name, scale, max_points);
  fail(name, "unknown point-cloud format '" + std::string(format) + "' (ply or xyz)");
}

PointCloudData read_point_cloud_file(const std::string& path, double scale, std::size_t max_points) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  std::string extension = std::filesystem::path(path).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  return parse_point_cloud(bytes.str(), extension, path, scale, max_points);
}

}  // namespace frogger
