// scene/hdr_image.cpp — exact fp16 conversions, the HDR store rule, HALF RGBA writer, float reader.
#include "scene/hdr_image.h"

#include <cstring>
#include <exception>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>

#include "scene/atomic_file.h"
#include "scene/exr_io.h"
#include "scene/gbuffer.h"

namespace tileshade {

namespace {
uint32_t bitsOf(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
float floatOf(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
}  // namespace

uint16_t floatToHalf(float f) {
  const uint32_t x = bitsOf(f);
  const uint16_t sign = uint16_t((x >> 16) & 0x8000u);
  const uint32_t a = x & 0x7fffffffu;
  if (a > 0x7f800000u) return uint16_t(sign | 0x7e00u | ((a >> 13) & 0x3ffu));  // NaN: quiet, payload top bits
  if (a >= 0x477ff000u) return uint16_t(sign | 0x7c00u);  // >= 65520 (the tie rounds to even: Inf), or Inf
  if (a >= 0x38800000u) {                                 // normal half: rebias, round to nearest even
    const uint32_t v = a - 0x38000000u;
    return uint16_t(sign | ((v + 0xfffu + ((v >> 13) & 1u)) >> 13));
  }
  if (a <= 0x33000000u) return sign;  // <= 2^-25: rounds to (signed) zero; 2^-25 is a tie to even 0
  // Half subnormal: value = m * 2^(e - 150), half units are 2^-24, so q = m >> (126 - e).
  const uint32_t e = a >> 23;
  const uint32_t m = (a & 0x7fffffu) | 0x800000u;
  const uint32_t shift = 126u - e;  // 14..24
  uint32_t q = m >> shift;
  const uint32_t rem = m & ((1u << shift) - 1u);
  const uint32_t halfway = 1u << (shift - 1u);
  if (rem > halfway || (rem == halfway && (q & 1u))) ++q;  // may carry into the smallest normal
  return uint16_t(sign | q);
}

float halfToFloat(uint16_t h) {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  const uint32_t e = (h >> 10) & 0x1fu;
  const uint32_t m = h & 0x3ffu;
  if (e == 0) {
    const float v = float(m) * 0x1p-24f;  // exact: m < 2^10
    return floatOf(bitsOf(v) | sign);
  }
  if (e == 31) {
    // Inf, or NaN with the payload kept and the quiet bit set (as VCVTPH2PS does).
    return floatOf(sign | 0x7f800000u | (m << 13) | (m ? 0x400000u : 0u));
  }
  return floatOf(sign | ((e + 112u) << 23) | (m << 13));
}

uint16_t storeHalf(float f) {
  float y = f > 0.0f ? f : 0.0f;      // max(x, 0): NaN and negatives (and -0) become +0
  y = y < kHalfMax ? y : kHalfMax;    // min(x, 65504): +Inf becomes 65504
  return floatToHalf(y);
}

FileWriter hdrExrWriter(const HdrImage& image) {
  return [&image](int fd, std::string* werr) {
    if (image.width < 1 || image.height < 1 || image.width > kMaxDimension || image.height > kMaxDimension ||
        int64_t(image.width) * image.height > kMaxPixels) {
      *werr = "cannot write an image of size " + std::to_string(image.width) + "x" + std::to_string(image.height);
      return false;
    }
    const size_t n = size_t(image.width) * size_t(image.height);
    if (image.rgba.size() != 4 * n) {
      *werr = "image has " + std::to_string(image.rgba.size()) + " values, expected " + std::to_string(4 * n);
      return false;
    }
    try {
      Imf::Header header(image.width, image.height);
      header.compression() = Imf::ZIP_COMPRESSION;
      static const char* const names[4] = {"R", "G", "B", "A"};
      for (const char* c : names) header.channels().insert(c, Imf::Channel(Imf::HALF));
      exr::CheckedOStream os(fd, "output");
      if (!os.isOpen()) return os.finish(werr);
      {
        Imf::OutputFile out(os, header);
        Imf::FrameBuffer fb;
        const Imath::Box2i dw = header.dataWindow();
        for (int c = 0; c < 4; ++c)
          fb.insert(names[c], Imf::Slice::Make(Imf::HALF, image.rgba.data() + c, dw, 4 * sizeof(uint16_t),
                                               4 * sizeof(uint16_t) * size_t(image.width)));
        out.setFrameBuffer(fb);
        out.writePixels(image.height);
      }
      return os.finish(werr);
    } catch (const std::exception& e) {
      *werr = exr::oneLine(e.what());
      return false;
    }
  };
}

bool writeHdrExr(const std::string& path, const HdrImage& image, std::string* err) {
  return writeFileAtomically(path, hdrExrWriter(image), err);
}

namespace {

bool readFloatImpl(const std::string& path, FloatImage* out, std::string* what) {
  exr::ProbeResult probe;
  if (!exr::probeExrFile(path, &probe, what)) return false;
  static const char* const names[4] = {"R", "G", "B", "A"};
  bool has_a = false;
  for (int c = 0; c < 4; ++c) {
    const exr::ChannelInfo* ch = probe.find(names[c]);
    if (!ch) {
      if (c == 3) break;
      *what = std::string("missing channel ") + names[c] + " (an RGB image needs channels R, G and B)";
      return false;
    }
    if (ch->x_sampling != 1 || ch->y_sampling != 1) {
      *what = std::string("channel ") + names[c] + " is subsampled (" + std::to_string(ch->x_sampling) + "x" +
              std::to_string(ch->y_sampling) + "); only full-resolution channels are supported";
      return false;
    }
    if (c == 3) has_a = true;
  }
  exr::configureOpenExrLimits();
  Imf::InputFile file(path.c_str());
  const Imf::Header& h = file.header();
  if (!exr::agreesWithProbe(h, probe, what)) return false;
  const Imath::Box2i dw = h.dataWindow();
  out->width = probe.width;
  out->height = probe.height;
  out->rgba.assign(size_t(probe.width) * size_t(probe.height) * 4, 0.0f);
  for (size_t i = 3; i < out->rgba.size(); i += 4) out->rgba[i] = 1.0f;
  Imf::FrameBuffer fb;
  for (int c = 0; c < (has_a ? 4 : 3); ++c)
    fb.insert(names[c], Imf::Slice::Make(Imf::FLOAT, out->rgba.data() + c, dw, 4 * sizeof(float),
                                         4 * sizeof(float) * size_t(probe.width)));
  file.setFrameBuffer(fb);
  try {
    file.readPixels(dw.min.y, dw.max.y);
  } catch (const std::exception& e) {
    *what = "corrupt or truncated pixel data: " + exr::oneLine(e.what());
    return false;
  }
  return true;
}

}  // namespace

bool readFloatExr(const std::string& path, FloatImage* out, std::string* err) {
  std::string what;
  bool ok = false;
  try {
    ok = readFloatImpl(path, out, &what);
  } catch (const std::bad_alloc&) {
    what = "out of memory";
  } catch (const std::exception& e) {
    what = "cannot read OpenEXR file: " + exr::oneLine(e.what());
  } catch (...) {
    what = "cannot read OpenEXR file: unknown error";
  }
  if (!ok && err) *err = path + ": " + what;
  return ok;
}

FloatImage toFloatImage(const HdrImage& image) {
  FloatImage f;
  f.width = image.width;
  f.height = image.height;
  f.rgba.resize(image.rgba.size());
  for (size_t i = 0; i < image.rgba.size(); ++i) f.rgba[i] = halfToFloat(image.rgba[i]);
  return f;
}

}  // namespace tileshade
