// cli/cmd_render.cpp — `tileshade render`: shade a scene to an fp16 EXR, optionally with stats.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/png_image.h"
#include "cli/render_debug_outputs.h"
#include "cli/render_settings.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/stats_json.h"
#include "reference/reference_shader.h"
#include "scene/atomic_file.h"
#include "scene/image_compare.h"
#include "scene/worker_count.h"

namespace tileshade::cli {


int runRender(const Argv& argv) {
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
  std::unique_ptr<FrameRecorder> recorder;
  if (debug.wantsRecorder()) {
    FrameRecorder::Options ro;
    ro.pixel_lights = debug.wantsPixelLights();
    ro.validate_culling = debug.validate;
    ro.validate_rate = debug.validate_rate;
    recorder = std::make_unique<FrameRecorder>(ro);
    settings.runtime.recorder = recorder.get();
  }

  HdrImage image;
  FrameStats fs;
  nlohmann::json stats_json;
  double seconds = 0;
  if (settings.reference) {
    ReferenceOptions ro;
    ro.specular = settings.runtime.specular_sg ? SpecularModel::SphericalGaussian : SpecularModel::Exact;
    ro.workers = settings.runtime.workers;
    ReferenceStats rs;
    if (!renderReference(scene.gbuffer, scene.lights, ro, &image, &rs, &err))
      return fail("render", label + ": " + err);
    seconds = rs.seconds;
    stats_json["frame_seconds"] = rs.seconds;
    stats_json["workers"] = workerCount(ro.workers);
    stats_json["work"] = {{"lit_light_pixels", rs.lit_light_pixels},
                          {"sky_pixels", rs.sky_pixels},
                          {"unknown_material_pixels", rs.unknown_material_pixels}};
  } else {
    auto renderer = FrameRenderer::create(settings.runtime, &err);
    if (!renderer) return fail("render", err);
    long long repeat;
    if (!args.getInt("repeat", 1, 100000, 1, &repeat, &err)) return fail("render", err);
    std::vector<double> times;
    for (long long r = 0; r < repeat; ++r) {
      if (!renderer->render(scene.gbuffer, scene.lights, &image, &fs, &err))
        return fail("render", label + ": " + err);
      times.push_back(fs.frame_seconds);
    }
    std::sort(times.begin(), times.end());
    seconds = times[times.size() / 2];
    stats_json = frameStatsToJson(fs);
  }
  const RecordedFrame recorded{&scene, &image, recorder.get(), &fs, &settings.runtime, label,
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
  if (args.has("preview")) {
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
    if (!encodePngRgba(r, &png, &perr)) return fail("render", args.get("preview") + ": " + perr);
    if (!outputs.stage(args.get("preview"), std::string(png.begin(), png.end()), &err)) return fail("render", err);
  }
  DebugOutputFiles debug_files;  // removes a --debug-png directory it created if the render fails
  if (recorder && !stageDebugOutputs(debug, recorded, &outputs, &debug_files, &err)) return fail("render", err);
  if (!outputs.stage(out, recorder ? outImageWriter(debug, recorded) : hdrExrWriter(image), &err) ||
      !outputs.commitAll(&err))
    return fail("render", err);
  debug_files.keep();
  std::cout << "wrote " << out << " (" << image.width << "x" << image.height << ", " << label << ", mode "
            << settings.mode_name << ", " << seconds << " s)\n";
  for (const std::string& w : debug_files.written()) std::cout << "wrote " << w << "\n";
  if (culling_errors) return fail("render", "--validate-culling: " + std::to_string(culling_errors) + " culling error(s)");
  return 0;
}

}  // namespace tileshade::cli
