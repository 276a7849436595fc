// scene/exr_io.cpp — bounded EXR header pre-check: parses the header before OpenEXR allocates.
#include "scene/exr_io.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "scene/gbuffer.h"
#include "scene/printable_text.h"

namespace tileshade::exr {

namespace {

constexpr uint32_t kMagic = 20000630;      // 0x76 0x2f 0x31 0x01, little-endian
constexpr uint32_t kTiledFlag = 0x200;
constexpr uint32_t kLongNamesFlag = 0x400;
constexpr uint32_t kNonImageFlag = 0x800;  // deep data
constexpr uint32_t kMultiPartFlag = 0x1000;
constexpr uint32_t kKnownFlags = kTiledFlag | kLongNamesFlag | kNonImageFlag | kMultiPartFlag;
constexpr int64_t kMaxParsedAttribute = int64_t(16) << 20;

/// Sequential reader over a FILE* that knows the file size and never reads past it.
class HeaderReader {
 public:
  HeaderReader(std::FILE* f, int64_t size) : f_(f), size_(size) {}
  int64_t pos() const { return pos_; }
  int64_t remaining() const { return size_ - pos_; }
  bool bytes(void* dst, int64_t n) {
    if (n < 0 || n > remaining()) return false;
    if (n > 0 && std::fread(dst, 1, size_t(n), f_) != size_t(n)) return false;
    pos_ += n;
    return true;
  }
  bool skip(int64_t n) {
    if (n < 0 || n > remaining()) return false;
    if (fseeko(f_, off_t(pos_ + n), SEEK_SET) != 0) return false;
    pos_ += n;
    return true;
  }
  bool u32(uint32_t* v) {
    unsigned char b[4];
    if (!bytes(b, 4)) return false;
    *v = uint32_t(b[0]) | uint32_t(b[1]) << 8 | uint32_t(b[2]) << 16 | uint32_t(b[3]) << 24;
    return true;
  }
  /// A NUL-terminated string of at most max_len characters; false if longer or at end of file.
  bool cstr(std::string* s, size_t max_len) {
    s->clear();
    for (;;) {
      char c;
      if (!bytes(&c, 1)) return false;
      if (c == 0) return true;
      if (s->size() >= max_len) return false;
      s->push_back(c);
    }
  }

 private:
  std::FILE* f_;
  int64_t size_;
  int64_t pos_ = 0;
};

std::string printable(const std::string& s) { return printableText(s); }

/// Encoded size of the fixed-size attribute types OpenEXR 3.1 knows. OpenEXR reads those values by
/// their natural size and ignores the declared one, so the two must agree or OpenEXR and this
/// pre-check would walk the header differently. -1: size-delimited (string, vectors, opaque).
int64_t naturalSize(const std::string& type) {
  static const std::pair<const char*, int64_t> table[] = {
      {"int", 4},          {"float", 4},        {"double", 8},      {"box2i", 16},      {"box2f", 16},
      {"v2i", 8},          {"v2f", 8},          {"v2d", 16},        {"v3i", 12},        {"v3f", 12},
      {"v3d", 24},         {"m33f", 36},        {"m33d", 72},       {"m44f", 64},       {"m44d", 128},
      {"compression", 1},  {"lineOrder", 1},    {"envmap", 1},      {"deepImageState", 1},
      {"tiledesc", 9},     {"chromaticities", 32}, {"keycode", 28}, {"timecode", 8},    {"rational", 8}};
  for (const auto& [name, size] : table)
    if (type == name) return size;
  return -1;
}

int32_t le32(const unsigned char* p) {
  return int32_t(uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24);
}

int linesPerChunk(int compression) {
  switch (compression) {
    case 0: case 1: case 2: return 1;    // NONE, RLE, ZIPS
    case 3: case 5: return 16;           // ZIP, PXR24
    case 4: case 6: case 7: case 8: return 32;  // PIZ, B44, B44A, DWAA
    case 9: return 256;                  // DWAB
    default: return 0;
  }
}

int64_t levelSize(int64_t full, int level, bool round_up) {
  int64_t s = round_up ? (full + (int64_t(1) << level) - 1) >> level : full >> level;
  return s < 1 ? 1 : s;
}

int numLevels(int64_t full, bool round_up) {
  int n = 0;
  while ((int64_t(1) << n) < full) ++n;  // ceil(log2)
  if (!round_up && (int64_t(1) << n) != full) --n;  // floor(log2)
  return n + 1;
}

struct HeaderFields {
  bool have_channels = false, have_compression = false, have_window = false, have_tiles = false;
  std::vector<ChannelInfo> channels;
  int compression = -1;
  int32_t box[4] = {0, 0, 0, 0};
  uint32_t tile_x = 0, tile_y = 0;
  int level_mode = 0, rounding = 0;
  std::string type;
};

bool parseChannels(const std::vector<unsigned char>& v, std::vector<ChannelInfo>* out, std::string* what) {
  size_t i = 0;
  for (;;) {
    if (i >= v.size()) { *what = "channel list is truncated"; return false; }
    if (v[i] == 0) {
      if (i + 1 != v.size()) { *what = "corrupt header: channel list size does not match its contents"; return false; }
      return true;
    }
    ChannelInfo c;
    while (i < v.size() && v[i] != 0) c.name.push_back(char(v[i++]));
    ++i;
    if (c.name.size() > 255 || i + 16 > v.size()) { *what = "channel list is corrupt"; return false; }
    c.pixel_type = le32(&v[i]);
    c.x_sampling = le32(&v[i + 8]);
    c.y_sampling = le32(&v[i + 12]);
    i += 16;
    if (c.pixel_type < 0 || c.pixel_type > 2) {
      *what = "channel " + printable(c.name) + " has unknown pixel type " + std::to_string(c.pixel_type);
      return false;
    }
    if (c.x_sampling < 1 || c.y_sampling < 1) {
      *what = "channel " + printable(c.name) + " has invalid sampling";
      return false;
    }
    out->push_back(std::move(c));
  }
}

/// Reads one header's attributes; *empty is set when the header has none (multipart terminator).
bool readHeader(HeaderReader& r, size_t max_name, HeaderFields* h, bool* empty, std::string* what) {
  *empty = true;
  for (;;) {
    std::string name, type;
    if (!r.cstr(&name, max_name)) { *what = "header is truncated or has an over-long attribute name"; return false; }
    if (name.empty()) return true;
    *empty = false;
    if (!r.cstr(&type, max_name)) { *what = "attribute '" + printable(name) + "' has a corrupt type name"; return false; }
    uint32_t usize = 0;
    if (!r.u32(&usize)) { *what = "header is truncated"; return false; }
    const int64_t size = int32_t(usize);
    if (size < 0) {
      *what = "corrupt header: attribute '" + printable(name) + "' has a negative size (" + std::to_string(size) + ")";
      return false;
    }
    if (size > r.remaining()) {
      *what = "corrupt or truncated header: attribute '" + printable(name) + "' declares " + std::to_string(size) +
              " bytes but only " + std::to_string(r.remaining()) + " remain in the file";
      return false;
    }
    const int64_t natural = naturalSize(type);
    if (natural >= 0 && size != natural) {
      *what = "corrupt header: attribute '" + printable(name) + "' of type " + printable(type) + " has size " +
              std::to_string(size) + ", expected " + std::to_string(natural);
      return false;
    }
    if (type == "preview") {  // OpenEXR allocates width * height * 4 bytes from these two fields
      unsigned char wh[8];
      if (size < 8 || !r.bytes(wh, 8)) { *what = "corrupt header: preview attribute is truncated"; return false; }
      const int64_t pw = uint32_t(le32(wh)), ph = uint32_t(le32(wh + 4));
      // Compared without overflow: pw * ph * 4 must equal size - 8 exactly.
      const int64_t preview_pixels = int64_t(size - 8) / 4;
      const bool no_preview = pw == 0 || ph == 0;
      if ((size - 8) % 4 != 0 || (no_preview ? preview_pixels != 0 : (preview_pixels % pw != 0 || preview_pixels / pw != ph))) {
        *what = "corrupt header: preview image size does not match its attribute size";
        return false;
      }
      if (!r.skip(size - 8)) { *what = "header is truncated"; return false; }
      continue;
    }
    // Every chlist is parsed, not only "channels": OpenEXR reads a channel list by its contents and
    // ignores the declared size, so one whose contents disagree with its size (under any name)
    // would make OpenEXR walk the rest of the header differently from this pre-check.
    const bool wanted = type == "chlist" || (name == "compression" && type == "compression") ||
                        (name == "dataWindow" && type == "box2i") || (name == "tiles" && type == "tiledesc") ||
                        (name == "type" && type == "string");
    if (!wanted) {
      if (!r.skip(size)) { *what = "header is truncated"; return false; }
      continue;
    }
    if (size > kMaxParsedAttribute) { *what = "attribute '" + printable(name) + "' is absurdly large (" + std::to_string(size) + " bytes)"; return false; }
    std::vector<unsigned char> v(static_cast<size_t>(size));
    if (!r.bytes(v.data(), size)) { *what = "header is truncated"; return false; }
    if (type == "chlist") {
      std::vector<ChannelInfo> list;
      if (!parseChannels(v, &list, what)) {
        if (name != "channels") *what = "attribute '" + printable(name) + "': " + *what;
        return false;
      }
      if (name == "channels") {
        h->channels = std::move(list);
        h->have_channels = true;
      }
    } else if (name == "compression") {
      if (size < 1) { *what = "compression attribute is empty"; return false; }
      h->compression = v[0];
      h->have_compression = true;
    } else if (name == "dataWindow") {
      if (size < 16) { *what = "dataWindow attribute is truncated"; return false; }
      for (int k = 0; k < 4; ++k) h->box[k] = le32(&v[size_t(4 * k)]);
      h->have_window = true;
    } else if (name == "tiles") {
      if (size < 9) { *what = "tiles attribute is truncated"; return false; }
      h->tile_x = uint32_t(le32(&v[0]));
      h->tile_y = uint32_t(le32(&v[4]));
      h->level_mode = v[8] & 0x0f;
      h->rounding = v[8] >> 4;
      h->have_tiles = true;
    } else {
      h->type.assign(v.begin(), v.end());
    }
  }
}

}  // namespace

const ChannelInfo* ProbeResult::find(const std::string& name) const {
  for (const ChannelInfo& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

namespace {

/// Opens `path` for reading after checking it is a non-empty regular file.
std::FILE* openRegularFile(const std::string& path, int64_t* file_size, std::string* what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) { *what = std::string("cannot open: ") + std::strerror(errno); return nullptr; }
  if (S_ISDIR(st.st_mode)) { *what = "is a directory, not a file"; return nullptr; }
  if (!S_ISREG(st.st_mode)) { *what = "not a regular file"; return nullptr; }
  *file_size = int64_t(st.st_size);
  if (*file_size == 0) { *what = "empty file (not an OpenEXR file)"; return nullptr; }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) *what = std::string("cannot open: ") + std::strerror(errno);
  return f;
}

/// The magic number and the version field (2, known flags, no deep single part).
bool readVersion(HeaderReader& r, uint32_t* version, std::string* what) {
  uint32_t magic = 0;
  if (!r.u32(&magic) || magic != kMagic) { *what = "not an OpenEXR file (bad magic number)"; return false; }
  if (!r.u32(version)) { *what = "truncated OpenEXR file (no version field)"; return false; }
  if ((*version & 0xff) != 2) { *what = "unsupported OpenEXR version " + std::to_string(*version & 0xff); return false; }
  if (*version & ~(kKnownFlags | 0xffu)) { *what = "unknown OpenEXR version flags"; return false; }
  if ((*version & kNonImageFlag) && !(*version & kMultiPartFlag)) {
    *what = "deep data is not supported (flat images only)";
    return false;
  }
  return true;
}

/// The header of a single-part flat image (a multipart file must hold exactly one part), with
/// every attribute the reader needs; *tiled from the version flag or the part type.
bool readSinglePartHeader(HeaderReader& r, uint32_t version, HeaderFields* h, int* parts, bool* tiled,
                          std::string* what) {
  const bool multipart = version & kMultiPartFlag;
  const size_t max_name = 255;  // lenient about the long-names flag; OpenEXR re-checks
  bool empty = false;
  if (!readHeader(r, max_name, h, &empty, what)) return false;
  if (empty) { *what = "header has no attributes"; return false; }
  *parts = 1;
  if (multipart) {
    for (;;) {
      HeaderFields other;
      if (!readHeader(r, max_name, &other, &empty, what)) return false;
      if (empty) break;
      ++*parts;
    }
  }
  if (*parts > 1) { *what = "multipart file with " + std::to_string(*parts) + " parts (only single-part files are supported)"; return false; }
  if (h->type == "deepscanline" || h->type == "deeptile") { *what = "deep data is not supported (part type " + printable(h->type) + ")"; return false; }
  if (multipart && h->type != "scanlineimage" && h->type != "tiledimage") {
    *what = h->type.empty() ? "part has no type attribute" : "unsupported part type '" + printable(h->type) + "'";
    return false;
  }
  *tiled = multipart ? h->type == "tiledimage" : bool(version & kTiledFlag);
  if (!h->have_channels) { *what = "header has no channel list"; return false; }
  if (!h->have_compression) { *what = "header has no compression attribute"; return false; }
  if (!h->have_window) { *what = "header has no dataWindow"; return false; }
  if (*tiled && !h->have_tiles) { *what = "tiled file without a tiles attribute"; return false; }
  return true;
}

/// The chunks of a w x ht image (tiles of every level, or scanline blocks) and the pixels of one.
bool countChunks(const HeaderFields& h, bool tiled, int64_t w, int64_t ht, int64_t* chunks, int64_t* chunk_pixels,
                 std::string* what) {
  *chunks = 0;
  if (!tiled) {
    const int lpc = linesPerChunk(h.compression);
    *chunks = (ht + lpc - 1) / lpc;
    *chunk_pixels = w * lpc;
    return true;
  }
  if (h.tile_x < 1 || h.tile_y < 1 || h.tile_x > uint32_t(kMaxTileSide) || h.tile_y > uint32_t(kMaxTileSide)) {
    *what = "invalid tile size " + std::to_string(h.tile_x) + "x" + std::to_string(h.tile_y);
    return false;
  }
  if (h.level_mode > 2 || h.rounding > 1) { *what = "invalid tile level mode"; return false; }
  const bool up = h.rounding == 1;
  const int64_t tx = h.tile_x, ty = h.tile_y;
  auto tilesX = [&](int l) { return (levelSize(w, l, up) + tx - 1) / tx; };
  auto tilesY = [&](int l) { return (levelSize(ht, l, up) + ty - 1) / ty; };
  if (h.level_mode == 0) {
    *chunks = tilesX(0) * tilesY(0);
  } else if (h.level_mode == 1) {
    const int n = numLevels(std::max(w, ht), up);
    for (int l = 0; l < n; ++l) *chunks += tilesX(l) * tilesY(l);
  } else {
    int64_t sx = 0, sy = 0;
    for (int l = 0; l < numLevels(w, up); ++l) sx += tilesX(l);
    for (int l = 0; l < numLevels(ht, up); ++l) sy += tilesY(l);
    *chunks = sx * sy;
  }
  *chunk_pixels = tx * ty;
  // InputFile reads tiled files through a buffer of one full-width row of tiles.
  if (w * ty > kMaxPixels) { *what = "tile rows too large for the image width"; return false; }
  return true;
}

/// The smallest file this header can describe: the offset table, every chunk's own header (y, size;
/// tiled: 4 tile coordinates, size), and for uncompressed data every sample of the first level.
/// Checked before OpenEXR allocates a frame buffer for the whole image.
bool checkFileHoldsChunks(const HeaderReader& r, const HeaderFields& h, bool tiled, int64_t w, int64_t ht,
                          int64_t chunks, int64_t file_size, std::string* what) {
  if (chunks > r.remaining() / 8) {
    *what = "truncated file: the chunk offset table (" + std::to_string(chunks) + " entries) does not fit";
    return false;
  }
  int64_t min_data = 0;
  if (h.compression == 0) {
    for (const ChannelInfo& c : h.channels)
      min_data += (w / c.x_sampling) * (ht / c.y_sampling) * (c.pixel_type == 1 ? 2 : 4);
  }
  const int64_t min_size = r.pos() + chunks * 8 + chunks * (tiled ? 20 : 8) + min_data;
  if (file_size < min_size) {
    *what = "truncated file: its header implies at least " + std::to_string(min_size) + " bytes (" +
            std::to_string(w) + "x" + std::to_string(ht) + ", " + std::to_string(chunks) + " chunks) but the file has " +
            std::to_string(file_size);
    return false;
  }
  return true;
}

}  // namespace

bool probeExrFile(const std::string& path, ProbeResult* out, std::string* what) {
  int64_t file_size = 0;
  std::FILE* f = openRegularFile(path, &file_size, what);
  if (!f) return false;
  struct Closer { std::FILE* f; ~Closer() { std::fclose(f); } } closer{f};
  HeaderReader r(f, file_size);
  uint32_t version = 0;
  HeaderFields h;
  int parts = 1;
  bool tiled = false;
  if (!readVersion(r, &version, what) || !readSinglePartHeader(r, version, &h, &parts, &tiled, what)) return false;
  if (linesPerChunk(h.compression) == 0) { *what = "unknown compression method " + std::to_string(h.compression); return false; }
  const int64_t w = int64_t(h.box[2]) - h.box[0] + 1, ht = int64_t(h.box[3]) - h.box[1] + 1;
  if (w < 1 || ht < 1) { *what = "empty or inverted data window"; return false; }
  if (w > kMaxDimension || ht > kMaxDimension || w * ht > kMaxPixels) {
    *what = "image too large: " + std::to_string(w) + "x" + std::to_string(ht) + " (limit " +
            std::to_string(kMaxDimension) + " per side and " + std::to_string(kMaxPixels) + " pixels)";
    return false;
  }
  int64_t bytes_per_pixel = 0;
  for (const ChannelInfo& c : h.channels) bytes_per_pixel += c.pixel_type == 1 ? 2 : 4;
  int64_t chunks = 0, chunk_pixels = 0;
  if (!countChunks(h, tiled, w, ht, &chunks, &chunk_pixels, what)) return false;
  if (bytes_per_pixel * chunk_pixels > kMaxChunkBytes) {
    *what = "chunks too large (" + std::to_string(bytes_per_pixel * chunk_pixels) + " bytes each)";
    return false;
  }
  if (!checkFileHoldsChunks(r, h, tiled, w, ht, chunks, file_size, what)) return false;
  out->parts = parts;
  out->tiled = tiled;
  out->min_x = h.box[0];
  out->min_y = h.box[1];
  out->width = int(w);
  out->height = int(ht);
  out->compression = h.compression;
  out->tile_x = h.tile_x;
  out->tile_y = h.tile_y;
  out->level_mode = h.level_mode;
  out->rounding = h.rounding;
  out->channels = std::move(h.channels);
  return true;
}

}  // namespace tileshade::exr
