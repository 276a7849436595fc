// cli/cmd_watch.cpp — `tileshade watch`: renders continuously while the master shader is
// edited; each change is scanned, rebuilt (übershader first), probed and published as a new
// catalog generation (live_reload/live_reload.h) into the public tileshade::api::Renderer that
// renders the frames. One status line per frame.
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <thread>

#include <nlohmann/json.hpp>

#include "api/catalog_impl.h"
#include "live_reload/live_reload.h"
#include "build_tools/process.h"
#include "cli/commands.h"
#include "cli/debug_views.h"
#include "cli/public_scene.h"
#include "cli/render_debug_outputs.h"
#include "cli/render_settings.h"
#include "cli/report_charts.h"
#include "cli/report_data.h"
#include "cli/report_html.h"
#include "cli/watch_server.h"
#include "scene/atomic_file.h"
#include "tileshade/renderer.h"

namespace tileshade::cli {
namespace {

namespace fs = std::filesystem;

volatile sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

/// SIGINT and SIGTERM end the loop after the frame in flight (the session then cleans up).
void stopOnSignals() {
  struct sigaction sa{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string defaultCacheDir() {
  if (const char* x = getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/tileshade/blobs";
  if (const char* h = getenv("HOME"); h && *h) return std::string(h) + "/.cache/tileshade/blobs";
  return "";
}

std::string oneLine(const std::string& s) {
  std::string l = s.substr(0, s.find('\n'));
  return l.size() > 160 ? l.substr(0, 157) + "..." : l;
}

std::string seconds(double s) {
  char b[32];
  if (s < 0) return "-";
  std::snprintf(b, sizeof b, "%.3f s", s);
  return b;
}

nlohmann::json reloadJson(const build::LiveReloadStatus& st) {
  return {{"generation", st.generation},    {"reloads", st.reloads},
          {"keys_rebuilt", st.rebuilt},     {"keys_pending", st.pending},
          {"keys_refused", st.refused},     {"last_error", st.last_error},
          {"last_reload", {{"detect_s", st.last.detect}, {"scan_s", st.last.scan}, {"uber_s", st.last.uber},
                           {"uber_build_s", st.last.uber_compile}, {"uber_probe_s", st.last.uber_probe},
                           {"published_s", st.last.published}, {"first_frame_s", st.last.first_frame},
                           {"keys_done_s", st.last.keys_done}, {"compiles", st.last.compiles}}}};
}

/// The files and the live page of a watch session: every new generation's frame, stats, report
/// and views, and the status the page polls.
struct WatchOutputs {
  const Arguments& args;
  const Scene& scene;
  const std::string& label;
  const api::Renderer& renderer;  ///< records with --report / --serve
  const HdrImage& image;          ///< the last frame
  const api::RenderStatistics& stats;  ///< ... and its statistics
  WatchServer& server;

  void write(const build::LiveReloadStatus& st, bool frame_too) const {
    std::string err;
    // The frame first: a reader that sees the stats of a generation finds its picture.
    if (frame_too && args.has("out") && !writeHdrExr(args.get("out"), image, &err)) std::cerr << "watch: " << err << "\n";
    if (args.has("stats")) {
      nlohmann::json j = nlohmann::json::parse(renderer.statisticsJson());
      j["scene"] = label;
      j["watch"] = reloadJson(st);
      if (!writeBytesAtomically(args.get("stats"), j.dump(2) + "\n", &err)) std::cerr << "watch: " << err << "\n";
    }
  }
  /// A new generation's picture: the report file and the page's frame, views and report.
  void publishPicture() const {
    const api::FrameRecording& recording = renderer.recording();
    if (recording.empty()) return;
    std::string err;
    const nlohmann::json stats_json = nlohmann::json::parse(renderer.statisticsJson());
    const RecordedFrame recorded{&scene, &image, &recording, &stats, &stats_json, label, "perm"};
    std::string html;
    const nlohmann::json data = reportData(recorded);
    if (!reportHtml(data, reportCharts(data, recording.pixelLights()), &html, &err)) {
      std::cerr << "watch: report: " << err << "\n";
      html.clear();
    }
    if (args.has("report") && !html.empty() && !writeBytesAtomically(args.get("report"), html, &err))
      std::cerr << "watch: " << err << "\n";
    if (!args.has("serve")) return;
    std::vector<uint8_t> frame_png;
    if (!encodePngRgba(tonemapped(image), &frame_png, &err)) std::cerr << "watch: " << err << "\n";
    std::vector<WatchServer::View> views;
    for (ViewImage& v : renderViews(image, recording)) {
      WatchServer::View view{v.name, v.legend, {}};
      if (encodePngRgba(v.image, &view.png, &err)) views.push_back(std::move(view));
    }
    server.setPicture(stats.catalog_generation, std::move(frame_png), std::move(views), std::move(html));
  }
  void serveStatus(const build::LiveReloadStatus& s, uint64_t frame) const {
    if (!args.has("serve")) return;
    nlohmann::json j = reloadJson(s);
    j["published_generation"] = s.generation;
    j["generation"] = stats.catalog_generation;
    j["frame"] = frame;
    j["frame_ms"] = stats.frame_seconds * 1e3;
    j["busy"] = s.busy;
    j["kernel_calls_permutation"] = stats.kernel_calls_permutation;
    j["kernel_calls_uber"] = stats.kernel_calls_ubershader;
    server.setStatus(std::move(j));
  }
};

void printFrameLine(uint64_t frame, const api::RenderStatistics& fs, const build::LiveReloadStatus& st) {
  std::cerr << "watch: frame " << frame << " | gen " << fs.catalog_generation << " | keys " << st.rebuilt
            << " rebuilt, " << st.pending << " pending, " << st.refused << " refused | " << std::fixed
            << std::setprecision(1) << fs.frame_seconds * 1e3 << std::defaultfloat << " ms | perm "
            << fs.kernel_calls_permutation << " uber " << fs.kernel_calls_ubershader << " | "
            << (st.last_error.empty() ? "ok" : "error: " + oneLine(st.last_error)) << "\n";
}

void printReloadDone(const build::LiveReloadStatus& st) {
  // A reload stopped by an error (shown above in full) is finished too, but not done.
  std::cerr << "watch: reload " << st.reloads << (st.last_error.empty() ? " done" : " failed") << ": detect "
            << seconds(st.last.detect) << ", scan "
            << seconds(st.last.scan) << ", uber " << seconds(st.last.uber) << " (build "
            << seconds(st.last.uber_compile) << ", probe " << seconds(st.last.uber_probe) << "), first frame "
            << seconds(st.last.first_frame) << ", used keys " << seconds(st.last.keys_done) << ", "
            << st.last.compiles << " compiles\n";
}

/// What the loop has shown and written so far, so that each message and file comes once per change.
struct FrameReporting {
  bool quiet = false;
  uint64_t written_generation = ~uint64_t(0), reported_reloads = 0;
  std::string shown_error, written_status;

  /// After each frame: its status line, a new error in full, a finished reload's summary, the
  /// files of a new generation (frame, stats, report, page) or of a changed reload status.
  void afterFrame(uint64_t frame, const api::RenderStatistics& fs, const build::LiveReloadStatus& st,
                  const WatchOutputs& outputs) {
    if (!quiet) printFrameLine(frame, fs, st);
    if (st.last_error != shown_error) {  // the whole message once (clang's file:line:col lines)
      if (!st.last_error.empty()) std::cerr << "watch: error:\n" << st.last_error << "\n";
      shown_error = st.last_error;
    }
    if (st.reloads > reported_reloads) {
      reported_reloads = st.reloads;
      printReloadDone(st);
    }
    // The frame when a generation lands; the stats also when the reload status changes.
    const std::string status_key = std::to_string(st.reloads) + "/" + std::to_string(st.refused) + "/" + st.last_error;
    if (fs.catalog_generation != written_generation) {
      written_generation = fs.catalog_generation;
      written_status = status_key;
      outputs.write(st, true);
      outputs.publishPicture();
    } else if (status_key != written_status) {
      written_status = status_key;
      outputs.write(st, false);
    }
    outputs.serveStatus(st, frame);
  }
};

/// Waits for the interval, or less when a generation after `generation` lands (the new code
/// renders at once) or a signal stops the loop.
void waitForNextFrame(const build::LiveReload& live, uint64_t generation, long long interval_ms) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(interval_ms);
  while (!g_stop && std::chrono::steady_clock::now() < until && live.status().generation == generation)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

struct WatchLimits {
  long long frames = 0, reloads = 0, interval_ms = 200, probe_seconds = 2, max_keys = 0;
};

bool parseWatchLimits(const Arguments& args, WatchLimits* l, std::string* err) {
  return args.getInt("frames", 1, 1LL << 40, 0, &l->frames, err) &&
         args.getInt("reloads", 1, 1LL << 40, 0, &l->reloads, err) &&
         args.getInt("interval", 0, 60000, 200, &l->interval_ms, err) &&
         args.getInt("probe-seconds", 1, 600, 2, &l->probe_seconds, err) &&
         args.getInt("rebuild-keys", 0, 1 << 16, 0, &l->max_keys, err);
}

/// --source: a folder named master_shader holding master_shader.c (default: the tree's).
bool watchedSource(const Arguments& args, std::string* source, std::string* err) {
  *source =
      fs::absolute(args.get("source", std::string(TILESHADE_SOURCE_DIR) + "/master_shader")).lexically_normal().string();
  std::error_code ec;
  if (!fs::is_directory(*source, ec)) return *err = *source + ": no such folder (--source names master_shader/)", false;
  if (!fs::is_regular_file(*source + "/master_shader.c", ec))
    return *err = *source + ": no master_shader.c in this folder", false;
  if (fs::path(*source).filename() != "master_shader")
    return *err = *source + ": the folder must be named master_shader (its files include \"master_shader/...\")", false;
  return true;
}

/// The live-reload loop's settings; creates the cache folder (--cache, else the user's, else `work`'s).
bool liveReloadConfig(const Arguments& args, const std::string& source, const std::string& work, const WatchLimits& l,
                      bool specular_sg, build::LiveReloadConfig* config, std::string* err) {
  if (!build::parseCompilePath(args.get("compile-path", "server"), &config->compile_path))
    return *err = "unknown --compile-path '" + args.get("compile-path") + "' (server, driver, inprocess or auto)", false;
  config->source_dir = source;
  config->cache_dir = args.get("cache", defaultCacheDir());
  if (config->cache_dir.empty()) config->cache_dir = work + "/cache";
  std::error_code ec;
  fs::create_directories(config->cache_dir, ec);
  if (ec) return *err = "cannot create cache folder " + config->cache_dir + ": " + ec.message(), false;
  config->work_dir = work + "/generations";
  config->probe_command = {build::buildToolExecutable()};
  config->probe_seconds = double(l.probe_seconds);
  config->max_keys = size_t(l.max_keys);
  config->specular_sg = specular_sg;
  return true;
}

/// --serve: the live page's server, started (its address on stderr).
bool startServer(const std::string& host, int port, WatchServer* server, std::string* err) {
  if (!server->start(host, port, err)) return false;
  std::cerr << "watch: serving http://" << (host.find(':') != std::string::npos ? "[" + host + "]" : host) << ":"
            << server->port() << "/\n";
  return true;
}

/// The ISA the live reload builds for (the renderer's) and the catalog's other keys, rebuilt in
/// the background after the used ones.
bool rebuildTargets(const api::Renderer& renderer, const api::Catalog& catalog, build::LiveReloadConfig* config,
                    std::string* err) {
  if (!parseIsa(renderer.isa(), &config->isa)) return *err = std::string("unknown ISA ") + renderer.isa(), false;
  for (uint32_t bits : catalog.keyBits(renderer.isa()))
    if (PermutationKey{bits} != uberKey(PermutationKey{bits})) config->background_keys.push_back(PermutationKey{bits});
  return true;
}

CommandSpec watchSpec() {
  CommandSpec spec{
      "watch",
      "tileshade watch [--scene default|DIR | --gbuffer G.exr --lights L.json] [--source DIR] [options]",
      "Renders continuously while the master shader is edited. Every file of its include graph\n"
      "is watched (inotify on their folders: saves by rename work; bursts are debounced). On a\n"
      "change: libclang scan (errors with file:line; the last good kernels keep rendering), the\n"
      "übershader built as a blob, probed in a child process and published at once (keys not yet\n"
      "rebuilt run on it: the picture is already exact), then the keys the last frame used, most\n"
      "screen area first, each probed and published as a new catalog generation, then the rest.\n"
      "Reverting an edit revives its kernels from the cache with no compile. One status line per\n"
      "frame. SIGINT stops cleanly (no temporary files, no child processes).",
      sceneOptions(),
      0,
      0};
  for (const OptionSpec& o : renderSettingOptions())
    if (o.name != "mode" && o.name != "strict") spec.options.push_back(o);
  for (const OptionSpec& o : std::vector<OptionSpec>{
           {"source", "DIR", "the master_shader/ folder to watch and build (default: the tree's)"},
           {"cache", "DIR", "content cache of blobs (default: ~/.cache/tileshade/blobs)"},
           {"frames", "N", "exit after N frames"},
           {"reloads", "N", "exit after N reloads have finished (every used key rebuilt or refused)"},
           {"interval", "MS", "milliseconds between frames when nothing changes (default 200; 0: back to back)"},
           {"probe-seconds", "S", "time limit of a blob's probe (default 2)"},
           {"rebuild-keys", "N", "rebuild only the N used keys of most screen area (default: all, then the embedded set)"},
           {"compile-path", "PATH", "server (default: clang's and lld's libraries in one child process per builder, "
                                    "so a crash or hang of the compiler refuses its key and is never fatal), driver "
                                    "(clang-19 and ld.lld-19 processes per blob: as safe, slower), inprocess (the "
                                    "libraries in this process: a compiler crash is recovered and fails its key, but the compiler "
                                    "runs, and leaks on a crash, in the renderer's address space) or auto (inprocess)"},
           {"out", "F.exr", "write the frame of every new generation (and the last one) here"},
           {"stats", "FILE", "write that frame's statistics and the reload status as JSON"},
           {"report", "F.html", "the HTML report of the visualisation (docs/visualisation.md), rewritten per generation"},
           {"serve", "HOST:PORT", "serve a live page (frame, views, generation, progress, last error) on HOST:PORT; port 0: any free port"},
           {"serve-remote", "", "allow --serve on an address other than loopback (the page is then reachable from other machines)"},
           {"quiet", "", "no status line per frame (reload summaries and errors only)"}})
    spec.options.push_back(o);
  return spec;
}

}  // namespace

int runWatch(const Argv& argv) {
  const CommandSpec spec = watchSpec();
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (printDisableHelp(args)) return 0;
  RenderSettings settings;
  std::string err, label;
  if (!parseRenderSettings(args, &settings, &err)) return fail("watch", err);
  // Its outputs are rewritten per generation: a destination that cannot be written is refused now.
  std::vector<std::string> output_paths;
  for (const char* o : {"out", "stats", "report"})
    if (args.has(o)) output_paths.push_back(args.get(o));
  if (!checkDistinctOutputs(output_paths, &err)) return fail("watch", err);
  for (const std::string& p : output_paths)
    if (!checkOutputDestination(p, &err)) return fail("watch", err);
  Scene scene;
  if (!loadScene(args, &scene, &label, &err)) return fail("watch", err);
  WatchLimits limits;
  std::string source;
  if (!parseWatchLimits(args, &limits, &err) || !watchedSource(args, &source, &err)) return fail("watch", err);

  char tmpl[] = "/tmp/tileshade-watch.XXXXXX";
  if (!mkdtemp(tmpl)) return fail("watch", std::string("cannot create a scratch folder in /tmp: ") + strerror(errno));
  const std::string work = tmpl;
  struct RemoveWork {
    std::string dir;
    ~RemoveWork() {
      std::error_code e;
      fs::remove_all(dir, e);
    }
  } remove_work{work};

  build::LiveReloadConfig config;
  if (!liveReloadConfig(args, source, work, limits, settings.options.specular == api::Specular::SphericalGaussian,
                        &config, &err))
    return fail("watch", err);
  std::string serve_host;
  int serve_port = 0;
  if (args.has("serve") && !parseServeAddress(args.get("serve"), args.has("serve-remote"), &serve_host, &serve_port, &err))
    return fail("watch", err);
  // --report and --serve record every frame (their views need it); off otherwise.
  settings.options.record = args.has("report") || args.has("serve");
  const std::unique_ptr<api::Renderer> renderer = api::Renderer::create(settings.options, settings.catalog, &err);
  if (!renderer) return fail("watch", err);
  WatchServer server;
  if (args.has("serve") && !startServer(serve_host, serve_port, &server, &err)) return fail("watch", err);
  if (!rebuildTargets(*renderer, settings.catalog, &config, &err)) return fail("watch", err);

  stopOnSignals();

  // Each generation the live reload publishes is a public catalog handed to the renderer.
  build::LiveReload live(config, [&renderer](std::shared_ptr<const Catalog> catalog, uint64_t generation, std::string* e) {
    return renderer->setCatalog(api::publicCatalog(std::move(catalog)), generation, e);
  });
  if (!live.start(&err)) return fail("watch", source + ": " + err);
  std::cerr << "watch: " << label << ", watching " << source << " (cache " << config.cache_dir << ", scratch "
            << work << ")\n";

  HdrImage image;
  image.resize(scene.gbuffer.width, scene.gbuffer.height);
  const api::OutputView output{image.rgba.data(), image.width, image.height, 0};
  const std::vector<api::Light> lights = publicLights(scene.lights);
  api::RenderStatistics fs_last;
  const WatchOutputs outputs{args, scene, label, *renderer, image, fs_last, server};
  FrameReporting reporting;
  reporting.quiet = args.has("quiet");
  uint64_t frame = 0;
  build::LiveReloadStatus st;
  while (!g_stop) {
    if (!renderer->render(publicView(scene.gbuffer), lights, output, &fs_last, &err)) {
      live.stop();
      return fail("watch", label + ": " + err);
    }
    ++frame;
    live.noteFrame(renderer->subtilesPerKey(), fs_last.catalog_generation);
    st = live.status();
    reporting.afterFrame(frame, fs_last, st, outputs);
    if (limits.frames && frame >= uint64_t(limits.frames)) break;
    if (limits.reloads && st.reloads >= uint64_t(limits.reloads)) break;
    waitForNextFrame(live, st.generation, limits.interval_ms);
  }
  live.stop();
  server.stop();
  st = live.status();
  outputs.write(st, true);
  std::cerr << "watch: " << (g_stop ? "interrupted" : "done") << " after " << frame << " frames, generation "
            << st.generation << ", " << st.reloads << " reloads\n";
  return 0;
}

}  // namespace tileshade::cli
