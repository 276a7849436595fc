// cli/cmd_error_report.cpp — `tileshade error-report --out DIR`: every approximation's time and error on each scene, Pareto charts, JSON/CSV/HTML.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <unistd.h>

#include <glm/gtc/matrix_transform.hpp>

#include "cli/catalog_loading.h"
#include "cli/commands.h"
#include "cli/error_report.h"

namespace tileshade::cli {

namespace {

struct NamedScene {
  std::string name, label;
  Scene scene;
};

// The same scene seen from a world origin `shift` away: every light, clip plane and the camera
// moved by it (SHADING_REFERENCE §5, precision far from the origin); the image is unchanged.
Scene shiftedScene(Scene s, const glm::dvec3& shift) {
  const glm::dmat4 back = glm::translate(glm::dmat4(1.0), -shift);
  s.gbuffer.camera.world_to_camera = s.gbuffer.camera.world_to_camera * back;
  s.gbuffer.camera.world_to_ndc = s.gbuffer.camera.world_to_ndc * back;
  for (Light& l : s.lights.lights) {
    l.position += shift;
    l.end += shift;
    for (int i = 0; i < l.num_clip_planes; ++i)
      l.clip_planes[i].w -= glm::dot(glm::dvec3(l.clip_planes[i]), shift);
  }
  return s;
}

}  // namespace

int runErrorReport(const Argv& argv) {
  CommandSpec spec{
      "error-report",
      "tileshade error-report --out DIR [--frames N] [--width W --height H] [--scene DIR ...] [--no-hard-cases]",
      "Renders every approximation setting (SG vs exact specular, LUT vs computed unpacking, att-skip,\n"
      "diffuse-fast, sky-skip, culling levels, attenuation cut-offs, and the shipping combinations)\n"
      "on each scene, frames interleaved across settings, and measures each against the double-\n"
      "precision reference: median frame time with its spread, ns per lit light-pixel per core,\n"
      "max/p99 relative error, PSNR, LDR-FLIP, HDR-FLIP, the worst pixels (coordinates, material,\n"
      "key), and perm against uber (embedded catalog). Scenes: the built-in default scene, its hard\n"
      "cases (seed 11 at 640x360 through its exported files, issue 11; the default scene 20 km from the\n"
      "world origin), and every --scene DIR (e.g. an imported Sponza; an absent one is skipped with\n"
      "a note). Writes DIR/index.html (inline SVG Pareto chart per scene, FLIP maps of the shipping\n"
      "and worst setting, tables), DIR/report.json, DIR/points.csv, DIR/<scene>_pareto.svg and the\n"
      "FLIP map PNGs.",
      {{"out", "DIR", "output directory (created)"},
       {"frames", "N", "timed frames per setting, interleaved (default 5)"},
       {"width", "W", "default scene width (default 1280)"},
       {"height", "H", "default scene height (default 720)"},
       {"num-lights", "N", "default scene light count (default 1024)"},
       {"scene", "DIR", "also measure DIR/gbuffer.exr + DIR/lights.json (repeatable)"},
       {"no-hard-cases", "", "only the default scene and the --scene directories"},
       {"no-perm-check", "", "skip the perm-vs-uber render of each setting"}},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (!args.has("out")) return fail("error-report", "--out DIR is required");
  long long frames, w, h, n;
  std::string err;
  DefaultSceneParams p;
  if (!args.getInt("frames", 1, 1000, 5, &frames, &err) || !args.getInt("width", 16, 8192, p.width, &w, &err) ||
      !args.getInt("height", 16, 8192, p.height, &h, &err) ||
      !args.getInt("num-lights", 0, 65536, p.num_lights, &n, &err))
    return fail("error-report", err);
  std::vector<std::string> notes;
  std::vector<NamedScene> scenes;
  p.width = int(w);
  p.height = int(h);
  p.num_lights = int(n);
  scenes.push_back({"default", "default scene " + std::to_string(w) + "x" + std::to_string(h), makeDefaultScene(p)});
  if (!args.has("no-hard-cases")) {
    DefaultSceneParams s11;
    s11.width = 640;
    s11.height = 360;
    s11.seed = 11;
    // Through its files, as `export-scene` writes them (the EXR stores the camera in float, which
    // moves the picture): the scene of issue 11 exactly.
    NamedScene exported{"seed11", "hard case: export-scene --width 640 --height 360 --seed 11 (issue 11)", {}};
    const std::filesystem::path tmp =
        std::filesystem::temp_directory_path() / ("tileshade-error-report-" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::create_directories(tmp, ec);
    const Scene s11_scene = makeDefaultScene(s11);
    const bool ok = !ec && writeGBufferExr((tmp / "gbuffer.exr").string(), s11_scene.gbuffer, &err) &&
                    writeLightsJson((tmp / "lights.json").string(), s11_scene.lights, &err) &&
                    readGBufferExr((tmp / "gbuffer.exr").string(), &exported.scene.gbuffer, &err) &&
                    readLightsJson((tmp / "lights.json").string(), &exported.scene.lights, &err);
    std::filesystem::remove_all(tmp, ec);
    if (!ok) return fail("error-report", "seed 11 scene through " + tmp.string() + ": " + err);
    scenes.push_back(std::move(exported));
    DefaultSceneParams far = p;
    far.width = int(std::min<long long>(w, 640));
    far.height = int(std::min<long long>(h, 360));
    scenes.push_back({"far_origin", "hard case: default scene 20 km from the world origin",
                      shiftedScene(makeDefaultScene(far), glm::dvec3(2.0e4, 0.0, 1.2e4))});
  }
  for (const std::string& dir : args.all("scene")) {
    const std::filesystem::path d(dir);
    if (!std::filesystem::exists(d / "gbuffer.exr") || !std::filesystem::exists(d / "lights.json")) {
      notes.push_back("scene " + dir + " skipped: no gbuffer.exr + lights.json there (import it with tileshade import-scene)");
      continue;
    }
    NamedScene ns;
    ns.name = d.filename().empty() ? d.parent_path().filename().string() : d.filename().string();
    ns.label = "scene " + dir;
    if (!readGBufferExr((d / "gbuffer.exr").string(), &ns.scene.gbuffer, &err) ||
        !readLightsJson((d / "lights.json").string(), &ns.scene.lights, &err))
      return fail("error-report", err);
    for (char& c : ns.name)
      if (!std::isalnum((unsigned char)c) && c != '_' && c != '-') c = '_';
    scenes.push_back(std::move(ns));
  }
  std::shared_ptr<const Catalog> catalogs[2];
  if (!args.has("no-perm-check")) {
    for (int sg = 0; sg < 2; ++sg) {
      PermutationKey mode;
      mode.set(Feature::SpecSg, sg == 1);
      std::shared_ptr<Catalog> c;
      if (!loadCatalog(args, "error-report", mode, &c, &err)) return fail("error-report", err);
      catalogs[sg] = c;
    }
  }
  const std::vector<ReportSetting> settings = errorReportSettings();
  std::vector<SceneReport> reports;
  for (NamedScene& ns : scenes) {
    std::fprintf(stderr, "error-report: %s: %zu settings x %lld frames\n", ns.label.c_str(), settings.size(), frames);
    SceneReport r;
    r.name = ns.name;
    r.label = ns.label;
    if (!measureScene(ns.scene, settings, int(frames), catalogs, &r, &err)) return fail("error-report", ns.label + ": " + err);
    std::printf("\n%s (%dx%d, %zu lights; reference %.1f ms)\n", r.label.c_str(), r.width, r.height, r.lights,
                r.reference_seconds * 1e3);
    std::printf("%-18s %9s %15s %8s %10s %10s %8s %10s %10s %6s %s\n", "setting", "median ms", "IQR ms", "ns/lp/c",
                "max rel", "p99 rel", "PSNR", "LDR-FLIP", "HDR-FLIP", "front", "perm px!=uber");
    for (const ReportPoint& pt : r.points)
      std::printf("%-18s %9.3f %7.3f-%-7.3f %8.3f %10.2e %10.2e %8.2f %10.2e %10.2e %6s %lld\n", pt.setting.name.c_str(),
                  pt.median_ms, pt.q1_ms, pt.q3_ms, pt.ns_per_lit_px_core, pt.compare.max_rel, pt.compare.p99_rel,
                  std::isfinite(pt.compare.psnr_db) ? pt.compare.psnr_db : 999.0, pt.ldr_flip_mean, pt.hdr_flip_mean,
                  pt.on_front ? "yes" : "", (long long)pt.perm_pixels_differing);
    reports.push_back(std::move(r));
  }
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  if (!writeErrorReport(args.get("out"), reports, notes, &err)) return fail("error-report", err);
  std::printf("\nwrote %s/index.html, report.json, points.csv, *_pareto.svg, *_flip_*.png\n", args.get("out").c_str());
  return 0;
}

}  // namespace tileshade::cli
