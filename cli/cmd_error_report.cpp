// cli/cmd_error_report.cpp — `tileshade error-report --out DIR`: every approximation's time and error on each scene, Pareto charts, JSON/CSV/HTML.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/catalog_loading.h"
#include "cli/commands.h"
#include "cli/error_report.h"

namespace tileshade::cli {

int runErrorReport(const Argv& argv) {
  CommandSpec spec{
      "error-report",
      "tileshade error-report --out DIR [--frames N] [--width W --height H] [--scene DIR ...] [--no-hard-cases] [--hard-width W --hard-height H]",
      "Renders every approximation setting (SG vs exact specular, each optimisation of `render --disable`\n"
      "switched off, culling levels, normal-cone thresholds, rsqrt steps, fast exp2/log2,\n"
      "attenuation cut-offs, and the shipping combinations)\n"
      "on each scene, frames interleaved across settings, and measures each against the double-\n"
      "precision reference: median frame time with its spread, ns per lit light-pixel per core,\n"
      "max/p99 relative error, PSNR, LDR-FLIP, HDR-FLIP, the worst pixels (coordinates, material,\n"
      "key), and perm against uber (embedded catalog). Scenes: the built-in default scene, its hard\n"
      "cases at 640x360 or --hard-width x --hard-height (seed 11 through its exported files, issue 11; the default scene 20 km from the\n"
      "world origin; SHADING_REFERENCE §5 scenes: grazing N.L, n = 2048 at the mirror direction, lights\n"
      "on the surface, degenerate lights), and every --scene DIR (e.g. an imported Sponza; an absent one is skipped with\n"
      "a note). Writes DIR/index.html (inline SVG Pareto chart per scene, FLIP maps of the shipping\n"
      "and worst setting, tables), DIR/report.json, DIR/points.csv, DIR/<scene>_pareto.svg and the\n"
      "FLIP map PNGs; a summary gives each setting across the scenes (front everywhere, worst scene).",
      {{"out", "DIR", "output directory (created)"},
       {"frames", "N", "timed frames per setting, interleaved (default 5)"},
       {"width", "W", "default scene width (default 1280)"},
       {"height", "H", "default scene height (default 720)"},
       {"num-lights", "N", "default scene light count (default 1024)"},
       {"scene", "DIR", "also measure DIR/gbuffer.exr + DIR/lights.json (repeatable)"},
       {"no-hard-cases", "", "only the default scene and the --scene directories"},
       {"hard-width", "W", "hard-case width (default 640; the seed-11 scene of issue 11 is 640x360)"},
       {"hard-height", "H", "hard-case height (default 360)"},
       {"no-perm-check", "", "skip the perm-vs-uber render of each setting"}},
      0,
      0};
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  if (!args.has("out")) return fail("error-report", "--out DIR is required");
  long long frames, w, h, n, hw, hh;
  std::string err;
  DefaultSceneParams p;
  if (!args.getInt("frames", 1, 1000, 5, &frames, &err) || !args.getInt("width", 16, 8192, p.width, &w, &err) ||
      !args.getInt("height", 16, 8192, p.height, &h, &err) ||
      !args.getInt("num-lights", 0, 65536, p.num_lights, &n, &err) ||
      !args.getInt("hard-width", 16, 4096, 640, &hw, &err) || !args.getInt("hard-height", 16, 4096, 360, &hh, &err))
    return fail("error-report", err);
  std::vector<std::string> notes;
  std::vector<NamedScene> scenes;
  p.width = int(w);
  p.height = int(h);
  p.num_lights = int(n);
  scenes.push_back({"default", "default scene " + std::to_string(w) + "x" + std::to_string(h), makeDefaultScene(p)});
  if (!args.has("no-hard-cases")) {
    std::vector<NamedScene> hard;
    if (!errorReportHardCases(p, int(hw), int(hh), &hard, &err)) return fail("error-report", err);
    for (NamedScene& ns : hard) scenes.push_back(std::move(ns));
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
    std::printf("speed: %lld interleaved repetitions per setting (after a warm-up round), %d workers; IQR = spread of\n"
                "its frames; vs shipping = median and IQR of its frame minus the shipping frame of the same round,\n"
                "'not resolved' when that IQR contains 0 (the difference is smaller than the spread)\n",
                frames, r.points.empty() ? 0 : r.points[0].workers);
    std::printf("%-16s %9s %15s %8s %24s %10s %10s %8s %10s %10s %6s %5s %6s\n", "setting", "median ms", "IQR ms",
                "ns/lp/c", "vs shipping ms (IQR)", "max rel", "p99 rel", "PSNR", "LDR-FLIP", "HDR-FLIP", "front", "bound",
                "perm!=");
    for (const ReportPoint& pt : r.points) {
      char vs[64];
      if (pt.setting.shipping) std::snprintf(vs, sizeof vs, "-");
      else
        std::snprintf(vs, sizeof vs, "%+.3f (%+.3f..%+.3f)%s", pt.vs_shipping_ms, pt.vs_shipping_q1, pt.vs_shipping_q3,
                      pt.speed_resolved ? "" : " nr");
      std::printf("%-16s %9.3f %7.3f-%-7.3f %8.3f %24s %10.2e %10.2e %8.2f %10.2e %10.2e %6s %5s %6lld\n",
                  pt.setting.name.c_str(), pt.median_ms, pt.q1_ms, pt.q3_ms, pt.ns_per_lit_px_core, vs,
                  pt.compare.max_rel, pt.compare.p99_rel, std::isfinite(pt.compare.psnr_db) ? pt.compare.psnr_db : 999.0,
                  pt.ldr_flip_mean, pt.hdr_flip_mean, pt.on_front ? "yes" : "", pt.within_bound ? "ok" : "OVER",
                  (long long)pt.perm_pixels_differing);
    }
    std::printf("(nr: not resolved; bound: the setting's documented error bound, docs/error_report.md; perm!=: pixels\n"
                "where --mode perm differs from uber, -1 = not checked)\n");
    reports.push_back(std::move(r));
  }
  std::printf("\nacross the %zu scenes (front: on the Pareto front of every scene; worst: the largest over the scenes;\n"
              "added: the largest HDR-FLIP mean it adds to the shipping setting's in the same scene)\n",
              reports.size());
  std::printf("%-16s %5s %9s %9s %-17s %10s %-17s %9s %9s %-17s %s\n", "setting", "front", "HDR-FLIP", "worst",
              "(scene)", "added", "(scene)", "p99 rel", "worst", "(scene)", "over its bound in");
  for (const SettingSummary& s : summarizeSettings(reports)) {
    std::string over;
    for (const std::string& o : s.over_bound_in) over += (over.empty() ? "" : ",") + o;
    std::printf("%-16s %5s %9.2e %9.2e %-17s %+10.2e %-17s %9.2e %9.2e %-17s %s\n", s.setting.c_str(),
                s.on_front_everywhere ? "yes" : "", s.default_hdr_flip, s.worst_hdr_flip, s.worst_hdr_flip_scene.c_str(),
                s.worst_added_hdr_flip, s.worst_added_scene.c_str(), s.default_p99, s.worst_p99, s.worst_p99_scene.c_str(),
                over.empty() ? "none" : over.c_str());
  }
  for (const std::string& note : notes) std::printf("note: %s\n", note.c_str());
  if (!writeErrorReport(args.get("out"), reports, notes, &err)) return fail("error-report", err);
  std::printf("\nwrote %s/index.html, report.json, points.csv, *_pareto.svg, *_flip_*.png\n", args.get("out").c_str());
  return 0;
}

}  // namespace tileshade::cli
