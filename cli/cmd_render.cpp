// cli/cmd_render.cpp — `tileshade render`: shade a scene to an fp16 EXR, optionally with stats. The
// perm and uber frames are rendered by the public tileshade::api::Renderer, like any client's.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/light_conversion.h"
#include "api/renderer_internals.h"
#include "cli/commands.h"
#include "cli/png_image.h"
#include "cli/render_debug_outputs.h"
#include "cli/render_settings.h"
#include "reference/reference_shader.h"
#include "scene/atomic_file.h"
#include "scene/image_compare.h"
#include "scene/worker_count.h"

namespace tileshade::cli {

namespace {

/// The loaded scene's G-buffer as the public view (no copy).
api::GBufferView publicView(const GBuffer& g) {
  api::GBufferView v;
  v.width = g.width;
  v.height = g.height;
  const std::vector<uint32_t>* planes[5] = {&g.gb0, &g.gb1, &g.gb2, &g.gb3, &g.z};
  for (int p = 0; p < 5; ++p) v.planes[p] = planes[p]->data();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      v.camera.world_to_camera[c * 4 + r] = g.camera.world_to_camera[c][r];
      v.camera.world_to_ndc[c * 4 + r] = g.camera.world_to_ndc[c][r];
    }
  v.irradiance_scale = g.irradiance_scale;
  return v;
}

CommandSpec renderSpec() {
  CommandSpec spec{
      "render",
      "tileshade render (--scene default | --gbuffer G.exr --lights L.json) [--out F.exr] [options]",
      "Shades a scene and writes HALF R,G,B,A (sky pixels 0 with A = 0). The default scene is\n"
      "generated in memory. Modes: 'perm' (default) = each subtile's permutation through the\n"
      "per-worker overlay cache (blobs from --permutations DIR, else those embedded in this\n"
      "executable); 'uber' = the übershader on every subtile; 'reference' = the scalar\n"
      "double-precision oracle of docs/shading.md. perm and uber give the same bits.",
      sceneOptions(),
      0,
      0};
  spec.options.push_back({"out", "F.exr", "output image (default render.exr)"});
  spec.options.push_back({"stats", "FILE", "write frame statistics as JSON"});
  spec.options.push_back({"preview", "FILE.png", "also write a tonemapped PNG (x/(1+x), sRGB: the compare tonemap)"});
  spec.options.push_back({"repeat", "N", "render N frames (for profiling); report the median frame time"});
  for (const OptionSpec& o : renderSettingOptions()) spec.options.push_back(o);
  for (const OptionSpec& o : debugOutputOptions()) spec.options.push_back(o);
  return spec;
}

/// One rendered frame and what `--stats` reports of it.
struct RenderedFrame {
  HdrImage image;
  FrameStats stats;         ///< perm and uber
  nlohmann::json stats_json;
  double seconds = 0;       ///< the median of --repeat frames
};

bool renderWithReference(const RenderSettings& settings, const Scene& scene, RenderedFrame* f, std::string* err) {
  ReferenceOptions ro;
  ro.specular = settings.runtime.specular_sg ? SpecularModel::SphericalGaussian : SpecularModel::Exact;
  ro.workers = settings.runtime.workers;
  ReferenceStats rs;
  if (!renderReference(scene.gbuffer, scene.lights, ro, &f->image, &rs, err)) return false;
  f->seconds = rs.seconds;
  f->stats_json["frame_seconds"] = rs.seconds;
  f->stats_json["workers"] = workerCount(ro.workers);
  f->stats_json["work"] = {{"lit_light_pixels", rs.lit_light_pixels},
                           {"sky_pixels", rs.sky_pixels},
                           {"unknown_material_pixels", rs.unknown_material_pixels}};
  return true;
}

/// perm and uber: `repeat` frames through the public renderer (recorded when `recorder` is set).
/// *setup_failed tells a renderer that could not be created from a frame that failed.
bool renderWithApi(const RenderSettings& settings, const Scene& scene, FrameRecorder* recorder, long long repeat,
                   RenderedFrame* f, bool* setup_failed, std::string* err) {
  auto renderer = api::RendererInternals::createRecording(settings.options, settings.catalog, recorder, err);
  *setup_failed = !renderer;
  if (!renderer) return false;
  std::vector<api::Light> lights;
  lights.reserve(scene.lights.lights.size());
  for (const Light& l : scene.lights.lights) lights.push_back(api::publicLight(l));
  f->image.resize(scene.gbuffer.width, scene.gbuffer.height);
  const api::OutputView output{f->image.rgba.data(), f->image.width, f->image.height, 0};
  std::vector<double> times;
  for (long long r = 0; r < repeat; ++r) {
    api::RenderStatistics rs;
    if (!renderer->render(publicView(scene.gbuffer), lights, output, &rs, err)) return false;
    times.push_back(rs.frame_seconds);
  }
  std::sort(times.begin(), times.end());
  f->seconds = times[times.size() / 2];
  f->stats = api::RendererInternals::lastFrameStats(*renderer);
  f->stats_json = nlohmann::json::parse(renderer->statisticsJson());
  return true;
}

/// --preview: the frame tonemapped like `compare` (x/(1+x), sRGB) as a PNG.
bool stagePreview(const std::string& path, const HdrImage& image, OutputTransaction* outputs, std::string* err) {
  Rgba8Image r;
  r.resize(image.width, image.height);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const uint16_t* p = &image.rgba[(size_t(y) * size_t(image.width) + size_t(x)) * 4];
      auto c = [&](int i) { return uint8_t(tonemapForPsnr(halfToFloat(p[i])) * 255.0 + 0.5); };
      uint8_t* q = r.at(x, y);
      q[0] = c(0), q[1] = c(1), q[2] = c(2), q[3] = 255;
    }
  std::vector<uint8_t> png;
  std::string perr;
  if (!encodePngRgba(r, &png, &perr)) return *err = path + ": " + perr, false;
  return outputs->stage(path, std::string(png.begin(), png.end()), err);
}

std::unique_ptr<FrameRecorder> makeRecorder(const DebugOutputRequest& debug) {
  if (!debug.wantsRecorder()) return nullptr;
  FrameRecorder::Options ro;
  ro.pixel_lights = debug.wantsPixelLights();
  ro.validate_culling = debug.validate;
  ro.validate_rate = debug.validate_rate;
  return std::make_unique<FrameRecorder>(ro);
}

}  // namespace

int runRender(const Argv& argv) {
  const CommandSpec spec = renderSpec();
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;

  RenderSettings settings;
  std::string err, label;
  if (!parseRenderSettings(args, &settings, &err)) return fail("render", err);
  // Outputs that name one file twice are refused before any work (the second would replace the first).
  const std::string out = args.get("out", "render.exr");
  DebugOutputRequest debug;
  if (!parseDebugOutputs(args, settings.reference, &debug, &err)) return fail("render", err);
  std::vector<std::string> output_paths = {out};
  for (const char* o : {"stats", "preview"})
    if (args.has(o)) output_paths.push_back(args.get(o));
  for (const std::string& p : debug.paths()) output_paths.push_back(p);
  if (!checkDistinctOutputs(output_paths, &err)) return fail("render", err);
  Scene scene;
  if (!loadScene(args, &scene, &label, &err)) return fail("render", err);
  const std::unique_ptr<FrameRecorder> recorder = makeRecorder(debug);
  settings.runtime.recorder = recorder.get();

  RenderedFrame frame;
  if (settings.reference) {
    if (!renderWithReference(settings, scene, &frame, &err)) return fail("render", label + ": " + err);
  } else {
    long long repeat;
    bool setup_failed = false;
    if (!args.getInt("repeat", 1, 100000, 1, &repeat, &err)) return fail("render", err);
    if (!renderWithApi(settings, scene, recorder.get(), repeat, &frame, &setup_failed, &err))
      return fail("render", setup_failed ? err : label + ": " + err);
  }
  const HdrImage& image = frame.image;
  nlohmann::json& stats_json = frame.stats_json;
  const RecordedFrame recorded{&scene, &image, recorder.get(), &frame.stats, &settings.runtime, label,
                               settings.mode_name};
  uint64_t culling_errors = 0;
  if (recorder && debug.validate) culling_errors = reportCullingValidation(*recorder, stdout);
  if (recorder) stats_json["recording"] = recordingJson(recorded);

  // Outputs: every file is written to its own exclusive temporary first and all are renamed into
  // place only when all were written, so a failed render leaves every destination untouched.
  OutputTransaction outputs;
  if (args.has("stats")) {
    stats_json["mode"] = settings.mode_name;
    stats_json["spec"] = settings.runtime.specular_sg ? "sg" : "exact";
    stats_json["scene"] = label;
    stats_json["width"] = image.width;
    stats_json["height"] = image.height;
    stats_json["lights"] = scene.lights.lights.size();
    if (!outputs.stage(args.get("stats"), stats_json.dump(2) + "\n", &err)) return fail("render", err);
  }
  if (args.has("preview") && !stagePreview(args.get("preview"), image, &outputs, &err)) return fail("render", err);
  DebugOutputFiles debug_files;  // removes a --debug-png directory it created if the render fails
  if (recorder && !stageDebugOutputs(debug, recorded, &outputs, &debug_files, &err)) return fail("render", err);
  if (!outputs.stage(out, recorder ? outImageWriter(debug, recorded) : hdrExrWriter(image), &err) ||
      !outputs.commitAll(&err))
    return fail("render", err);
  debug_files.keep();
  std::cout << "wrote " << out << " (" << image.width << "x" << image.height << ", " << label << ", mode "
            << settings.mode_name << ", " << frame.seconds << " s)\n";
  for (const std::string& w : debug_files.written()) std::cout << "wrote " << w << "\n";
  if (culling_errors) return fail("render", "--validate-culling: " + std::to_string(culling_errors) + " culling error(s)");
  return 0;
}

}  // namespace tileshade::cli
