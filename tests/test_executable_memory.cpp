// tests/test_executable_memory.cpp — W^X code memory: runs what was written, never W and X at once.
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>

#include "overlay_runtime/executable_memory.h"
#include "tests/support/test_paths.h"

using namespace tileshade;

using tileshade::test::writableExecutableMappings;

TEST_CASE("ExecutableMemory runs code written through its writable view", "[wx]") {
  ExecutableMemory mem;
  std::string err;
  REQUIRE(mem.create(4096, &err));
  const unsigned char code[] = {0xB8, 0x2A, 0x00, 0x00, 0x00, 0xC3};  // mov eax, 42; ret
  mem.load(64, code, sizeof code);
  auto fn = reinterpret_cast<int (*)()>(const_cast<uint8_t*>(mem.executable()) + 64);
  CHECK(fn() == 42);
  CHECK(mem.executable() != mem.writable());
}

TEST_CASE("ExecutableMemory never maps a page writable and executable at once", "[wx]") {
  ExecutableMemory a, b;
  std::string err;
  REQUIRE(a.create(1 << 16, &err));
  REQUIRE(b.create(100, &err));
  const std::string bad = writableExecutableMappings();
  INFO(bad);
  CHECK(bad.empty());
  // And the two views of one region really are the same memory with different rights.
  std::ifstream maps("/proc/self/maps");
  const uintptr_t w = reinterpret_cast<uintptr_t>(a.writable()), x = reinterpret_cast<uintptr_t>(a.executable());
  bool saw_w = false, saw_x = false;
  std::string line;
  while (std::getline(maps, line)) {
    const uintptr_t lo = std::stoull(line.substr(0, line.find('-')), nullptr, 16);
    const std::string perms = line.substr(line.find(' ') + 1, 4);
    if (lo == w) saw_w = perms.substr(0, 3) == "rw-";
    if (lo == x) saw_x = perms.substr(0, 3) == "r-x";
  }
  CHECK(saw_w);
  CHECK(saw_x);
}
