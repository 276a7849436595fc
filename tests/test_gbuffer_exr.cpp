// tests/test_gbuffer_exr.cpp — G-buffer EXR round trips (scanline, tiled, offset windows) and rejections.
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <catch2/catch.hpp>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfMultiPartOutputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfOutputPart.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfTiledOutputFile.h>

#include "scene/camera.h"
#include "scene/gbuffer.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
namespace fs = std::filesystem;

namespace {

const char* const kNames[5] = {"GB0", "GB1", "GB2", "GB3", "Z"};

/// A G-buffer of random words (including the extremes) and an off-origin camera.
GBuffer randomGBuffer(int w, int h, uint32_t seed) {
  GBuffer g;
  g.resize(w, h);
  std::mt19937 rng(seed);
  for (auto* c : {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z})
    for (uint32_t& v : *c) v = rng();
  g.gb0[0] = 0xFFFFFFFFu;
  g.z[g.pixelCount() - 1] = 0xFFFFFFFFu;
  g.gb1[0] = 0;
  g.camera = makePerspectiveCamera({100.0, 20.0, -50.0}, {101.0, 20.5, -60.0}, {0, 1, 0}, 60.0, double(w) / h, 0.5, 500.0);
  g.irradiance_scale = 0.75;
  return g;
}

std::vector<uint32_t>& chan(GBuffer& g, int i) {
  std::vector<uint32_t>* v[5] = {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z};
  return *v[i];
}

/// The matrix as it travels in the file: every element rounded to float.
glm::dmat4 asFloat(const glm::dmat4& m) {
  glm::dmat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r[i][j] = double(float(m[i][j]));
  return r;
}

void addCamera(Imf::Header& hdr, const Camera& cam, bool with_ndc = true) {
  Imath::M44f wc, wn;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      wc[i][j] = float(cam.world_to_camera[i][j]);
      wn[i][j] = float(cam.world_to_ndc[i][j]);
    }
  hdr.insert("worldToCamera", Imf::M44fAttribute(wc));
  if (with_ndc) hdr.insert("worldToNDC", Imf::M44fAttribute(wn));
}

/// Writes g with the OpenEXR API directly: data window origin (ox, oy), channel types overridable.
void writeCustom(const std::string& path, GBuffer g, int ox, int oy, Imf::PixelType z_type = Imf::UINT,
                 bool skip_gb3 = false, bool with_ndc = true, int x_sampling_gb2 = 1) {
  Imath::Box2i dw({ox, oy}, {ox + g.width - 1, oy + g.height - 1});
  Imf::Header hdr(dw, dw);
  addCamera(hdr, g.camera, with_ndc);
  std::vector<uint16_t> zh(g.pixelCount(), 0x3C00);
  Imf::FrameBuffer fb;
  for (int i = 0; i < 5; ++i) {
    if (skip_gb3 && i == 3) continue;
    const bool is_z = i == 4;
    const Imf::PixelType t = is_z ? z_type : Imf::UINT;
    const int xs = i == 2 ? x_sampling_gb2 : 1;
    hdr.channels().insert(kNames[i], Imf::Channel(t, xs, 1));
    if (is_z && t == Imf::HALF)
      fb.insert(kNames[i], Imf::Slice::Make(t, zh.data(), dw, 2, 2 * size_t(g.width)));
    else
      fb.insert(kNames[i], Imf::Slice::Make(t, chan(g, i).data(), dw, 4, 4 * size_t(g.width), xs, 1));
  }
  Imf::OutputFile out(path.c_str(), hdr);
  out.setFrameBuffer(fb);
  out.writePixels(g.height);
}

void requireSameWords(const GBuffer& a, GBuffer& b) {
  REQUIRE(b.width == a.width);
  REQUIRE(b.height == a.height);
  CHECK(b.gb0 == a.gb0);
  CHECK(b.gb1 == a.gb1);
  CHECK(b.gb2 == a.gb2);
  CHECK(b.gb3 == a.gb3);
  CHECK(b.z == a.z);
}

std::string expectReadFailure(const std::string& path) {
  GBuffer g;
  std::string err;
  CHECK_FALSE(readGBufferExr(path, &g, &err));
  CHECK_THAT(err, Catch::StartsWith(path + ": "));
  return err;
}

std::string validFile(const std::string& dir, int w = 64, int h = 64) {
  const std::string path = dir + "/valid.exr";
  std::string err;
  REQUIRE(writeGBufferExr(path, randomGBuffer(w, h, 7), &err));
  return path;
}

}  // namespace

TEST_CASE("G-buffer EXR round-trips every word at sizes 1x1, 37x23 and 64x64", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_roundtrip");
  for (auto [w, h] : {std::pair{1, 1}, std::pair{37, 23}, std::pair{64, 64}}) {
    const GBuffer g = randomGBuffer(w, h, uint32_t(w * 1000 + h));
    const std::string path = dir + "/g" + std::to_string(w) + ".exr";
    std::string err;
    REQUIRE(writeGBufferExr(path, g, &err));
    GBuffer back;
    REQUIRE(readGBufferExr(path, &back, &err));
    requireSameWords(g, back);
  }
}

TEST_CASE("G-buffer EXR writer uses ZIP scanlines with five UINT channels", "[formats]") {
  const std::string path = validFile(test::scratchDir("gbuffer_layout"), 5, 3);
  Imf::InputFile f(path.c_str());
  CHECK(f.header().compression() == Imf::ZIP_COMPRESSION);
  CHECK_FALSE(f.header().hasTileDescription());
  int n = 0;
  for (auto it = f.header().channels().begin(); it != f.header().channels().end(); ++it, ++n)
    CHECK(it.channel().type == Imf::UINT);
  CHECK(n == 5);
}

TEST_CASE("G-buffer EXR round-trips the camera at float precision and irradianceScale", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_camera");
  const GBuffer g = randomGBuffer(8, 4, 3);
  std::string err;
  REQUIRE(writeGBufferExr(dir + "/c.exr", g, &err));
  GBuffer back;
  REQUIRE(readGBufferExr(dir + "/c.exr", &back, &err));
  const glm::dmat4 wc = asFloat(g.camera.world_to_camera), wn = asFloat(g.camera.world_to_ndc);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      CHECK(back.camera.world_to_camera[i][j] == wc[i][j]);
      CHECK(back.camera.world_to_ndc[i][j] == wn[i][j]);
    }
  // The translation of a look-at matrix sits in column 3 of GLM = row 3 of Imath: not transposed.
  CHECK(back.camera.world_to_camera[3][3] == 1.0);
  CHECK(back.camera.world_to_camera[0][3] == 0.0);
  CHECK(back.irradiance_scale == 0.75);
}

TEST_CASE("G-buffer EXR reader reads a tiled file with the same words", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_tiled") + "/tiled.exr";
  GBuffer g = randomGBuffer(37, 23, 11);
  {
    Imf::Header hdr(g.width, g.height);
    hdr.setTileDescription(Imf::TileDescription(16, 8, Imf::ONE_LEVEL));
    hdr.compression() = Imf::PIZ_COMPRESSION;
    addCamera(hdr, g.camera);
    Imf::FrameBuffer fb;
    for (int i = 0; i < 5; ++i) {
      hdr.channels().insert(kNames[i], Imf::Channel(Imf::UINT));
      fb.insert(kNames[i], Imf::Slice::Make(Imf::UINT, chan(g, i).data(), hdr.dataWindow(), 4, 4 * size_t(g.width)));
    }
    Imf::TiledOutputFile out(path.c_str(), hdr);
    out.setFrameBuffer(fb);
    out.writeTiles(0, out.numXTiles() - 1, 0, out.numYTiles() - 1);
  }
  GBuffer back;
  std::string err;
  REQUIRE(readGBufferExr(path, &back, &err));
  requireSameWords(g, back);
  CHECK(back.irradiance_scale == 1.0);  // absent attribute: the default
}

TEST_CASE("G-buffer EXR reader takes the data window with a non-zero origin as the image", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_origin") + "/origin.exr";
  const GBuffer g = randomGBuffer(9, 6, 5);
  writeCustom(path, g, -20, 33);
  GBuffer back;
  std::string err;
  REQUIRE(readGBufferExr(path, &back, &err));
  requireSameWords(g, back);
  CHECK(back.gb1[0] == 0u);  // row 0 is the top (min y) row of the data window
}

TEST_CASE("G-buffer EXR reader rejects a missing file", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_missing") + "/nope.exr";
  CHECK_THAT(expectReadFailure(path), Catch::Contains("No such file"));
}

TEST_CASE("G-buffer EXR reader rejects an empty file", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_empty") + "/empty.exr";
  std::ofstream(path).close();
  CHECK_THAT(expectReadFailure(path), Catch::Contains("empty file"));
}

TEST_CASE("G-buffer EXR reader rejects random bytes as not an OpenEXR file", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_random") + "/random.exr";
  std::mt19937 rng(1);
  std::ofstream f(path, std::ios::binary);
  for (int i = 0; i < 4096; ++i) f.put(char(rng()));
  f.close();
  CHECK_THAT(expectReadFailure(path), Catch::Contains("not an OpenEXR file"));
}

TEST_CASE("G-buffer EXR reader rejects a valid file cut in half", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_truncated");
  const std::string path = validFile(dir);
  fs::resize_file(path, fs::file_size(path) / 2);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("truncated") || Catch::Contains("corrupt"));
}

TEST_CASE("G-buffer EXR reader rejects a header cut short", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_trunc_header");
  const std::string path = validFile(dir);
  fs::resize_file(path, 100);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("truncated"));
}

TEST_CASE("G-buffer EXR reader rejects a file missing channel GB3", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_no_gb3") + "/nogb3.exr";
  writeCustom(path, randomGBuffer(4, 4, 1), 0, 0, Imf::UINT, /*skip_gb3=*/true);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("missing channel GB3"));
}

TEST_CASE("G-buffer EXR reader rejects a HALF Z channel", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_half_z") + "/halfz.exr";
  writeCustom(path, randomGBuffer(4, 4, 1), 0, 0, Imf::HALF);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("channel Z is HALF, expected UINT"));
}

TEST_CASE("G-buffer EXR reader rejects a subsampled channel", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_subsampled") + "/sub.exr";
  writeCustom(path, randomGBuffer(4, 4, 1), 0, 0, Imf::UINT, false, true, /*x_sampling_gb2=*/2);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("channel GB2 is subsampled"));
}

TEST_CASE("G-buffer EXR reader rejects a multipart file", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_multipart") + "/multi.exr";
  GBuffer g = randomGBuffer(4, 4, 2);
  {
    std::vector<Imf::Header> headers(2, Imf::Header(4, 4));
    for (int p = 0; p < 2; ++p) {
      headers[p].setName(p == 0 ? "left" : "right");
      headers[p].setType(Imf::SCANLINEIMAGE);
      addCamera(headers[p], g.camera);
      for (const char* n : kNames) headers[p].channels().insert(n, Imf::Channel(Imf::UINT));
    }
    Imf::MultiPartOutputFile out(path.c_str(), headers.data(), 2);
    for (int p = 0; p < 2; ++p) {
      Imf::OutputPart part(out, p);
      Imf::FrameBuffer fb;
      for (int i = 0; i < 5; ++i)
        fb.insert(kNames[i], Imf::Slice::Make(Imf::UINT, chan(g, i).data(), headers[p].dataWindow(), 4, 16));
      part.setFrameBuffer(fb);
      part.writePixels(4);
    }
  }
  CHECK_THAT(expectReadFailure(path), Catch::Contains("multipart file with 2 parts"));
}

TEST_CASE("G-buffer EXR reader rejects a non-invertible camera", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_singular") + "/singular.exr";
  GBuffer g = randomGBuffer(4, 4, 3);
  g.camera.world_to_ndc = glm::dmat4(0.0);
  std::string err;
  REQUIRE(writeGBufferExr(path, g, &err));
  CHECK_THAT(expectReadFailure(path), Catch::Contains("invalid camera") && Catch::Contains("not invertible"));
}

TEST_CASE("G-buffer EXR reader rejects a file without worldToNDC, naming the attribute", "[formats]") {
  const std::string path = test::scratchDir("gbuffer_no_ndc") + "/nondc.exr";
  writeCustom(path, randomGBuffer(4, 4, 1), 0, 0, Imf::UINT, false, /*with_ndc=*/false);
  CHECK_THAT(expectReadFailure(path), Catch::Contains("missing camera attribute worldToNDC"));
}

TEST_CASE("G-buffer EXR reader rejects an absurd declared size before allocating", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_huge");
  const std::string path = validFile(dir, 2, 2);
  // Patch the dataWindow attribute (box2i: xmin ymin xmax ymax) to 100000 x 100000 pixels.
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  const std::string key = std::string("dataWindow") + '\0' + "box2i" + '\0';
  const size_t at = bytes.find(key);
  REQUIRE(at != std::string::npos);
  const int32_t big = 99999;
  std::memcpy(&bytes[at + key.size() + 4 + 8], &big, 4);
  std::memcpy(&bytes[at + key.size() + 4 + 12], &big, 4);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  CHECK_THAT(expectReadFailure(path), Catch::Contains("image too large: 100000x100000"));
}

TEST_CASE("G-buffer EXR writer leaves no file when the directory does not exist", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_write_fail");
  const std::string path = dir + "/missing/out.exr";
  std::string err;
  CHECK_FALSE(writeGBufferExr(path, randomGBuffer(2, 2, 1), &err));
  CHECK_THAT(err, Catch::Contains(path));
  CHECK(fs::is_empty(dir));
}

TEST_CASE("G-buffer EXR writer refuses mismatched channel sizes and leaves no file", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_write_bad");
  GBuffer g = randomGBuffer(3, 3, 1);
  g.gb2.resize(8);
  std::string err;
  CHECK_FALSE(writeGBufferExr(dir + "/bad.exr", g, &err));
  CHECK_THAT(err, Catch::Contains("channel GB2 has 8 words, expected 9"));
  CHECK(fs::is_empty(dir));
}

TEST_CASE("G-buffer EXR reader survives byte mutations of a valid file without crashing", "[formats]") {
  const std::string dir = test::scratchDir("gbuffer_mutations");
  const std::string src = validFile(dir, 40, 33);
  std::string bytes;
  {
    std::ifstream f(src, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  std::mt19937 rng(2024);
  const std::string path = dir + "/mutant.exr";
  int rejected = 0;
  for (int iter = 0; iter < 300; ++iter) {
    std::string m = bytes;
    const int edits = 1 + int(rng() % 4);
    // Mostly the header and offset table (the first ~600 bytes), where damage is most dangerous.
    for (int e = 0; e < edits; ++e) m[rng() % std::min<size_t>(m.size(), iter % 2 ? m.size() : 600)] = char(rng());
    if (iter % 10 == 0) m.resize(rng() % m.size());
    std::ofstream(path, std::ios::binary | std::ios::trunc) << m;
    GBuffer g;
    std::string err;
    if (!readGBufferExr(path, &g, &err)) {
      ++rejected;
      CHECK_THAT(err, Catch::StartsWith(path + ": "));
    } else {
      CHECK(g.pixelCount() == g.z.size());
    }
  }
  CHECK(rejected > 100);  // most mutations of the header must be caught
}
