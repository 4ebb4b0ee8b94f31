// Content ids: SHA-256 of a length-prefixed encoding. Expected digests were computed
// independently with Python's hashlib over the same byte encoding.
#include <gtest/gtest.h>

#include "content_hash.hpp"

namespace frogger::server {
namespace {

TEST(ContentHasher, MatchesIndependentSha256OfTheEncoding) {
  ContentHasher hasher("frogger.test");
  hasher.add_bytes("abc").add_uint(42);
  EXPECT_EQ(hasher.finish_id(),
            "sha256:741c9e6cffca27cf08bcbaa0d631210ee6cabaca9e6e449b0faf9e906cac9910");

  ContentHasher doubles("frogger.test");
  doubles.add_double(1.5);
  EXPECT_EQ(doubles.finish_id(),
            "sha256:c5d89845a4aab85c217b0ea65bd2d955df0a9f75c0d038d34eb6c6aef52887a3");
}

TEST(ContentHasher, LengthPrefixesSeparateFields) {
  ContentHasher a("d"), b("d");
  a.add_bytes("ab").add_bytes("c");
  b.add_bytes("a").add_bytes("bc");
  EXPECT_NE(a.finish_id(), b.finish_id());
}

TEST(ContentHasher, DomainSeparatesKinds) {
  ContentHasher a("frogger.robot.v1"), b("frogger.object.mesh.v1");
  a.add_bytes("same");
  b.add_bytes("same");
  EXPECT_NE(a.finish_id(), b.finish_id());
}

TEST(ContentHasher, NegativeZeroHashesLikeZero) {
  ContentHasher a("d"), b("d");
  a.add_double(0.0);
  b.add_double(-0.0);
  EXPECT_EQ(a.finish_id(), b.finish_id());
}

TEST(ContentHasher, IdFormat) {
  ContentHasher hasher("d");
  const std::string id = hasher.finish_id();
  EXPECT_TRUE(is_content_id(id));
  EXPECT_FALSE(is_content_id("allegro_rh"));
  EXPECT_FALSE(is_content_id("sha256:XYZ"));
  EXPECT_THROW(hasher.finish_id(), std::logic_error);
}

}  // namespace
}  // namespace frogger::server
