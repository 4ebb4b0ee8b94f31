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
  std::shared_ptr<const ObjectModel> model;
};

/// Resolves and loads the object set, sorted by name for directories. Mesh lengths are
/// multiplied by `scale`. Throws InputError naming --objects (and the file) when the argument
/// is none of the forms above, a directory holds no mesh, or a mesh cannot be loaded.
std::vector<BenchObject> load_bench_objects(const std::string& argument, double scale);

}  // namespace frogger::bench
