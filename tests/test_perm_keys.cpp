// tests/test_perm_keys.cpp — every key of a built catalog computes the übershader's bits on a
// synthetic subtile built to contain exactly that key's features (kernels called directly).
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "overlay_runtime/executable_memory.h"
#include "overlay_runtime/synthetic_subtile.h"
#include "tests/perm_test_support.h"
#include "tests/pipeline_helpers.h"

using namespace tileshade;
using namespace tileshade::test;
using tileshade::pipeline::defaultScene;

namespace {

KernelIsa testIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

}  // namespace

TEST_CASE("every key of a built catalog equals the übershader on a subtile of exactly its features", "[perm]") {
  const Scene& s = defaultScene(640, 360);
  std::vector<PermutationKey> keys = topKeys(s.gbuffer, s.lights, 12, false);
  for (PermutationKey k : topKeys(s.gbuffer, s.lights, 6, true)) keys.push_back(k);
  const auto catalog = loadCatalog(buildCatalogDir("perm_keys_catalog", keys, testIsa()));
  ExecutableMemory mem;
  std::string err;
  size_t total = 0;
  for (const CatalogEntry& e : catalog->entries()) total += (e.code.size() + 63) / 64 * 64;
  REQUIRE(mem.create(total, &err));
  std::vector<ts_KernelEntry> entries;
  size_t at = 0;
  for (const CatalogEntry& e : catalog->entries()) {
    mem.load(at, e.code.data(), e.code.size());
    entries.push_back(reinterpret_cast<ts_KernelEntry>(const_cast<uint8_t*>(mem.executable()) + at + e.info.entry_offset));
    at += (e.code.size() + 63) / 64 * 64;
  }
  int compared = 0;
  for (size_t i = 0; i < catalog->entries().size(); ++i) {
    const PermutationKey key = catalog->entries()[i].info.key;
    PermutationKey mode;
    mode.set(Feature::SpecSg, key.has(Feature::SpecSg));
    const int uber = catalog->find(uberKey(mode), catalog->entries()[i].info.isa);
    REQUIRE(uber >= 0);
    const SyntheticSubtile st = makeSyntheticSubtile(key);
    const std::vector<uint16_t> a = runOnSyntheticSubtile(entries[i], st).rgba;
    const std::vector<uint16_t> b = runOnSyntheticSubtile(entries[size_t(uber)], st).rgba;
    INFO("key " << keyToId(key) << " " << keyToNames(key));
    CHECK(a == b);
    ++compared;
  }
  CHECK(compared >= 10);
}
