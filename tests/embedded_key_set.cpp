// tests/embedded_key_set.cpp — the embedded key set as a catalog for the pipeline tests.
#include <fstream>

#include "tests/perm_test_support.h"
#include "tests/pipeline_helpers.h"

namespace tileshade::pipeline {

std::shared_ptr<const Catalog> embeddedKeySetCatalog() {
  static const std::shared_ptr<const Catalog> catalog = [] {
    std::ifstream in(std::string(TILESHADE_SOURCE_DIR) + "/permutations/default_scene_keys.txt");
    std::vector<PermutationKey> keys;
    std::string line, err;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      const auto k = parseKey(line, &err);
      REQUIRE(k);
      keys.push_back(*k);
    }
    REQUIRE(keys.size() >= 4);  // a few supersets per specular mode (scripts/update_default_keys.sh)
    auto c = test::loadCatalog(test::buildCatalogDir("embedded_key_set_avx2", keys, KernelIsa::Avx2));
    if (cpuSupports(KernelIsa::Avx512))
      test::loadCatalog(test::buildCatalogDir("embedded_key_set_avx512", keys, KernelIsa::Avx512), c);
    return std::shared_ptr<const Catalog>(c);
  }();
  return catalog;
}

}  // namespace tileshade::pipeline
