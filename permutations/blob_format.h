// permutations/blob_format.h — the on-disk permutation blob (SPEC section 7): a fixed header and
// flat position-independent code, shared by the build tool (writer) and the runtime (reader).
//
// Layout (little-endian), header 128 bytes, then code_size bytes of code:
//   0  u64 magic              "TSBLOB01" (kBlobMagic)
//   8  u32 format_version     kBlobFormatVersion
//  12  u32 header_size        128
//  16  u32 abi_version        TS_KERNEL_ABI_VERSION of the kernel_abi.h it was compiled against
//  20  u32 abi_layout         kernelAbiLayout() (FNV-1a of the struct sizes at 72..)
//  24  u64 feature_table_hash featureTableHash() of the features.def it was built with
//  32  u32 key                canonical permutation key bits
//  36  u32 isa                KernelIsa
//  40  u32 code_size          bytes of code after the header
//  44  u32 entry_offset       offset of the entry point in the code
//  48  u64 source_hash        hash of what it was built from (preprocessed source, defines,
//                             compiler identity, flags, ABI)
//  56  u64 code_checksum      fnv1a64 of the code bytes
//  64  u64 header_checksum    fnv1a64 of bytes 0..127 with this field zeroed
//  72  u32 x 14 abi sizes     sizeof each struct of TS_KERNEL_ABI_STRUCTS, in its order; the
//                             slots after the last struct are zero
// The reader trusts nothing: every field is checked before a byte of code is used.
#pragma once
#include <cstdint>
#include <string>

#include "permutations/kernel_isa.h"
#include "permutations/permutation_key.h"

namespace tileshade {

constexpr uint64_t kBlobMagic = 0x3130424F4C425354ull;  // "TSBLOB01" read as little-endian u64
constexpr uint32_t kBlobFormatVersion = 2;  // 2: per-struct ABI sizes at 72
constexpr uint32_t kBlobHeaderSize = 128;
/// No blob larger than this is ever accepted (the overlay area bounds it further).
constexpr uint32_t kMaxBlobCodeSize = 4u << 20;

/// Structs of the kernel ABI whose sizes a header records (at most 14 slots of 4 bytes).
constexpr size_t kAbiSizeSlots = 14;
/// FNV-1a (32-bit) of the sizes of TS_KERNEL_ABI_STRUCTS, as this executable compiled them.
uint32_t kernelAbiLayout();
/// When the sizes recorded in a blob header (`header` of at least kBlobHeaderSize bytes) differ from
/// this executable's: "ts_SubtileJob is 200 bytes in the blob, 208 here"; "" when they agree.
std::string abiSizeDifference(const uint8_t* header);

struct BlobInfo {
  PermutationKey key;
  KernelIsa isa = KernelIsa::Avx2;
  uint32_t code_size = 0;
  uint32_t entry_offset = 0;
  uint64_t source_hash = 0;
  uint64_t code_checksum = 0;
};

enum class BlobError : uint8_t {
  None,
  Truncated,             ///< shorter than the header, or than header + code_size
  TrailingBytes,         ///< longer than header + code_size
  BadMagic,
  BadFormatVersion,
  BadHeaderSize,
  BadHeaderChecksum,
  AbiVersionMismatch,
  AbiLayoutMismatch,
  FeatureTableMismatch,
  UnknownKey,            ///< bits outside the table, or a key that is not canonical
  UnknownIsa,
  EmptyCode,
  CodeTooLarge,          ///< above kMaxBlobCodeSize or the caller's limit
  EntryOutOfBounds,
  BadCodeChecksum,
  ReservedNotZero,
};
const char* blobErrorText(BlobError e);

/// Builds a blob (header + code). The key must be canonical; entry_offset < code.size().
std::string makeBlob(PermutationKey key, KernelIsa isa, const std::string& code, uint32_t entry_offset,
                     uint64_t source_hash);

/// Validates a whole blob. On success fills *info and points *code at the code bytes inside data.
/// max_code_size further bounds code_size (e.g. the overlay area). CPU support of the ISA is the
/// loader's check, not this one's.
BlobError parseBlob(const uint8_t* data, size_t size, uint32_t max_code_size, BlobInfo* info,
                    const uint8_t** code);

/// Blob file stem for a key and ISA: "<keyId>.<isa>" (e.g. "k60c1.avx512").
std::string blobStem(PermutationKey key, KernelIsa isa);

}  // namespace tileshade
