// tests/test_content_hash.cpp — the project's one FNV-1a (permutations/content_hash.h) against values
// computed byte by byte from the algorithm's definition (h = (h ^ byte) * prime).
#include <catch2/catch.hpp>

#include <string>

#include "permutations/content_hash.h"

using namespace tileshade;

namespace {
uint64_t hash64(const std::string& s) { return fnv1a64(s.data(), s.size()); }
uint32_t hash32(const std::string& s) { return fnv1a32(s.data(), s.size()); }
}  // namespace

TEST_CASE("fnv1a32 gives the published FNV-1a 32 test vectors", "[hash]") {
  CHECK(hash32("") == 0x811c9dc5u);
  CHECK(hash32("a") == 0xe40c292cu);
  CHECK(hash32("foobar") == 0xbf9cf968u);
}

TEST_CASE("fnv1a64 steps FNV-1a from the project's start value, and continues a hash", "[hash]") {
  // Values from a Python loop over the bytes with start 1469598103934665603 and prime 1099511628211.
  CHECK(hash64("") == 0x14650fb0739d0383ull);
  CHECK(hash64("foobar") == 0x88fad7c0a8ff07f2ull);
  CHECK(fnv1a64("bar", 3, fnv1a64("foo", 3)) == hash64("foobar"));
}

TEST_CASE("ContentHash adds a string's length and a number's marker byte as delimiters", "[hash]") {
  // "ab" then its length as 8 little-endian bytes; 7 as 8 little-endian bytes then 0xA5.
  CHECK(ContentHash().add(std::string_view("ab")).value() == 0x173676ce55af0eaeull);
  CHECK(ContentHash().add(uint64_t(7)).value() == 0x766dc3a1e3712593ull);
  CHECK(ContentHash().add(std::string_view("ab")).add(std::string_view("c")).value() !=
        ContentHash().add(std::string_view("a")).add(std::string_view("bc")).value());
}
