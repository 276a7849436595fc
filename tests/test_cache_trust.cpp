// tests/test_cache_trust.cpp — the content cache serves only what this user's builds stored with
// this toolchain and launcher: tagged entries, launcher-separated addresses, the compiler check.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstring>
#include <filesystem>

#include "build_tools/build_one.h"
#include "build_tools/build_record.h"
#include "permutations/content_hash.h"
#include "tests/build_test_helpers.h"
#include "tests/support/forged_blob.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

std::string cachedBin(const std::string& cache, uint64_t address, const std::string& stem) {
  return cache + "/" + build::hex16(address) + "/" + stem + ".bin";
}

}  // namespace

TEST_CASE("cache trust: a poisoned cache entry is not a hit, and the rebuilt blob is the genuine one", "[cache-trust]") {
  const std::string root = shaderCopy("cache-poison"), cache = scratchDir("cache-poison-cache");
  const build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  const build::BuildOneResult first = build::buildOne(req, cache);
  REQUIRE(first.ok());
  const std::string genuine = readText(root + "/out/" + req.stem() + ".bin");
  // The attack: the cached blob's code changed and both of its FNV-1a checksums recomputed.
  const unsigned char flipped = static_cast<unsigned char>(genuine[kBlobHeaderSize + 3] ^ 0x55);
  const std::string forged = forgeBlobCode(genuine, &flipped, 1, 3);
  writeText(cachedBin(cache, first.record.cache_address, req.stem()), forged);
  fs::remove(root + "/out/" + req.stem() + ".bin");
  const build::BuildOneResult second = build::buildOne(req, cache);
  REQUIRE(second.ok());
  CHECK_FALSE(second.record.cached);
  CHECK(readText(root + "/out/" + req.stem() + ".bin") == genuine);
}

TEST_CASE("cache trust: a blob built through a launcher never serves a build without it", "[cache-trust]") {
  const std::string root = shaderCopy("cache-launcher"), cache = scratchDir("cache-launcher-cache");
  build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  req.launcher = {"env", "CCC_OVERRIDE_OPTIONS=+-O1"};  // silently compiles at -O1
  const build::BuildOneResult with_launcher = build::buildOne(req, cache);
  REQUIRE(with_launcher.ok());
  const std::string o1 = readText(root + "/out/" + req.stem() + ".bin");
  req.launcher.clear();
  const build::BuildOneResult plain = build::buildOne(req, cache);
  REQUIRE(plain.ok());
  CHECK_FALSE(plain.record.cached);
  CHECK(readText(root + "/out/" + req.stem() + ".bin") != o1);
  // The same launcher again is served from its own entry.
  req.launcher = {"env", "CCC_OVERRIDE_OPTIONS=+-O1"};
  const build::BuildOneResult again = build::buildOne(req, cache);
  REQUIRE(again.ok());
  CHECK(again.record.cached);
  CHECK(readText(root + "/out/" + req.stem() + ".bin") == o1);
}

TEST_CASE("cache trust: an object compiled by another compiler (a distcc host's) is refused", "[cache-trust]") {
  const std::string root = shaderCopy("cache-producer"), cache = scratchDir("cache-producer-cache");
  // A launcher that compiles with the real clang, then relabels the object as another compiler's,
  // as a remote host with a different clang would produce.
  const std::string script = root + "/other-compiler.sh";
  writeText(script,
            "#!/bin/sh\n"
            "\"$@\" || exit $?\n"
            "out=''; prev=''\n"
            "for a in \"$@\"; do [ \"$prev\" = -o ] && out=\"$a\"; prev=\"$a\"; done\n"
            "printf 'clang version 17.0.6 (some other host)\\0' > \"$out.comment\"\n"
            "exec llvm-objcopy-19 --update-section .comment=\"$out.comment\" \"$out\"\n");
  REQUIRE(chmod(script.c_str(), 0755) == 0);
  build::BlobCompileRequest req = blobRequest(root, root + "/out", smallKey(), KernelIsa::Avx512);
  req.launcher = {script};
  const build::BuildOneResult r = build::buildOne(req, cache);
  CHECK_FALSE(r.ok());
  CHECK(r.error.find("clang version 17.0.6") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/out/" + req.stem() + ".bin"));
}

TEST_CASE("cache trust: build-one refuses a cache directory others can write unless --trust-cache", "[cache-trust]") {
  const std::string root = shaderCopy("cache-mode"), cache = scratchDir("cache-mode-cache");
  REQUIRE(chmod(cache.c_str(), 0777) == 0);
  const std::vector<std::string> args = {"build-one", "--key", keyToId(canonicalize(smallKey())), "--isa", "avx2",
                                         "--source", root + "/master_shader/master_shader.c", "--include", root,
                                         "--out", root + "/out", "--cache", cache};
  const build::ProcessResult refused = runBuildTool(args);
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("writable by others") != std::string::npos);
  CHECK(refused.err.find("--trust-cache") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/out/" + blobStem(canonicalize(smallKey()), KernelIsa::Avx2) + ".bin"));
  std::vector<std::string> trusted = args;
  trusted.push_back("--trust-cache");
  const build::ProcessResult accepted = runBuildTool(trusted);
  INFO(accepted.err);
  CHECK(accepted.exit_code == 0);
}

}  // namespace tileshade::test
