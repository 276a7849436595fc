// tests/test_trust_cli.cpp — the trust model end to end through the tileshade executable: forged
// blobs never run, refused übershaders fall back to the executable's own bits, signed catalogs.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <cstring>
#include <filesystem>

#include "permutations/blob_format.h"
#include "permutations/content_hash.h"
#include "tests/build_test_helpers.h"
#include "tests/support/forged_blob.h"

namespace tileshade::test {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kScene = {"--scene", "default", "--width", "160", "--height", "96", "--num-lights", "64"};

build::ProcessResult tileshade(std::vector<std::string> args) {
  args.insert(args.begin(), TILESHADE_CLI);
  return build::runProcess(args);
}

/// A catalog of the übershaders and one embedded key, built by `tileshade build` through the
/// content cache of the executable's own embedded blobs (so it compiles nothing).
std::string builtCatalog(const std::string& name) {
  const std::string root = scratchDir(name);
  writeText(root + "/keys.txt", "MatStandard|LightPoint|LightSpot|DiffuseOnlyLights|SpecularLights|SpecularAlbedo\n");
  const build::ProcessResult r =
      tileshade({"build", "--keys", root + "/keys.txt", "--isa", "avx2,avx512", "--out", root + "/cat", "--cache",
                 std::string(TILESHADE_BINARY_DIR) + "/embedded_blobs/.cache", "-j", "2"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  return root;
}

std::string uberImage(const std::string& root) {
  std::vector<std::string> a = kScene;
  a.insert(a.begin(), "render");
  for (const char* s : {"--mode", "uber", "--out"}) a.push_back(s);
  a.push_back(root + "/uber.exr");
  REQUIRE(tileshade(a).exit_code == 0);
  return readText(root + "/uber.exr");
}

build::ProcessResult renderPerm(const std::string& root, std::vector<std::string> extra) {
  std::vector<std::string> a = kScene;
  a.insert(a.begin(), "render");
  for (const std::string& s : {std::string("--permutations"), root + "/cat", std::string("--out"), root + "/perm.exr"})
    a.push_back(s);
  a.insert(a.end(), extra.begin(), extra.end());
  return tileshade(a);
}

void forgeExit42InPlace(const std::string& path) { writeText(path, forgeExit42(readText(path))); }

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("trust cli: forged übershaders with valid checksums never run, and the executable's own render the same bits", "[trust-cli]") {
  const std::string root = builtCatalog("trust-cli-forged");
  for (const auto& f : fs::directory_iterator(root + "/cat"))
    if (f.path().extension() == ".bin") forgeExit42InPlace(f.path().string());
  const build::ProcessResult r = renderPerm(root, {});
  INFO(r.err);
  CHECK(r.exit_code == 0);  // 42 would mean the forged code ran
  CHECK(count(r.err, "refused") == 1);  // one summary line, not one line per blob
  CHECK(r.err.find("digest mismatch") != std::string::npos);
  CHECK(count(r.err, "using this executable's own") == 1);
  CHECK(readText(root + "/perm.exr") == uberImage(root));
}

/// A catalog of `isa` alone (the übershaders and one key), built through the executable's cache.
std::string oneIsaCatalog(const std::string& name, const std::string& isa) {
  const std::string root = scratchDir(name);
  writeText(root + "/keys.txt", "MatStandard|LightPoint|LightSpot|DiffuseOnlyLights|SpecularLights|SpecularAlbedo\n");
  const build::ProcessResult b =
      tileshade({"build", "--keys", root + "/keys.txt", "--isa", isa, "--out", root + "/cat", "--cache",
                 std::string(TILESHADE_BINARY_DIR) + "/embedded_blobs/.cache", "-j", "2"});
  INFO(b.err);
  REQUIRE(b.exit_code == 0);
  return root;
}

TEST_CASE("trust cli: a catalog of the ISA the frame runs loads without a warning about another ISA's übershader", "[trust-cli]") {
  // The übershader warning is for an ISA the catalog holds blobs of (the forged test above); an
  // ISA it was not built for and the frame does not run gets the executable's, silently.
  const std::string isa = cpuSupports(KernelIsa::Avx512) ? "avx512" : "avx2";
  const std::string root = oneIsaCatalog("trust-cli-one-isa", isa);
  const build::ProcessResult r = renderPerm(root, {"--stats", root + "/s.json"});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("warning") == std::string::npos);
  CHECK(readText(root + "/s.json").find("\"isa\": \"" + isa + "\"") != std::string::npos);
  CHECK(readText(root + "/perm.exr") == uberImage(root));
}

TEST_CASE("trust cli: a catalog without blobs for the ISA the frame runs says that every subtile runs the übershader", "[trust-cli]") {
  if (!cpuSupports(KernelIsa::Avx512)) {
    WARN("this CPU lacks AVX-512: an avx2 catalog is the ISA its frames run, nothing to warn about");
    return;
  }
  const std::string root = oneIsaCatalog("trust-cli-other-isa", "avx2");
  const build::ProcessResult r = renderPerm(root, {});  // the frame prefers avx512, which the catalog lacks
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.find("holds no blobs for avx512, the ISA this frame runs") != std::string::npos);
  CHECK(r.err.find("--isa avx2") != std::string::npos);
  const build::ProcessResult forced = renderPerm(root, {"--isa", "avx2"});  // its own ISA: nothing to say
  INFO(forced.err);
  REQUIRE(forced.exit_code == 0);
  CHECK(forced.err.find("warning") == std::string::npos);
}

TEST_CASE("trust cli: keygen creates the missing directories above its key with mode 0700, the key 0600", "[trust-cli]") {
  const std::string root = tileshade::test::scratchDir("trust-cli-keygen-dirs");
  const std::string name = root + "/config/tileshade/release";
  const build::ProcessResult r = tileshade({"keygen", "--out", name});
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  struct stat st;
  for (const std::string& d : {root + "/config", root + "/config/tileshade"}) {
    REQUIRE(stat(d.c_str(), &st) == 0);
    CHECK(S_ISDIR(st.st_mode));
    CHECK((st.st_mode & 0777) == 0700);
  }
  REQUIRE(stat((name + ".key").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);
  CHECK(fs::exists(name + ".pub"));
  CHECK(r.out.find("created " + root + "/config (mode 0700)") != std::string::npos);
}

TEST_CASE("trust cli: a keygen that fails leaves no directory it made, and refuses to create through '..'", "[trust-cli]") {
  const std::string root = tileshade::test::scratchDir("trust-cli-keygen-fail");
  // The key's name is too long for the file system: the open fails after the directories were made.
  const build::ProcessResult r = tileshade({"keygen", "--out", root + "/new/deeper/" + std::string(300, 'k')});
  CHECK(r.exit_code == 1);
  CHECK(r.err.find("File name too long") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/new"));
  const build::ProcessResult dots = tileshade({"keygen", "--out", root + "/x/../y/k"});
  CHECK(dots.exit_code == 1);
  CHECK(dots.err.find("through '..'") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/x"));
  CHECK_FALSE(fs::exists(root + "/y"));
}

TEST_CASE("trust cli: keygen, build --sign and render --require-signature accept only the signer's catalog", "[trust-cli]") {
  const std::string root = builtCatalog("trust-cli-signed");
  REQUIRE(tileshade({"keygen", "--out", root + "/mine"}).exit_code == 0);
  REQUIRE(tileshade({"keygen", "--out", root + "/theirs"}).exit_code == 0);
  struct stat st;
  REQUIRE(stat((root + "/mine.key").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);
  CHECK(tileshade({"keygen", "--out", root + "/mine"}).exit_code == 1);  // never replaces a key
  build::ProcessResult signed_build =
      tileshade({"build", "--keys", root + "/keys.txt", "--isa", "avx2,avx512", "--out", root + "/cat", "--cache",
                 std::string(TILESHADE_BINARY_DIR) + "/embedded_blobs/.cache", "--sign", root + "/mine.key"});
  INFO(signed_build.err);
  REQUIRE(signed_build.exit_code == 0);
  REQUIRE(fs::exists(root + "/cat/catalog.sig"));
  const build::ProcessResult ok = renderPerm(root, {"--require-signature", root + "/mine.pub"});
  INFO(ok.err);
  CHECK(ok.exit_code == 0);
  CHECK(readText(root + "/perm.exr") == uberImage(root));
  fs::remove(root + "/perm.exr");
  const build::ProcessResult other = renderPerm(root, {"--require-signature", root + "/theirs.pub"});
  CHECK(other.exit_code == 1);
  CHECK(other.err.find("signed by key") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/perm.exr"));
}

TEST_CASE("trust cli: render refuses a catalog directory others can write unless --trust-catalog", "[trust-cli]") {
  const std::string root = builtCatalog("trust-cli-mode");
  REQUIRE(chmod((root + "/cat").c_str(), 0777) == 0);
  const build::ProcessResult refused = renderPerm(root, {});
  CHECK(refused.exit_code == 1);
  CHECK(refused.err.find("--trust-catalog") != std::string::npos);
  CHECK_FALSE(fs::exists(root + "/perm.exr"));
  CHECK(renderPerm(root, {"--trust-catalog"}).exit_code == 0);
}

}  // namespace tileshade::test
