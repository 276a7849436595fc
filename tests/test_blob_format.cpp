// tests/test_blob_format.cpp — parseBlob accepts what makeBlob writes and refuses every corruption.
#include <catch2/catch.hpp>

#include <cstring>

#include "master_shader/kernel_abi.h"
#include "permutations/blob_format.h"
#include "permutations/content_hash.h"

using namespace tileshade;

namespace {

PermutationKey diffuseKey() {
  PermutationKey k;
  k.set(Feature::MatStandard);
  k.set(Feature::LightPoint);
  k.set(Feature::DiffuseOnlyLights);
  return canonicalize(k);
}

std::string sampleBlob() {
  std::string code = "\xB8\x2A\x00\x00\x00\xC3";  // mov eax, 42; ret
  code.resize(256, '\xCC');
  return makeBlob(diffuseKey(), KernelIsa::Avx2, code, 0, 0x1234);
}

BlobError parse(const std::string& b, uint32_t max = kMaxBlobCodeSize) {
  BlobInfo info;
  const uint8_t* code;
  return parseBlob(reinterpret_cast<const uint8_t*>(b.data()), b.size(), max, &info, &code);
}

// Rewrites a header field and recomputes the header checksum, as a build with other inputs would.
std::string patched(std::string b, size_t at, uint32_t value) {
  std::memcpy(&b[at], &value, 4);
  std::memset(&b[64], 0, 8);
  const uint64_t h = fnv1a64(b.data(), kBlobHeaderSize);
  std::memcpy(&b[64], &h, 8);
  return b;
}

}  // namespace

TEST_CASE("parseBlob accepts a blob written by makeBlob and reports its fields", "[blob]") {
  const std::string b = sampleBlob();
  BlobInfo info;
  const uint8_t* code = nullptr;
  REQUIRE(parseBlob(reinterpret_cast<const uint8_t*>(b.data()), b.size(), kMaxBlobCodeSize, &info, &code) ==
          BlobError::None);
  CHECK(info.key == diffuseKey());
  CHECK(info.isa == KernelIsa::Avx2);
  CHECK(info.code_size == 256);
  CHECK(info.source_hash == 0x1234);
  CHECK(code == reinterpret_cast<const uint8_t*>(b.data()) + kBlobHeaderSize);
}

TEST_CASE("parseBlob rejects every truncation and trailing bytes", "[blob]") {
  const std::string b = sampleBlob();
  for (size_t n = 0; n < b.size(); ++n) CHECK(parse(b.substr(0, n)) != BlobError::None);
  CHECK(parse(b + "x") == BlobError::TrailingBytes);
}

TEST_CASE("parseBlob rejects a flipped bit anywhere in the header", "[blob]") {
  const std::string b = sampleBlob();
  for (size_t i = 0; i < kBlobHeaderSize; ++i) {
    std::string c = b;
    c[i] = char(c[i] ^ 0x10);
    CHECK(parse(c) != BlobError::None);
  }
}

TEST_CASE("parseBlob rejects a flipped byte in the code", "[blob]") {
  std::string b = sampleBlob();
  b[kBlobHeaderSize + 3] = char(b[kBlobHeaderSize + 3] ^ 1);
  CHECK(parse(b) == BlobError::BadCodeChecksum);
}

TEST_CASE("parseBlob rejects a blob built against another kernel ABI", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 16, TS_KERNEL_ABI_VERSION + 1)) == BlobError::AbiVersionMismatch);
  CHECK(parse(patched(sampleBlob(), 20, kernelAbiLayout() ^ 0x40)) == BlobError::AbiLayoutMismatch);
}

TEST_CASE("parseBlob rejects a blob recording another size of one ABI struct, and the difference names it", "[blob]") {
  // Slot 4 is ts_SubtileJob (TS_KERNEL_ABI_STRUCTS order); a blob of another layout records its own size.
  const std::string b = sampleBlob();
  uint32_t recorded = 0;
  std::memcpy(&recorded, &b[72 + 4 * 4], 4);
  CHECK(recorded == sizeof(ts_SubtileJob));
  const std::string other = patched(b, 72 + 4 * 4, uint32_t(sizeof(ts_SubtileJob) + 8));
  CHECK(parse(other) == BlobError::AbiLayoutMismatch);
  const std::string why = abiSizeDifference(reinterpret_cast<const uint8_t*>(other.data()));
  CHECK(why == "ts_SubtileJob is " + std::to_string(sizeof(ts_SubtileJob) + 8) + " bytes in the blob, " +
                   std::to_string(sizeof(ts_SubtileJob)) + " here");
  CHECK(abiSizeDifference(reinterpret_cast<const uint8_t*>(b.data())).empty());
  // A byte in the slots after the last struct is refused as reserved.
  CHECK(parse(patched(b, 72 + 4 * 13, 1)) == BlobError::ReservedNotZero);
}

TEST_CASE("parseBlob rejects a blob built with another feature table", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 24, 0xDEADBEEF)) == BlobError::FeatureTableMismatch);
}

TEST_CASE("parseBlob rejects an unknown ISA", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 36, 7)) == BlobError::UnknownIsa);
}

TEST_CASE("parseBlob rejects an entry offset outside the code", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 44, 256)) == BlobError::EntryOutOfBounds);
  CHECK(parse(patched(sampleBlob(), 44, 0xFFFFFFFF)) == BlobError::EntryOutOfBounds);
}

TEST_CASE("parseBlob rejects a code size its header does not match", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 40, 255)) == BlobError::TrailingBytes);
  CHECK(parse(patched(sampleBlob(), 40, 257)) == BlobError::Truncated);
}

TEST_CASE("parseBlob rejects code larger than the overlay area", "[blob]") {
  CHECK(parse(sampleBlob(), 255) == BlobError::CodeTooLarge);
  CHECK(parse(sampleBlob(), 256) == BlobError::None);
}

TEST_CASE("parseBlob rejects keys outside the table or not canonical", "[blob]") {
  CHECK(parse(patched(sampleBlob(), 32, 1u << 30)) == BlobError::UnknownKey);
  PermutationKey raw;  // specular lights without specular pixels: canonical form differs
  raw.set(Feature::MatStandard);
  raw.set(Feature::LightPoint);
  raw.set(Feature::SpecularLights);
  REQUIRE_FALSE(isCanonical(raw));
  CHECK(parse(patched(sampleBlob(), 32, raw.bits)) == BlobError::UnknownKey);
}

TEST_CASE("parseBlob rejects a non-tileshade file", "[blob]") {
  std::string b = sampleBlob();
  b[0] = 'X';
  CHECK(parse(b) == BlobError::BadMagic);
  CHECK(parse(std::string(200, '\0')) == BlobError::BadMagic);
}
