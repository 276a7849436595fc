// permutations/blob_format.cpp — writing and validating permutation blobs.
#include "permutations/blob_format.h"

#include <array>
#include <cstring>

#include "master_shader/kernel_abi.h"
#include "permutations/content_hash.h"

namespace tileshade {

namespace {

template <typename T>
void put(std::string& s, size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof v);
}
template <typename T>
T get(const uint8_t* p, size_t at) {
  T v;
  std::memcpy(&v, p + at, sizeof v);
  return v;
}

struct AbiStruct {
  const char* name;
  uint32_t size;
};
constexpr std::array kAbiStructs = {
#define TS_ABI_STRUCT_ROW(T) AbiStruct{#T, uint32_t(sizeof(T))},
    TS_KERNEL_ABI_STRUCTS(TS_ABI_STRUCT_ROW)
#undef TS_ABI_STRUCT_ROW
};
static_assert(kAbiStructs.size() <= kAbiSizeSlots, "more ABI structs than the blob header has size slots");

}  // namespace

uint32_t kernelAbiLayout() {
  uint32_t h = kFnv1a32Offset;
  for (const AbiStruct& s : kAbiStructs) {
    const unsigned char size_le[4] = {uint8_t(s.size), uint8_t(s.size >> 8), uint8_t(s.size >> 16), uint8_t(s.size >> 24)};
    h = fnv1a32(size_le, sizeof size_le, h);
  }
  return h;
}

std::string abiSizeDifference(const uint8_t* header) {
  for (size_t i = 0; i < kAbiStructs.size(); ++i) {
    const uint32_t recorded = get<uint32_t>(header, 72 + 4 * i);
    if (recorded != kAbiStructs[i].size)
      return std::string(kAbiStructs[i].name) + " is " + std::to_string(recorded) + " bytes in the blob, " +
             std::to_string(kAbiStructs[i].size) + " here";
  }
  return "";
}

const char* blobErrorText(BlobError e) {
  switch (e) {
    case BlobError::None: return "ok";
    case BlobError::Truncated: return "truncated (shorter than its header says)";
    case BlobError::TrailingBytes: return "trailing bytes after the code";
    case BlobError::BadMagic: return "bad magic number (not a tileshade blob)";
    case BlobError::BadFormatVersion: return "unsupported blob format version";
    case BlobError::BadHeaderSize: return "bad header size";
    case BlobError::BadHeaderChecksum: return "header checksum mismatch (corrupt header)";
    case BlobError::AbiVersionMismatch: return "kernel ABI version mismatch (built against another kernel_abi.h)";
    case BlobError::AbiLayoutMismatch: return "kernel ABI layout mismatch (struct sizes differ)";
    case BlobError::FeatureTableMismatch: return "feature table mismatch (built with another features.def)";
    case BlobError::UnknownKey: return "unknown or non-canonical permutation key";
    case BlobError::UnknownIsa: return "unknown ISA";
    case BlobError::EmptyCode: return "no code";
    case BlobError::CodeTooLarge: return "code larger than allowed";
    case BlobError::EntryOutOfBounds: return "entry offset outside the code";
    case BlobError::BadCodeChecksum: return "code checksum mismatch (corrupt code)";
    case BlobError::ReservedNotZero: return "reserved header bytes are not zero";
  }
  return "unknown error";
}

std::string makeBlob(PermutationKey key, KernelIsa isa, const std::string& code, uint32_t entry_offset,
                     uint64_t source_hash) {
  std::string s(kBlobHeaderSize, '\0');
  put<uint64_t>(s, 0, kBlobMagic);
  put<uint32_t>(s, 8, kBlobFormatVersion);
  put<uint32_t>(s, 12, kBlobHeaderSize);
  put<uint32_t>(s, 16, TS_KERNEL_ABI_VERSION);
  put<uint32_t>(s, 20, kernelAbiLayout());
  for (size_t i = 0; i < kAbiStructs.size(); ++i) put<uint32_t>(s, 72 + 4 * i, kAbiStructs[i].size);
  put<uint64_t>(s, 24, featureTableHash());
  put<uint32_t>(s, 32, key.bits);
  put<uint32_t>(s, 36, uint32_t(isa));
  put<uint32_t>(s, 40, uint32_t(code.size()));
  put<uint32_t>(s, 44, entry_offset);
  put<uint64_t>(s, 48, source_hash);
  put<uint64_t>(s, 56, fnv1a64(code.data(), code.size()));
  put<uint64_t>(s, 64, fnv1a64(s.data(), s.size()));  // field still zero while hashing
  return s + code;
}

BlobError parseBlob(const uint8_t* data, size_t size, uint32_t max_code_size, BlobInfo* info,
                    const uint8_t** code) {
  if (size < kBlobHeaderSize) return BlobError::Truncated;
  if (get<uint64_t>(data, 0) != kBlobMagic) return BlobError::BadMagic;
  if (get<uint32_t>(data, 8) != kBlobFormatVersion) return BlobError::BadFormatVersion;
  if (get<uint32_t>(data, 12) != kBlobHeaderSize) return BlobError::BadHeaderSize;
  uint8_t header[kBlobHeaderSize];
  std::memcpy(header, data, kBlobHeaderSize);
  std::memset(header + 64, 0, 8);
  if (fnv1a64(header, kBlobHeaderSize) != get<uint64_t>(data, 64)) return BlobError::BadHeaderChecksum;
  for (size_t i = 72 + 4 * kAbiStructs.size(); i < kBlobHeaderSize; ++i)
    if (data[i] != 0) return BlobError::ReservedNotZero;
  if (get<uint32_t>(data, 16) != TS_KERNEL_ABI_VERSION) return BlobError::AbiVersionMismatch;
  if (get<uint32_t>(data, 20) != kernelAbiLayout() || !abiSizeDifference(data).empty()) return BlobError::AbiLayoutMismatch;
  if (get<uint64_t>(data, 24) != featureTableHash()) return BlobError::FeatureTableMismatch;
  const PermutationKey key{get<uint32_t>(data, 32)};
  if ((key.bits & ~allFeatureBits()) || !isCanonical(key)) return BlobError::UnknownKey;
  const uint32_t isa = get<uint32_t>(data, 36);
  if (!isKnownIsaId(isa)) return BlobError::UnknownIsa;
  const uint32_t code_size = get<uint32_t>(data, 40), entry = get<uint32_t>(data, 44);
  if (code_size == 0) return BlobError::EmptyCode;
  if (code_size > kMaxBlobCodeSize || code_size > max_code_size) return BlobError::CodeTooLarge;
  if (size < size_t(kBlobHeaderSize) + code_size) return BlobError::Truncated;
  if (size > size_t(kBlobHeaderSize) + code_size) return BlobError::TrailingBytes;
  if (entry >= code_size) return BlobError::EntryOutOfBounds;
  const uint8_t* c = data + kBlobHeaderSize;
  const uint64_t checksum = fnv1a64(c, code_size);
  if (checksum != get<uint64_t>(data, 56)) return BlobError::BadCodeChecksum;
  info->key = key;
  info->isa = KernelIsa(isa);
  info->code_size = code_size;
  info->entry_offset = entry;
  info->source_hash = get<uint64_t>(data, 48);
  info->code_checksum = checksum;
  *code = c;
  return BlobError::None;
}

std::string blobStem(PermutationKey key, KernelIsa isa) { return keyToId(key) + "." + isaName(isa); }

}  // namespace tileshade
