#pragma once
// SealedIOSystem: the only file system assimp sees while it parses mesh bytes. It serves one
// in-memory file under one name and refuses every other name — absolute paths, "../..",
// file:// URIs, glTF buffers and images, OBJ mtllib, anything an importer asks for — without
// ever touching the real file system. Refused names are recorded so that the loader can say
// "external reference refused" the same way whether or not such a file exists on this machine.

#include <cstddef>
#include <string>
#include <vector>

#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>

namespace frogger {

class SealedIOSystem final : public Assimp::IOSystem {
 public:
  /// `name`: the one file name assimp may open (read only); `data`/`size`: its bytes, which must
  /// outlive this object (they are not copied).
  SealedIOSystem(std::string name, const char* data, std::size_t size);

  bool Exists(const char* file) const override;
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode) override;
  void Close(Assimp::IOStream* stream) override;
  bool ComparePaths(const char* one, const char* second) const override;
  // The base class's directory stack is bookkeeping only; these three would reach the real
  // file system (mkdir, chdir, remove) and refuse instead.
  bool CreateDirectory(const std::string& path) override;
  bool ChangeDirectory(const std::string& path) override;
  bool DeleteFile(const std::string& file) override;

  /// Every other name an importer asked for, in order, without duplicates (at most 16 kept).
  const std::vector<std::string>& refused() const { return refused_; }

 private:
  void refuse(const char* file) const;

  std::string name_;
  const char* data_;
  std::size_t size_;
  mutable std::vector<std::string> refused_;
};

}  // namespace frogger
