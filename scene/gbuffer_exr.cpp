// scene/gbuffer_exr.cpp — G-buffer OpenEXR reader (scanline/tiled, validating) and atomic writer.
#include <cmath>
#include <exception>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>

#include "scene/atomic_file.h"
#include "scene/camera.h"
#include "scene/exr_io.h"
#include "scene/gbuffer.h"
#include "scene/printable_text.h"

namespace tileshade {

void GBuffer::resize(int w, int h) {
  width = w;
  height = h;
  const size_t n = size_t(w) * size_t(h);
  for (std::vector<uint32_t>* c : {&gb0, &gb1, &gb2, &gb3, &z}) c->assign(n, 0u);
}

namespace {

constexpr const char* kChannelNames[5] = {"GB0", "GB1", "GB2", "GB3", "Z"};

std::vector<uint32_t>* channelVector(GBuffer* g, int i) {
  std::vector<uint32_t>* v[5] = {&g->gb0, &g->gb1, &g->gb2, &g->gb3, &g->z};
  return v[i];
}
const std::vector<uint32_t>* channelVector(const GBuffer& g, int i) {
  const std::vector<uint32_t>* v[5] = {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z};
  return v[i];
}

template <typename M>
glm::dmat4 toGlm(const M& x) {
  glm::dmat4 m(1.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) m[i][j] = double(x[i][j]);
  return m;
}

/// Finds a camera matrix stored as M44f (standard) or M44d; false with *what if absent/mistyped.
bool readMatrix(const Imf::Header& h, const char* name, glm::dmat4* out, std::string* what) {
  if (const auto* f = h.findTypedAttribute<Imf::M44fAttribute>(name)) {
    *out = toGlm(f->value());
    return true;
  }
  if (const auto* d = h.findTypedAttribute<Imf::M44dAttribute>(name)) {
    *out = toGlm(d->value());
    return true;
  }
  if (auto it = h.find(name); it != h.end()) {
    *what = std::string("camera attribute ") + name + " has type " + printableText(it.attribute().typeName()) + ", expected m44f";
    return false;
  }
  *what = std::string("missing camera attribute ") + name;
  return false;
}

bool readHeaderFields(const Imf::Header& h, GBuffer* out, std::string* what) {
  if (!readMatrix(h, "worldToCamera", &out->camera.world_to_camera, what)) return false;
  if (!readMatrix(h, "worldToNDC", &out->camera.world_to_ndc, what)) return false;
  CameraRelative rel;
  std::string cam_err;
  if (!makeCameraRelative(out->camera, &rel, &cam_err)) {
    *what = "invalid camera: " + cam_err;
    return false;
  }
  out->irradiance_scale = 1.0;
  if (auto it = h.find("irradianceScale"); it != h.end()) {
    const Imf::Attribute* a = &it.attribute();
    double s = 0.0;
    if (const auto* f = dynamic_cast<const Imf::FloatAttribute*>(a)) {
      s = f->value();
    } else if (const auto* d = dynamic_cast<const Imf::DoubleAttribute*>(a)) {
      s = d->value();
    } else {
      *what = std::string("attribute irradianceScale has type ") + printableText(a->typeName()) + ", expected float";
      return false;
    }
    if (!std::isfinite(s) || s < 0.0) {
      *what = "attribute irradianceScale must be finite and >= 0 (got " + std::to_string(s) + ")";
      return false;
    }
    out->irradiance_scale = s;
  }
  return true;
}

bool readImpl(const std::string& path, GBuffer* out, std::string* what) {
  exr::ProbeResult probe;
  if (!exr::probeExrFile(path, &probe, what)) return false;
  for (const char* name : kChannelNames) {
    const exr::ChannelInfo* c = probe.find(name);
    if (!c) {
      *what = std::string("missing channel ") + name + " (a G-buffer needs UINT channels GB0, GB1, GB2, GB3, Z)";
      return false;
    }
    if (c->pixel_type != 0) {
      *what = std::string("channel ") + name + " is " + exr::pixelTypeName(c->pixel_type) + ", expected UINT";
      return false;
    }
    if (c->x_sampling != 1 || c->y_sampling != 1) {
      *what = std::string("channel ") + name + " is subsampled (" + std::to_string(c->x_sampling) + "x" +
              std::to_string(c->y_sampling) + "); G-buffer channels must have sampling 1";
      return false;
    }
  }
  exr::configureOpenExrLimits();
  Imf::InputFile file(path.c_str());
  const Imf::Header& h = file.header();
  if (!exr::agreesWithProbe(h, probe, what)) return false;
  const Imath::Box2i dw = h.dataWindow();
  if (!readHeaderFields(h, out, what)) return false;
  out->resize(probe.width, probe.height);
  Imf::FrameBuffer fb;
  for (int i = 0; i < 5; ++i)
    fb.insert(kChannelNames[i], Imf::Slice::Make(Imf::UINT, channelVector(out, i)->data(), dw, sizeof(uint32_t),
                                                 sizeof(uint32_t) * size_t(probe.width)));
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

bool readGBufferExr(const std::string& path, GBuffer* out, std::string* err) {
  std::string what;
  bool ok = false;
  try {
    ok = readImpl(path, out, &what);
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

std::string gbufferSizeProblem(int64_t width, int64_t height) {
  if (width < 1 || height < 1 || width > kMaxDimension || height > kMaxDimension || width * height > kMaxPixels)
    return "cannot write a G-buffer of size " + std::to_string(width) + "x" + std::to_string(height) + " (limit " +
           std::to_string(kMaxPixels) + " pixels, " + std::to_string(kMaxDimension) + " per side)";
  return "";
}

FileWriter gbufferExrWriter(const GBuffer& g) {
  return [&g](int fd, std::string* werr) {
    if (std::string why = gbufferSizeProblem(g.width, g.height); !why.empty()) {
      *werr = why;
      return false;
    }
    for (int i = 0; i < 5; ++i) {
      if (channelVector(g, i)->size() != g.pixelCount()) {
        *werr = std::string("channel ") + kChannelNames[i] + " has " + std::to_string(channelVector(g, i)->size()) +
                " words, expected " + std::to_string(g.pixelCount());
        return false;
      }
    }
    if (!std::isfinite(g.irradiance_scale) || g.irradiance_scale < 0.0) {
      *werr = "irradiance_scale must be finite and >= 0";
      return false;
    }
    try {
      Imf::Header header(g.width, g.height);
      header.compression() = Imf::ZIP_COMPRESSION;
      for (const char* name : kChannelNames) header.channels().insert(name, Imf::Channel(Imf::UINT));
      Imath::M44f wc, wn;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          wc[i][j] = float(g.camera.world_to_camera[i][j]);
          wn[i][j] = float(g.camera.world_to_ndc[i][j]);
        }
      header.insert("worldToCamera", Imf::M44fAttribute(wc));
      header.insert("worldToNDC", Imf::M44fAttribute(wn));
      header.insert("irradianceScale", Imf::FloatAttribute(float(g.irradiance_scale)));
      exr::CheckedOStream os(fd, "output");
      if (!os.isOpen()) return os.finish(werr);
      {
        Imf::OutputFile out(os, header);
        Imf::FrameBuffer fb;
        const Imath::Box2i dw = header.dataWindow();
        for (int i = 0; i < 5; ++i)
          fb.insert(kChannelNames[i], Imf::Slice::Make(Imf::UINT, channelVector(g, i)->data(), dw, sizeof(uint32_t),
                                                       sizeof(uint32_t) * size_t(g.width)));
        out.setFrameBuffer(fb);
        out.writePixels(g.height);
      }  // the destructor writes the offset table; CheckedOStream records any failure
      return os.finish(werr);
    } catch (const std::exception& e) {
      *werr = exr::oneLine(e.what());
      return false;
    }
  };
}

bool writeGBufferExr(const std::string& path, const GBuffer& g, std::string* err) {
  return writeFileAtomically(path, gbufferExrWriter(g), err);
}

}  // namespace tileshade
