// tests/test_hdr_image.cpp — fp16 conversions against F16C, the store rule, HDR EXR write/read.
#include <immintrin.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <catch2/catch.hpp>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include "scene/hdr_image.h"
#include "tests/support/test_paths.h"

using namespace tileshade;

namespace {

float fromBits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
uint32_t toBits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
uint16_t hwFloatToHalf(float f) {
  return uint16_t(_mm_extract_epi16(_mm_cvtps_ph(_mm_set_ss(f), _MM_FROUND_TO_NEAREST_INT), 0));
}
float hwHalfToFloat(uint16_t h) { return _mm_cvtss_f32(_mm_cvtph_ps(_mm_cvtsi32_si128(h))); }
uint16_t hwStore(float f) {
  __m128 y = _mm_max_ps(_mm_set_ss(f), _mm_setzero_ps());
  y = _mm_min_ps(y, _mm_set_ss(65504.0f));
  return uint16_t(_mm_extract_epi16(_mm_cvtps_ph(y, _MM_FROUND_TO_NEAREST_INT), 0));
}

}  // namespace

TEST_CASE("floatToHalf matches F16C round-to-nearest-even bit for bit on a float sweep", "[formats]") {
  // Every 251st bit pattern of all 2^32 (17 million floats: every exponent, both signs, NaNs),
  // plus the boundary values where rounding changes (ties, overflow, subnormal edges).
  uint64_t mismatches = 0;
  uint32_t first_bad = 0;
  for (uint64_t u = 0; u <= 0xffffffffull; u += 251) {
    const float f = fromBits(uint32_t(u));
    if (floatToHalf(f) != hwFloatToHalf(f) && mismatches++ == 0) first_bad = uint32_t(u);
  }
  const uint32_t edges[] = {0x477fe000u, 0x477fefffu, 0x477ff000u, 0x477ff001u, 0x38800000u, 0x387fffffu,
                            0x387fe000u, 0x387ff000u, 0x33000000u, 0x33000001u, 0x33400000u, 0x33c00000u,
                            0x7f800000u, 0x7f800001u, 0x7fc12345u, 0xffc00000u, 0x00000001u, 0x80000000u};
  for (uint32_t e : edges)
    for (uint32_t s : {0u, 0x80000000u}) {
      const float f = fromBits(e ^ s);
      if (floatToHalf(f) != hwFloatToHalf(f) && mismatches++ == 0) first_bad = e ^ s;
    }
  INFO("first mismatch at float bits 0x" << std::hex << first_bad);
  CHECK(mismatches == 0);
}

TEST_CASE("floatToHalf gives the IEEE limits: 65504, Inf above 65520, quiet NaN, subnormals", "[formats]") {
  CHECK(floatToHalf(65504.0f) == 0x7BFF);
  CHECK(floatToHalf(65519.996f) == 0x7BFF);
  CHECK(floatToHalf(65520.0f) == 0x7C00);
  CHECK(floatToHalf(-1e10f) == 0xFC00);
  CHECK(floatToHalf(std::ldexp(1.0f, -14)) == 0x0400);
  CHECK(floatToHalf(std::ldexp(1.0f, -24)) == 0x0001);
  CHECK(floatToHalf(std::ldexp(1.0f, -25)) == 0x0000);  // the tie rounds to even (zero)
  CHECK(floatToHalf(std::ldexp(1.5f, -25)) == 0x0001);
  CHECK(floatToHalf(fromBits(0x7fc12345u)) == 0x7E09);  // quietened, payload truncated
  CHECK(floatToHalf(fromBits(0xff800001u)) == 0xFE00);  // signalling NaN keeps its sign, becomes quiet
  CHECK(floatToHalf(1.0f + std::ldexp(1.0f, -11)) == 0x3C00);  // tie between 1 and 1+2^-10: even
  CHECK(floatToHalf(1.0f + 3 * std::ldexp(1.0f, -11)) == 0x3C02);
}

TEST_CASE("halfToFloat matches F16C for all 65536 halves", "[formats]") {
  int mismatches = 0;
  for (uint32_t h = 0; h < 65536; ++h)
    if (toBits(halfToFloat(uint16_t(h))) != toBits(hwHalfToFloat(uint16_t(h)))) ++mismatches;
  CHECK(mismatches == 0);
  CHECK(halfToFloat(0x0001) == std::ldexp(1.0f, -24));
  CHECK(halfToFloat(0x7BFF) == 65504.0f);
  CHECK(std::isinf(halfToFloat(0xFC00)));
}

TEST_CASE("halfToFloat then floatToHalf returns every non-NaN half unchanged", "[formats]") {
  int bad = 0;
  for (uint32_t h = 0; h < 65536; ++h) {
    const bool nan = (h & 0x7C00) == 0x7C00 && (h & 0x3FF) != 0;
    if (!nan && floatToHalf(halfToFloat(uint16_t(h))) != h) ++bad;
  }
  CHECK(bad == 0);
}

TEST_CASE("storeHalf clamps max(x,0) first so NaN stores 0, then 65504, then rounds", "[formats]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  CHECK(storeHalf(nan) == 0x0000);
  CHECK(storeHalf(-nan) == 0x0000);
  CHECK(storeHalf(inf) == 0x7BFF);
  CHECK(storeHalf(-inf) == 0x0000);
  CHECK(storeHalf(-0.0f) == 0x0000);
  CHECK(storeHalf(-3.0f) == 0x0000);
  CHECK(storeHalf(1e9f) == 0x7BFF);
  CHECK(storeHalf(1.0f) == 0x3C00);
  // And the same as the SSE max/min/cvtps_ph sequence of SHADING_REFERENCE 4.2 over a sweep.
  int bad = 0;
  for (uint64_t u = 7; u <= 0xffffffffull; u += 65521) {
    const float f = fromBits(uint32_t(u));
    if (storeHalf(f) != hwStore(f)) ++bad;
  }
  CHECK(bad == 0);
}

TEST_CASE("writeHdrExr writes HALF RGBA that readFloatExr reads back exactly", "[formats]") {
  const std::string dir = test::scratchDir("hdr_roundtrip");
  const std::string path = dir + "/frame.exr";
  HdrImage img;
  img.resize(13, 7);
  for (size_t i = 0; i < img.rgba.size(); ++i) img.rgba[i] = uint16_t((i * 2654435761u) % 0x7C00);  // finite
  img.rgba[0] = 0x7BFF;
  img.rgba[1] = 0x0001;
  std::string err;
  REQUIRE(writeHdrExr(path, img, &err));
  Imf::InputFile check(path.c_str());
  for (const char* c : {"R", "G", "B", "A"}) {
    const Imf::Channel* ch = check.header().channels().findChannel(c);
    REQUIRE(ch != nullptr);
    CHECK(ch->type == Imf::HALF);
  }
  FloatImage back;
  REQUIRE(readFloatExr(path, &back, &err));
  REQUIRE(back.width == 13);
  REQUIRE(back.height == 7);
  int bad = 0;
  for (size_t i = 0; i < img.rgba.size(); ++i)
    if (toBits(back.rgba[i]) != toBits(hwHalfToFloat(img.rgba[i]))) ++bad;
  CHECK(bad == 0);
  CHECK(back.rgba[0] == 65504.0f);
}

TEST_CASE("readFloatExr keeps NaN and Inf and sets A to 1 when the file has no A", "[formats]") {
  const std::string path = test::scratchDir("hdr_rgb_only") + "/rgb.exr";
  const int w = 3, h = 2;
  std::vector<float> rgb(size_t(w * h * 3));
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = float(i) * 0.25f - 1.0f;
  rgb[0] = std::numeric_limits<float>::quiet_NaN();
  rgb[4] = -std::numeric_limits<float>::infinity();
  {
    Imf::Header hdr(w, h);
    for (const char* c : {"R", "G", "B"}) hdr.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile out(path.c_str(), hdr);
    Imf::FrameBuffer fb;
    for (int c = 0; c < 3; ++c)
      fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B",
                Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb.data() + c), 12, 12 * w));
    out.setFrameBuffer(fb);
    out.writePixels(h);
  }
  FloatImage img;
  std::string err;
  REQUIRE(readFloatExr(path, &img, &err));
  CHECK(std::isnan(img.rgba[0]));
  CHECK(img.rgba[5] == -std::numeric_limits<float>::infinity());  // pixel 1, G (rgb index 4)
  CHECK(img.rgba[4] == rgb[3]);
  for (size_t p = 0; p < size_t(w * h); ++p) CHECK(img.rgba[p * 4 + 3] == 1.0f);
}

TEST_CASE("readFloatExr rejects a file without a B channel naming the path", "[formats]") {
  const std::string path = test::scratchDir("hdr_no_b") + "/rg.exr";
  {
    Imf::Header hdr(2, 2);
    hdr.channels().insert("R", Imf::Channel(Imf::HALF));
    hdr.channels().insert("G", Imf::Channel(Imf::HALF));
    std::vector<uint16_t> px(8, 0x3C00);
    Imf::OutputFile out(path.c_str(), hdr);
    Imf::FrameBuffer fb;
    fb.insert("R", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(px.data()), 4, 8));
    fb.insert("G", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(px.data() + 1), 4, 8));
    out.setFrameBuffer(fb);
    out.writePixels(2);
  }
  FloatImage img;
  std::string err;
  CHECK_FALSE(readFloatExr(path, &img, &err));
  CHECK_THAT(err, Catch::Contains(path) && Catch::Contains("missing channel B"));
}

TEST_CASE("writeHdrExr refuses a pixel array of the wrong size and leaves no file", "[formats]") {
  const std::string path = test::scratchDir("hdr_bad_size") + "/bad.exr";
  HdrImage img;
  img.resize(4, 4);
  img.rgba.pop_back();
  std::string err;
  CHECK_FALSE(writeHdrExr(path, img, &err));
  CHECK_THAT(err, Catch::Contains(path));
  CHECK_FALSE(std::filesystem::exists(path));
}
