// tests/test_local_store_plan.cpp — the local-store layout (permutations/local_store_plan.h): region
// sizes from the tile geometry, the overlay rule, refusal of a budget the data cannot fit.
#include <catch2/catch.hpp>

#include "master_shader/kernel_abi.h"
#include "permutations/local_store_plan.h"

using namespace tileshade;

TEST_CASE("local-store plan: regions follow each other at 64-byte offsets and the overlay takes what the data leaves", "[local-store]") {
  LocalStoreMap m;
  std::string err;
  REQUIRE(planLocalStore(262144, 0, 512, &m, &err));
  // The fields are offsets: five 32-bit planes of a 64x64 tile, then 64x64 fp16 RGBA, then three
  // float channels of a 32x16 subtile (each size a multiple of 64 already).
  CHECK(m.gbuffer == 0);
  CHECK(m.output == 5u * 64 * 64 * 4);
  CHECK(m.accum == m.output + 64u * 64 * 4 * 2);
  CHECK(m.tables == m.accum + 3u * 512 * 4);
  CHECK(m.lights % 64 == 0);
  CHECK(m.planes >= m.lights + 512 * sizeof(ts_Light));
  CHECK(m.lists >= m.planes + 512 * 4 * sizeof(float));
  CHECK(m.data_bytes == (m.lists + 8u * 512 * 2 + 63) / 64 * 64);  // eight uint16 index lists, aligned
  CHECK(m.light_capacity == 512);
  CHECK(m.total == 262144);
  CHECK(m.data_bytes + m.overlay_bytes == m.total);
}

TEST_CASE("local-store plan: an explicit overlay is exactly that size and the rest stays unused", "[local-store]") {
  LocalStoreMap m;
  std::string err;
  REQUIRE(planLocalStore(262144, 20000, 512, &m, &err));
  CHECK(m.overlay_bytes == 20000);
  CHECK(m.data_bytes + m.overlay_bytes <= m.total);
}

TEST_CASE("local-store plan: a budget the data regions do not fit is refused with a message", "[local-store]") {
  LocalStoreMap m;
  std::string err;
  CHECK_FALSE(planLocalStore(4096, 0, 512, &m, &err));
  CHECK_FALSE(err.empty());
}

TEST_CASE("local-store plan: a tile light capacity beyond the lists' 16-bit indices is refused, 65535 is not", "[local-store]") {
  // A budget large enough for either capacity, so only the index width decides.
  const size_t budget = size_t(64) << 20;
  LocalStoreMap m;
  std::string err;
  CHECK(planLocalStore(budget, 0, 65535, &m, &err));
  CHECK(m.light_capacity == 65535);
  CHECK_FALSE(planLocalStore(budget, 0, 65536, &m, &err));
  CHECK(err.find("65535") != std::string::npos);
}
