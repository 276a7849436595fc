// tests/test_atomic_file_safety.cpp — temporaries are exclusive and unguessable; multi-output transactions.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include <catch2/catch.hpp>

#include "scene/atomic_file.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

void spit(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

/// The names the old writer used (<path>.tmp.<pid>.<n>) for the first few writes of this process.
std::vector<std::string> oldPredictableNames(const std::string& path) {
  std::vector<std::string> names;
  for (int n = 0; n < 64; ++n) names.push_back(path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(n));
  return names;
}

}  // namespace

TEST_CASE("atomic writes never follow a symlink planted at the old predictable temporary name", "[formats]") {
  const std::string dir = test::scratchDir("atomic_symlink_old");
  const std::string victim = dir + "/victim.txt", path = dir + "/out.json";
  spit(victim, "precious");
  for (const std::string& name : oldPredictableNames(path)) fs::create_symlink(victim, name);
  std::string err;
  REQUIRE(writeBytesAtomically(path, "{\"new\": 1}", &err));
  REQUIRE(writeBytesAtomically(path, "{\"new\": 2}", &err));
  CHECK(slurp(victim) == "precious");
  CHECK(slurp(path) == "{\"new\": 2}");
  CHECK(fs::is_symlink(oldPredictableNames(path)[0]));  // left alone, not replaced
}

TEST_CASE("createTempSibling refuses to open a planted symlink and picks an unguessable name", "[formats]") {
  const std::string dir = test::scratchDir("atomic_symlink_guess");
  const std::string victim = dir + "/victim.txt", path = dir + "/frame.exr";
  spit(victim, "precious");
  // Names are random: two temporaries of one destination never share a name.
  std::set<std::string> seen;
  for (int i = 0; i < 32; ++i) {
    std::string tmp, err;
    const int fd = createTempSibling(path, &tmp, &err);
    REQUIRE(fd >= 0);
    ::close(fd);
    CHECK(seen.insert(tmp).second);
    // Plant a symlink at this exact (now guessed) name: the next creation must not reuse it.
    fs::remove(tmp);
    fs::create_symlink(victim, tmp);
  }
  // Every name of the run is now a symlink to the victim; writes still land in the destination only.
  std::string err;
  REQUIRE(writeBytesAtomically(path, "exr bytes", &err));
  CHECK(slurp(victim) == "precious");
  CHECK(slurp(path) == "exr bytes");
  for (const std::string& t : seen) CHECK(fs::is_symlink(t));
}

TEST_CASE("an output transaction renames nothing when a later output fails", "[formats]") {
  const std::string dir = test::scratchDir("atomic_txn_fail");
  const std::string stats = dir + "/old.json";
  spit(stats, "old stats");
  std::string err;
  {
    OutputTransaction t;
    REQUIRE(t.stage(stats, std::string("new stats"), &err));
    CHECK_FALSE(t.stage("/nonexistent/x.exr", std::string("image"), &err));
    CHECK_THAT(err, Catch::Contains("/nonexistent/x.exr"));
    CHECK_FALSE(t.commitAll(&err));
  }
  CHECK(slurp(stats) == "old stats");
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.is_regular_file() ? 1 : 0;
  CHECK(entries == 1);  // no temporary left behind
}

TEST_CASE("an output transaction commits every output only after all were written", "[formats]") {
  const std::string dir = test::scratchDir("atomic_txn_ok");
  std::string err;
  OutputTransaction t;
  REQUIRE(t.stage(dir + "/a.txt", std::string("A"), &err));
  CHECK_FALSE(fs::exists(dir + "/a.txt"));  // staged, not yet in place
  REQUIRE(t.stage(dir + "/b.txt", [](int fd, std::string* e) { return writeAllToFd(fd, "B", e); }, &err));
  REQUIRE(t.commitAll(&err));
  CHECK(slurp(dir + "/a.txt") == "A");
  CHECK(slurp(dir + "/b.txt") == "B");
}

TEST_CASE("an output transaction refuses two outputs that name the same file", "[formats]") {
  const std::string dir = test::scratchDir("atomic_txn_same");
  fs::create_directories(dir + "/sub");
  std::string err;
  OutputTransaction t;
  REQUIRE(t.stage(dir + "/s.exr", std::string("json"), &err));
  // The same file spelled differently: through "sub/..", and relative to the working directory.
  CHECK_FALSE(t.stage(dir + "/sub/../s.exr", std::string("exr"), &err));
  CHECK_THAT(err, Catch::Contains("same file"));
  CHECK_FALSE(t.commitAll(&err));
  CHECK_FALSE(fs::exists(dir + "/s.exr"));
  std::vector<std::string> paths = {dir + "/x", fs::relative(dir + "/x").string()};
  CHECK_FALSE(checkDistinctOutputs(paths, &err));
  CHECK(checkDistinctOutputs({dir + "/x", dir + "/y"}, &err));
}
