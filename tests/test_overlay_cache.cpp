// tests/test_overlay_cache.cpp — the per-worker overlay cache: pinning, resolution order, eviction
// policies and budgets, on synthetic blobs whose code is a tiny function.
#include <catch2/catch.hpp>

#include "overlay_runtime/overlay_cache.h"
#include "permutations/blob_format.h"

using namespace tileshade;

namespace {

// A blob of `size` bytes whose entry returns immediately (ret, then int3 padding).
void addBlob(Catalog& c, PermutationKey key, uint32_t size) {
  std::string code(size, '\xCC');
  code[0] = '\xC3';
  const std::string b = makeBlob(canonicalize(key), KernelIsa::Avx2, code, 0, key.bits);
  REQUIRE(c.addBlob(reinterpret_cast<const uint8_t*>(b.data()), b.size(), keyToId(key)));
}

PermutationKey keyOf(std::initializer_list<Feature> fs) {
  PermutationKey k;
  for (Feature f : fs) k.set(f);
  return canonicalize(k);
}

const PermutationKey kUber = uberKey(PermutationKey{});
const PermutationKey kA = keyOf({Feature::MatStandard, Feature::LightPoint, Feature::DiffuseOnlyLights});
const PermutationKey kB = keyOf({Feature::MatStandard, Feature::LightSpot, Feature::DiffuseOnlyLights});
const PermutationKey kC = keyOf({Feature::MatStandard, Feature::LightLine, Feature::DiffuseOnlyLights});
const PermutationKey kAB = keyOf({Feature::MatStandard, Feature::LightPoint, Feature::LightSpot,
                                  Feature::DiffuseOnlyLights});

void callIt(const KernelChoice& k) { k.entry(nullptr); }  // the synthetic entry ignores its argument

}  // namespace

TEST_CASE("OverlayCache pins the übershader and serves an unbuilt key with it", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1000);
  OverlayCache cache(&c, KernelIsa::Avx2, false, 4096, EvictionPolicy::Lru);
  std::string err;
  REQUIRE(cache.init(&err));
  const KernelChoice k = cache.resolve(kA);
  CHECK(k.resolution == KernelResolution::Uber);
  callIt(k);
  CHECK(cache.stats().resolved_uber == 1);
  CHECK(cache.stats().strict_violations == 1);
  CHECK(cache.stats().misses == 0);  // the übershader is resident from the start
}

TEST_CASE("OverlayCache prefers the exact key, then the cheapest superset", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1000);
  addBlob(c, kAB, 600);
  addBlob(c, kA, 500);
  OverlayCache cache(&c, KernelIsa::Avx2, false, 8192, EvictionPolicy::Lru);
  std::string err;
  REQUIRE(cache.init(&err));
  CHECK(cache.resolve(kA).resolution == KernelResolution::Exact);
  const KernelChoice b = cache.resolve(kB);  // kAB is a superset of kB and cheaper than the übershader
  CHECK(b.resolution == KernelResolution::Superset);
  callIt(b);
  CHECK(cache.resolve(kC).resolution == KernelResolution::Uber);  // only the übershader covers lines
  CHECK(cache.stats().resolved_exact == 1);
  CHECK(cache.stats().resolved_superset == 1);
  CHECK(cache.stats().resolved_uber == 1);
}

TEST_CASE("OverlayCache with LRU evicts the least recently used permutation", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1024);
  addBlob(c, kA, 1024);
  addBlob(c, kB, 1024);
  addBlob(c, kC, 1024);
  // Room for the pinned übershader and two more.
  OverlayCache cache(&c, KernelIsa::Avx2, false, 3 * 1024, EvictionPolicy::Lru);
  std::string err;
  REQUIRE(cache.init(&err));
  cache.resolve(kA);  // miss
  cache.resolve(kB);  // miss
  cache.resolve(kA);  // hit: B is now least recent
  cache.resolve(kC);  // miss: evicts B
  cache.resolve(kA);  // hit
  cache.resolve(kB);  // miss: evicts C
  CHECK(cache.stats().misses == 4);
  CHECK(cache.stats().hits == 2);
  CHECK(cache.stats().evictions == 2);
  CHECK(cache.stats().resident_high_water == 3 * 1024);
  callIt(cache.resolve(kB));
}

TEST_CASE("OverlayCache with flush-all empties every unpinned slot when full", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1024);
  addBlob(c, kA, 1024);
  addBlob(c, kB, 1024);
  addBlob(c, kC, 1024);
  OverlayCache cache(&c, KernelIsa::Avx2, false, 3 * 1024, EvictionPolicy::FlushAll);
  std::string err;
  REQUIRE(cache.init(&err));
  cache.resolve(kA);
  cache.resolve(kB);
  cache.resolve(kC);  // full: flushes A and B
  CHECK(cache.stats().evictions == 2);
  cache.resolve(kA);  // miss again
  CHECK(cache.stats().misses == 4);
  CHECK(cache.stats().hits == 0);
}

TEST_CASE("OverlayCache serves a permutation that can never fit with the übershader", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 2048);
  addBlob(c, kA, 4096);
  OverlayCache cache(&c, KernelIsa::Avx2, false, 4096, EvictionPolicy::Lru);
  std::string err;
  REQUIRE(cache.init(&err));
  const KernelChoice k = cache.resolve(kA);
  CHECK(k.resolution == KernelResolution::Uber);
  CHECK(cache.stats().too_large == 1);
  callIt(k);
  cache.resolve(kA);  // remembered: no second attempt to load, and not counted as a hit
  CHECK(cache.stats().too_large == 2);
  CHECK(cache.stats().misses == 1);
  CHECK(cache.stats().hits == 0);
}

TEST_CASE("OverlayCache refuses an overlay area smaller than the übershader", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 5000);
  OverlayCache cache(&c, KernelIsa::Avx2, false, 4096, EvictionPolicy::Lru);
  std::string err;
  CHECK_FALSE(cache.init(&err));
  CHECK(err.find("cannot hold the übershader") != std::string::npos);
}

TEST_CASE("OverlayCache needs the übershader of its specular mode", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1000);  // exact-mode übershader only
  OverlayCache cache(&c, KernelIsa::Avx2, true, 4096, EvictionPolicy::Lru);
  std::string err;
  CHECK_FALSE(cache.init(&err));
  CHECK(err.find("no übershader") != std::string::npos);
}

TEST_CASE("Catalog refuses corrupt blobs with a reason and keeps the good ones", "[overlay]") {
  Catalog c;
  addBlob(c, kUber, 1000);
  std::string code(64, '\xC3');
  std::string bad = makeBlob(kA, KernelIsa::Avx2, code, 0, 1);
  bad[kBlobHeaderSize + 5] ^= 1;
  CHECK_FALSE(c.addBlob(reinterpret_cast<const uint8_t*>(bad.data()), bad.size(), "bad.bin"));
  REQUIRE(c.refusals().size() == 1);
  CHECK(c.refusals()[0].source == "bad.bin");
  CHECK(c.refusals()[0].reason.find("checksum") != std::string::npos);
  CHECK(c.entries().size() == 1);
}
