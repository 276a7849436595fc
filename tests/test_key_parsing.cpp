// tests/test_key_parsing.cpp — parseKey reads every spelling of a key and refuses what is not one.
#include <catch2/catch.hpp>

#include <string>

#include "permutations/permutation_key.h"

using namespace tileshade;

TEST_CASE("parseKey reads names, ids and numbers of one key alike", "[overlay]") {
  PermutationKey k;
  k.set(Feature::MatStandard);
  k.set(Feature::LightPoint);
  std::string err;
  const auto by_names = parseKey("MatStandard|LightPoint", &err);
  const auto by_plus = parseKey(" LightPoint + MatStandard ", &err);
  const auto by_id = parseKey(keyToId(k), &err);
  const auto by_number = parseKey(std::to_string(k.bits), &err);
  REQUIRE(by_names);
  REQUIRE(by_plus);
  REQUIRE(by_id);
  REQUIRE(by_number);
  CHECK(by_names->bits == k.bits);
  CHECK(by_plus->bits == k.bits);
  CHECK(by_id->bits == k.bits);
  CHECK(by_number->bits == k.bits);
}

TEST_CASE("parseKey refuses a key with a NUL byte instead of reading up to it", "[overlay]") {
  std::string err;
  const std::string number = std::string("1") + '\0' + "junk";
  CHECK_FALSE(parseKey(number, &err));
  CHECK_THAT(err, Catch::Contains("NUL"));
  const std::string id = std::string("k0241") + '\0';
  CHECK_FALSE(parseKey(id, &err));
  const std::string names = std::string("MatStandard") + '\0' + "|LightPoint";
  CHECK_FALSE(parseKey(names, &err));
}
