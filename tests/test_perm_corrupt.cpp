// tests/test_perm_corrupt.cpp — corrupted blobs are refused with a reason, and the frame rendered
// without them is still bit-identical to the übershader's.
#include <catch2/catch.hpp>

#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "permutations/catalog_crypto.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"
#include "tests/perm_test_support.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::test;
using tileshade::pipeline::defaultScene;

namespace {

KernelIsa testIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

std::string patchField(std::string b, size_t at, uint32_t v) {
  std::memcpy(&b[at], &v, 4);
  std::memset(&b[64], 0, 8);
  const uint64_t h = fnv1a64(b.data(), kBlobHeaderSize);
  std::memcpy(&b[64], &h, 8);
  return b;
}

/// Copies a catalog directory (index and blobs).
void copyCatalog(const std::string& from, const std::string& to) {
  for (const auto& f : std::filesystem::directory_iterator(from))
    if (f.path().extension() == ".bin" || f.path().filename() == "catalog.json")
      std::filesystem::copy_file(f.path(), to + "/" + f.path().filename().string());
}

/// Replaces `file` in a catalog directory and rewrites its digest in catalog.json, as an attacker
/// who can write the whole directory could: the blob's own checks must still refuse it.
void replaceWithDigest(const std::string& dir, const std::string& file, const std::string& bytes) {
  std::string err, text;
  REQUIRE(writeBytesAtomically(dir + "/" + file, bytes, &err));
  REQUIRE(readFileBytes(dir + "/catalog.json", 1 << 26, &text, &err));
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(text);
  for (auto& b : j["blobs"])
    if (b["files"]["bin"] == file) b["blake2b"] = toHex(blobDigest(bytes.data(), bytes.size()));
  REQUIRE(writeBytesAtomically(dir + "/catalog.json", j.dump(2), &err));
}

}  // namespace

TEST_CASE("perm refuses each kind of corrupted blob and still renders the übershader's bits", "[perm]") {
  const Scene& s = defaultScene(320, 180);
  const std::vector<PermutationKey> keys = topKeys(s.gbuffer, s.lights, 3);
  const std::string good = buildCatalogDir("perm_corrupt_good", keys, testIsa());
  const std::string victim = blobStem(canonicalize(keys[0]), testIsa()) + ".bin";
  std::string bytes, err;
  REQUIRE(readFileBytes(good + "/" + victim, 1 << 24, &bytes, &err));
  const HdrImage uber = renderWith(s.gbuffer, s.lights, RenderOptions{});

  const struct {
    const char* name;
    std::string blob;
    const char* reason;
  } cases[] = {
      {"truncated", bytes.substr(0, bytes.size() / 2), "truncated"},
      {"header byte flipped", [&] { std::string b = bytes; b[33] ^= 0x04; return b; }(), "header checksum"},
      {"code byte flipped", [&] { std::string b = bytes; b[kBlobHeaderSize + 100] ^= 0x01; return b; }(), "code checksum"},
      {"wrong ABI version", patchField(bytes, 16, TS_KERNEL_ABI_VERSION + 7), "ABI version"},
      {"unknown ISA", patchField(bytes, 36, 9), "ISA"},
      {"entry out of bounds", patchField(bytes, 44, uint32_t(bytes.size())), "entry offset"},
      {"oversized code", patchField(bytes, 40, kMaxBlobCodeSize + 1), "larger than allowed"},
  };
  for (const auto& c : cases) {
    DYNAMIC_SECTION(c.name) {
      const std::string dir = scratchDir(std::string("perm_corrupt_") + std::to_string(std::hash<std::string>{}(c.name)));
      copyCatalog(good, dir);
      replaceWithDigest(dir, victim, c.blob);
      auto catalog = loadCatalog(dir);
      REQUIRE(catalog->refusals().size() == 1);
      CHECK(catalog->refusals()[0].source.find(victim) != std::string::npos);
      INFO(catalog->refusals()[0].reason);
      CHECK(catalog->refusals()[0].reason.find(c.reason) != std::string::npos);
      RenderOptions o;
      o.mode = RenderMode::Perm;
      o.catalog = catalog;
      FrameStats fs;
      CHECK(differingWords(renderWith(s.gbuffer, s.lights, o, &fs), uber) == 0);
      CHECK(fs.overlay.resolved_exact + fs.overlay.resolved_superset + fs.overlay.resolved_uber > 0);
    }
  }
}

TEST_CASE("perm refuses to start without a valid übershader when none can replace it", "[perm]") {
  // This test executable embeds no blobs, so nothing can stand in for the refused übershader.
  const std::string good = buildCatalogDir("perm_corrupt_uber_src", {}, testIsa());
  const std::string dir = scratchDir("perm_corrupt_uber");
  copyCatalog(good, dir);
  const std::string uber = dir + "/" + blobStem(uberKey(PermutationKey{}), testIsa()) + ".bin";
  std::string bytes, err;
  REQUIRE(readFileBytes(uber, 1 << 24, &bytes, &err));
  bytes[kBlobHeaderSize + 7] ^= 0x20;
  REQUIRE(writeBytesAtomically(uber, bytes, &err));
  RenderOptions o;
  o.mode = RenderMode::Perm;
  auto catalog = loadCatalog(dir);
  CHECK(catalog->refusals().size() == 1);
  CHECK(catalog->addEmbeddedUbershaders(PermutationKey{}).empty());
  o.catalog = catalog;
  CHECK(FrameRenderer::create(o, &err) == nullptr);
  CHECK(err.find("übershader") != std::string::npos);
}
