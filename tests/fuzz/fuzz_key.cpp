// tests/fuzz/fuzz_key.cpp — libFuzzer harness for the permutation key parser (parseKey).
#include <cstdint>
#include <string>
#include <string_view>

#include "permutations/permutation_key.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::string err;
  const auto key = tileshade::parseKey(text, &err);
  if (key && text.find('\0') != std::string_view::npos) __builtin_trap();  // no text after a NUL is ignored
  if (key) {
    // A parsed key survives both of its printed forms.
    std::string e2;
    const auto by_names = tileshade::parseKey(tileshade::keyToNames(*key), &e2);
    const auto by_id = tileshade::parseKey(tileshade::keyToId(*key), &e2);
    if (!by_names || !by_id || by_names->bits != key->bits || by_id->bits != key->bits) __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();
  }
  return 0;
}
