// include/tileshade/renderer.h — the public renderer: persistent worker threads that shade a
// G-buffer and a light list into an fp16 RGBA frame, tile by tile (docs/embedding.md).
//
// Ownership: a Renderer owns its worker threads and local stores (created by create(), joined by
// the destructor) and a reference to its catalog. It never keeps a pointer into a view or a light
// list after render() returns.
// Threads: render(), the statistics, recording() and subtilesPerKey() are for one thread at a
// time per Renderer (calls from several threads must be serialised by the caller); setCatalog()
// may be called from any thread at any time. Separate Renderers are independent.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tileshade/catalog.h"
#include "tileshade/frame_recording.h"
#include "tileshade/frame_views.h"
#include "tileshade/light.h"

namespace tileshade::api {

enum class KernelMode : uint8_t {
  Permutations,  ///< each subtile's specialised kernel from the catalog, through an overlay cache
  Ubershader,    ///< the übershader linked into the library on every subtile (same bits)
  /// The scalar double-precision oracle (docs/shading.md): every pixel shaded from every light,
  /// no tiles, no catalog. Only specular and workers apply; record must be false.
  Reference,
};
/// Which culling stages run; each removes only lights whose contribution is exactly zero, so every
/// level gives the same bits (fewer stages: slower, for measuring them).
enum class Culling : uint8_t {
  Full,     ///< frustum, 64x64 tile, 32x16 subtile bounds, clip planes, stencil masks, normal cones
  Subtile,  ///< frustum, tile and subtile bounds
  Tile,     ///< frustum and tile
  None,     ///< every subtile gets every light
};
/// The overlay cache's choice of what to evict when a kernel does not fit.
enum class Eviction : uint8_t { LeastRecentlyUsed, FlushAll };
/// The optimisations RendererOptions::disabled_optimisations switches off, to measure them: one
/// enumerator per row of tileshade/optimisations.def, whose columns say what each does (`On`),
/// what the frame does without it (`Off`) and whether the frame is then the same bits (`SameBits`);
/// kAllOptimisations is every one.
enum Optimisation : uint32_t {
#define TS_OPTIMISATION(Enumerator, Bit, Flag, KernelBit, HostSwitch, SameBits, On, Off) Enumerator = 1u << (Bit),
#include "tileshade/optimisations.def"
  kAllOptimisations = 0
#define TS_OPTIMISATION(Enumerator, Bit, Flag, KernelBit, HostSwitch, SameBits, On, Off) | Enumerator
#include "tileshade/optimisations.def"
  ,
};

struct RendererOptions {
  KernelMode kernels = KernelMode::Permutations;
  Specular specular = Specular::Exact;
  int workers = 0;                   ///< worker threads; 0: one per hardware thread
  /// A kernel ISA by name, as `tileshade render --isa` takes it ("avx2", "avx512": the rows of the
  /// kernel table); empty: the best the CPU runs (and, with permutations, the catalog holds).
  std::string isa;
  size_t local_store_bytes = 0;      ///< each worker's local-store budget; 0: the default (docs/local_store.md)
  size_t overlay_bytes = 0;          ///< its overlay (code) part; 0: what the data leaves of the budget
  uint32_t tile_light_capacity = 0;  ///< lights one tile pass holds (at most 65535, at least 16); 0: the default (512)
  bool strict = false;               ///< Permutations: a subtile without an exact permutation fails the frame
  Culling culling = Culling::Full;
  uint32_t disabled_optimisations = 0;  ///< Optimisation bits to switch off (0: all on)
  Eviction eviction = Eviction::LeastRecentlyUsed;  ///< Permutations: overlay-cache policy
  bool group_by_key = true;          ///< Permutations: shade a tile's subtiles grouped by key (fewer loads)
  /// Permutations: serve a subtile with a resident superset kernel up to this much costlier
  /// instead of loading a cheaper one (-1..100; negative: off).
  float resident_slack = 0.25f;
  /// Record every frame's tile and subtile decisions and costs (Renderer::recording()); the
  /// image stays bit-identical. Off: the per-subtile path pays nothing for it.
  bool record = false;
  RecordingOptions recording;  ///< with record: the optional per-pixel and validation passes
  /// Approximations, each measured for speed and error by `tileshade error-report`
  /// (docs/error_report.md); 0 = exact (the default). Not for KernelMode::Reference, the oracle.
  /// Attenuation cut-off in [0, 1]: each light shades and culls as if its radius ended where its
  /// attenuation falls to this fraction of its value at half the radius.
  double attenuation_cutoff = 0.0;
  /// Normal-cone threshold in [0, 1): a subtile also culls the lights whose N . L is at most this
  /// at every one of its pixels (their grazing light is lost).
  double normal_cone_max_nl = 0.0;
};

/// What one frame did.
struct RenderStatistics {
  double frame_seconds = 0;
  double setup_seconds = 0;  ///< of frame_seconds: light conversion and culling set-up
  int workers = 0;
  const char* isa = "";      ///< "avx2" or "avx512"
  uint64_t lights_in_list = 0, lights_visible = 0;
  uint64_t tiles = 0, subtiles = 0, quads_shaded = 0, lit_light_pixels = 0;
  uint64_t kernel_calls = 0, kernel_calls_permutation = 0, kernel_calls_ubershader = 0;
  uint64_t distinct_keys = 0;  ///< distinct permutation keys among the frame's subtiles
  uint64_t overlay_hits = 0, overlay_misses = 0, overlay_evictions = 0, overlay_bytes_loaded = 0;
  uint64_t overlay_resident_substitutes = 0;  ///< misses avoided by a resident superset within resident_slack
  uint64_t sky_pixels = 0, unknown_material_pixels = 0;  ///< Reference mode only (else 0)
  /// Permutations: the catalog generation the whole frame ran (setCatalog() numbers them; the
  /// catalog create() was given is 0).
  uint64_t catalog_generation = 0;
};

class Renderer {
 public:
  /// Checks the options (local-store plan, ISA available, catalog has the übershader) and starts
  /// the workers. Null with *error when they are not usable.
  static std::unique_ptr<Renderer> create(const RendererOptions& options, const Catalog& catalog,
                                          std::string* error);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Shades one frame: reads `gbuffer` and `lights`, writes every pixel of `output` (which must
  /// have the G-buffer's size). False with *error, and `output` untouched, when a view or a light
  /// is invalid (the message names it) or the camera is not invertible. With strict, a frame that
  /// needed a missing permutation is written (with the übershader's bits) and reported as failed.
  bool render(const GBufferView& gbuffer, std::span<const Light> lights, const OutputView& output,
              RenderStatistics* statistics, std::string* error);
  /// Permutations mode: the next render() uses `catalog` from its first tile (a frame never
  /// mixes two). False with *error, nothing changed, when it lacks the übershader or in
  /// Ubershader mode.
  bool setCatalog(const Catalog& catalog, std::string* error);
  /// setCatalog() with the caller's generation number (e.g. a live reload's, increasing), which
  /// RenderStatistics::catalog_generation then reports for every frame that ran it.
  bool setCatalog(const Catalog& catalog, uint64_t generation, std::string* error);
  /// The kernel ISA the workers run ("avx2", "avx512"); "" in Reference mode.
  const char* isa() const;
  /// The last successful frame's canonical permutation keys (bits) and how many subtiles each
  /// shaded, ascending by key; built on request like statisticsJson().
  std::vector<std::pair<uint32_t, uint64_t>> subtilesPerKey() const;
  /// Every statistic of the last successful render() as the JSON document `tileshade render
  /// --stats` writes (docs/formats.md, "Frame statistics": timings, work counts, per-key counts,
  /// overlay cache); "{}" before the first frame. Built on request: render() does not pay for it.
  /// Reference mode: {"frame_seconds", "workers", "work": {lit_light_pixels, sky_pixels,
  /// unknown_material_pixels}}.
  std::string statisticsJson() const;
  /// With RendererOptions::record: the last successful render()'s recording (empty() before the
  /// first frame, and always without record). Valid until the next render().
  const FrameRecording& recording() const;

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tileshade::api
