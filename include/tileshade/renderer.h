// include/tileshade/renderer.h — the public renderer: persistent worker threads that shade a
// G-buffer and a light list into an fp16 RGBA frame, tile by tile (docs/embedding.md).
//
// Ownership: a Renderer owns its worker threads and local stores (created by create(), joined by
// the destructor) and a reference to its catalog. It never keeps a pointer into a view or a light
// list after render() returns.
// Threads: render() and statistics are for one thread at a time per Renderer (calls from several
// threads must be serialised by the caller); setCatalog() may be called from any thread at any
// time. Separate Renderers are independent.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "tileshade/catalog.h"
#include "tileshade/frame_views.h"
#include "tileshade/light.h"

namespace tileshade::api {

enum class KernelMode : uint8_t {
  Permutations,  ///< each subtile's specialised kernel from the catalog, through an overlay cache
  Ubershader,    ///< the übershader linked into the library on every subtile (same bits)
};
enum class Specular : uint8_t { Exact, SphericalGaussian };
enum class Isa : uint8_t { Best, Avx2, Avx512 };

struct RendererOptions {
  KernelMode kernels = KernelMode::Permutations;
  Specular specular = Specular::Exact;
  int workers = 0;                   ///< worker threads; 0: one per hardware thread
  Isa isa = Isa::Best;               ///< Best: the best the CPU runs (and, with permutations, the catalog holds)
  size_t local_store_bytes = 0;      ///< each worker's local-store budget; 0: the default (docs/local_store.md)
  size_t overlay_bytes = 0;          ///< its overlay (code) part; 0: what the data leaves of the budget
  uint32_t tile_light_capacity = 0;  ///< lights one tile pass holds; 0: the default (512)
  bool strict = false;               ///< Permutations: a subtile without an exact permutation fails the frame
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

 private:
  struct Impl;
  explicit Renderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tileshade::api
