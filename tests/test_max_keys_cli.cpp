// tests/test_max_keys_cli.cpp — `tileshade-build build --max-keys N` end to end: bad N refused
// before anything is written, N at or above the key count changes nothing, N = 1 builds the one
// superset and key_map.json maps every requested key to it; a keys file's use counts decide the merge.
#include <catch2/catch.hpp>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

const char* kThreeKeys =
    "MatStandard|LightPoint|DiffuseOnlyLights\n"
    "MatStandard|LightPoint|DiffuseOnlyLights|ClipPlanes\n"
    "MatStandard|LightPoint|DiffuseOnlyLights|Sky\n";

std::vector<std::string> catalogStems(const std::string& out) {
  const auto catalog = nlohmann::json::parse(readText(out + "/catalog.json"));
  std::vector<std::string> stems;
  for (const auto& b : catalog["blobs"]) stems.push_back(b["stem"].get<std::string>());
  return stems;
}

build::ProcessResult buildKeys(const std::string& dir, const std::string& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {"build", "--keys", dir + "/keys.txt", "--isa", "avx2", "--spec", "exact",
                                   "--out", out, "--cache", sharedBlobCache(), "-j", "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  return runBuildTool(args);
}

}  // namespace

TEST_CASE("build --max-keys: a bad N is refused with one message naming the option, and nothing is written") {
  const std::string dir = scratchDir("max-keys-bad");
  writeText(dir + "/keys.txt", kThreeKeys);
  for (const std::string n : {"0", "-3", "abc", "4097", "1.5"}) {
    const auto r = buildKeys(dir, dir + "/out", {"--max-keys", n});
    INFO(n << ": " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(r.err.find("--max-keys") != std::string::npos);
    CHECK_FALSE(fs::exists(dir + "/out"));
  }
  const auto all = runBuildTool({"build", "--all", "--spec", "exact", "--max", "100000", "--max-keys", "8", "--out",
                                 dir + "/out"});
  INFO(all.err);
  CHECK(all.exit_code != 0);
  CHECK(all.err.find("--max-keys") != std::string::npos);
  CHECK(all.err.find("--all") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
}

TEST_CASE("build --max-keys N at or above the key count builds the catalog a build without it builds") {
  const std::string dir = scratchDir("max-keys-same");
  writeText(dir + "/keys.txt", kThreeKeys);
  const auto plain = buildKeys(dir, dir + "/plain", {});
  INFO(plain.err);
  REQUIRE(plain.exit_code == 0);
  CHECK_FALSE(fs::exists(dir + "/plain/key_map.json"));
  const auto capped = buildKeys(dir, dir + "/capped", {"--max-keys", "3"});
  INFO(capped.err);
  REQUIRE(capped.exit_code == 0);
  CHECK(catalogStems(dir + "/capped") == catalogStems(dir + "/plain"));
  CHECK(catalogStems(dir + "/plain").size() == 4);  // three keys and the exact übershader
  const auto map = nlohmann::json::parse(readText(dir + "/capped/key_map.json"));
  REQUIRE(map["modes"].size() == 1);
  CHECK(map["modes"][0]["requested"] == 3);
  CHECK(map["modes"][0]["built"] == 3);
  for (const auto& k : map["modes"][0]["keys"]) CHECK(k["served_by"] == k["key"]);
}

TEST_CASE("build --max-keys 1 builds the one superset of three keys and maps each of them to it") {
  const std::string dir = scratchDir("max-keys-one");
  writeText(dir + "/keys.txt", kThreeKeys);
  const auto r = buildKeys(dir, dir + "/out", {"--max-keys", "1"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  // MatStandard 0x1 | LightPoint 0x40 | DiffuseOnlyLights 0x200 | ClipPlanes 0x800 | Sky 0x4000.
  const std::vector<std::string> expected = {"k4a41.avx2", "k7fff.avx2"};
  CHECK(catalogStems(dir + "/out") == expected);
  const auto map = nlohmann::json::parse(readText(dir + "/out/key_map.json"));
  CHECK(map["max_keys"] == 1);
  REQUIRE(map["modes"][0]["keys"].size() == 3);
  for (const auto& k : map["modes"][0]["keys"]) CHECK(k["served_by"] == "k4a41");
  // A later build without --max-keys removes the map, which would no longer describe the catalog.
  REQUIRE(buildKeys(dir, dir + "/out", {}).exit_code == 0);
  CHECK_FALSE(fs::exists(dir + "/out/key_map.json"));
}

TEST_CASE("build --max-keys merges by a keys file's use counts: the rarely used key joins the partner that adds least") {
  const std::string dir = scratchDir("max-keys-counts");
  // MatStandard 0x1 | LightPoint 0x40 | DiffuseOnlyLights 0x200 = k0241; + ClipPlanes 0x800 = k0a41;
  // + Sky 0x4000 = k4241. The base key is used once, the others 100 times each: the base key goes
  // where it adds least, into Sky's kernel (Sky weighs less than ClipPlanes, features.def).
  writeText(dir + "/keys.txt",
            "MatStandard|LightPoint|DiffuseOnlyLights 1\n"
            "MatStandard|LightPoint|DiffuseOnlyLights|ClipPlanes 100\n"
            "MatStandard|LightPoint|DiffuseOnlyLights|Sky 100\n");
  const auto r = buildKeys(dir, dir + "/out", {"--max-keys", "2"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const std::vector<std::string> expected = {"k0a41.avx2", "k4241.avx2", "k7fff.avx2"};
  CHECK(catalogStems(dir + "/out") == expected);
  const auto map = nlohmann::json::parse(readText(dir + "/out/key_map.json"));
  REQUIRE(map["modes"][0]["keys"].size() == 3);
  for (const auto& k : map["modes"][0]["keys"]) {
    INFO(k.dump());
    if (k["key"] == "k0241") {
      CHECK(k["uses"] == 1);
      CHECK(k["served_by"] == "k4241");
    } else {
      CHECK(k["uses"] == 100);
      CHECK(k["served_by"] == k["key"]);
    }
  }
}

}  // namespace tileshade::test
