// tests/test_png_plot.cpp — the PNG encoder and line chart of cli/png_plot.h: file structure,
// chunk CRCs (computed here independently), decoded pixel size and content.
#include <zlib.h>

#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "cli/png_plot.h"

namespace tileshade::plot {
namespace {

uint32_t be32(const std::vector<uint8_t>& v, size_t at) {
  return uint32_t(v[at]) << 24 | uint32_t(v[at + 1]) << 16 | uint32_t(v[at + 2]) << 8 | uint32_t(v[at + 3]);
}

/// Bitwise CRC-32 (ISO-HDLC, the PNG polynomial), independent of zlib's table implementation.
uint32_t referenceCrc(const uint8_t* p, size_t n) {
  uint32_t c = 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

struct Chunk {
  std::string type;
  std::vector<uint8_t> data;
  bool crc_ok = false;
};

/// Splits a PNG after its signature into chunks; fails the test on a truncated file.
std::vector<Chunk> parseChunks(const std::vector<uint8_t>& png) {
  std::vector<Chunk> chunks;
  size_t at = 8;
  while (at < png.size()) {
    REQUIRE(at + 12 <= png.size());
    const uint32_t len = be32(png, at);
    REQUIRE(at + 12 + len <= png.size());
    Chunk c;
    c.type.assign(png.begin() + long(at + 4), png.begin() + long(at + 8));
    c.data.assign(png.begin() + long(at + 8), png.begin() + long(at + 8 + len));
    c.crc_ok = referenceCrc(png.data() + at + 4, 4 + len) == be32(png, at + 8 + len);
    chunks.push_back(std::move(c));
    at += 12 + len;
  }
  return chunks;
}

/// The decoded scanlines (filter byte + RGB per row) of a PNG's concatenated IDAT chunks.
std::vector<uint8_t> inflateIdat(const std::vector<Chunk>& chunks, size_t expected) {
  std::vector<uint8_t> z;
  for (const Chunk& c : chunks)
    if (c.type == "IDAT") z.insert(z.end(), c.data.begin(), c.data.end());
  std::vector<uint8_t> raw(expected + 16);
  uLongf raw_size = uLongf(raw.size());
  REQUIRE(uncompress(raw.data(), &raw_size, z.data(), uLong(z.size())) == Z_OK);
  raw.resize(raw_size);
  return raw;
}

bool containsColour(const std::vector<uint8_t>& raw, int width, int height, Rgb c) {
  const size_t stride = size_t(width) * 3 + 1;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const uint8_t* p = raw.data() + size_t(y) * stride + 1 + size_t(x) * 3;
      if (p[0] == c.r && p[1] == c.g && p[2] == c.b) return true;
    }
  return false;
}

}  // namespace

TEST_CASE("a small raster encodes to a valid PNG with the right pixels") {
  Raster r(7, 3, Rgb{10, 20, 30});
  r.set(6, 2, Rgb{200, 1, 2});
  const std::vector<uint8_t> png = encodePng(r);
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  REQUIRE(png.size() > 8);
  CHECK(std::equal(sig, sig + 8, png.begin()));
  const std::vector<Chunk> chunks = parseChunks(png);
  REQUIRE(chunks.size() >= 3);
  CHECK(chunks.front().type == "IHDR");
  CHECK(chunks.back().type == "IEND");
  CHECK(chunks.back().data.empty());
  for (const Chunk& c : chunks) CHECK(c.crc_ok);
  const Chunk& ihdr = chunks.front();
  REQUIRE(ihdr.data.size() == 13);
  CHECK(be32(ihdr.data, 0) == 7);
  CHECK(be32(ihdr.data, 4) == 3);
  CHECK(ihdr.data[8] == 8);  // bit depth
  CHECK(ihdr.data[9] == 2);  // RGB
  const std::vector<uint8_t> raw = inflateIdat(chunks, 3 * (1 + 7 * 3));
  REQUIRE(raw.size() == 3 * (1 + 7 * 3));
  for (int y = 0; y < 3; ++y) CHECK(raw[size_t(y) * 22] == 0);  // filter None
  CHECK(raw[1] == 10);
  CHECK(raw[2] == 20);
  CHECK(raw[3] == 30);
  CHECK(raw[2 * 22 + 1 + 6 * 3] == 200);
}

TEST_CASE("a line chart PNG holds its size and the curve colours") {
  const Rgb blue{31, 119, 180}, orange{230, 120, 20};
  LineChart chart;
  chart.title = "Overlay size sweep";
  chart.x_label = "overlay area (KiB)";
  chart.left_label = "frame ms";
  chart.right_label = "hit rate %";
  chart.series.push_back({"frame ms", blue, {13.4, 24, 32, 48, 64, 84.6}, {60, 45, 40, 35, 33, 30}, false});
  chart.series.push_back({"hit rate %", orange, {13.4, 24, 32, 48, 64, 84.6}, {0, 20, 40, 60, 70, 79}, true});
  chart.right_fixed = true;
  chart.width = 640;
  chart.height = 400;
  const Raster img = renderLineChart(chart);
  REQUIRE(img.width() == 640);
  REQUIRE(img.height() == 400);
  const std::vector<uint8_t> png = encodePng(img);
  const std::vector<Chunk> chunks = parseChunks(png);
  REQUIRE(chunks.size() >= 3);
  for (const Chunk& c : chunks) CHECK(c.crc_ok);
  CHECK(be32(chunks.front().data, 0) == 640);
  CHECK(be32(chunks.front().data, 4) == 400);
  const size_t expected = size_t(400) * (1 + 640 * 3);
  const std::vector<uint8_t> raw = inflateIdat(chunks, expected);
  REQUIRE(raw.size() == expected);
  CHECK(containsColour(raw, 640, 400, blue));
  CHECK(containsColour(raw, 640, 400, orange));
  CHECK(containsColour(raw, 640, 400, Rgb{0, 0, 0}));  // axes and tick labels
}

TEST_CASE("text draws glyph pixels and unknown characters fall back to '?'") {
  Raster a(40, 10, Rgb{255, 255, 255}), b(40, 10, Rgb{255, 255, 255});
  a.text(1, 1, "\x01", Rgb{0, 0, 0});
  b.text(1, 1, "?", Rgb{0, 0, 0});
  CHECK(a.rgb() == b.rgb());
  Raster c(40, 10, Rgb{255, 255, 255});
  c.text(1, 1, "10%", Rgb{0, 0, 0});
  CHECK(c.rgb() != Raster(40, 10, Rgb{255, 255, 255}).rgb());
  CHECK(Raster::textWidth("10%", 2) == (3 * 6 - 1) * 2);
}

TEST_CASE("tick labels keep the decimals of their step") {
  CHECK(formatTickLabel(2.5, 2.5) == "2.5");
  CHECK(formatTickLabel(10, 2.5) == "10.0");
  CHECK(formatTickLabel(20, 10) == "20");
  CHECK(formatTickLabel(0.2, 0.1) == "0.2");
}

TEST_CASE("nice ticks cover the range at a 1-2-5 step") {
  double lo = 13.4, hi = 84.6;
  const std::vector<double> t = niceTicks(&lo, &hi, 8);
  CHECK(lo <= 13.4);
  CHECK(hi >= 84.6);
  REQUIRE(t.size() >= 4);
  CHECK(t.front() == Approx(lo));
  CHECK(t.back() == Approx(hi));
  CHECK(t[1] - t[0] == Approx(10.0));
}

}  // namespace tileshade::plot
