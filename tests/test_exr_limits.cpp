// tests/test_exr_limits.cpp — EXR readers refuse what a header implies but the file cannot hold, and deep data.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDeepFrameBuffer.h>
#include <OpenEXR/ImfDeepScanLineOutputFile.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfPartType.h>

#include "scene/gbuffer.h"
#include "scene/hdr_image.h"
#include "tests/support/test_paths.h"

using namespace tileshade;
namespace fs = std::filesystem;

namespace {

void u32(std::string* b, uint32_t v) {
  for (int i = 0; i < 4; ++i) b->push_back(char((v >> (8 * i)) & 0xff));
}
void attr(std::string* b, const std::string& name, const std::string& type, const std::string& value) {
  *b += name + '\0' + type + '\0';
  u32(b, uint32_t(value.size()));
  *b += value;
}

/// A scanline EXR header for width x height, the given channels (type 0 UINT, 1 HALF, 2 FLOAT) and
/// compression, followed by a complete chunk offset table (one entry per scanline block) and no
/// pixel data at all: what a crafted "header only" file looks like.
std::string headerOnlyExr(int width, int height, const std::vector<std::pair<std::string, int>>& channels,
                          uint8_t compression, int lines_per_chunk) {
  std::string b;
  u32(&b, 20000630);
  u32(&b, 2);
  std::string chlist;
  for (const auto& [name, type] : channels) {
    chlist += name + '\0';
    u32(&chlist, uint32_t(type));
    u32(&chlist, 0);  // pLinear + reserved
    u32(&chlist, 1);  // x sampling
    u32(&chlist, 1);  // y sampling
  }
  chlist.push_back('\0');
  attr(&b, "channels", "chlist", chlist);
  attr(&b, "compression", "compression", std::string(1, char(compression)));
  std::string box;
  for (uint32_t v : {0u, 0u, uint32_t(width - 1), uint32_t(height - 1)}) u32(&box, v);
  attr(&b, "dataWindow", "box2i", box);
  attr(&b, "displayWindow", "box2i", box);
  attr(&b, "lineOrder", "lineOrder", std::string(1, '\0'));
  b.push_back('\0');  // end of header
  const size_t chunks = size_t((height + lines_per_chunk - 1) / lines_per_chunk);
  const uint64_t table_end = b.size() + 8 * chunks;
  for (size_t i = 0; i < chunks; ++i)
    for (int k = 0; k < 8; ++k) b.push_back(char((table_end >> (8 * k)) & 0xff));
  return b;
}

void spit(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

}  // namespace

TEST_CASE("G-buffer EXR reader refuses an 8192x8192 NONE header with no pixel data from its size", "[formats]") {
  const std::string path = test::scratchDir("exr_header_only") + "/crafted.exr";
  const std::string bytes =
      headerOnlyExr(8192, 8192, {{"GB0", 0}, {"GB1", 0}, {"GB2", 0}, {"GB3", 0}, {"Z", 0}}, 0, 1);
  REQUIRE(bytes.size() < 70 * 1024);  // the crafted file of the report: about 66 KB
  spit(path, bytes);
  GBuffer g;
  std::string err;
  CHECK_FALSE(readGBufferExr(path, &g, &err));
  // 8192 chunks of 8192 x 5 UINT samples: 8192 * (8 + 8) bytes of tables and headers + 1.34 GB data.
  const int64_t implied = int64_t(bytes.size()) - 8 * 8192 + 8192 * 16 + int64_t(8192) * 8192 * 20;
  CHECK_THAT(err, Catch::Contains("truncated file: its header implies at least " + std::to_string(implied) + " bytes"));
  CHECK(g.gb0.empty());  // nothing was allocated for the image
}

TEST_CASE("float EXR reader refuses a ZIP header whose chunks cannot fit in the file", "[formats]") {
  const std::string path = test::scratchDir("exr_header_only_zip") + "/crafted.exr";
  // 4096 x 4096 HALF RGBA, ZIP (16 lines a chunk): 256 chunks need 256 * 8 bytes of chunk headers.
  spit(path, headerOnlyExr(4096, 4096, {{"A", 1}, {"B", 1}, {"G", 1}, {"R", 1}}, 3, 16));
  FloatImage img;
  std::string err;
  CHECK_FALSE(readFloatExr(path, &img, &err));
  CHECK_THAT(err, Catch::StartsWith(path + ": truncated file: its header implies at least"));
}

TEST_CASE("EXR readers still read a file exactly as large as its header implies", "[formats]") {
  // A 3x2 G-buffer written by the project: ZIP, so only tables and chunk headers are implied.
  const std::string path = test::scratchDir("exr_exact") + "/small.exr";
  GBuffer g;
  g.resize(3, 2);
  g.camera.world_to_ndc = glm::dmat4(1.0);
  std::string err;
  REQUIRE(writeGBufferExr(path, g, &err));
  GBuffer back;
  REQUIRE(readGBufferExr(path, &back, &err));
  CHECK(back.width == 3);
  CHECK(back.height == 2);
}

TEST_CASE("G-buffer EXR reader rejects a deep scanline file (made here with OpenEXR)", "[formats]") {
  const std::string path = test::scratchDir("exr_deep") + "/deep.exr";
  {
    Imf::Header h(4, 4);
    h.setType(Imf::DEEPSCANLINE);
    h.compression() = Imf::ZIPS_COMPRESSION;
    h.channels().insert("Z", Imf::Channel(Imf::FLOAT));
    Imf::DeepScanLineOutputFile out(path.c_str(), h);
    std::vector<unsigned> counts(16, 1);
    std::vector<float> z(16, 1.0f);
    std::vector<float*> ptrs(16);
    for (size_t i = 0; i < 16; ++i) ptrs[i] = &z[i];
    Imf::DeepFrameBuffer fb;
    fb.insertSampleCountSlice(Imf::Slice(Imf::UINT, reinterpret_cast<char*>(counts.data()), sizeof(unsigned),
                                         sizeof(unsigned) * 4));
    fb.insert("Z", Imf::DeepSlice(Imf::FLOAT, reinterpret_cast<char*>(ptrs.data()), sizeof(float*),
                                  sizeof(float*) * 4, sizeof(float)));
    out.setFrameBuffer(fb);
    out.writePixels(4);
  }
  GBuffer g;
  std::string err;
  CHECK_FALSE(readGBufferExr(path, &g, &err));
  CHECK_THAT(err, Catch::StartsWith(path + ": ") && Catch::Contains("deep"));
}
