// tests/test_keys_file.cpp — keys files (build_tools/key_selection.h): one key per line with an
// optional use count, the weight `build --max-keys` merges by; a bad count names its file and line.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "build_tools/key_selection.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {

TEST_CASE("keys file: a line's optional count is its key's uses, 1 without one, and `uber` gives it to both übershaders") {
  const std::string dir = scratchDir("keys-file-counts");
  writeText(dir + "/keys.txt",
            "# comment\n"
            "MatStandard|LightPoint|DiffuseOnlyLights 12\n"
            "  MatStandard|LightPoint|DiffuseOnlyLights|Sky\t40   # trailing comment\n"
            "MatStandard|LightPoint|DiffuseOnlyLights|ClipPlanes\n"
            "uber 7\n");
  std::vector<PermutationKey> keys;
  std::vector<uint64_t> uses;
  std::string err;
  REQUIRE(build::readKeysFile(dir + "/keys.txt", &keys, &err, &uses));
  REQUIRE(keys.size() == 5);
  REQUIRE(uses.size() == keys.size());
  CHECK(uses == std::vector<uint64_t>{12, 40, 1, 7, 7});
  std::vector<PermutationKey> expected;
  REQUIRE(build::parseKeyWord("MatStandard|LightPoint|DiffuseOnlyLights", &expected, &err));
  REQUIRE(build::parseKeyWord("MatStandard|LightPoint|DiffuseOnlyLights|Sky", &expected, &err));
  REQUIRE(build::parseKeyWord("MatStandard|LightPoint|DiffuseOnlyLights|ClipPlanes", &expected, &err));
  REQUIRE(build::parseKeyWord("uber", &expected, &err));
  CHECK(keys == expected);
  // Keys already in the list count 1; the file's keys are appended with theirs.
  std::vector<PermutationKey> more = {expected[0]};
  std::vector<uint64_t> more_uses;
  REQUIRE(build::readKeysFile(dir + "/keys.txt", &more, &err, &more_uses));
  CHECK(more_uses == std::vector<uint64_t>{1, 12, 40, 1, 7, 7});
  // Without the uses vector the same file reads as before.
  std::vector<PermutationKey> plain;
  REQUIRE(build::readKeysFile(dir + "/keys.txt", &plain, &err));
  CHECK(plain == keys);
}

TEST_CASE("keys file: a bad count or a third word fails with the file, the line and the word") {
  const std::string dir = scratchDir("keys-file-bad");
  const std::string big = std::to_string(build::kMaxKeyUses + 1);
  for (const std::string word : {"0", "-3", "x", "1.5", "+4", big.c_str(), "12 13"}) {
    writeText(dir + "/keys.txt", "MatStandard|LightPoint\nMatStandard|LightPoint|Sky " + word + "\n");
    std::vector<PermutationKey> keys;
    std::vector<uint64_t> uses;
    std::string err;
    CHECK_FALSE(build::readKeysFile(dir + "/keys.txt", &keys, &err, &uses));
    INFO(word << ": " << err);
    CHECK(err.find(dir + "/keys.txt:2: ") != std::string::npos);
    const std::string shown = word == "12 13" ? "'13'" : "'" + word + "'";
    CHECK(err.find(shown) != std::string::npos);
  }
  // The largest count is accepted.
  writeText(dir + "/keys.txt", "MatStandard|LightPoint " + std::to_string(build::kMaxKeyUses) + "\n");
  std::vector<PermutationKey> keys;
  std::vector<uint64_t> uses;
  std::string err;
  CHECK(build::readKeysFile(dir + "/keys.txt", &keys, &err, &uses));
  CHECK(uses == std::vector<uint64_t>{build::kMaxKeyUses});
}

}  // namespace tileshade::test
