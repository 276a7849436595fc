// tests/test_canonical_code.cpp — features.def's Live column checked against the compiler: every
// bit the canonical form drops (a feature not live in the key) or sets (a feature implied by
// another) leaves the compiled kernel byte for byte the same.
#include <catch2/catch.hpp>

#include <map>

#include "build_tools/blob_compiler.h"
#include "build_tools/process.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

/// The object file of the master shader compiled with exactly a kernel's flags and defines for
/// `bits` (any key, canonical or not), through the compiler driver; memoised per key.
class KernelObjects {
 public:
  KernelObjects() : out_(scratchDir("canonical-code")) {
    std::string err;
    const bool found = build::findToolchain(&tc_, &err);
    INFO(err);
    REQUIRE(found);
  }
  const std::string& of(uint32_t bits) {
    auto it = objects_.find(bits);
    if (it != objects_.end()) return it->second;
    build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out_, PermutationKey{bits}, KernelIsa::Avx2);
    const std::string obj = out_ + "/" + keyToId(PermutationKey{bits}) + ".obj";
    std::vector<std::string> cmd = build::blobCompileCommand(tc_, req, obj, obj + ".d");
    const build::ProcessResult r = build::runProcess(cmd);
    INFO(keyToNames(PermutationKey{bits}) << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const std::string bytes = readText(obj);
    REQUIRE(bytes.size() > 100);
    return objects_[bits] = bytes;
  }

 private:
  build::Toolchain tc_;
  std::string out_;
  std::map<uint32_t, std::string> objects_;
};

constexpr uint32_t bitOf(int b) { return 1u << unsigned(b); }

}  // namespace

TEST_CASE("every bit the canonical form drops or sets compiles to the same code (features.def Live column)") {
  KernelObjects objects;
  const uint32_t all = presenceBits();
  int rules = 0;
  for (const FeatureInfo& f : featureTable()) {
    if (f.kind == FeatureKind::Retired) continue;
    const uint32_t m = bitOf(f.bit);
    // Each way the feature can be dead: without its group (e.g. no lights), without one of its
    // all-of features (e.g. specular pixels without specular lights).
    std::vector<uint32_t> dead_keys;
    if (f.live.has_any_of_group) dead_keys.push_back((all & ~featureGroupBits(f.live.any_of_group)) | m);
    for (uint32_t need = f.live.all_of; need; need &= need - 1) dead_keys.push_back((all & ~(need & (0u - need))) | m);
    for (uint32_t with : dead_keys) {
      REQUIRE_FALSE(featureIsLive(f, PermutationKey{with}));
      const uint32_t without = (with & ~m) | f.else_bits;
      INFO(f.name << " dead: " << keyToNames(PermutationKey{with}) << " vs " << keyToNames(PermutationKey{without}));
      CHECK(objects.of(with) == objects.of(without));
      ++rules;
    }
    // Implied: every presence on (the feature live, its implying features present), with and without it.
    if (f.live.implied_by) {
      REQUIRE(featureIsLive(f, PermutationKey{all}));
      INFO(f.name << " implied by " << keyToNames(PermutationKey{f.live.implied_by}));
      CHECK(objects.of(all) == objects.of(all & ~m));
      ++rules;
    }
  }
  // The table states 14 today: MatStandard 2 (no lights, implied), four other materials, the
  // four light styles (specular lights 2 ways), specular pixels, the sg mode 2 ways.
  CHECK(rules >= 14);
  // The check can fail: a bit whose code is live changes the object.
  CHECK(objects.of(all) != objects.of(all & ~bitOf(int(Feature::MatMetallic))));
}

}  // namespace tileshade::test
