// tests/test_blob_build_cli.cpp — `tileshade-build build` end to end: key de-duplication,
// compile errors, every small key compiling, the --all limit, bad input, compile_commands.json and
// embedded blobs.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "build_tools/build_record.h"
#include "tileshade/embedded_blobs.h"
#include "build_tools/key_selection.h"
#include "permutations/blob_format.h"
#include "permutations/permutation_key.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

size_t countOf(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("keys given by several spellings are canonicalised and built once") {
  const std::string dir = scratchDir("build-spellings");
  writeText(dir + "/keys.txt",
            "# one permutation, five spellings\n"
            "MatStandard|LightPoint|DiffuseOnlyLights\n"
            "LightPoint+MatStandard+DiffuseOnlyLights   # reordered\n"
            "k0241\n"
            "577\n"
            "MatStandard|LightPoint|SpecularLights      # no specular pixels: canonically diffuse-only\n");
  // The ninja path (driver), whose build.ninja shows the edges.
  const auto r = runBuildTool({"build", "--keys", dir + "/keys.txt", "--isa", "avx512", "--spec", "exact", "--out",
                               dir + "/out", "--cache", sharedBlobCache(), "-j", "2", "--compile-path", "driver"});
  INFO(r.out << r.err);
  REQUIRE(r.exit_code == 0);
  const std::string ninja = readText(dir + "/out/build.ninja");
  CHECK(countOf(ninja, "build k0241.avx512.bin ") == 1);
  CHECK(countOf(ninja, ": blob ") == 2);  // k0241 and the exact übershader
  const auto catalog = nlohmann::json::parse(readText(dir + "/out/catalog.json"));
  REQUIRE(catalog["blobs"].size() == 2);
  CHECK(catalog["blobs"][0]["key"] == "k0241");
  CHECK(catalog["blobs"][0]["features"] == "MatStandard|LightPoint|DiffuseOnlyLights");
  CHECK(catalog["feature_table_hash"] == build::hex16(featureTableHash()));
  CHECK(std::regex_search(r.err, std::regex("requested +6 ")));
  CHECK(std::regex_search(r.err, std::regex("distinct canonical keys +2")));
}

TEST_CASE("a compile error in one key reports clang's file:line:col and the key while the other keys still build") {
  const std::string root = shaderCopy("build-compile-error",
                                      "#if !PERM_SKY\nstatic const int ts_broken = ts_no_such_identifier;\n#endif");
  writeText(root + "/keys.txt", "MatStandard|LightPoint|DiffuseOnlyLights\nMatStandard|LightPoint|DiffuseOnlyLights|Sky\n");
  const auto r = runBuildTool({"build", "--keys", root + "/keys.txt", "--isa", "avx512", "--spec", "exact",
                               "--source", root + "/master_shader/master_shader.c", "--include", root, "--out",
                               root + "/out", "--cache", sharedBlobCache(), "-j", "2"});
  INFO(r.out << r.err);
  CHECK(r.exit_code != 0);
  CHECK(std::regex_search(r.err, std::regex("master_shader\\.c:[0-9]+:[0-9]+: error: use of undeclared identifier "
                                            "'ts_no_such_identifier'")));
  CHECK(r.err.find("key k0241 (MatStandard|LightPoint|DiffuseOnlyLights) for avx512") != std::string::npos);
  CHECK(std::regex_search(r.err, std::regex("failed +1")));
  CHECK_FALSE(fs::exists(root + "/out/k0241.avx512.bin"));
  CHECK(fs::exists(root + "/out/k4241.avx512.bin"));
  CHECK(fs::exists(root + "/out/k7fff.avx512.bin"));
  const auto catalog = nlohmann::json::parse(readText(root + "/out/catalog.json"));
  CHECK(catalog["blobs"].size() == 2);
}

TEST_CASE("every key of at most three features compiles: no feature combination leaves the shader refused by -Werror") {
  // 41 of these 150 canonical keys (k0000, MatMetallic|MatSkin|LightPoint, ...) once failed on an
  // unread variable, so their subtiles could only ever run the übershader.
  std::vector<uint32_t> bits;  // each presence feature's bit, from the feature table
  for (uint32_t b = 0; b < 32; ++b)
    if (presenceBits() >> b & 1u) bits.push_back(1u << b);
  std::string keys;
  for (size_t a = 0; a < bits.size(); ++a)
    for (size_t b = a; b < bits.size(); ++b)
      for (size_t c = b; c < bits.size(); ++c) {
        char line[16];
        std::snprintf(line, sizeof line, "k%04x\n", bits[a] | bits[b] | bits[c]);
        keys += line;
      }
  const std::string dir = scratchDir("build-small-keys");
  writeText(dir + "/keys.txt", "k0000\n" + keys);
  const auto r = runBuildTool({"build", "--keys", dir + "/keys.txt", "--isa", "avx512", "--spec", "exact", "--out",
                               dir + "/out", "--cache", sharedBlobCache(), "-j", "2"});
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
  CHECK(std::regex_search(r.err, std::regex("failed +0")));
  CHECK(countOf(r.err, "FAILED") == 0);
}

TEST_CASE("build --all above the limit is refused with the number of keys it would build") {
  const std::string dir = scratchDir("build-all");
  std::vector<PermutationKey> modes;
  std::string err;
  REQUIRE(build::parseSpecModes("both", &modes, &err));
  const size_t count = build::allCanonicalKeys(modes).size();
  REQUIRE(count > build::kDefaultMaxAllKeys);
  const auto r = runBuildTool({"build", "--all", "--out", dir + "/out"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("--all would build " + std::to_string(count) + " canonical keys") != std::string::npos);
  CHECK(r.err.find("--max") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
  const auto raised = runBuildTool({"build", "--all", "--spec", "exact", "--max", "10", "--out", dir + "/out"});
  CHECK(raised.exit_code == 1);
  CHECK(raised.err.find("above the limit of 10 keys") != std::string::npos);
}

TEST_CASE("bad build input fails with one message naming it and leaves no output") {
  const std::string dir = scratchDir("build-bad-input");
  writeText(dir + "/keys.txt", "MatStandard|LightPoint\nMatStandrd|LightPoint\n");
  const auto r = runBuildTool({"build", "--keys", dir + "/keys.txt", "--out", dir + "/out"});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("keys.txt:2: unknown feature 'MatStandrd'") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
  const auto missing = runBuildTool({"build", "--keys", dir + "/nope.txt", "--out", dir + "/out"});
  CHECK(missing.exit_code == 1);
  CHECK(missing.err.find("nope.txt") != std::string::npos);
  const auto isa = runBuildTool({"build", "--isa", "avx3", "--out", dir + "/out"});
  CHECK(isa.exit_code == 1);
  CHECK(isa.err.find("unknown ISA 'avx3'") != std::string::npos);
  const auto scene = runBuildTool({"build", "--profile", dir + "/no-scene", "--out", dir + "/out"});
  CHECK(scene.exit_code == 1);
  CHECK(scene.err.find("no-scene") != std::string::npos);
  CHECK_FALSE(fs::exists(dir + "/out"));
}

TEST_CASE("build --compile-commands-key writes the exact compile of that permutation for clangd") {
  const std::string dir = scratchDir("build-compdb");
  const auto r = runBuildTool({"build", "--isa", "avx512", "--spec", "exact", "--out", dir + "/out", "--cache",
                               sharedBlobCache(), "--compile-commands-key", "MatStandard|LightPoint|DiffuseOnlyLights"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto db = nlohmann::json::parse(readText(dir + "/out/compile_commands.json"));
  REQUIRE(db.size() == 1);
  const std::vector<std::string> args = db[0]["arguments"];
  auto has = [&args](const std::string& a) { return std::find(args.begin(), args.end(), a) != args.end(); };
  CHECK(db[0]["file"].get<std::string>().ends_with("master_shader/master_shader.c"));
  CHECK(has("-DPERM_MAT_STANDARD=1"));
  CHECK(has("-DPERM_LIGHT_SPOT=0"));
  CHECK(has("-march=x86-64-v4"));
  CHECK(has("-DTS_KERNEL_ENTRY=ts_shade_subtile"));
  CHECK(has("-ffreestanding"));
}

TEST_CASE("the übershader blobs embedded by tileshade_add_permutations() parse with parseBlob") {
  const auto blobs = embeddedBlobs();
  REQUIRE(blobs.size() == 4);  // exact and sg, avx2 and avx512
  PermutationKey sg;
  sg.set(Feature::SpecSg);
  int exact_count = 0, sg_count = 0;
  for (const EmbeddedBlob& b : blobs) {
    BlobInfo info;
    const uint8_t* code = nullptr;
    INFO(b.name);
    REQUIRE(parseBlob(b.data, b.size, uint32_t(defaultOverlayBytes()), &info, &code) == BlobError::None);
    CHECK(blobStem(info.key, info.isa) == b.name);
    exact_count += info.key == uberKey(PermutationKey{0});
    sg_count += info.key == uberKey(sg);
  }
  CHECK(exact_count == 2);
  CHECK(sg_count == 2);
}

}  // namespace tileshade::test
