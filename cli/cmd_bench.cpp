// cli/cmd_bench.cpp — `tileshade bench`: speed against error, every configuration side by side
// from one run (medians of repeated frames), each compared with the double-precision reference.
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include "cli/bench_baselines.h"
#include "cli/bench_feature_cost.h"
#include "cli/bench_fixed_phases.h"
#include "cli/bench_key_sets.h"
#include "cli/bench_machine_moment.h"
#include "cli/bench_measure.h"
#include "cli/bench_perm.h"
#include "cli/bench_recording.h"
#include "cli/bench_scaling.h"
#include "cli/bench_scenes.h"
#include "cli/catalog_loading.h"
#include "cli/commands.h"
#include "cli/render_settings.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/optimisations.h"
#include "reference/reference_shader.h"
#include "scene/atomic_file.h"
#include "scene/image_compare.h"
#include "scene/worker_count.h"

namespace tileshade::cli {

namespace {

struct BenchRow {
  std::string name;
  RenderOptions options;
};

std::vector<BenchRow> benchRows(const RenderOptions& base, int cores) {
  std::vector<BenchRow> rows;
  auto add = [&](const std::string& name, auto tweak) {
    RenderOptions o = base;
    tweak(o);
    rows.push_back({name, o});
  };
  add("uber", [](RenderOptions&) {});
  add("uber 1 worker", [](RenderOptions& o) { o.workers = 1; });
  if (cores != 2) add("uber 2 workers", [](RenderOptions& o) { o.workers = 2; });
  for (const OptimisationInfo& opt : optimisations())  // the kernel's switches; the culling stages' are in --fixed-phases
    if (opt.kernel_bit) add("uber no " + std::string(opt.flag), [bit = opt.bit](RenderOptions& o) { disableOptimisations(bit, &o); });
  add("uber sg specular", [](RenderOptions& o) { o.specular_sg = true; });
  add("uber cull subtile", [](RenderOptions& o) { o.cull = CullMode::Subtile; });
  add("uber cull tile", [](RenderOptions& o) { o.cull = CullMode::Tile; });
  add("uber cull none", [](RenderOptions& o) { o.cull = CullMode::None; });
  for (const ImplementationSwitch& sw : kImplementationSwitches)  // the rest are in --fixed-phases
    if (sw.bench_table == SwitchBenchTable::Frame) add(sw.bench_row, [m = sw.member](RenderOptions& o) { o.*m = false; });
  add("uber avx2", [](RenderOptions& o) {
    o.isa = KernelIsa::Avx2;
    o.isa_forced = true;
  });
  return rows;
}

/// The reference row and every uber configuration, interleaved: one cold frame each, then `frames`
/// rounds of one frame per configuration (bench_measure.h), so the machine's slow moments hit every
/// row alike.
bool runUberRows(const Scene& scene, const ReferenceStats& rs, const FloatImage& ref_f, const FloatImage& ref_sg_f,
                 long long frames, bool quick, int cores, std::string* errp) {
  std::string& err = *errp;
  std::printf("\n%-22s %10s %9s %9s %7s %12s %9s %9s %10s %10s\n", "configuration", "median ms",
              "vs ref", "vs uber", "cull %", "lit lt-px", "ns/lp/c", "shade ns", "p99 rel", "max rel");
  std::printf("%-22s %10.1f %9s %9s %7s %12llu %9.2f %9s %10s %10s\n", "reference (exact)", rs.seconds * 1e3,
              "1.0x", "", "", (unsigned long long)rs.lit_light_pixels,
              rs.seconds * 1e9 * cores / double(std::max<uint64_t>(1, rs.lit_light_pixels)), "", "0", "0");
  std::vector<BenchRow> rows = benchRows(RenderOptions{}, cores);
  if (quick) rows.resize(2);
  std::vector<BenchConfig> configs;
  for (const BenchRow& row : rows) configs.push_back({row.name, &scene, row.options, 0});
  std::vector<BenchResult> res;
  // One untimed frame before each timed one: a frame of `uber cull none` (or any other row) would
  // otherwise leave the next row's data out of the caches.
  if (!measureInterleaved(configs, frames, &res, &err, 1)) return false;
  for (size_t i = 0; i < rows.size(); ++i) {
    const BenchRow& row = rows[i];
    const BenchResult& r = res[i];
    if (!r.ok()) {
      std::printf("%-22s skipped: %s\n", row.name.c_str(), r.skipped.c_str());
      continue;
    }
    const double ms = r.medianMs();
    // vs uber: the median over rounds of the uber row's frame over this row's, both from one round.
    std::vector<double> per_round;
    if (res[0].ok())
      for (size_t f = 0; f < r.ms.size() && f < res[0].ms.size(); ++f) per_round.push_back(res[0].ms[f] / r.ms[f]);
    const FrameStats& fs = r.steady;
    const double phases = double(fs.phaseNs());
    const double cull_share = phases > 0 ? 100.0 * double(fs.cull_tile_ns + fs.cull_subtile_ns) / phases : 0;
    const int workers = fs.workers;
    const double lit = double(std::max<uint64_t>(1, fs.lit_light_pixels));
    CompareResult cr;
    compareImages(row.options.specular_sg ? ref_sg_f : ref_f, toFloatImage(r.image), &cr, &err);
    std::printf("%-22s %10.2f %8.1fx %8.2fx %6.1f%% %12llu %9.3f %9.3f %10.2e %10.2e\n", row.name.c_str(), ms,
                rs.seconds * 1e3 / ms, per_round.empty() ? 1.0 : benchMedian(per_round), cull_share,
                (unsigned long long)fs.lit_light_pixels, ms * 1e6 * workers / lit,
                r.medianShadeMs() * 1e6 / lit, cr.p99_rel, cr.max_rel);
  }
  std::printf(
      "\nRows interleaved: one cold frame each, then rounds of an untimed and a timed frame per row. vs ref:\n"
      "speed-up of the median frame against the reference; vs uber: median over the rounds of the uber\n"
      "row's frame / this row's.\n"
      "cull %%: tile + subtile culling share of the summed phase time. ns/lp/c: frame time x workers\n"
      "per lit light-pixel; shade ns: kernel time (summed over workers) per lit light-pixel. Errors are\n"
      "relative, per channel, over pixels whose reference exceeds %g (sg rows against the sg reference).\n",
      kCompareFloor);
  return true;
}

}  // namespace

int runBench(const Argv& argv) {
  CommandSpec spec{
      "bench",
      "tileshade bench [--scene default | --gbuffer G --lights L] [--frames N] [--quick]\n"
      "                [--permutations DIR] [--perm-only] [--plot FILE.svg]",
      "Renders the scene with the reference and with each uber configuration (each optimisation\n"
      "off in turn, 1 and 2 workers, sg specular, each culling level, each ISA), --frames times\n"
      "per configuration, and prints median frame time, speed-up, culling share, lit light-pixels,\n"
      "ns per lit light-pixel per core, and the error of each against the reference (p99/max rel).\n"
      "With a catalog (--permutations DIR, or blobs embedded beyond the übershaders) it adds perm\n"
      "rows, measured interleaved frame by frame: perm vs uber (errors, differing pixels), the same on\n"
      "a diffuse-dominant variant of the scene, overlay-cache hit rates and miss cost, LRU vs\n"
      "flush-all, grouping by key on/off, and an overlay-size sweep (table + SVG chart).\n"
      "Recording-cost rows: the frame recorder off and on, interleaved (--recording-only: just those).\n"
      "Baselines, interleaved: the static übershader (every feature everywhere, branch-free), the\n"
      "übershader, perm and a plain float C++ tiled-deferred peer; cost per feature per quad (cycles), the\n"
      "light loop per shaded light-quad and the floor its divisions set.\n"
      "--scaling: only the lights x resolution table (minutes; --frames defaults to 3 there).\n"
      "--key-sets A,B,...: only catalogs side by side (keys, blobs, kernels, hit rate, frame time).\n"
      "--fixed-phases: only the phase shares with each fixed-phase switch on and off.\n"
      "All figures come from this one run: the machine is shared, so compare ratios, not runs.",
      sceneOptions(),
      0,
      0};
  spec.options.push_back({"frames", "N", "frames per configuration (default 7)"});
  spec.options.push_back({"quick", "", "only uber, uber 1 worker and the reference; perm: no eviction/grouping rows, 3-point sweep"});
  for (OptionSpec o : catalogOptions()) {
    if (o.name == "permutations") o.help = "catalog written by `tileshade build --out DIR`: adds the perm rows";
    spec.options.push_back(o);
  }
  spec.options.push_back({"perm-only", "", "skip the uber optimisation rows (perm rows only)"});
  spec.options.push_back({"plot", "FILE.svg", "also write the overlay-size sweep chart, SVG (none without it)"});
  spec.options.push_back({"recording-only", "", "only the recording-cost rows (frame recorder off vs on)"});
  spec.options.push_back({"baselines-only", "", "only the baseline table (static uber, uber, perm, float C++ peer), the cost per feature and the light-loop rows"});
  spec.options.push_back({"scaling", "", "only the scaling table: lights 256..64k x 360p..4K (frame, culling share, ns per lit light-pixel)"});
  spec.options.push_back({"scaling-max-pixels", "N", "--scaling: skip resolutions above N pixels"});
  spec.options.push_back({"scaling-max-lights", "N", "--scaling: skip light counts above N"});
  spec.options.push_back({"key-sets", "A,B,...", "only the key-set table: 'embedded' and catalog directories (e.g. `build --max-keys N` outputs) side by side with uber: keys, blobs, kernels, hit rate, frame time"});
  spec.options.push_back({"fixed-phases", "", "only the fixed-phase table: each phase's share of worker time and the serial setup, with each fixed-phase switch (batched bounds, streamed DMA out) on and off, interleaved (perm row with a catalog)"});
  spec.options.push_back({"isa", "ISA", "--key-sets, --fixed-phases: kernel ISA of every row, " + isaNameList() + " (default: the best this CPU runs)"});
  spec.options.push_back({"compare-scenes", "A,B,...", "only a side-by-side table of these scenes ('default' or import-scene directories), measured interleaved"});
  Arguments args;
  if (int rc = handleParse(spec, args, argv); rc >= 0) return rc;
  long long frames;
  std::string err, label;
  if (!args.getInt("frames", 1, 1000, args.has("scaling") ? 3 : 7, &frames, &err)) return fail("bench", err);
  // The chart is written after minutes of measuring: where it goes is checked first.
  if (!args.get("plot").empty() && !checkOutputDestination(args.get("plot"), &err)) return fail("bench", err);
  if (args.has("scaling")) {
    long long max_pixels, max_lights;
    if (!args.getInt("scaling-max-pixels", 1, 1LL << 40, 0, &max_pixels, &err) ||
        !args.getInt("scaling-max-lights", 1, 1LL << 40, 0, &max_lights, &err))
      return fail("bench", err);
    printMachineMoment("start");
    if (!runScalingBench(frames, max_pixels, max_lights, &err)) return fail("bench", err);
    std::printf("\n");
    printMachineMoment("end");
    return 0;
  }
  Scene scene;
  if (!loadScene(args, &scene, &label, &err)) return fail("bench", err);
  const int cores = workerCount(0);
  std::shared_ptr<const Catalog> catalog;
  std::string catalog_label, catalog_note;
  const BenchCatalog have = loadBenchCatalog(args, &catalog, &catalog_label, &catalog_note);
  if (have == BenchCatalog::Error) return fail("bench", catalog_note);
  if (args.has("perm-only") && have != BenchCatalog::Loaded) return fail("bench", "--perm-only: " + catalog_note);
  std::vector<KeySetRow> key_set_rows;  // loaded before anything is printed: a bad one is the only output
  if (args.has("key-sets") && !loadKeySetRows(args.get("key-sets"), args.has("trust-catalog"), &key_set_rows, &err))
    return fail("bench", err);

  KernelIsa isa_choice{};
  if (args.has("isa") && !parseIsa(args.get("isa"), &isa_choice))
    return fail("bench", "unknown --isa '" + args.get("isa") + "' (" + isaNameList() + ")");
  if (args.has("isa") && !args.has("key-sets") && !args.has("fixed-phases"))
    return fail("bench", "--isa applies to --key-sets and --fixed-phases only (the other tables have their ISA rows)");
  const KernelIsa* isa = args.has("isa") ? &isa_choice : nullptr;
  std::printf("scene: %s, %zu lights, %d cores, %lld frames per configuration\n", label.c_str(),
              scene.lights.lights.size(), cores, frames);
  printMachineMoment("start");
  // The same line after the tables: a run whose two lines differ spans both kinds of moment.
  auto done = [](int rc) {
    if (rc == 0) {
      std::printf("\n");
      printMachineMoment("end");
    }
    return rc;
  };
  const std::shared_ptr<const Catalog> recording_catalog = have == BenchCatalog::Loaded ? catalog : nullptr;
  if (args.has("compare-scenes")) {
    if (!runSceneComparison(args.get("compare-scenes"), recording_catalog, frames, &err)) return fail("bench", err);
    return done(0);
  }
  if (args.has("key-sets")) {
    if (!runKeySetBench(scene, key_set_rows, frames, isa, &err)) return fail("bench", err);
    return done(0);
  }
  if (args.has("fixed-phases")) {
    if (!runFixedPhaseBench(scene, recording_catalog, frames, isa, &err)) return fail("bench", err);
    return done(0);
  }
  if (args.has("recording-only")) {
    if (!runRecordingBench(scene, recording_catalog, frames, &err)) return fail("bench", err);
    return done(0);
  }
  HdrImage reference;
  ReferenceStats rs;
  if (!renderReference(scene.gbuffer, scene.lights, ReferenceOptions{}, &reference, &rs, &err))
    return fail("bench", err);
  const FloatImage ref_f = toFloatImage(reference);

  if (args.has("baselines-only")) {
    if (!runBaselineBench(scene, ref_f, recording_catalog, frames, &err)) return fail("bench", err);
    runFeatureCostBench(args.has("quick"));
    return done(0);
  }
  if (!args.has("perm-only")) {
    HdrImage reference_sg;
    ReferenceOptions rso;
    rso.specular = SpecularModel::SphericalGaussian;
    ReferenceStats rs_sg;
    if (!renderReference(scene.gbuffer, scene.lights, rso, &reference_sg, &rs_sg, &err)) return fail("bench", err);
    if (!runUberRows(scene, rs, ref_f, toFloatImage(reference_sg), frames, args.has("quick"), cores, &err))
      return fail("bench", err);
  }
  if (!args.has("perm-only")) {
    if (!runBaselineBench(scene, ref_f, recording_catalog, frames, &err)) return fail("bench", err);
    runFeatureCostBench(args.has("quick"));
    std::printf("\nkey-set table for several `build --max-keys N`: `tileshade bench --key-sets DIR,...` (benchmarks/key_sets.sh).\n");
  }
  if (!runRecordingBench(scene, recording_catalog, frames, &err)) return fail("bench", err);
  if (have != BenchCatalog::Loaded) {
    std::printf("\n%s\n", catalog_note.c_str());
    return done(0);
  }
  PermBenchInput pin;
  pin.scene = &scene;
  pin.reference = &ref_f;
  pin.catalog = catalog;
  pin.catalog_label = catalog_label;
  pin.frames = frames;
  pin.quick = args.has("quick");
  pin.plot_path = args.get("plot", "");
  return done(runPermBench(pin));
}

}  // namespace tileshade::cli
