#pragma once
// The object set of a frogger-bench run, from the --objects argument:
//   "builtin"              every builtin object (builtin_object_names());
//   "builtin:a,b,..."      those builtin objects (or primitive specs such as sphere:0.04);
//   a directory            one subdirectory per object, using <name>/<name>_clean.obj when
//                          present, else <name>/<name>.obj (the YCB layout of ../shared/ycb),
//                          or else the mesh files directly inside it (a flat directory);
//   a mesh file            that object alone.

#include <memory>
#include <string>
#include <vector>

#include "object/object_model.hpp"

namespace frogger::bench {

struct BenchObject {
  std::string name;    ///< short label for tables ("cup", "011_banana")
  std::string source;  ///< where it came from (builtin name, primitive spec or file path)
  std::shared_ptr<const ObjectModel> model;  ///< null when loading failed (see load_error)
  /// Why the mesh of a directory entry could not be loaded (empty when it loaded): one broken
  /// file in a directory is recorded, not fatal, so that a benchmark run goes on without it.
  std::string load_error;
};

/// Resolves and loads the object set, sorted by name for directories. Mesh lengths are
/// multiplied by `scale`. Throws InputError naming --objects (and the file) when the argument
/// is none of the forms above, a directory holds no mesh, a builtin name is unknown, or a mesh
/// given by name cannot be loaded. A mesh found in a directory that cannot be loaded is
/// returned with a null model and the reason in load_error.
std::vector<BenchObject> load_bench_objects(const std::string& argument, double scale);

}  // namespace frogger::bench
