// tests/test_ninja_injection.cpp — control characters in paths or the launcher never reach build.ninja.
#include <catch2/catch.hpp>

#include <filesystem>

#include "build_tools/ninja_writer.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

build::NinjaPlan plainPlan(const std::string& out) {
  build::NinjaPlan p;
  p.tool = "/usr/bin/tileshade-build";
  p.source = "/src/master_shader/master_shader.c";
  p.include_dir = "/src";
  p.out_dir = out;
  p.catalog_name = "permutations";
  p.keys = {smallKey()};
  p.isas = {KernelIsa::Avx512};
  return p;
}

}  // namespace

TEST_CASE("build.ninja is refused when a path or the launcher holds a control character") {
  const std::string out = scratchDir("ninja-control");
  std::string err;
  REQUIRE(build::writeNinjaFile(plainPlan(out), &err));  // the plain plan is fine
  fs::remove(out + "/build.ninja");
  const std::string injected = "/src\nrule x\n command = touch PWNED";
  build::NinjaPlan p = plainPlan(out);
  p.include_dir = injected;
  CHECK_FALSE(build::writeNinjaFile(p, &err));
  CHECK_THAT(err, Catch::Contains("--include '/src\\x0arule x\\x0a command = touch PWNED' contains a control character (0x0a"));
  p = plainPlan(out);
  p.launcher = "ccache\rdistcc";
  CHECK_FALSE(build::writeNinjaFile(p, &err));
  CHECK_THAT(err, Catch::Contains("--launcher"));
  p = plainPlan(out);
  p.cache_dir = std::string("/c\x1b") + "x";
  CHECK_FALSE(build::writeNinjaFile(p, &err));
  CHECK_THAT(err, Catch::Contains("--cache") && Catch::Contains("0x1b"));
  CHECK_FALSE(fs::exists(out + "/build.ninja"));
}

TEST_CASE("tileshade-build refuses a newline-injected --include path and runs no injected rule") {
  const std::string root = scratchDir("ninja-inject-cli");
  const std::string include = root + "/inc\nrule x\n command = touch PWNED\nbuild PWNED: x\ndefault PWNED\n#";
  fs::create_directories(include);  // exists, so only the newline can be the problem
  writeText(root + "/keys.txt", "k0241\n");
  const auto r = runBuildTool({"build", "--keys", root + "/keys.txt", "--isa", "avx512", "--spec", "exact", "--include", include,
                               "--out", root + "/out", "--cache", sharedBlobCache(), "-j", "1"});
  INFO(r.out << r.err);
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.err, Catch::Contains("--include") && Catch::Contains("contains a control character"));
  CHECK_FALSE(fs::exists(root + "/out/build.ninja"));
  CHECK_FALSE(fs::exists(root + "/out/PWNED"));
}

}  // namespace tileshade::test
