// scene/exr_util.cpp — OpenEXR helpers: limits, header cross-check, messages, a checked OStream.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>

#include <OpenEXR/IexBaseExc.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfTileDescription.h>

#include "scene/exr_io.h"
#include "scene/gbuffer.h"
#include "scene/printable_text.h"

namespace tileshade::exr {

std::string pixelTypeName(int t) {
  switch (t) {
    case 0: return "UINT";
    case 1: return "HALF";
    case 2: return "FLOAT";
    default: return "type " + std::to_string(t);
  }
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return printableText(s);  // OpenEXR quotes names from the file: no escape sequences through
}

void configureOpenExrLimits() {
  static std::once_flag once;
  std::call_once(once, [] {
    Imf::Header::setMaxImageSize(kMaxDimension, kMaxDimension);
    Imf::Header::setMaxTileSize(kMaxTileSide, kMaxTileSide);
  });
}


bool agreesWithProbe(const Imf::Header& header, const ProbeResult& p, std::string* what) {
  const Imath::Box2i dw = header.dataWindow();
  bool same = dw.min.x == p.min_x && dw.min.y == p.min_y && int64_t(dw.max.x) - dw.min.x + 1 == p.width &&
              int64_t(dw.max.y) - dw.min.y + 1 == p.height && int(header.compression()) == p.compression &&
              header.hasTileDescription() == p.tiled;
  if (same && p.tiled) {
    const Imf::TileDescription& td = header.tileDescription();
    same = td.xSize == p.tile_x && td.ySize == p.tile_y && int(td.mode) == p.level_mode &&
           int(td.roundingMode) == p.rounding;
  }
  for (const ChannelInfo& c : p.channels) {
    const Imf::Channel* ch = header.channels().findChannel(c.name);
    same = same && ch && int(ch->type) == c.pixel_type && ch->xSampling == c.x_sampling &&
           ch->ySampling == c.y_sampling;
  }
  if (!same) *what = "corrupt header: attribute sizes and contents disagree";
  return same;
}

CheckedOStream::CheckedOStream(int fd, const std::string& name) : Imf::OStream(name.c_str()) {
  const int own = fd >= 0 ? ::fcntl(fd, F_DUPFD_CLOEXEC, 0) : -1;
  file_ = own >= 0 ? ::fdopen(own, "wb") : nullptr;
  if (!file_) {
    error_ = std::string("cannot open output stream: ") + std::strerror(errno);
    if (own >= 0) ::close(own);
  }
}

CheckedOStream::~CheckedOStream() {
  if (file_) std::fclose(file_);
}

void CheckedOStream::write(const char c[], int n) {
  if (!file_ || n < 0 || std::fwrite(c, 1, size_t(n), file_) != size_t(n)) {
    if (error_.empty()) error_ = std::string("write failed: ") + std::strerror(errno);
    throw Iex::IoExc(error_);
  }
}

uint64_t CheckedOStream::tellp() {
  const off_t p = file_ ? ftello(file_) : off_t(-1);
  if (p < 0) {
    if (error_.empty()) error_ = "tell failed";
    throw Iex::IoExc(error_);
  }
  return uint64_t(p);
}

void CheckedOStream::seekp(uint64_t pos) {
  if (!file_ || fseeko(file_, off_t(pos), SEEK_SET) != 0) {
    if (error_.empty()) error_ = std::string("seek failed: ") + std::strerror(errno);
    throw Iex::IoExc(error_);
  }
}

bool CheckedOStream::finish(std::string* err) {
  if (file_) {
    if (std::fflush(file_) != 0 && error_.empty()) error_ = std::string("write failed: ") + std::strerror(errno);
    if (std::fclose(file_) != 0 && error_.empty()) error_ = std::string("close failed: ") + std::strerror(errno);
    file_ = nullptr;
  }
  if (!error_.empty()) {
    *err = error_;
    return false;
  }
  return true;
}

}  // namespace tileshade::exr
