// tests/fuzz/fuzz_float_exr.cpp — libFuzzer harness for the float EXR reader of `compare` (readFloatExr).
#include <cstdint>
#include <string>

#include "scene/hdr_image.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static tileshade::fuzz::InputFile file;
  if (!file.set(data, size)) return 0;
  tileshade::FloatImage image;
  std::string err;
  if (tileshade::readFloatExr(file.path(), &image, &err)) {
    if (image.width < 1 || image.height < 1 ||
        image.rgba.size() != size_t(image.width) * size_t(image.height) * 4)
      __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();
  }
  return 0;
}
