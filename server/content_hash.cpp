#include "content_hash.hpp"

#include <array>
#include <cstring>
#include <stdexcept>

#include <openssl/evp.h>

namespace frogger::server {

namespace {
constexpr std::string_view kIdPrefix = "sha256:";
constexpr std::size_t kDigestHexLength = 64;
}  // namespace

struct ContentHasher::Context {
  EVP_MD_CTX* md = nullptr;
  bool finished = false;
};

ContentHasher::ContentHasher(std::string_view domain) : context_(std::make_unique<Context>()) {
  context_->md = EVP_MD_CTX_new();
  if (context_->md == nullptr || EVP_DigestInit_ex(context_->md, EVP_sha256(), nullptr) != 1) {
    EVP_MD_CTX_free(context_->md);
    throw std::runtime_error("OpenSSL: cannot initialise SHA-256");
  }
  add_bytes(domain);
}

ContentHasher::~ContentHasher() { EVP_MD_CTX_free(context_->md); }

void ContentHasher::update(const void* data, std::size_t size) {
  if (context_->finished) throw std::logic_error("ContentHasher used after finish_id()");
  if (EVP_DigestUpdate(context_->md, data, size) != 1) {
    throw std::runtime_error("OpenSSL: SHA-256 update failed");
  }
}

ContentHasher& ContentHasher::add_uint(std::uint64_t value) {
  std::array<unsigned char, 8> little_endian{};
  for (std::size_t i = 0; i < little_endian.size(); ++i) {
    little_endian[i] = static_cast<unsigned char>(value >> (8 * i));
  }
  update(little_endian.data(), little_endian.size());
  return *this;
}

ContentHasher& ContentHasher::add_bytes(std::string_view bytes) {
  add_uint(bytes.size());
  update(bytes.data(), bytes.size());
  return *this;
}

ContentHasher& ContentHasher::add_double(double value) {
  if (value == 0.0) value = 0.0;  // folds -0.0
  std::uint64_t bits = 0;
  static_assert(sizeof(bits) == sizeof(value));
  std::memcpy(&bits, &value, sizeof(bits));
  return add_uint(bits);
}

std::string ContentHasher::finish_id() {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (context_->finished) throw std::logic_error("ContentHasher::finish_id() called twice");
  if (EVP_DigestFinal_ex(context_->md, digest.data(), &length) != 1) {
    throw std::runtime_error("OpenSSL: SHA-256 finalisation failed");
  }
  context_->finished = true;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string id(kIdPrefix);
  for (unsigned int i = 0; i < length; ++i) {
    id.push_back(kHex[digest[i] >> 4]);
    id.push_back(kHex[digest[i] & 0xF]);
  }
  return id;
}

bool is_content_id(std::string_view id) {
  if (id.size() != kIdPrefix.size() + kDigestHexLength || !id.starts_with(kIdPrefix)) return false;
  for (char c : id.substr(kIdPrefix.size())) {
    const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f');
    if (!hex) return false;
  }
  return true;
}

}  // namespace frogger::server
