// tests/fuzz/fuzz_blob.cpp — libFuzzer harness for the permutation blob parser (parseBlob).
#include <cstdint>

#include "permutations/blob_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tileshade::BlobInfo info;
  const uint8_t* code = nullptr;
  const tileshade::BlobError e = tileshade::parseBlob(data, size, tileshade::kMaxBlobCodeSize, &info, &code);
  if (e == tileshade::BlobError::None) {
    // An accepted blob's code lies inside the input and its entry inside the code.
    if (code != data + tileshade::kBlobHeaderSize || info.code_size == 0 ||
        size != tileshade::kBlobHeaderSize + size_t(info.code_size) || info.entry_offset >= info.code_size)
      __builtin_trap();
  } else if (tileshade::blobErrorText(e) == nullptr) {
    __builtin_trap();
  }
  return 0;
}
