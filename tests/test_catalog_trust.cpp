// tests/test_catalog_trust.cpp — the trust model in front of catalog directories: digests bound to
// file names, owner and mode checks, and Ed25519-signed catalogs refused whole on any change.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "permutations/catalog_crypto.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"
#include "tests/perm_test_support.h"
#include "tests/support/forged_blob.h"

using namespace tileshade;
using namespace tileshade::test;
namespace fs = std::filesystem;

namespace {

KernelIsa testIsa() { return cpuSupports(KernelIsa::Avx512) ? KernelIsa::Avx512 : KernelIsa::Avx2; }

PermutationKey smallKey() {
  PermutationKey k;
  k.set(Feature::MatStandard);
  k.set(Feature::LightPoint);
  k.set(Feature::DiffuseOnlyLights);
  return canonicalize(k);
}

/// A fresh copy of one small built catalog (built once per process through the shared cache).
std::string freshCatalog(const std::string& name) {
  static const std::string built = buildCatalogDir("trust_source", {smallKey()}, testIsa());
  const std::string dir = scratchDir(name);
  for (const auto& f : fs::directory_iterator(built))
    if (f.path().extension() == ".bin" || f.path().filename() == "catalog.json")
      fs::copy_file(f.path(), dir + "/" + f.path().filename().string());
  return dir;
}

std::string readBytes(const std::string& path) {
  std::string s, err;
  REQUIRE(readFileBytes(path, 1 << 26, &s, &err));
  return s;
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::string err;
  REQUIRE(writeBytesAtomically(path, bytes, &err));
}

std::string victimFile() { return blobStem(smallKey(), testIsa()) + ".bin"; }

bool hasEntry(const Catalog& c, PermutationKey key) { return c.find(key, testIsa()) >= 0; }

/// Rewrites one blob's digest in catalog.json.
void setDigest(const std::string& dir, const std::string& file, const std::string& bytes) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(readBytes(dir + "/catalog.json"));
  for (auto& b : j["blobs"])
    if (b["files"]["bin"] == file) b["blake2b"] = toHex(blobDigest(bytes.data(), bytes.size()));
  writeBytes(dir + "/catalog.json", j.dump(2));
}

struct KeyPair {
  PublicKey pk;
  SecretKey sk;
};

KeyPair newKeys() {
  KeyPair k;
  REQUIRE(generateSigningKey(&k.pk, &k.sk));
  return k;
}

void sign(const std::string& dir, const KeyPair& k) {
  const std::string key_file = dir + "/../" + fs::path(dir).filename().string() + ".key";
  std::string err;
  writeBytes(key_file, formatSecretKey(k.sk));
  REQUIRE(chmod(key_file.c_str(), 0600) == 0);
  REQUIRE(build::signCatalog(dir, key_file, &err));
}

CatalogTrust requireSigner(const PublicKey& pk) {
  CatalogTrust t;
  t.require_signature = true;
  t.signer = pk;
  return t;
}

}  // namespace

TEST_CASE("trust: a blob with forged code and recomputed checksums passes the format checks but not its digest", "[trust]") {
  const std::string dir = freshCatalog("trust_forged");
  const std::string forged = forgeExit42(readBytes(dir + "/" + victimFile()));
  BlobInfo info;
  const uint8_t* code = nullptr;
  REQUIRE(parseBlob(reinterpret_cast<const uint8_t*>(forged.data()), forged.size(), kMaxBlobCodeSize, &info, &code) ==
          BlobError::None);
  writeBytes(dir + "/" + victimFile(), forged);
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err));
  CHECK_FALSE(hasEntry(c, smallKey()));
  REQUIRE(c.refusals().size() == 1);
  CHECK(c.refusals()[0].kind == "digest mismatch");
  CHECK(hasEntry(c, uberKey(PermutationKey{})));
}

TEST_CASE("trust: a blob copied under another key's file name is refused even with its digest fixed", "[trust]") {
  const std::string dir = freshCatalog("trust_renamed");
  const std::string uber_file = blobStem(uberKey(PermutationKey{}), testIsa()) + ".bin";
  const std::string uber = readBytes(dir + "/" + uber_file);
  writeBytes(dir + "/" + victimFile(), uber);
  setDigest(dir, victimFile(), uber);
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err));
  CHECK_FALSE(hasEntry(c, smallKey()));
  REQUIRE(c.refusals().size() == 1);
  CHECK(c.refusals()[0].kind == "key or ISA differs from its name");
}

TEST_CASE("trust: a .bin file that catalog.json does not list is never loaded", "[trust]") {
  const std::string dir = freshCatalog("trust_unlisted");
  fs::rename(dir + "/" + victimFile(), dir + "/extra.bin");
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err));
  CHECK_FALSE(hasEntry(c, smallKey()));
  bool unlisted = false;
  for (const CatalogRefusal& r : c.refusals()) unlisted |= r.kind == "not listed in catalog.json";
  CHECK(unlisted);
}

TEST_CASE("trust: a directory without catalog.json is refused whole", "[trust]") {
  const std::string dir = freshCatalog("trust_noindex");
  fs::remove(dir + "/catalog.json");
  Catalog c;
  std::string err;
  CHECK_FALSE(c.addDirectory(dir, &err));
  CHECK(err.find("catalog.json") != std::string::npos);
  CHECK(c.entries().empty());
}

TEST_CASE("trust: a catalog directory or blob writable by group or others is refused unless trusted", "[trust]") {
  const std::string dir = freshCatalog("trust_modes");
  REQUIRE(chmod(dir.c_str(), 0777) == 0);
  Catalog c;
  std::string err;
  CHECK_FALSE(c.addDirectory(dir, &err));
  CHECK(err.find("writable by others") != std::string::npos);
  CHECK(err.find("--trust-catalog") != std::string::npos);
  CatalogTrust trusted;
  trusted.trust_permissions = true;
  Catalog t;
  CHECK(t.addDirectory(dir, &err, trusted));
  CHECK(hasEntry(t, smallKey()));
  REQUIRE(chmod(dir.c_str(), 0755) == 0);
  REQUIRE(chmod((dir + "/" + victimFile()).c_str(), 0664) == 0);
  Catalog f;
  REQUIRE(f.addDirectory(dir, &err));
  CHECK_FALSE(hasEntry(f, smallKey()));
  REQUIRE(f.refusals().size() == 1);
  CHECK(f.refusals()[0].reason.find("writable by group") != std::string::npos);
}

TEST_CASE("trust: a blob that is a symbolic link is refused", "[trust]") {
  const std::string dir = freshCatalog("trust_symlink");
  const std::string real = dir + "/../trust_symlink_target.bin";
  fs::rename(dir + "/" + victimFile(), real);
  fs::create_symlink(real, dir + "/" + victimFile());
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err));
  CHECK_FALSE(hasEntry(c, smallKey()));
  REQUIRE(c.refusals().size() == 1);
  CHECK(c.refusals()[0].reason.find("symbolic link") != std::string::npos);
}

TEST_CASE("trust: a catalog signed by the required key loads", "[trust]") {
  const std::string dir = freshCatalog("trust_signed");
  const KeyPair k = newKeys();
  sign(dir, k);
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err, requireSigner(k.pk)));
  CHECK(hasEntry(c, smallKey()));
  CHECK(c.refusals().empty());
}

TEST_CASE("trust: with --require-signature an unsigned catalog or one signed by another key is refused whole", "[trust]") {
  const std::string dir = freshCatalog("trust_wrong_signer");
  const KeyPair mine = newKeys(), theirs = newKeys();
  Catalog unsigned_catalog;
  std::string err;
  CHECK_FALSE(unsigned_catalog.addDirectory(dir, &err, requireSigner(mine.pk)));
  CHECK(err.find("not signed") != std::string::npos);
  CHECK(unsigned_catalog.entries().empty());
  sign(dir, theirs);
  Catalog other;
  CHECK_FALSE(other.addDirectory(dir, &err, requireSigner(mine.pk)));
  CHECK(err.find("signed by key " + keyId(theirs.pk)) != std::string::npos);
  CHECK(other.entries().empty());
}

TEST_CASE("trust: one changed byte in a signed catalog's index or in any blob refuses it whole", "[trust]") {
  const KeyPair k = newKeys();
  SECTION("index") {
    const std::string dir = freshCatalog("trust_index_byte");
    sign(dir, k);
    std::string index = readBytes(dir + "/catalog.json");
    const size_t at = index.find("\"name\": \"") + 9;
    index[at] ^= 0x01;
    writeBytes(dir + "/catalog.json", index);
    Catalog c;
    std::string err;
    CHECK_FALSE(c.addDirectory(dir, &err, requireSigner(k.pk)));
    CHECK(err.find("does not verify") != std::string::npos);
    CHECK(c.entries().empty());
  }
  SECTION("blob") {
    const std::string dir = freshCatalog("trust_blob_byte");
    sign(dir, k);
    std::string blob = readBytes(dir + "/" + victimFile());
    blob[blob.size() - 1] ^= 0x01;
    writeBytes(dir + "/" + victimFile(), blob);
    Catalog c;
    std::string err;
    CHECK_FALSE(c.addDirectory(dir, &err, requireSigner(k.pk)));
    CHECK(err.find("refused whole") != std::string::npos);
    CHECK(err.find("digest mismatch") != std::string::npos);
    CHECK(c.entries().empty());
  }
}

TEST_CASE("trust: many refusals are summarised in one line with counts by kind", "[trust]") {
  const std::string dir = freshCatalog("trust_summary");
  for (int i = 0; i < 5; ++i) fs::copy_file(dir + "/" + victimFile(), dir + "/x" + std::to_string(i) + ".bin");
  Catalog c;
  std::string err;
  REQUIRE(c.addDirectory(dir, &err));
  const std::string s = c.refusalSummary(3);
  CHECK(s.find("refused 5 blobs (5 not listed in catalog.json)") == 0);
  CHECK(s.find('\n') == std::string::npos);
  CHECK(s.find("; ...") != std::string::npos);
}
