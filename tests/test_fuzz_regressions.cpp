// tests/test_fuzz_regressions.cpp — every input a fuzzer (tests/fuzz/) found is refused cleanly.
#include <string>

#include <catch2/catch.hpp>

#include "scene/gbuffer.h"
#include "scene/hdr_image.h"

using namespace tileshade;

namespace {

std::string regression(const std::string& name) { return std::string(TILESHADE_SOURCE_DIR) + "/tests/data/regressions/" + name; }

}  // namespace

TEST_CASE("fuzz regression: a second chlist whose contents disagree with its size is refused from the header",
          "[formats][fuzz]") {
  // fuzz_gbuffer_exr, 477 bytes: an attribute "displns" of type chlist declares 99 bytes but its
  // channel list ends elsewhere; OpenEXR (which reads a chlist by contents) then took a string
  // attribute's size from the wrong bytes, 1.87 GB: 19 s and 1.9 GB before "early end of file".
  const std::string path = regression("exr_chlist_size_mismatch.exr");
  GBuffer g;
  std::string err;
  CHECK_FALSE(readGBufferExr(path, &g, &err));
  CHECK_THAT(err, Catch::StartsWith(path + ": ") && Catch::Contains("attribute 'displns'") &&
                      Catch::Contains("channel list"));
  FloatImage f;
  CHECK_FALSE(readFloatExr(path, &f, &err));
  CHECK_THAT(err, Catch::Contains("attribute 'displns'") && Catch::Contains("channel list"));
}
