// tests/test_inprocess_build.cpp — the in-process compile path (clang's and lld's libraries in
// this process) against the driver path (clang-19 and ld.lld-19 processes): the same blob bytes,
// separate cache entries, clang's own diagnostics, the compiler identity check, no-op builds, a
// compiler crash recovered.
#include <catch2/catch.hpp>

#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <thread>
#include <vector>

#include "build_tools/build_one.h"
#include "build_tools/inprocess_compiler.h"
#include "tests/build_test_helpers.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

build::BuildOneResult buildBy(build::CompilePath path, const std::string& root, const std::string& out,
                              PermutationKey key, KernelIsa isa, const std::string& cache = "") {
  build::BlobCompileRequest req = blobRequest(root, out, key, isa);
  req.compile_path = path;
  req.cache_dir = cache;
  return build::buildOne(req, cache);
}

/// `build` of ROOT's shader copy and keys.txt in process, one job, no cache. What a recovered
/// compile allocated is leaked by design (its state is unknown): under LeakSanitizer that would be
/// reported at exit and change the tool's exit status, so leak checking is off for this child.
build::ProcessResult buildCrashing(const std::string& root) {
  const char* asan = std::getenv("ASAN_OPTIONS");
  const std::string saved = asan ? asan : "";
  setenv("ASAN_OPTIONS", (saved.empty() ? std::string("detect_leaks=0") : saved + ":detect_leaks=0").c_str(), 1);
  const auto r = runBuildTool({"build", "--keys", root + "/keys.txt", "--isa", "avx512", "--spec", "exact", "--source",
                               root + "/master_shader/master_shader.c", "--include", root, "--out", root + "/out",
                               "--no-cache", "-j", "1", "--compile-path", "inprocess"});
  asan ? setenv("ASAN_OPTIONS", saved.c_str(), 1) : unsetenv("ASAN_OPTIONS");
  return r;
}

/// The first line of `tool --version`, from the binary itself.
std::string binaryVersionLine(const std::string& tool) {
  const build::ProcessResult r = build::runProcess({tool, "--version"});
  REQUIRE(r.exit_code == 0);
  return r.out.substr(0, r.out.find('\n'));
}

}  // namespace

TEST_CASE("the in-process path builds blobs byte-identical to the clang-19 and ld.lld-19 processes") {
  PermutationKey spot = smallKey();
  spot.set(Feature::LightSpot);
  spot.set(Feature::SpecularLights);
  const PermutationKey keys[] = {smallKey(), canonicalize(spot), uberKey(PermutationKey{0})};
  const std::string driver_out = scratchDir("inproc-driver"), inproc_out = scratchDir("inproc-lib");
  for (PermutationKey key : keys)
    for (KernelIsa isa : {KernelIsa::Avx2, KernelIsa::Avx512}) {
      const build::BuildOneResult d = buildBy(build::CompilePath::Driver, TILESHADE_SOURCE_DIR, driver_out, key, isa);
      const build::BuildOneResult l = buildBy(build::CompilePath::InProcess, TILESHADE_SOURCE_DIR, inproc_out, key, isa);
      INFO(keyToNames(key) << " " << isaName(isa) << ": " << d.error << l.error << l.compile.diagnostics);
      REQUIRE(d.ok());
      REQUIRE(l.ok());
      const std::string stem = blobStem(key, isa);
      const std::string bin = readText(driver_out + "/" + stem + ".bin");
      REQUIRE(bin.size() > 64);
      CHECK(readText(inproc_out + "/" + stem + ".bin") == bin);
      CHECK(l.record.code_checksum == d.record.code_checksum);
      CHECK(l.record.source_hash == d.record.source_hash);  // the same preprocessed text and flags
      CHECK(l.record.cache_address != d.record.cache_address);
    }
}

TEST_CASE("a blob compiled in process never serves the driver path from the cache, nor the reverse") {
  const std::string cache = scratchDir("inproc-cache");
  const std::string out = scratchDir("inproc-cache-out");
  const PermutationKey key = smallKey();
  const build::BuildOneResult first = buildBy(build::CompilePath::InProcess, TILESHADE_SOURCE_DIR, out, key, KernelIsa::Avx2, cache);
  REQUIRE(first.ok());
  CHECK_FALSE(first.record.cached);
  const build::BuildOneResult again = buildBy(build::CompilePath::InProcess, TILESHADE_SOURCE_DIR, out, key, KernelIsa::Avx2, cache);
  REQUIRE(again.ok());
  CHECK(again.record.cached);
  const build::BuildOneResult driver = buildBy(build::CompilePath::Driver, TILESHADE_SOURCE_DIR, out, key, KernelIsa::Avx2, cache);
  REQUIRE(driver.ok());
  CHECK_FALSE(driver.record.cached);
  const build::BuildOneResult driver_again = buildBy(build::CompilePath::Driver, TILESHADE_SOURCE_DIR, out, key, KernelIsa::Avx2, cache);
  REQUIRE(driver_again.ok());
  CHECK(driver_again.record.cached);
}

TEST_CASE("an in-process compile error comes back as clang's file:line:col diagnostic naming the key") {
  const std::string root = shaderCopy("inproc-error", "static int ts_broken_on_purpose = ;");
  const build::BuildOneResult r =
      buildBy(build::CompilePath::InProcess, root, root + "/out", smallKey(), KernelIsa::Avx2);
  REQUIRE_FALSE(r.ok());
  CHECK(r.compile.failed_stage == build::BlobStage::Compile);
  CHECK(r.error.find(keyToId(smallKey())) != std::string::npos);
  INFO(r.compile.diagnostics);
  CHECK(r.compile.diagnostics.find("master_shader.c:") != std::string::npos);
  CHECK(r.compile.diagnostics.find("error: expected expression") != std::string::npos);
  CHECK(r.compile.diagnostics.find("\033[") == std::string::npos);  // no terminal colours
  CHECK_FALSE(fs::exists(root + "/out/" + blobStem(smallKey(), KernelIsa::Avx2) + ".bin"));
}

TEST_CASE("the linked libclang-cpp and lld report the versions of this machine's clang-19 and ld.lld-19 binaries") {
  build::Toolchain tc;
  std::string err, lib_clang, lib_lld;
  REQUIRE(build::findToolchain(&tc, &err));
  REQUIRE(build::inprocessLibraryVersions(&lib_clang, &lib_lld, &err));
  CHECK(binaryVersionLine(tc.clang) == lib_clang);
  CHECK(binaryVersionLine(tc.lld).rfind(lib_lld, 0) == 0);
  CHECK(build::loadInprocessCompiler(tc, "", &err));
}

TEST_CASE("a compiler library of another version than the clang-19 binary is refused, naming both") {
  std::string err;
  CHECK(build::sameCompilerVersions("Debian clang version 19.1.7 (3~deb12u1)", "Debian LLD 19.1.7 (compatible with GNU linkers)",
                                    "Debian clang version 19.1.7 (3~deb12u1)", "Debian LLD 19.1.7", &err));
  CHECK_FALSE(build::sameCompilerVersions("Debian clang version 19.1.7 (3~deb12u1)", "Debian LLD 19.1.7",
                                          "clang version 19.1.0", "Debian LLD 19.1.7", &err));
  CHECK(err.find("clang version 19.1.0") != std::string::npos);
  CHECK(err.find("Debian clang version 19.1.7 (3~deb12u1)") != std::string::npos);
  CHECK_FALSE(build::sameCompilerVersions("Debian clang version 19.1.7 (3~deb12u1)", "Debian LLD 19.1.7 (compatible)",
                                          "Debian clang version 19.1.7 (3~deb12u1)", "LLD 18.1.8", &err));
  CHECK(err.find("LLD 18.1.8") != std::string::npos);
}

TEST_CASE("an in-process rebuild keeps intact outputs of the same blob and rebuilds a damaged one") {
  const std::string out = scratchDir("inproc-current");
  build::BlobCompileRequest req = blobRequest(TILESHADE_SOURCE_DIR, out, smallKey(), KernelIsa::Avx2);
  req.compile_path = build::CompilePath::InProcess;
  req.keep_current = true;
  const build::BuildOneResult first = build::buildOne(req, sharedBlobCache());
  REQUIRE(first.ok());
  CHECK_FALSE(first.up_to_date);
  const std::string bin = out + "/" + req.stem() + ".bin", json = out + "/" + req.stem() + ".json";
  const auto stamp = fs::last_write_time(json);
  const build::BuildOneResult second = build::buildOne(req, sharedBlobCache());
  REQUIRE(second.ok());
  CHECK(second.up_to_date);
  CHECK(fs::last_write_time(json) == stamp);
  std::string bytes = readText(bin);
  bytes[bytes.size() - 1] ^= 0x5a;  // a damaged blob no longer has its record's digest
  writeText(bin, bytes);
  const build::BuildOneResult third = build::buildOne(req, sharedBlobCache());
  REQUIRE(third.ok());
  CHECK_FALSE(third.up_to_date);
  CHECK(readText(bin) != bytes);
}

TEST_CASE("build refuses --compile-path inprocess with a launcher, and an unknown compile path") {
  const std::string out = scratchDir("inproc-cli");
  const build::ProcessResult a = runBuildTool({"build", "--keys", "/dev/null", "--compile-path", "inprocess",
                                               "--launcher", "ccache", "--out", out + "/a"});
  CHECK(a.exit_code == 1);
  CHECK(a.err.find("--launcher") != std::string::npos);
  const build::ProcessResult b = runBuildTool({"build", "--keys", "/dev/null", "--compile-path", "fast", "--out", out + "/b"});
  CHECK(b.exit_code == 1);
  CHECK(b.err.find("unknown --compile-path 'fast'") != std::string::npos);
  CHECK_FALSE(fs::exists(out + "/a"));
  CHECK_FALSE(fs::exists(out + "/b"));
}

TEST_CASE("in-process compiles on two worker threads at once leave the process's signal handlers and their threads' signal stacks alone") {
  // LLVM installs handlers (and a bigger alternate stack) the first time something asks it to
  // remove a file on a signal, and its crash recovery installs its own while a compile runs; in
  // `watch` that would take over SIGINT, under ASan it breaks the thread's exit. Checked on fresh
  // threads compiling and linking at the same time, as the -j builders and watch's builders do.
  struct sigaction before[4], after[4];
  const int signals[4] = {SIGINT, SIGTERM, SIGSEGV, SIGILL};
  for (int i = 0; i < 4; ++i) sigaction(signals[i], nullptr, &before[i]);
  const std::string out = scratchDir("inproc-signals");
  stack_t stack_before[2]{}, stack_after[2]{};
  bool ok[2] = {false, false};
  std::vector<std::thread> builders;
  for (int t = 0; t < 2; ++t)
    builders.emplace_back([&, t] {
      sigaltstack(nullptr, &stack_before[t]);
      ok[t] = buildBy(build::CompilePath::InProcess, TILESHADE_SOURCE_DIR, out + "/" + std::to_string(t), smallKey(),
                      t == 0 ? KernelIsa::Avx2 : KernelIsa::Avx512).ok();
      sigaltstack(nullptr, &stack_after[t]);
    });
  for (std::thread& b : builders) b.join();
  REQUIRE(ok[0]);
  REQUIRE(ok[1]);
  for (int i = 0; i < 4; ++i) {
    sigaction(signals[i], nullptr, &after[i]);
    CHECK(reinterpret_cast<void*>(after[i].sa_handler) == reinterpret_cast<void*>(before[i].sa_handler));
  }
  for (int t = 0; t < 2; ++t) {
    CHECK(stack_after[t].ss_sp == stack_before[t].ss_sp);
    CHECK(stack_after[t].ss_size == stack_before[t].ss_size);
  }
}

TEST_CASE("a real compiler crash in process fails only its blob, naming the signal, and later blobs go to the compile server") {
  // `#pragma clang __debug crash` makes clang itself trap (SIGILL), as an internal compiler error
  // would; here only for the keys without Sky. Two of those, so that whichever compiles first
  // crashes in this process and the other, compiled after it, crashes in a compile-server child.
  const std::string root = shaderCopy("build-compiler-crash", "#if !PERM_SKY\n#pragma clang __debug crash\n#endif");
  writeText(root + "/keys.txt", "MatStandard|LightPoint|DiffuseOnlyLights\nMatStandard|LightPoint\n"
                                "MatStandard|LightPoint|DiffuseOnlyLights|Sky\n");
  const auto r = buildCrashing(root);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);  // the tool's own failure status, not death by SIGILL (132)
  auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = r.err.find(what); at != std::string::npos; at = r.err.find(what, at + 1)) ++n;
    return n;
  };
  CHECK(count("clang crashed in this process (signal 4, ") == 1);
  CHECK(count("died of signal 4 (SIGILL)") == 1);
  CHECK(std::regex_search(r.err, std::regex("failed +2")));
  CHECK_FALSE(fs::exists(root + "/out/k0241.avx512.bin"));
  CHECK_FALSE(fs::exists(root + "/out/k0041.avx512.bin"));
  CHECK(fs::exists(root + "/out/k4241.avx512.bin"));
  CHECK(fs::exists(root + "/out/k7fff.avx512.bin"));
}

TEST_CASE("an LLVM fatal error in an in-process compile fails only its blob with the reason, and the tool goes on") {
  // clang's `#pragma clang __debug llvm_fatal_error` calls llvm::report_fatal_error, which would
  // exit() the process; only the key without Sky reaches it.
  const std::string root = shaderCopy("build-fatal-error", "#if !PERM_SKY\n#pragma clang __debug llvm_fatal_error\n#endif");
  writeText(root + "/keys.txt", "MatStandard|LightPoint|DiffuseOnlyLights\nMatStandard|LightPoint|DiffuseOnlyLights|Sky\n");
  const auto r = buildCrashing(root);
  INFO(r.out << r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("k0241 (MatStandard|LightPoint|DiffuseOnlyLights) for avx512: clang stopped on a fatal error in "
                   "this process") != std::string::npos);
  CHECK(r.err.find("#pragma clang __debug llvm_fatal_error") != std::string::npos);  // the reason, from LLVM
  CHECK(std::regex_search(r.err, std::regex("failed +1")));
  CHECK(fs::exists(root + "/out/k4241.avx512.bin"));
  CHECK(fs::exists(root + "/out/k7fff.avx512.bin"));
}

}  // namespace tileshade::test
