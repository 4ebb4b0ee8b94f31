#pragma once
// Content-addressed model ids: SHA-256 (OpenSSL) over a canonical, unambiguous encoding of a
// model's inputs. Every field is length-prefixed, so ("ab","c") and ("a","bc") never collide,
// and every replica of the server computes the same id for the same inputs.

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace frogger::server {

/// Incremental SHA-256 of a sequence of typed fields. Not copyable; one per id computation.
class ContentHasher {
 public:
  /// `domain` separates kinds of content (e.g. "frogger.robot.v1"): equal bytes of different
  /// kinds get different ids.
  explicit ContentHasher(std::string_view domain);
  ~ContentHasher();
  ContentHasher(const ContentHasher&) = delete;
  ContentHasher& operator=(const ContentHasher&) = delete;

  /// Appends a byte string, prefixed by its length.
  ContentHasher& add_bytes(std::string_view bytes);
  /// Appends an unsigned integer (8 bytes, little-endian).
  ContentHasher& add_uint(std::uint64_t value);
  /// Appends a double by its IEEE-754 bit pattern (8 bytes, little-endian); -0.0 is folded into
  /// 0.0 so that equal values hash equally.
  ContentHasher& add_double(double value);

  /// "sha256:" followed by 64 lowercase hex digits. The hasher is spent afterwards.
  std::string finish_id();

 private:
  void update(const void* data, std::size_t size);
  struct Context;
  std::unique_ptr<Context> context_;
};

/// True for strings of the form finish_id() produces.
bool is_content_id(std::string_view id);

}  // namespace frogger::server
