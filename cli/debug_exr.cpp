// cli/debug_exr.cpp — per-pixel debug layers from the per-subtile records, written with OpenEXR.
#include "cli/debug_exr.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfOutputFile.h>

#include "reference/reference_brdf.h"
#include "scene/atomic_file.h"
#include "scene/exr_io.h"

namespace tileshade::cli {

namespace {

struct Layer {
  std::string name;
  bool uint_type = false;
  std::vector<uint32_t> u;
  std::vector<float> f;
};

uint8_t byteOf(uint32_t w, int i) { return uint8_t(w >> (8 * i)); }

std::vector<Layer> buildLayers(const GBuffer& g, const api::FrameRecording& rec) {
  const size_t n = g.pixelCount();
  std::vector<Layer> layers;
  layers.reserve(64);  // add() hands out references: no reallocation
  auto add = [&](const std::string& name, bool is_uint) -> Layer& {
    layers.push_back(Layer{name, is_uint, {}, {}});
    if (is_uint) layers.back().u.assign(n, 0);
    else layers.back().f.assign(n, 0.0f);
    return layers.back();
  };
  Layer& key = add("debug.key", true);
  Layer& run = add("debug.runKey", true);
  Layer& res = add("debug.resolution", true);
  Layer& tl = add("debug.tileLights", true);
  Layer& sl = add("debug.subtileLights", true);
  Layer* pl = rec.pixelLights().empty() ? nullptr : &add("debug.pixelLights", true);
  Layer& cost = add("debug.costNs", false);
  Layer& tcost = add("debug.tileCostNs", false);
  Layer& miss = add("debug.cacheMiss", true);
  Layer& worker = add("debug.worker", true);
  Layer* errors = rec.options().validate_culling ? &add("debug.cullingErrors", true) : nullptr;
  Layer& alb_r = add("gbuffer.albedo.R", false);
  Layer& alb_g = add("gbuffer.albedo.G", false);
  Layer& alb_b = add("gbuffer.albedo.B", false);
  Layer& spec = add("gbuffer.specularAlbedo", false);
  Layer& nx = add("gbuffer.normal.X", false);
  Layer& ny = add("gbuffer.normal.Y", false);
  Layer& nz = add("gbuffer.normal.Z", false);
  Layer& smooth = add("gbuffer.smoothness", false);
  Layer& depth = add("gbuffer.depth", false);
  Layer& mat = add("gbuffer.material", true);
  Layer& mparam = add("gbuffer.materialParam", false);
  Layer& skyvis = add("gbuffer.skyVisibility", false);
  Layer& stencil = add("gbuffer.stencil", true);
  Layer& irr_r = add("gbuffer.irradiance.R", false);
  Layer& irr_g = add("gbuffer.irradiance.G", false);
  Layer& irr_b = add("gbuffer.irradiance.B", false);

  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      const size_t i = g.index(x, y);
      int t = 0, s = 0;
      api::FrameRecording::locate(x, y, rec.tilesX(), &t, &s);
      const api::SubtileRecord& r = rec.subtile(t, s);
      const api::TileRecord& tr = rec.tile(t);
      key.u[i] = r.key;
      run.u[i] = r.passes ? r.run_key : 0;
      res.u[i] = uint32_t(r.resolution);
      tl.u[i] = tr.lights;
      sl.u[i] = r.lights[api::kStageNormalCone];
      if (pl) pl->u[i] = rec.pixelLights()[i];
      cost.f[i] = float(r.cull_ns) + float(r.shade_ns);
      tcost.f[i] = float(tr.costNs());
      miss.u[i] = r.cache == api::CacheEvent::Miss ? 1u : 0u;
      worker.u[i] = uint32_t(tr.worker);
      if (errors) errors->u[i] = r.culling_errors;
      const uint32_t w0 = g.gb0[i], w1 = g.gb1[i], w2 = g.gb2[i], w3 = g.gb3[i], z = g.z[i];
      const bool sky = z >= kSkyThreshold;
      depth.f[i] = float(double(z >> 8) / double(0xFFFFFF));
      stencil.u[i] = z & 0xFFu;
      if (sky) continue;
      alb_r.f[i] = float(ref::srgbToLinear(byteOf(w1, 0)));
      alb_g.f[i] = float(ref::srgbToLinear(byteOf(w1, 1)));
      alb_b.f[i] = float(ref::srgbToLinear(byteOf(w1, 2)));
      spec.f[i] = float(byteOf(w1, 3) / 255.0);
      const glm::dvec3 nn = ref::robustNormalize(glm::dvec3(ref::decodeNormalComponent(byteOf(w0, 0)),
                                                            ref::decodeNormalComponent(byteOf(w0, 1)),
                                                            ref::decodeNormalComponent(byteOf(w0, 2))),
                                                 glm::dvec3(0.0, 0.0, 1.0));
      nx.f[i] = float(nn.x), ny.f[i] = float(nn.y), nz.f[i] = float(nn.z);
      smooth.f[i] = float(byteOf(w0, 3) / 255.0);
      skyvis.f[i] = float(byteOf(w2, 0) / 255.0);
      mparam.f[i] = float(byteOf(w2, 2) / 255.0);
      mat.u[i] = byteOf(w2, 3);
      irr_r.f[i] = float(byteOf(w3, 0) / 255.0 * g.irradiance_scale);
      irr_g.f[i] = float(byteOf(w3, 1) / 255.0 * g.irradiance_scale);
      irr_b.f[i] = float(byteOf(w3, 2) / 255.0 * g.irradiance_scale);
    }
  return layers;
}

}  // namespace

FileWriter debugExrWriter(const HdrImage& beauty, const GBuffer& g, const api::FrameRecording& rec) {
  return [&beauty, &g, &rec](int fd, std::string* werr) {
    if (beauty.width != g.width || beauty.height != g.height || rec.width() != g.width || rec.height() != g.height ||
        beauty.rgba.size() != g.pixelCount() * 4) {
      *werr = "the recorded frame does not match the G-buffer's size";
      return false;
    }
    const std::vector<Layer> layers = buildLayers(g, rec);
    try {
      Imf::Header header(g.width, g.height);
      header.compression() = Imf::ZIP_COMPRESSION;
      static const char* const rgba[4] = {"R", "G", "B", "A"};
      for (const char* c : rgba) header.channels().insert(c, Imf::Channel(Imf::HALF));
      for (const Layer& l : layers) header.channels().insert(l.name, Imf::Channel(l.uint_type ? Imf::UINT : Imf::FLOAT));
      exr::CheckedOStream os(fd, "debug EXR");
      if (!os.isOpen()) return os.finish(werr);
      {
        Imf::OutputFile out(os, header);
        Imf::FrameBuffer fb;
        const Imath::Box2i dw = header.dataWindow();
        for (int c = 0; c < 4; ++c)
          fb.insert(rgba[c], Imf::Slice::Make(Imf::HALF, beauty.rgba.data() + c, dw, 4 * sizeof(uint16_t),
                                              4 * sizeof(uint16_t) * size_t(g.width)));
        for (const Layer& l : layers) {
          const void* base = l.uint_type ? static_cast<const void*>(l.u.data()) : static_cast<const void*>(l.f.data());
          fb.insert(l.name, Imf::Slice::Make(l.uint_type ? Imf::UINT : Imf::FLOAT, base, dw, 4, 4 * size_t(g.width)));
        }
        out.setFrameBuffer(fb);
        out.writePixels(g.height);
      }
      return os.finish(werr);
    } catch (const std::exception& e) {
      *werr = exr::oneLine(e.what());
      return false;
    }
  };
}

bool writeDebugExr(const std::string& path, const HdrImage& beauty, const GBuffer& g, const api::FrameRecording& rec,
                   std::string* err) {
  return writeFileAtomically(path, debugExrWriter(beauty, g, rec), err);
}

}  // namespace tileshade::cli
