// tests/test_atomic_file.cpp — atomic writes leave either the whole new file or nothing.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "scene/atomic_file.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
namespace fs = std::filesystem;

namespace {

size_t countEntries(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("writeBytesAtomically writes the whole content and leaves no temporary file", "[formats]") {
  const std::string dir = test::scratchDir("atomic_ok");
  const std::string path = dir + "/out.bin";
  std::string bytes(100000, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = char(i * 7 + 3);
  std::string err;
  REQUIRE(writeBytesAtomically(path, bytes, &err));
  CHECK(slurp(path) == bytes);
  CHECK(countEntries(dir) == 1);
}

TEST_CASE("writeBytesAtomically replaces an existing file completely", "[formats]") {
  const std::string dir = test::scratchDir("atomic_replace");
  const std::string path = dir + "/out.txt";
  std::string err;
  REQUIRE(writeBytesAtomically(path, "a much longer original content", &err));
  REQUIRE(writeBytesAtomically(path, "short", &err));
  CHECK(slurp(path) == "short");
}

TEST_CASE("writeFileAtomically gives the writer a fresh temporary sibling, not the destination", "[formats]") {
  const std::string dir = test::scratchDir("atomic_tmpname");
  const std::string path = dir + "/x.exr";
  std::string seen;
  std::string err;
  REQUIRE(writeFileAtomically(
      path,
      [&](int fd, std::string* werr) {
        seen = fs::read_symlink("/proc/self/fd/" + std::to_string(fd)).string();
        // The destination must not exist while writing, and the temporary starts empty.
        return !fs::exists(path) && fs::file_size(seen) == 0 && writeAllToFd(fd, "data", werr);
      },
      &err));
  CHECK(fs::path(seen).parent_path() == fs::path(path).parent_path());
  CHECK(fs::path(seen).filename().string().rfind(".x.exr.tmp-", 0) == 0);
  CHECK_FALSE(fs::exists(seen));
  CHECK(slurp(path) == "data");
}

TEST_CASE("writeFileAtomically removes the temporary file when the writer fails", "[formats]") {
  const std::string dir = test::scratchDir("atomic_fail");
  const std::string path = dir + "/out.exr";
  std::string err;
  const bool ok = writeFileAtomically(
      path,
      [](int fd, std::string* werr) {
        writeAllToFd(fd, "partial", werr);
        *werr = "disk on fire";
        return false;
      },
      &err);
  CHECK_FALSE(ok);
  CHECK_THAT(err, Catch::StartsWith(path + ": ") && Catch::Contains("disk on fire"));
  CHECK(countEntries(dir) == 0);
}

TEST_CASE("writeFileAtomically turns a writer exception into an error and leaves nothing", "[formats]") {
  const std::string dir = test::scratchDir("atomic_throw");
  const std::string path = dir + "/out.exr";
  std::string err;
  const bool ok = writeFileAtomically(
      path,
      [](int fd, std::string* werr) -> bool {
        writeAllToFd(fd, "partial", werr);
        throw std::runtime_error("boom");
      },
      &err);
  CHECK_FALSE(ok);
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("boom"));
  CHECK(countEntries(dir) == 0);
}

TEST_CASE("writeFileAtomically keeps the old file when the writer fails", "[formats]") {
  const std::string dir = test::scratchDir("atomic_keep_old");
  const std::string path = dir + "/out.txt";
  std::string err;
  REQUIRE(writeBytesAtomically(path, "old", &err));
  CHECK_FALSE(writeFileAtomically(path, [](int, std::string*) { return false; }, &err));
  CHECK(slurp(path) == "old");
  CHECK(countEntries(dir) == 1);
}

TEST_CASE("writeBytesAtomically rejects a destination in a missing directory", "[formats]") {
  const std::string dir = test::scratchDir("atomic_nodir");
  const std::string path = dir + "/no/such/dir/out.txt";
  std::string err;
  CHECK_FALSE(writeBytesAtomically(path, "x", &err));
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("does not exist"));
  CHECK(countEntries(dir) == 0);
}

TEST_CASE("readFileBytes reads a file and refuses one above the size cap", "[formats]") {
  const std::string dir = test::scratchDir("atomic_read");
  const std::string path = dir + "/in.txt";
  std::string err, out;
  REQUIRE(writeBytesAtomically(path, "0123456789", &err));
  REQUIRE(readFileBytes(path, 10, &out, &err));
  CHECK(out == "0123456789");
  CHECK_FALSE(readFileBytes(path, 9, &out, &err));
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("too large"));
}

TEST_CASE("readFileBytes reports a missing file with the path and the system error", "[formats]") {
  const std::string path = test::scratchDir("atomic_missing") + "/nope.txt";
  std::string err, out;
  CHECK_FALSE(readFileBytes(path, 100, &out, &err));
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("No such file"));
}

TEST_CASE("readFileBytes rejects a directory as not a regular file", "[formats]") {
  const std::string dir = test::scratchDir("atomic_readdir");
  std::string err, out;
  CHECK_FALSE(readFileBytes(dir, 100, &out, &err));
  CHECK_THAT(err, Catch::Contains(dir) && Catch::Contains("not a regular file"));
}
