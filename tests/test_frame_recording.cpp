// tests/test_frame_recording.cpp — the frame recorder and render's debug outputs: the image is
// unchanged, EXR layers read back against the stats and a brute-force count, the trace's shape,
// culling validation on real scenes.
#include <map>
#include <random>
#include <set>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include "api/catalog_impl.h"
#include "cli/debug_exr.h"
#include "cli/debug_views.h"
#include "cli/frame_diff.h"
#include "cli/public_scene.h"
#include "cli/render_debug_outputs.h"
#include "cli/report_data.h"
#include "cli/trace_json.h"
#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_renderer.h"
#include "overlay_runtime/frame_setup.h"
#include "reference/reference_shader.h"
#include "scene/atomic_file.h"
#include "scene/default_scene.h"
#include "tests/pipeline_helpers.h"
#include "tests/support/public_recorded.h"
#include "tests/support/synthetic_scene.h"
#include "tests/support/test_paths.h"

using namespace tileshade;

namespace {

using test::PublicRecorded;
using test::renderRecorded;

const Scene& smallDefaultScene() {
  static const Scene scene = [] {
    DefaultSceneParams p;
    p.width = 320;
    p.height = 200;  // partial tiles at the bottom
    return makeDefaultScene(p);
  }();
  return scene;
}

struct Rendered {
  HdrImage image;
  FrameStats stats;
};

Rendered render(const GBuffer& g, const LightList& lights, RenderOptions o) {
  std::string err;
  auto r = FrameRenderer::create(o, &err);
  INFO(err);
  REQUIRE(r);
  Rendered out;
  REQUIRE(r->render(g, lights, &out.image, &out.stats, &err));
  return out;
}

RenderOptions permOptions() {
  RenderOptions o;
  o.mode = RenderMode::Perm;
  o.catalog = pipeline::embeddedKeySetCatalog();  // the key set the executable embeds
  o.workers = 2;
  return o;
}

/// One channel of an EXR as uint32 (UINT) or float, read with OpenEXR directly.
template <typename T>
std::vector<T> readChannel(const std::string& path, const std::string& name, int* w, int* h) {
  Imf::InputFile in(path.c_str());
  const Imath::Box2i dw = in.header().dataWindow();
  *w = dw.max.x - dw.min.x + 1;
  *h = dw.max.y - dw.min.y + 1;
  REQUIRE(in.header().channels().findChannel(name) != nullptr);
  std::vector<T> v(size_t(*w) * size_t(*h));
  Imf::FrameBuffer fb;
  fb.insert(name, Imf::Slice::Make(std::is_same_v<T, uint32_t> ? Imf::UINT : Imf::FLOAT, v.data(), dw, sizeof(T),
                                   sizeof(T) * size_t(*w)));
  in.setFrameBuffer(fb);
  in.readPixels(dw.min.y, dw.max.y);
  return v;
}

}  // namespace

TEST_CASE("recording: a recorder leaves the image bit-identical in perm and uber modes", "[recording]") {
  const Scene& s = smallDefaultScene();
  for (RenderMode mode : {RenderMode::Perm, RenderMode::Uber}) {
    RenderOptions o = permOptions();
    o.mode = mode;
    const Rendered plain = render(s.gbuffer, s.lights, o);
    FrameRecorder::Options ro;
    ro.pixel_lights = true;
    ro.validate_culling = true;
    FrameRecorder rec(ro);
    o.recorder = &rec;
    const Rendered recorded = render(s.gbuffer, s.lights, o);
    REQUIRE(plain.image.rgba.size() == recorded.image.rgba.size());
    CHECK(plain.image.rgba == recorded.image.rgba);
    CHECK(recorded.stats.subtiles_per_key == plain.stats.subtiles_per_key);
  }
}

TEST_CASE("recording: per-subtile records add up to the frame's counters", "[recording]") {
  const Scene& s = smallDefaultScene();
  FrameRecorder rec;
  RenderOptions o = permOptions();
  o.recorder = &rec;
  const Rendered r = render(s.gbuffer, s.lights, o);
  uint64_t shaded = 0, lit = 0, refs = 0, quads = 0, misses = 0, tile_refs = 0, calls = 0, spec = 0, lobe = 0;
  std::set<int> workers;
  for (const SubtileRecord& sr : rec.subtiles()) {
    shaded += sr.passes ? 1 : 0;
    calls += sr.passes;
    lit += sr.lit_light_pixels;
    spec += sr.specular_light_quads;
    lobe += sr.lobe_skipped_light_quads;
    refs += sr.lights[kStageNormalCone];
    quads += sr.quads_shaded;
    misses += sr.cache == CacheEvent::Miss;
  }
  for (const TileRecord& t : rec.tiles()) {
    tile_refs += t.lights;
    workers.insert(t.worker);
    CHECK(t.end_ns >= t.start_ns);
  }
  CHECK(shaded == r.stats.subtiles);  // subtiles with geometry (all-sky ones are counted apart)
  CHECK(calls == r.stats.kernel_calls);
  CHECK(lit == r.stats.lit_light_pixels);
  CHECK(spec == r.stats.light_quads_specular);
  CHECK(lobe == r.stats.light_quads_lobe_skipped);
  CHECK(r.stats.light_quads_lobe_skipped > 0);  // the default scene has glossy pixels
  CHECK(refs == r.stats.subtile_light_refs);
  CHECK(quads == r.stats.quads_shaded);
  CHECK(tile_refs == r.stats.tile_light_refs);
  CHECK(misses <= r.stats.overlay.misses);  // a subtile records its worst event; a miss is one lookup
  CHECK(workers.count(-1) == 0);
  CHECK(*workers.rbegin() < 2);
}

TEST_CASE("debug EXR: debug.key histogram over subtiles equals the stats' subtiles per key", "[recording][exr]") {
  const Scene& s = smallDefaultScene();
  api::RecordingOptions ro;
  ro.pixel_lights = true;
  const PublicRecorded r = renderRecorded(s.gbuffer, s.lights, api::KernelMode::Permutations, ro);
  const std::string path = test::scratchDir("debug_exr_keys") + "/d.exr";
  std::string err;
  REQUIRE(cli::writeDebugExr(path, r.image, s.gbuffer, r.recording(), &err));
  int w = 0, h = 0;
  const std::vector<uint32_t> key = readChannel<uint32_t>(path, "debug.key", &w, &h);
  REQUIRE(w == s.gbuffer.width);
  REQUIRE(h == s.gbuffer.height);
  // One sample per subtile (its top-left pixel); every pixel of a subtile must agree with it.
  std::map<uint32_t, uint64_t> histogram;
  for (int y0 = 0; y0 < h; y0 += int(TS_SUBTILE_H))
    for (int x0 = 0; x0 < w; x0 += int(TS_SUBTILE_W)) {
      const uint32_t k = key[size_t(y0) * size_t(w) + size_t(x0)];
      for (int y = y0; y < std::min(h, y0 + int(TS_SUBTILE_H)); ++y)
        for (int x = x0; x < std::min(w, x0 + int(TS_SUBTILE_W)); ++x) REQUIRE(key[size_t(y) * size_t(w) + size_t(x)] == k);
      if (k) ++histogram[k];  // 0: not shaded (all sky)
    }
  const std::vector<std::pair<uint32_t, uint64_t>> per_key = r.renderer->subtilesPerKey();
  for (const auto& [k, n] : per_key) {
    INFO("key " << keyToId(PermutationKey{k}));
    CHECK(histogram[k] == n);
  }
  CHECK(histogram.size() == per_key.size());
  for (const char* name : {"R", "debug.resolution", "debug.tileLights", "debug.subtileLights", "debug.pixelLights",
                           "debug.costNs", "debug.cacheMiss", "gbuffer.albedo.R", "gbuffer.normal.Z", "gbuffer.depth",
                           "gbuffer.material"}) {
    Imf::InputFile in(path.c_str());
    INFO(name);
    CHECK(in.header().channels().findChannel(name) != nullptr);
  }
}

TEST_CASE("debug EXR: debug.pixelLights equals a brute-force count with the double reference", "[recording][exr]") {
  test::PlaneSceneParams p;
  p.width = 96;
  p.height = 72;
  p.eye = {0.0, 0.0, 4.0};
  p.material.albedo = {200, 180, 160};
  p.material.specular_albedo = 40;
  p.material.smoothness = 120;
  const GBuffer g = test::makePlaneGBuffer(p);
  LightList lights;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> xy(-2.5, 2.5), height(0.2, 1.0), radius(0.6, 2.2);
  for (int i = 0; i < 14; ++i)
    lights.lights.push_back(makePointLight({xy(rng), xy(rng), height(rng)}, {1.0, 0.9, 0.8}, 2.0, radius(rng)));
  lights.lights.push_back(makeSpotLight({0.5, -0.5, 1.5}, {0.0, 0.0, -1.0}, 10.0, 30.0, {1, 1, 1}, 3.0, 3.0));
  lights.lights.push_back(makeLineLight({-2.0, 1.0, 0.5}, {1.0, 1.5, 0.4}, {0.5, 0.7, 1.0}, 2.0, 1.0));
  Light clipped = makePointLight({1.5, 1.5, 0.6}, {1, 1, 1}, 2.0, 1.8);
  clipped.num_clip_planes = 1;
  clipped.clip_planes[0] = {1.0, 0.0, 0.0, -1.4};  // lit only where x >= 1.4
  lights.lights.push_back(clipped);

  for (api::KernelMode mode : {api::KernelMode::Ubershader, api::KernelMode::Permutations}) {
    api::RecordingOptions ro;
    ro.pixel_lights = true;
    const PublicRecorded r = renderRecorded(g, lights, mode, ro);
    const std::string path = test::scratchDir("debug_exr_pixels") + "/d.exr";
    std::string err;
    REQUIRE(cli::writeDebugExr(path, r.image, g, r.recording(), &err));
    int w = 0, h = 0;
    const std::vector<uint32_t> counts = readChannel<uint32_t>(path, "debug.pixelLights", &w, &h);
    ReferenceOptions ref;
    int mismatches = 0, lit_pixels = 0, max_count = 0;
    std::vector<LightList> each(lights.lights.size());
    for (size_t i = 0; i < lights.lights.size(); ++i) each[i].lights = {lights.lights[i]};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const glm::dvec3 base = shadeReferencePixel(g, LightList{}, x, y, ref).rgb;
        int n = 0;
        for (const LightList& one : each) n += shadeReferencePixel(g, one, x, y, ref).rgb != base;
        mismatches += int(counts[size_t(y) * size_t(w) + size_t(x)]) != n;
        lit_pixels += n > 0;
        max_count = std::max(max_count, n);
      }
    INFO("lit pixels " << lit_pixels << ", max count " << max_count);
    CHECK(lit_pixels > w * h / 3);  // the scene is not trivially dark
    CHECK(max_count >= 3);
    CHECK(mismatches == 0);
  }
}

TEST_CASE("trace: valid JSON with one slice per tile on per-worker tracks, phases inside their tile", "[recording][trace]") {
  const Scene& s = smallDefaultScene();
  const PublicRecorded r = renderRecorded(s.gbuffer, s.lights, api::KernelMode::Permutations, {});
  const std::string path = test::scratchDir("trace") + "/t.json";
  std::string err, text;
  REQUIRE(writeBytesAtomically(path, cli::frameTrace(r.recording(), "test").dump(), &err));
  REQUIRE(readFileBytes(path, 64 << 20, &text, &err));
  const nlohmann::json j = nlohmann::json::parse(text);  // throws (fails the test) if invalid
  const int tiles = ((320 + 63) / 64) * ((200 + 63) / 64);
  std::map<std::string, int> tile_names;
  std::set<int> tracks, named_tracks;
  std::map<int, std::vector<std::pair<double, double>>> tile_spans;
  for (const auto& e : j["traceEvents"]) {
    if (e["ph"] == "M" && e["name"] == "thread_name") named_tracks.insert(e["tid"].get<int>());
    if (e["ph"] != "X") continue;
    const std::string name = e["name"];
    if (name.rfind("tile ", 0) == 0) {
      ++tile_names[name];
      tracks.insert(e["tid"].get<int>());
      tile_spans[e["tid"].get<int>()].push_back({e["ts"].get<double>(), e["ts"].get<double>() + e["dur"].get<double>()});
    }
  }
  CHECK(int(tile_names.size()) == tiles);
  for (const auto& [name, n] : tile_names) CHECK(n == 1);
  // Every tile is on a worker's track (which worker takes which tile is up to the scheduler), and
  // each worker has its named track.
  for (int t : tracks) CHECK((t == 0 || t == 1));
  CHECK(named_tracks == std::set<int>{0, 1});
  for (const auto& e : j["traceEvents"]) {  // every phase slice lies within a tile of its track
    if (e["ph"] != "X" || e["name"].get<std::string>().rfind("tile ", 0) == 0) continue;
    const double b = e["ts"], end = b + e["dur"].get<double>();
    bool inside = false;
    for (const auto& [tb, te] : tile_spans[e["tid"].get<int>()]) inside |= b >= tb - 1e-6 && end <= te + 1e-6;
    CHECK(inside);
  }
}

TEST_CASE("validate-culling: zero errors on the default scene, every removed light shaded", "[recording][validate]") {
  const Scene& s = smallDefaultScene();
  // Capacity 16: multi-pass tiles, whose subtiles shade their kept lights in several runs; each
  // removed light must still be validated once per subtile, not once per run.
  const uint32_t capacity = GENERATE(uint32_t(kDefaultTileLightCapacity), 16u);
  INFO("tile light capacity " << capacity);
  FrameRecorder::Options ro;
  ro.validate_culling = true;
  FrameRecorder rec(ro);
  RenderOptions o = permOptions();
  o.tile_light_capacity = capacity;
  o.recorder = &rec;
  const Rendered r = render(s.gbuffer, s.lights, o);
  CHECK(rec.cullingErrorTotal() == 0);
  // Every shaded subtile is validated against every light of the file with R > 0, less those it kept.
  FrameSetup all;  // every light the frame setup keeps (R > 0, finite), before the camera cull
  std::string err;
  REQUIRE(prepareFrame(s.gbuffer, s.lights, &all, &err, false));
  const uint64_t lights_with_radius = all.lights[0].size() + all.lights[1].size() + all.lights[2].size();
  uint64_t expected_pairs = 0, shaded = 0;
  for (const SubtileRecord& sr : rec.subtiles())
    if (sr.passes) {
      ++shaded;
      expected_pairs += lights_with_radius - sr.lights[kStageNormalCone];
    }
  CHECK(rec.subtilesValidated() == shaded);
  CHECK(rec.lightsValidated() == expected_pairs);
  CHECK(expected_pairs > shaded * 100);  // culling really removed lights
  (void)r;
}

TEST_CASE("validate-culling: a rate samples that fraction of subtiles, deterministically", "[recording][validate]") {
  FrameRecorder::Options ro;
  ro.validate_culling = true;
  ro.validate_rate = 0.25;
  FrameRecorder rec(ro);
  int sampled = 0, again = 0;
  for (int t = 0; t < 1000; ++t)
    for (int s = 0; s < 8; ++s) {
      sampled += rec.sampledForValidation(t, s);
      again += rec.sampledForValidation(t, s);
    }
  CHECK(sampled == again);
  CHECK(sampled > 1800);
  CHECK(sampled < 2200);
}

TEST_CASE("frame diff: identical recordings change nothing, another light count changes exactly the keys that differ", "[recording][diff]") {
  DefaultSceneParams pa;
  pa.width = 256;
  pa.height = 128;
  DefaultSceneParams pb = pa;
  pb.num_lights = 200;  // fewer lights: fewer light types per subtile, other keys
  const Scene a = makeDefaultScene(pa), b = makeDefaultScene(pb);
  auto recorded = [](const Scene& s, nlohmann::json* out, std::vector<uint32_t>* keys) {
    // One worker: a deterministic tile order, so the same overlay-cache decisions.
    const PublicRecorded r = renderRecorded(s.gbuffer, s.lights, api::KernelMode::Permutations, {}, 1);
    cli::RecordedFrame f{&s, &r.image, &r.recording(), &r.stats, &r.stats_json, "test", "perm"};
    (*out)["recording"] = cli::recordingJson(f);
    for (const api::SubtileRecord& sr : r.recording().subtiles()) keys->push_back(sr.passes ? sr.key : 0u);
  };
  nlohmann::json ja, ja2, jb;
  std::vector<uint32_t> ka, ka2, kb;
  recorded(a, &ja, &ka);
  recorded(a, &ja2, &ka2);
  recorded(b, &jb, &kb);
  cli::FrameDiff same, diff;
  std::string err;
  REQUIRE(cli::diffRecordedFrames(ja, "a", ja2, "a2", 0.5, 1u << 30, &same, &err));
  CHECK(same.key_changed == 0);
  CHECK(same.kernel_changed == 0);
  CHECK(same.cost_changed == 0);  // min_ns of 1 s: no cost change can count
  REQUIRE(cli::diffRecordedFrames(ja, "a", jb, "b", 0.5, 1u << 30, &diff, &err));
  uint64_t expected = 0, shaded = 0;
  for (size_t i = 0; i < ka.size(); ++i) {
    expected += ka[i] != kb[i];
    shaded += ka[i] || kb[i];
  }
  CHECK(expected > 0);
  CHECK(diff.key_changed == expected);
  CHECK(diff.subtiles == shaded);
  uint64_t listed = 0;
  for (const auto& [t, n] : diff.transitions) listed += n;
  CHECK(listed == expected);
  // Different frame sizes are refused with the file's name.
  nlohmann::json other = ja;
  other["recording"]["width"] = 128;
  CHECK_FALSE(cli::diffRecordedFrames(ja, "a.json", other, "other.json", 0.5, 0, &diff, &err));
  CHECK(err.find("other.json") != std::string::npos);
  CHECK_FALSE(cli::diffRecordedFrames(nlohmann::json::object(), "none.json", ja, "a", 0.5, 0, &diff, &err));
  CHECK(err.find("none.json: no per-subtile recording") != std::string::npos);
}

TEST_CASE("recording: a tile's cost in the report data, the EXR and the PNG view is its span less the recorder's per-pixel passes", "[recording]") {
  const Scene& s = smallDefaultScene();
  api::RecordingOptions ro;
  ro.pixel_lights = true;  // the views' exact light count: a pass a frame without a recording does not run
  const PublicRecorded r = renderRecorded(s.gbuffer, s.lights, api::KernelMode::Permutations, ro);
  const api::FrameRecording& rec = r.recording();
  const cli::RecordedFrame frame{&s, &r.image, &rec, &r.stats, &r.stats_json, "small", "perm"};
  const nlohmann::json data = cli::reportData(frame);
  const std::string path = test::scratchDir("tile_cost") + "/d.exr";
  std::string err;
  REQUIRE(cli::writeDebugExr(path, r.image, s.gbuffer, rec, &err));
  int w = 0, h = 0;
  const std::vector<float> exr_cost = readChannel<float>(path, "debug.tileCostNs", &w, &h);
  const int tiles_x = (w + int(TS_TILE_SIZE) - 1) / int(TS_TILE_SIZE);
  REQUIRE(data["tiles"].size() == rec.tiles().size());
  double view_max = 0;
  const std::vector<double> view = cli::subtileValues(rec, "tile-cost", &view_max);  // the PNG view's values
  REQUIRE(view.size() == rec.tiles().size() * 8);
  uint64_t debug_ns = 0;
  for (size_t i = 0; i < rec.tiles().size(); ++i) {
    const api::TileRecord& t = rec.tiles()[i];
    if (t.worker < 0) continue;
    INFO("tile " << i);
    debug_ns += t.phase_ns[api::kPhaseDebug];
    REQUIRE(t.end_ns - t.start_ns >= t.phase_ns[api::kPhaseDebug]);
    const uint64_t cost = t.end_ns - t.start_ns - t.phase_ns[api::kPhaseDebug];
    CHECK(t.costNs() == cost);
    CHECK(data["tiles"][i]["cost"].get<uint64_t>() == cost);
    const size_t px = size_t(int(i) / tiles_x) * TS_TILE_SIZE * size_t(w) + size_t(int(i) % tiles_x) * TS_TILE_SIZE;
    CHECK(exr_cost[px] == float(cost));
    CHECK(view[i * 8] == double(cost));
  }
  CHECK(debug_ns > 0);  // the passes ran, so the spans hold more than the costs
}
