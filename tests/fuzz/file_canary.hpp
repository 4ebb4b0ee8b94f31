#pragma once
// Detects a loader that opens files named by its input (glTF buffer/image uris, OBJ mtllib,
// ...): canary files are planted where such references can point (the working directory and a
// fixed absolute directory) and watched with inotify; check() aborts when one was opened.
// Request bytes must never make the process touch its file system (issue 12).
// inotify does not say which process opened a file: fuzzing processes running side by side
// (-jobs, -fork) share the canaries, so one loader that opens them is reported by all. That
// only happens while a real finding exists; replay the saved inputs one by one to tell.

#include <sys/inotify.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "fuzz_check.hpp"

namespace frogger::fuzz {

/// The fixed absolute directory of the canaries (seed inputs reference it).
inline const char* kCanaryDirectory = "/tmp/frogger-fuzz-canary";

class FileCanary {
 public:
  FileCanary() : fd_(inotify_init1(IN_NONBLOCK | IN_CLOEXEC)) {}
  ~FileCanary() {
    if (fd_ >= 0) close(fd_);
  }
  FileCanary(const FileCanary&) = delete;
  FileCanary& operator=(const FileCanary&) = delete;

  /// Writes `bytes` to `path` unless it exists (other fuzzing processes watch it: rewriting
  /// would be an open they report) and watches it for opens.
  void plant(const std::filesystem::path& path, const std::string& bytes) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (!std::filesystem::exists(path, error)) std::ofstream(path, std::ios::binary) << bytes;
    if (fd_ < 0) return;
    const int wd = inotify_add_watch(fd_, path.c_str(), IN_OPEN);
    if (wd >= 0) watched_[wd] = path.string();
  }

  /// Aborts (a finding) when a planted file was opened since the last call.
  void check() {
    if (fd_ < 0) return;
    alignas(inotify_event) char buffer[4096];
    for (;;) {
      const ssize_t n = read(fd_, buffer, sizeof(buffer));
      if (n <= 0) return;  // EAGAIN: no event
      for (ssize_t at = 0; at < n;) {
        const auto* event = reinterpret_cast<const inotify_event*>(buffer + at);
        if ((event->mask & IN_OPEN) != 0) {
          const auto it = watched_.find(event->wd);
          FUZZ_CHECK(false, "the input made the process open the file '" +
                                (it == watched_.end() ? std::string("?") : it->second) + "'");
        }
        at += static_cast<ssize_t>(sizeof(inotify_event) + event->len);
      }
    }
  }

 private:
  int fd_ = -1;
  std::map<int, std::string> watched_;
};

/// The glTF buffer of the seeds' tetrahedron (make_mesh_seeds.py): 4 float32 VEC3 positions,
/// then 12 uint16 indices.
inline std::string tetrahedron_gltf_buffer() {
  const float positions[12] = {0, 0, 0, 0.05f, 0, 0, 0, 0.05f, 0, 0, 0, 0.05f};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bytes(reinterpret_cast<const char*>(positions), sizeof(positions));
  bytes.append(reinterpret_cast<const char*>(indices), sizeof(indices));
  return bytes;
}

/// Canaries for mesh references, "tetra.bin" (a valid buffer, so a loader that reads it
/// succeeds) and "tetra.mtl": in kCanaryDirectory, and in the working directory when that is
/// under the system's temporary directory (deploy/fuzz.sh runs the harnesses in a fresh one;
/// nothing is written into a source tree).
inline void plant_mesh_canaries(FileCanary& canary) {
  std::error_code error;
  const std::filesystem::path temp = std::filesystem::temp_directory_path(error);
  const std::filesystem::path cwd = std::filesystem::current_path(error);
  std::vector<std::filesystem::path> directories = {kCanaryDirectory};
  const std::string prefix = temp.string() + "/";
  if (!temp.empty() && cwd.string().rfind(prefix, 0) == 0) directories.push_back(cwd);
  for (const std::filesystem::path& directory : directories) {
    canary.plant(directory / "tetra.bin", tetrahedron_gltf_buffer());
    canary.plant(directory / "tetra.mtl", "newmtl skin\nKd 1 0 0\n");
  }
}

}  // namespace frogger::fuzz
