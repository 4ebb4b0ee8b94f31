#pragma once
// The objects the command line accepts, one string each:
//   builtin name         "cup", "analytic_sphere", ... (builtin_object_names())
//   primitive spec       "sphere:R", "box:X,Y,Z", "cylinder:R,L", "capsule:R,L",
//                        "ellipsoid:A,B,C" (metres; see Primitive for the meaning)
//   mesh file            any path assimp reads, e.g. "/data/ycb/011_banana_clean.obj"
// and, as --cloud, a point-cloud file (.ply or .xyz) reconstructed into a closed surface.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "object/object_model.hpp"
#include "object/primitive.hpp"

namespace frogger::cli {

/// Parses a primitive spec ("box:0.06,0.04,0.1"). Throws InputError naming `option` for an
/// unknown shape, a wrong number of dimensions, a non-number or a non-positive dimension.
Primitive parse_primitive_spec(const std::string& spec, const std::string& option);

/// True when `spec` has the form "<shape>:<numbers>" with a known primitive shape name.
bool looks_like_primitive_spec(const std::string& spec);

/// Builds the object a spec names, every length multiplied by `scale` (> 0) and with uniform
/// `density` (kg/m³). Analytic objects stay analytic; builtin meshes are scaled meshes.
/// Throws InputError naming `option` when the spec is none of the accepted forms (a missing
/// file, an unknown builtin name) or the object cannot be built.
std::shared_ptr<const ObjectModel> load_object_spec(const std::string& spec, double scale,
                                                    const std::string& option,
                                                    double density = 150.0);

/// An observed object: the options of `--cloud` (see Client::register_point_cloud_file).
struct CloudSpec {
  std::string path;                          ///< .ply or .xyz; empty: no cloud
  std::vector<std::string> viewpoints;       ///< "x,y,z" camera positions (m), may be empty
  int grid_resolution = 0;                   ///< 0: the default (PointCloudOptions)
};

/// The camera positions of `spec` (InputError naming --viewpoint for anything but three numbers).
std::vector<Eigen::Vector3d> parse_viewpoints(const CloudSpec& spec);

/// Reads the file (coordinates times `scale`) and reconstructs the object in-process, printing
/// nothing. InputError names --cloud (unreadable file) or the cloud's field.
std::shared_ptr<const ObjectModel> load_cloud_spec(const CloudSpec& spec, double scale, double density = 150.0);

/// One paragraph on what the reconstruction did (points used, watertight, distances, warnings).
std::string describe_reconstruction(const ObjectModel& model);

}  // namespace frogger::cli
