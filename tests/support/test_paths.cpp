// tests/support/test_paths.cpp — shared data and scratch directory locations for tests.
#include "tests/support/test_paths.h"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace tileshade::test {

std::string sharedDataDir() {
  return (std::filesystem::path(TILESHADE_SOURCE_DIR) / ".." / "shared" / "data").lexically_normal();
}

void skipTest(const std::string& reason) {
  std::cout << "SKIPPED: " << reason << std::endl;
  WARN("SKIPPED: " << reason);
}

std::string writableExecutableMappings() {
  std::ifstream maps("/proc/self/maps");
  std::string line, bad;
  while (std::getline(maps, line)) {
    std::istringstream in(line);
    std::string range, perms;
    in >> range >> perms;
    if (perms.size() >= 3 && perms[1] == 'w' && perms[2] == 'x') bad += line + "\n";
  }
  return bad;
}

std::string scratchDir(const std::string& name) {
  // Per process: CTest runs test cases of one executable in parallel processes.
  const auto dir = std::filesystem::path(TILESHADE_BINARY_DIR) / "test_scratch" /
                   (name + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  // Catalogs and caches are built here: keep it private to this user whatever the umask.
  std::filesystem::permissions(dir, std::filesystem::perms(0755));
  return dir.string();
}

}  // namespace tileshade::test
