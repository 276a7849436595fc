// cli/cmd_render.cpp — `tileshade render`: shade a scene to an fp16 EXR, optionally with stats and
// the recording's debug outputs. Every mode (perm, uber, reference) renders through the public
// tileshade::api::Renderer, like any client's; its recording feeds the debug outputs.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/png_image.h"
#include "cli/public_scene.h"
#include "cli/render_debug_outputs.h"
#include "cli/render_settings.h"
#include "scene/atomic_file.h"
#include "scene/image_compare.h"
#include "tileshade/renderer.h"

namespace tileshade::cli {

namespace {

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
  std::unique_ptr<api::Renderer> renderer;  ///< holds the frame's recording
  HdrImage image;
  api::RenderStatistics stats;  ///< of the last frame
  nlohmann::json stats_json;    ///< api::Renderer::statisticsJson()
  double seconds = 0;           ///< the median of --repeat frames
};

/// `repeat` frames through the public renderer (every mode, the reference too).
/// *setup_failed tells a renderer that could not be created from a frame that failed.
bool renderWithApi(const RenderSettings& settings, const Scene& scene, long long repeat, RenderedFrame* f,
                   bool* setup_failed, std::string* err) {
  f->renderer = api::Renderer::create(settings.options, settings.catalog, err);
  *setup_failed = !f->renderer;
  if (!f->renderer) return false;
  const std::vector<api::Light> lights = publicLights(scene.lights);
  f->image.resize(scene.gbuffer.width, scene.gbuffer.height);
  const api::OutputView output{f->image.rgba.data(), f->image.width, f->image.height, 0};
  std::vector<double> times;
  for (long long r = 0; r < repeat; ++r) {
    if (!f->renderer->render(publicView(scene.gbuffer), lights, output, &f->stats, err)) return false;
    times.push_back(f->stats.frame_seconds);
  }
  std::sort(times.begin(), times.end());
  f->seconds = times[times.size() / 2];
  f->stats_json = nlohmann::json::parse(f->renderer->statisticsJson());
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

}  // namespace

int runRender(const Argv& argv) {
  const CommandSpec spec = renderSpec();
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (printDisableHelp(args)) return 0;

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
  // Where each goes is checked now, not after the frame (a missing directory would fail it then);
  // but --out may go into the --debug-png folder, which is made before --out is written.
  namespace fs = std::filesystem;
  const bool out_in_png_dir = !debug.debug_png.empty() && (fs::path(out).parent_path() / "").lexically_normal() ==
                                                              (fs::path(debug.debug_png) / "").lexically_normal();
  if (!out_in_png_dir && !checkOutputDestination(out, &err)) return fail("render", err);
  for (const char* o : {"stats", "preview"})
    if (args.has(o) && !checkOutputDestination(args.get(o), &err)) return fail("render", err);
  if (!debug.checkDestinations(&err)) return fail("render", err);
  Scene scene;
  if (!loadScene(args, &scene, &label, &err)) return fail("render", err);
  settings.options.record = debug.wantsRecorder();
  settings.options.recording = debug.recordingOptions();

  RenderedFrame frame;
  long long repeat;
  bool setup_failed = false;
  if (!args.getInt("repeat", 1, 100000, 1, &repeat, &err)) return fail("render", err);
  if (!renderWithApi(settings, scene, repeat, &frame, &setup_failed, &err))
    return fail("render", setup_failed ? err : label + ": " + err);
  const HdrImage& image = frame.image;
  nlohmann::json& stats_json = frame.stats_json;
  const bool recorded_frame = settings.options.record;
  const RecordedFrame recorded{&scene,       &image, &frame.renderer->recording(), &frame.stats, &stats_json, label,
                               settings.mode_name};
  uint64_t culling_errors = 0;
  if (recorded_frame && debug.validate) culling_errors = reportCullingValidation(frame.renderer->recording(), stdout);
  if (recorded_frame) stats_json["recording"] = recordingJson(recorded);

  // Outputs: every file is written to its own exclusive temporary first and all are renamed into
  // place only when all were written, so a failed render leaves every destination untouched.
  OutputTransaction outputs;
  if (args.has("stats")) {
    stats_json["mode"] = settings.mode_name;
    stats_json["spec"] = settings.options.specular == api::Specular::SphericalGaussian ? "sg" : "exact";
    stats_json["scene"] = label;
    stats_json["width"] = image.width;
    stats_json["height"] = image.height;
    stats_json["lights"] = scene.lights.lights.size();
    if (!outputs.stage(args.get("stats"), stats_json.dump(2) + "\n", &err)) return fail("render", err);
  }
  if (args.has("preview") && !stagePreview(args.get("preview"), image, &outputs, &err)) return fail("render", err);
  DebugOutputFiles debug_files;  // removes a --debug-png directory it created if the render fails
  if (recorded_frame && !stageDebugOutputs(debug, recorded, &outputs, &debug_files, &err)) return fail("render", err);
  if (!outputs.stage(out, recorded_frame ? outImageWriter(debug, recorded) : hdrExrWriter(image), &err) ||
      !outputs.commitAll(&err))
    return fail("render", err);
  debug_files.keep();
  const double debug_s = recorded_frame ? debugPassSeconds(frame.renderer->recording()) : 0.0;
  // With the recorder's passes the last frame's time is shown, the one they were measured in (the
  // median of --repeat otherwise).
  std::printf("wrote %s (%dx%d, scene %s, mode %s, %s %.2f ms", out.c_str(), image.width, image.height,
              label.c_str(), settings.mode_name.c_str(),
              debug_s > 0.0 ? (repeat > 1 ? "last frame" : "frame") : (repeat > 1 ? "median frame" : "frame"),
              (debug_s > 0.0 ? frame.stats.frame_seconds : frame.seconds) * 1e3);
  if (debug_s > 0.0) {
    // The passes that ran: the exact light count for the views, the brute-force culling check.
    const char* passes = debug.wantsPixelLights() && debug.validate ? "light count, culling validation"
                         : debug.validate                           ? "culling validation"
                                                                    : "light count";
    std::printf(", of which %.2f ms the recorder's per-pixel passes (%s)", debug_s * 1e3, passes);
  }
  std::printf(")\n");
  std::fflush(stdout);
  for (const std::string& w : debug_files.written()) std::cout << "wrote " << w << "\n";
  if (culling_errors) return fail("render", "--validate-culling: " + std::to_string(culling_errors) + " culling error(s)");
  return 0;
}

}  // namespace tileshade::cli
