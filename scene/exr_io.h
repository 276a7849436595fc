// scene/exr_io.h — shared OpenEXR helpers: a bounded header pre-check and a checked output stream.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <OpenEXR/ImfForward.h>
#include <OpenEXR/ImfIO.h>

namespace tileshade::exr {

/// Largest decode buffer (bytes of all channels of one chunk: a tile or a block of scanlines) that
/// a file may require; bounds what OpenEXR itself allocates per chunk.
constexpr int64_t kMaxChunkBytes = int64_t(256) << 20;

/// Largest tile side accepted (also set as OpenEXR's own limit).
constexpr int kMaxTileSide = 8192;

struct ChannelInfo {
  std::string name;
  int pixel_type = 0;  ///< 0 UINT, 1 HALF, 2 FLOAT (Imf::PixelType)
  int x_sampling = 1, y_sampling = 1;
};

/// What the pre-check learned from the first header.
struct ProbeResult {
  int parts = 1;
  bool tiled = false;
  int min_x = 0, min_y = 0;
  int width = 0, height = 0;
  int compression = 0;
  uint32_t tile_x = 0, tile_y = 0;
  int level_mode = 0, rounding = 0;
  std::vector<ChannelInfo> channels;
  const ChannelInfo* find(const std::string& name) const;
};

/// Parses the magic, version and header(s) of an EXR file itself, before OpenEXR sees it, and
/// rejects anything that is not a single-part flat image within the size limits of gbuffer.h, or
/// whose chunk offset table cannot fit in the file. On failure *what says why (no path prefix).
bool probeExrFile(const std::string& path, ProbeResult* out, std::string* what);

/// After OpenEXR has re-read the header itself: checks that it saw the same data window,
/// compression and tiling that the pre-check bounded (OpenEXR ignores some attribute sizes, so a
/// corrupt header could otherwise be read two ways).
bool agreesWithProbe(const Imf::Header& header, const ProbeResult& probe, std::string* what);

/// Sets OpenEXR's own header limits (max image and tile size) once per process.
void configureOpenExrLimits();

/// "UINT", "HALF", "FLOAT" or "type N".
std::string pixelTypeName(int pixel_type);

/// Makes an exception message one line, with non-printable bytes escaped (printable_text.h).
std::string oneLine(std::string s);

/// An Imf::OStream over an already open descriptor (an exclusive temporary of atomic_file.h; it
/// is duplicated, never opened by name) that remembers any failure, so a writer can detect errors
/// that OpenEXR swallows (its OutputFile destructor writes the offset table and ignores exceptions).
class CheckedOStream : public Imf::OStream {
 public:
  CheckedOStream(int fd, const std::string& name);
  ~CheckedOStream() override;
  bool isOpen() const { return file_ != nullptr; }
  void write(const char c[], int n) override;
  uint64_t tellp() override;
  void seekp(uint64_t pos) override;
  /// Flushes and closes; returns false (with *err) if any operation ever failed.
  bool finish(std::string* err);

 private:
  std::FILE* file_ = nullptr;
  std::string error_;
};

}  // namespace tileshade::exr
