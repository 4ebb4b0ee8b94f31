#include "object/sealed_io_system.hpp"

#include <algorithm>
#include <cstring>

namespace frogger {
namespace {

// A read-only view of the served bytes. Reads past the end return what is left; a zero element
// size reads nothing (assimp's own memory stream would divide by it).
class ByteViewStream final : public Assimp::IOStream {
 public:
  ByteViewStream(const char* data, std::size_t size) : data_(data), size_(size) {}

  size_t Read(void* buffer, size_t element_size, size_t count) override {
    if (buffer == nullptr || element_size == 0 || count == 0) return 0;
    const std::size_t whole = std::min(count, (size_ - position_) / element_size);
    const std::size_t bytes = whole * element_size;
    if (bytes > 0) std::memcpy(buffer, data_ + position_, bytes);
    position_ += bytes;
    return whole;
  }
  size_t Write(const void*, size_t, size_t) override { return 0; }
  aiReturn Seek(size_t offset, aiOrigin origin) override {
    std::size_t target = 0;
    switch (origin) {
      case aiOrigin_SET: target = offset; break;
      case aiOrigin_CUR:
        if (offset > size_ - position_) return AI_FAILURE;
        target = position_ + offset;
        break;
      case aiOrigin_END:  // assimp passes the distance back from the end
        if (offset > size_) return AI_FAILURE;
        target = size_ - offset;
        break;
      default: return AI_FAILURE;
    }
    if (target > size_) return AI_FAILURE;
    position_ = target;
    return AI_SUCCESS;
  }
  size_t Tell() const override { return position_; }
  size_t FileSize() const override { return size_; }
  void Flush() override {}

 private:
  const char* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

bool read_only_mode(const char* mode) {
  return mode != nullptr && std::strchr(mode, 'w') == nullptr && std::strchr(mode, 'a') == nullptr &&
         std::strchr(mode, '+') == nullptr;
}

}  // namespace

SealedIOSystem::SealedIOSystem(std::string name, const char* data, std::size_t size)
    : name_(std::move(name)), data_(data), size_(size) {}

bool SealedIOSystem::Exists(const char* file) const {
  if (file != nullptr && name_ == file) return true;
  refuse(file);
  return false;
}

Assimp::IOStream* SealedIOSystem::Open(const char* file, const char* mode) {
  if (file != nullptr && name_ == file && read_only_mode(mode)) return new ByteViewStream(data_, size_);
  refuse(file);
  return nullptr;
}

void SealedIOSystem::Close(Assimp::IOStream* stream) { delete stream; }

bool SealedIOSystem::ComparePaths(const char* one, const char* second) const {
  return one != nullptr && second != nullptr && std::strcmp(one, second) == 0;
}

bool SealedIOSystem::CreateDirectory(const std::string&) { return false; }
bool SealedIOSystem::ChangeDirectory(const std::string&) { return false; }
bool SealedIOSystem::DeleteFile(const std::string&) { return false; }

void SealedIOSystem::refuse(const char* file) const {
  std::string name = file != nullptr ? std::string(file) : std::string("(null)");
  if (name.size() > 200) name = name.substr(0, 200) + "...";
  if (refused_.size() < 16 && std::find(refused_.begin(), refused_.end(), name) == refused_.end()) {
    refused_.push_back(std::move(name));
  }
}

}  // namespace frogger
