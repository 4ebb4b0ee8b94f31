#pragma once
// The objects the command line accepts, one string each:
//   builtin name         "cup", "analytic_sphere", ... (builtin_object_names())
//   primitive spec       "sphere:R", "box:X,Y,Z", "cylinder:R,L", "capsule:R,L",
//                        "ellipsoid:A,B,C" (metres; see Primitive for the meaning)
//   mesh file            any path assimp reads, e.g. "/data/ycb/011_banana_clean.obj"

#include <memory>
#include <string>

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

}  // namespace frogger::cli
