#include "object_spec.hpp"

#include <sstream>

#include "frogger/client/point_cloud_file.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string_view>
#include <vector>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"

namespace frogger::cli {
namespace {

struct ShapeSyntax {
  std::string_view name;
  int dimensions;
  std::string_view meaning;
};

constexpr std::array<ShapeSyntax, 5> kShapes{{
    {"sphere", 1, "R"},
    {"box", 3, "X,Y,Z"},
    {"cylinder", 2, "R,L"},
    {"capsule", 2, "R,L"},
    {"ellipsoid", 3, "A,B,C"},
}};

const ShapeSyntax* find_shape(std::string_view name) {
  for (const ShapeSyntax& shape : kShapes) {
    if (shape.name == name) return &shape;
  }
  return nullptr;
}

std::string shape_list() {
  std::string list;
  for (const ShapeSyntax& shape : kShapes) {
    list += (list.empty() ? "" : ", ") + std::string(shape.name) + ":" + std::string(shape.meaning);
  }
  return list;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& context) {
  std::vector<double> numbers;
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    require(used > 0 && used == item.size() && std::isfinite(value),
            context + ": '" + item + "' is not a finite number");
    numbers.push_back(value);
  }
  // getline drops a trailing empty field; "0.1," is malformed all the same.
  require(!text.empty() && text.back() != ',', context + ": empty dimension");
  return numbers;
}

Primitive scaled(Primitive primitive, double scale) {
  primitive.radius *= scale;
  primitive.length *= scale;
  primitive.size *= scale;
  primitive.semi_axes *= scale;
  return primitive;
}

std::string builtin_list() {
  std::string list;
  for (const std::string& name : builtin_object_names()) list += (list.empty() ? "" : ", ") + name;
  return list;
}

}  // namespace

bool looks_like_primitive_spec(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  return colon != std::string::npos && find_shape(std::string_view(spec).substr(0, colon)) != nullptr;
}

Primitive parse_primitive_spec(const std::string& spec, const std::string& option) {
  const std::size_t colon = spec.find(':');
  const std::string shape_name = spec.substr(0, colon);
  const ShapeSyntax* shape = find_shape(shape_name);
  require(colon != std::string::npos && shape != nullptr,
          option + ": '" + spec + "' is not a primitive spec (valid: " + shape_list() + ")");
  const std::string context = option + " '" + spec + "'";
  const std::vector<double> d = parse_numbers(spec.substr(colon + 1), context);
  require(static_cast<int>(d.size()) == shape->dimensions,
          context + ": " + std::string(shape->name) + " takes " + std::to_string(shape->dimensions) +
              " dimension(s) " + std::string(shape->meaning) + " in metres, got " +
              std::to_string(d.size()));
  require(std::all_of(d.begin(), d.end(), [](double v) { return v > 0.0; }),
          context + ": every dimension must be > 0");
  // The named constructors validate as well; this keeps the option in the message.
  try {
    switch (d.size()) {
      case 1: return Primitive::sphere(d[0]);
      case 2:
        return shape->name == "cylinder" ? Primitive::cylinder(d[0], d[1]) : Primitive::capsule(d[0], d[1]);
      default: {
        const Eigen::Vector3d v(d[0], d[1], d[2]);
        return shape->name == "box" ? Primitive::box(v) : Primitive::ellipsoid(v);
      }
    }
  } catch (const InputError& e) {
    throw InputError(context + ": " + e.what());
  }
}

std::shared_ptr<const ObjectModel> load_object_spec(const std::string& spec, double scale,
                                                    const std::string& option, double density) {
  require(std::isfinite(scale) && scale > 0.0,
          "--scale: must be a positive finite number, got " + std::to_string(scale));
  require(!spec.empty(), option + ": empty object spec");
  try {
    if (looks_like_primitive_spec(spec)) {
      return ObjectModel::from_primitive(scaled(parse_primitive_spec(spec, option), scale), density);
    }
    const std::vector<BuiltinObjectInfo>& builtins = builtin_objects();
    const auto builtin = std::find_if(builtins.begin(), builtins.end(),
                                      [&](const BuiltinObjectInfo& info) { return info.name == spec; });
    MeshLoadOptions mesh_options;
    mesh_options.scale = scale;
    mesh_options.density = density;
    if (builtin != builtins.end()) {
      if (scale == 1.0) return load_builtin_object(spec, density);
      require(!builtin->analytic, option + ": --scale applies to meshes and primitive specs, not to '" +
                                      spec + "' (write it as a primitive spec instead)");
      return ObjectModel::from_mesh(builtin_object_mesh(spec), spec, mesh_options);
    }
    std::error_code error;
    require(std::filesystem::is_regular_file(spec, error),
            option + ": '" + spec + "' is neither a mesh file, a builtin object (" + builtin_list() +
                ") nor a primitive spec (" + shape_list() + ")");
    return ObjectModel::from_file(spec, mesh_options);
  } catch (const InputError& e) {
    const std::string message = e.what();
    if (message.rfind(option, 0) == 0) throw;
    throw InputError(option + " '" + spec + "': " + message);
  }
}

std::vector<Eigen::Vector3d> parse_viewpoints(const CloudSpec& spec) {
  std::vector<Eigen::Vector3d> out;
  for (const std::string& text : spec.viewpoints) {
    Eigen::Vector3d v;
    std::istringstream in(text);
    char comma1 = 0, comma2 = 0;
    in >> v.x() >> comma1 >> v.y() >> comma2 >> v.z();
    require(in && comma1 == ',' && comma2 == ',' && (in >> std::ws).eof() && v.allFinite(),
            "--viewpoint: '" + text + "' is not X,Y,Z (three numbers, metres)");
    out.push_back(v);
  }
  return out;
}

std::shared_ptr<const ObjectModel> load_cloud_spec(const CloudSpec& spec, double scale, double density) {
  PointCloudData data;
  try {
    data = read_point_cloud_file(spec.path, scale);
  } catch (const PointCloudFileError& error) {
    throw InputError(std::string("--cloud: ") + error.what());
  }
  PointCloud cloud;
  cloud.points.resize(data.points.size() / 3);
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    cloud.points[i] = Eigen::Vector3d(data.points[3 * i], data.points[3 * i + 1], data.points[3 * i + 2]);
  }
  cloud.normals.resize(data.normals.size() / 3);
  for (std::size_t i = 0; i < cloud.normals.size(); ++i) {
    cloud.normals[i] = Eigen::Vector3d(data.normals[3 * i], data.normals[3 * i + 1], data.normals[3 * i + 2]);
  }
  cloud.viewpoints = parse_viewpoints(spec);
  PointCloudOptions options;
  if (spec.grid_resolution > 0) options.grid_resolution = spec.grid_resolution;
  return ObjectModel::from_point_cloud(cloud, options, density, "--cloud " + spec.path);
}

std::string describe_reconstruction(const ObjectModel& model) {
  const PointCloudReport* report = model.point_cloud_report();
  if (report == nullptr) return "";
  std::ostringstream out;
  out.precision(3);
  out << "reconstruction: " << report->points_used << " of " << report->input_points << " points used ("
      << report->outliers_removed << " outliers), " << report->samples << " samples, grid cell "
      << report->grid_cell * 1e3 << " mm, noise estimate " << report->noise_estimate * 1e3 << " mm, "
      << (model.report().watertight ? "watertight" : "NOT watertight")
      << ", distance to the points median " << report->distance_median * 1e3 << " mm, p95 "
      << report->distance_p95 * 1e3 << " mm, " << report->reconstruction_seconds << " s\n";
  for (const std::string& warning : model.report().warnings) out << "warning: " << warning << "\n";
  return out.str();
}

}  // namespace frogger::cli
