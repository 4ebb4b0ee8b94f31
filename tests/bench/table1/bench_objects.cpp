#include "bench_objects.hpp"

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "common/error.hpp"
#include "object/builtin_objects.hpp"
#include "object/mesh_loading.hpp"
#include "object_spec.hpp"

namespace frogger::bench {
namespace {

namespace fs = std::filesystem;

BenchObject load_one(const std::string& name, const std::string& source, double scale) {
  return {name, source, cli::load_object_spec(source, scale, "--objects"), {}};
}

// A directory entry: a mesh that does not load is recorded with its reason.
BenchObject load_entry(const std::string& name, const std::string& source, double scale) {
  try {
    return load_one(name, source, scale);
  } catch (const std::exception& e) {
    return {name, source, nullptr, e.what()};
  }
}

// <dir>/<name>/<name>_clean.obj, else <dir>/<name>/<name>.obj; empty when neither exists.
fs::path object_file_in(const fs::path& subdirectory) {
  const std::string name = subdirectory.filename().string();
  std::error_code error;
  for (const std::string& candidate : {name + "_clean.obj", name + ".obj"}) {
    const fs::path path = subdirectory / candidate;
    if (fs::is_regular_file(path, error)) return path;
  }
  return {};
}

std::vector<BenchObject> load_directory(const fs::path& directory, double scale) {
  std::vector<fs::path> entries;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(directory, error)) entries.push_back(entry.path());
  require(!error, "--objects: cannot list directory '" + directory.string() + "': " + error.message());
  std::sort(entries.begin(), entries.end());

  std::vector<BenchObject> objects;
  for (const fs::path& entry : entries) {
    if (!fs::is_directory(entry, error)) continue;
    const fs::path file = object_file_in(entry);
    if (!file.empty()) objects.push_back(load_entry(entry.filename().string(), file.string(), scale));
  }
  if (!objects.empty()) return objects;

  // A flat directory of meshes.
  for (const fs::path& entry : entries) {
    if (!fs::is_regular_file(entry, error)) continue;
    if (!is_mesh_format_supported(normalize_format_hint(entry.extension().string()))) continue;
    objects.push_back(load_entry(entry.stem().string(), entry.string(), scale));
  }
  require(!objects.empty(), "--objects: directory '" + directory.string() +
                                "' holds neither <name>/<name>[_clean].obj subdirectories nor mesh files");
  return objects;
}

}  // namespace

std::vector<BenchObject> load_bench_objects(const std::string& argument, double scale) {
  require(!argument.empty(), "--objects: empty argument");
  std::vector<BenchObject> objects;
  if (argument == "builtin") {
    for (const std::string& name : builtin_object_names()) objects.push_back(load_one(name, name, scale));
    return objects;
  }
  constexpr std::string_view kPrefix = "builtin:";
  if (argument.rfind(kPrefix, 0) == 0) {
    std::stringstream list(argument.substr(kPrefix.size()));
    std::string item;
    // Primitive specs contain commas too ("box:0.06,0.05,0.09"): a comma-separated item
    // that is only a number continues the previous spec.
    std::vector<std::string> items;
    while (std::getline(list, item, ',')) {
      const bool continues_spec = !items.empty() && cli::looks_like_primitive_spec(items.back()) &&
                                  !item.empty() && item.find_first_not_of("0123456789.eE+-") == std::string::npos;
      if (continues_spec) {
        items.back() += "," + item;
      } else {
        items.push_back(item);
      }
    }
    require(!items.empty(), "--objects: 'builtin:' needs at least one name");
    for (const std::string& name : items) objects.push_back(load_one(name, name, scale));
    return objects;
  }
  std::error_code error;
  if (fs::is_directory(argument, error)) return load_directory(argument, scale);
  require(fs::is_regular_file(argument, error),
          "--objects: '" + argument + "' is neither 'builtin', 'builtin:<names>', a directory nor a mesh file");
  objects.push_back(load_one(fs::path(argument).stem().string(), argument, scale));
  return objects;
}

}  // namespace frogger::bench
