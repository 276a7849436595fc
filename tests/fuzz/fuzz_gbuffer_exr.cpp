// tests/fuzz/fuzz_gbuffer_exr.cpp — libFuzzer harness for the G-buffer EXR reader (readGBufferExr).
#include <cstdint>
#include <string>

#include "scene/gbuffer.h"
#include "tests/fuzz/fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static tileshade::fuzz::InputFile file;
  if (!file.set(data, size)) return 0;
  tileshade::GBuffer g;
  std::string err;
  if (tileshade::readGBufferExr(file.path(), &g, &err)) {
    // A success must describe a consistent buffer.
    if (g.width < 1 || g.height < 1 || g.gb0.size() != g.pixelCount() || g.z.size() != g.pixelCount())
      __builtin_trap();
  } else if (err.empty()) {
    __builtin_trap();  // every refusal names its reason
  }
  return 0;
}
