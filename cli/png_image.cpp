// cli/png_image.cpp — PNG encoding through libpng into memory, and base64.
#include "cli/png_image.h"

#include <csetjmp>

#include <png.h>

#include "scene/atomic_file.h"

namespace tileshade::cli {

namespace {
struct PngWriteState {
  std::vector<uint8_t>* out;
  std::string message;
};
void appendData(png_structp png, png_bytep data, png_size_t length) {
  auto* st = static_cast<PngWriteState*>(png_get_io_ptr(png));
  st->out->insert(st->out->end(), data, data + length);
}
void flushNothing(png_structp) {}
void onError(png_structp png, png_const_charp message) {
  auto* st = static_cast<PngWriteState*>(png_get_error_ptr(png));
  st->message = message;
  png_longjmp(png, 1);
}
void onWarning(png_structp, png_const_charp) {}
}  // namespace

bool encodePngRgba(const Rgba8Image& image, std::vector<uint8_t>* out, std::string* err) {
  if (image.width < 1 || image.height < 1 || image.rgba.size() != size_t(image.width) * size_t(image.height) * 4) {
    *err = "cannot encode an empty or inconsistent image as PNG";
    return false;
  }
  out->clear();
  PngWriteState st{out, {}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &st, onError, onWarning);
  if (!png) {
    *err = "libpng: cannot create a write struct";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  std::vector<png_const_bytep> rows(size_t(image.height));
  for (int y = 0; y < image.height; ++y) rows[size_t(y)] = image.at(0, y);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    *err = "libpng: " + (st.message.empty() ? std::string("cannot create an info struct") : st.message);
    return false;
  }
  png_set_write_fn(png, &st, appendData, flushNothing);
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGBA,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_rows(png, const_cast<png_bytepp>(rows.data()), png_uint_32(image.height));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool writePngRgba(const std::string& path, const Rgba8Image& image, std::string* err) {
  std::vector<uint8_t> bytes;
  std::string what;
  if (!encodePngRgba(image, &bytes, &what)) {
    *err = path + ": " + what;
    return false;
  }
  return writeBytesAtomically(path, std::string(bytes.begin(), bytes.end()), err);
}

std::string base64(const std::vector<uint8_t>& b) {
  static const char* const kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  s.reserve((b.size() + 2) / 3 * 4);
  for (size_t i = 0; i < b.size(); i += 3) {
    const uint32_t n = uint32_t(b[i]) << 16 | (i + 1 < b.size() ? uint32_t(b[i + 1]) << 8 : 0u) |
                       (i + 2 < b.size() ? uint32_t(b[i + 2]) : 0u);
    s += kAlphabet[(n >> 18) & 63];
    s += kAlphabet[(n >> 12) & 63];
    s += i + 1 < b.size() ? kAlphabet[(n >> 6) & 63] : '=';
    s += i + 2 < b.size() ? kAlphabet[n & 63] : '=';
  }
  return s;
}

}  // namespace tileshade::cli
