// overlay_runtime/frame_renderer.cpp — worker threads (with FTZ/DAZ), tile dispatch, statistics.
#include "overlay_runtime/frame_renderer.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include <cpuid.h>
#include <immintrin.h>

#include "overlay_runtime/frame_recording.h"
#include "overlay_runtime/frame_setup.h"
#include "overlay_runtime/scoped_mxcsr.h"
#include "overlay_runtime/tile_worker.h"
#include "scene/worker_count.h"

namespace tileshade {

namespace {

class ThreadedFrameRenderer final : public FrameRenderer {
 public:
  ThreadedFrameRenderer(const RenderOptions& options, const LocalStoreMap& map)
      : options_(options), map_(map), cone_test_(NormalConeTest::forMaxNL(options.normal_cone_max_nl)) {
    cone_test_.enabled = options.normal_cone_cull;
    cone_test_.byte_box = options.byte_box_cone;
  }

  /// Creates each worker's resolver (and, for perm mode, its overlay cache), then the threads.
  bool start(std::string* err) {
    const int n = workerCount(options_.workers);
    for (int i = 0; i < n; ++i) {
      if (options_.mode == RenderMode::Perm) {
        auto cache = std::make_unique<OverlayCache>(options_.catalog.get(), options_.isa, options_.specular_sg,
                                                    map_.overlay_bytes, options_.eviction,
                                                    options_.strict ? -1.0f : options_.resident_slack);
        if (!cache->init(err)) return false;
        caches_.push_back(cache.get());
        resolvers_.push_back(std::move(cache));
      } else {
        resolvers_.push_back(std::make_unique<UberResolver>(options_.isa, options_.specular_sg, options_.static_uber,
                                                            options_.kernel_math));
      }
      workers_.push_back(std::make_unique<TileWorker>(map_, resolvers_.back().get(), i));
    }
    // With caller_renders, worker 0 is the thread that calls renderView: only the others get
    // threads of their own.
    for (int i = options_.caller_renders ? 1 : 0; i < n; ++i) threads_.emplace_back([this, i] { workerLoop(i); });
    return true;
  }

  ~ThreadedFrameRenderer() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
      ++generation_;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  const RenderOptions& options() const override { return options_; }

  bool setCatalog(std::shared_ptr<const Catalog> catalog, uint64_t generation, std::string* err) override {
    if (options_.mode != RenderMode::Perm) {
      *err = "only --mode perm renders from a catalog";
      return false;
    }
    if (!catalog) {
      *err = "no catalog";
      return false;
    }
    if (!caches_.front()->accepts(*catalog, err)) return false;
    std::lock_guard<std::mutex> lock(pending_mutex_);
    pending_catalog_ = std::move(catalog);
    pending_generation_ = generation;
    return true;
  }

  bool renderView(const GBufferView& gbuffer, const LightList& lights, const HdrImageView& out, FrameStats* stats,
                  std::string* err) override {
    const auto t0 = std::chrono::steady_clock::now();
    const ScopedMxcsr setup_mode(kSetupMxcsr);
    if (out.width != gbuffer.width || out.height != gbuffer.height) {
      *err = "the output is " + std::to_string(out.width) + "x" + std::to_string(out.height) + " but the G-buffer is " +
             std::to_string(gbuffer.width) + "x" + std::to_string(gbuffer.height);
      return false;
    }
    adoptPendingCatalog();
    FrameSetup& setup = setup_;
    // --cull none also skips the camera-frustum cull.
    if (!prepareFrame(gbuffer, lights, &setup, err, options_.cull != CullMode::None, options_.attenuation_cutoff))
      return false;
    ctx_ = FrameContext{gbuffer, &setup, &options_, out,
                        int((gbuffer.width + TS_TILE_SIZE - 1) / TS_TILE_SIZE),
                        int((gbuffer.height + TS_TILE_SIZE - 1) / TS_TILE_SIZE)};
    ctx_.lights_visible = setup.visibleLights();
    ctx_.cone_test = cone_test_;
    if (options_.light_bins && options_.cull != CullMode::None) {
      bins_.build(setup, gbuffer.width, gbuffer.height, options_.batched_bounds);
      ctx_.bins = &bins_;
    }
    FrameSetup all_lights;
    std::vector<uint8_t> visible;
    if (FrameRecorder* rec = options_.recorder) {
      ctx_.recorder = rec;
      if (rec->options().validate_culling && options_.cull != CullMode::None) {
        // Every light of the file (but R = 0), so the camera cull's removals are checked too.
        if (!prepareFrame(gbuffer, lights, &all_lights, err, false, options_.attenuation_cutoff)) return false;
        visible.assign(setup.lights_in_file, 0);
        for (const auto& list : setup.lights)
          for (const FrameLight& f : list) visible[f.file_index] = 1;
        ctx_.all_lights = &all_lights;
        ctx_.visible = &visible;
      }
      rec->beginFrame(gbuffer.width, gbuffer.height, ctx_.tiles_x, ctx_.tiles_y, int(workers_.size()));
    }
    for (auto& w : workers_) w->beginFrame(ctx_);
    for (OverlayCache* c : caches_) c->stats() = resetFrameStats(c->stats());
    const auto t1 = std::chrono::steady_clock::now();
    next_tile_.store(0);
    tile_count_ = ctx_.tiles_x * ctx_.tiles_y;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_.store(int(threads_.size()));  // the threads of their own (not the caller)
      ++generation_;
    }
    wake_.notify_all();
    if (options_.caller_renders) {
      renderCallerTiles();  // this thread is worker 0
      waitForWorkers(kTailSpinUs);
    } else {
      waitForWorkers(0);
    }
    FrameStats total;
    for (auto& w : workers_) {
      w->endFrame();
      total.add(w->stats());
      for (const uint32_t k : w->keysSeen()) total.subtiles_per_key[k] += w->keyCounts()[k];
    }
    for (OverlayCache* c : caches_) {
      total.overlay.add(c->stats());
      total.overlay_per_worker.push_back(c->stats());
    }
    const auto t2 = std::chrono::steady_clock::now();
    total.setup_seconds = std::chrono::duration<double>(t1 - t0).count();
    total.frame_seconds = std::chrono::duration<double>(t2 - t0).count();
    total.workers = int(workers_.size());
    total.catalog_generation = catalog_generation_;
    if (caches_.empty()) {
      total.calls_uber = total.kernel_calls;
    } else {
      total.calls_permutation = total.overlay.resolved_exact + total.overlay.resolved_superset;
      total.calls_uber = total.overlay.resolved_uber;
    }
    total.isa = options_.isa;
    total.local_store_budget = map_.total;
    total.local_store_data = map_.data_bytes;
    total.local_store_overlay = caches_.empty() ? 0 : map_.overlay_bytes;
    total.lights_in_file = setup.lights_in_file;
    total.lights_visible = setup.lights[0].size() + setup.lights[1].size() + setup.lights[2].size();
    if (stats) *stats = total;
    if (options_.strict && total.overlay.strict_violations) {
      *err = "--strict: " + std::to_string(total.overlay.strict_violations) +
             " subtile(s) had no exact permutation in the catalog, e.g. " +
             keyToId(PermutationKey{total.overlay.last_strict_key}) + " (" +
             keyToNames(PermutationKey{total.overlay.last_strict_key}) + ")";
      return false;
    }
    return true;
  }

 private:
  /// Between frames (every worker idle): the published catalog, if any, replaces the current one.
  void adoptPendingCatalog() {
    std::shared_ptr<const Catalog> next;
    uint64_t generation = 0;
    {
      std::lock_guard<std::mutex> lock(pending_mutex_);
      if (!pending_catalog_) return;
      next = std::move(pending_catalog_);
      pending_catalog_.reset();
      generation = pending_generation_;
    }
    std::string ignored;  // accepts() was checked by setCatalog; rebind cannot fail after it
    for (OverlayCache* c : caches_) c->rebind(next.get(), &ignored);
    options_.catalog = std::move(next);  // the previous generation's last reference here
    catalog_generation_ = generation;
  }

  /// The frame's setup on the calling thread (the double-precision light conversion and bounds):
  /// the default mode (round to nearest, every exception masked, no flushing), whatever the
  /// caller's, so the image does not depend on the thread that asks for it.
  static constexpr unsigned kSetupMxcsr = 0x1F80;
  /// The kernels' MXCSR on every worker, whatever the thread had: the setup's mode with
  /// flush-to-zero and denormals-are-zero (0x9FC0).
  static constexpr unsigned kKernelMxcsr = kSetupMxcsr | kMxcsrFlushDenormals;
  static_assert(kKernelMxcsr == 0x9FC0u, "round to nearest, exceptions masked, FTZ and DAZ");

  /// The caller's share of the tiles. Worker 0's overlay cache may hold code another calling
  /// thread loaded in an earlier frame, so a new caller first executes a serialising instruction
  /// (the cross-modifying-code rule; the cache's own load serialises only the thread that loads).
  /// If a tile throws, the other workers are drained before the exception leaves, so none still
  /// writes into the caller's frame.
  void renderCallerTiles() {
    const std::thread::id self = std::this_thread::get_id();
    if (self != last_caller_) {
      unsigned a, b, c, d;
      __cpuid(0, a, b, c, d);
      (void)a, (void)b, (void)c, (void)d;
      last_caller_ = self;
    }
    const ScopedMxcsr mode(kKernelMxcsr);
    try {
      renderTiles(*workers_[0]);
    } catch (...) {
      next_tile_.store(tile_count_);
      waitForWorkers(0);
      throw;
    }
  }

  /// Takes tiles by atomic increment until none is left.
  void renderTiles(TileWorker& w) {
    for (int t = next_tile_.fetch_add(1); t < tile_count_; t = next_tile_.fetch_add(1)) w.renderTile(t);
  }

  /// Until every helper thread has finished the frame's tiles. After worker 0's last tile the
  /// others have at most a tile or two left, so the caller spins on the count for `spin_us` (a
  /// sleeping thread's wake-up costs tens of microseconds on this kind of machine) before sleeping.
  void waitForWorkers(int spin_us) {
    const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(spin_us);
    while (running_.load(std::memory_order_acquire) != 0) {
      if (std::chrono::steady_clock::now() > spin_until) {
        std::unique_lock<std::mutex> lock(mutex_);
        done_.wait(lock, [this] { return running_.load(std::memory_order_acquire) == 0; });
        return;
      }
      _mm_pause();
    }
  }
  static constexpr int kTailSpinUs = 500;

  void workerLoop(int index) {
    _mm_setcsr(kKernelMxcsr);  // not the creating thread's mode: every worker computes alike
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (quit_) return;
      }
      renderTiles(*workers_[size_t(index)]);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) done_.notify_one();
      }
    }
  }

  // Per-frame counters restart each frame; the resident set (and its high-water mark) persists.
  static OverlayStats resetFrameStats(const OverlayStats& s) {
    OverlayStats fresh;
    fresh.resident_high_water = s.resident_high_water;
    return fresh;
  }

  RenderOptions options_;
  LocalStoreMap map_;
  std::vector<OverlayCache*> caches_;
  std::vector<std::unique_ptr<KernelResolver>> resolvers_;
  std::vector<std::unique_ptr<TileWorker>> workers_;
  std::vector<std::thread> threads_;
  FrameContext ctx_;
  NormalConeTest cone_test_;  ///< options_.normal_cone_max_nl, once
  TileLightBins bins_;  ///< per-frame light bins (storage reused across frames)
  FrameSetup setup_;     ///< this frame's lights and constants (light lists reused across frames)
  std::atomic<int> next_tile_{0};
  std::thread::id last_caller_;  ///< the thread that last rendered worker 0's tiles
  int tile_count_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  uint64_t generation_ = 0;
  std::atomic<int> running_{0};  ///< helper threads still rendering this frame's tiles
  bool quit_ = false;
  std::mutex pending_mutex_;
  std::shared_ptr<const Catalog> pending_catalog_;
  uint64_t pending_generation_ = 0;
  uint64_t catalog_generation_ = 0;
};

}  // namespace

bool FrameRenderer::render(const GBuffer& gbuffer, const LightList& lights, HdrImage* out, FrameStats* stats,
                           std::string* err) {
  // Every pixel is written by exactly one tile: reuse the buffer, no zero-fill per frame.
  if (out->width != gbuffer.width || out->height != gbuffer.height ||
      out->rgba.size() != size_t(gbuffer.width) * size_t(gbuffer.height) * 4)
    out->resize(gbuffer.width, gbuffer.height);
  return renderView(gbuffer.view(), lights, out->view(), stats, err);
}

std::unique_ptr<FrameRenderer> FrameRenderer::create(const RenderOptions& options, std::string* err) {
  RenderOptions o = options;
  if (!o.isa_forced) o.isa = bestCpuIsa();
  if (!cpuSupports(o.isa)) {
    *err = std::string("this CPU cannot run ") + isaName(o.isa) + " kernels";
    return nullptr;
  }
  if (o.static_uber && (o.mode != RenderMode::Uber || o.specular_sg)) {
    *err = "the static übershader exists for uber mode with exact specular only";
    return nullptr;
  }
  if (!(o.normal_cone_max_nl >= 0.0 && o.normal_cone_max_nl < 1.0)) {
    *err = "the normal-cone threshold (max N.L of a culled light) must be in [0, 1)";
    return nullptr;
  }
  if (o.kernel_math != KernelMath::Shipping && (o.mode != RenderMode::Uber || o.specular_sg || o.static_uber)) {
    *err = "a kernel math tier other than the shipping one exists only as the exact-specular übershader (--mode uber)";
    return nullptr;
  }
  LocalStoreMap map;
  if (!planLocalStore(o.local_store_bytes, o.overlay_bytes, o.tile_light_capacity, &map, err)) return nullptr;
  const uint64_t workers = uint64_t(workerCount(o.workers));
  // Committed up front per worker: the data block, and in perm mode the overlay's code memory.
  const uint64_t per_worker = map.data_bytes + (o.mode == RenderMode::Perm ? map.overlay_bytes : 0);
  constexpr uint64_t kMaxTotalLocalStore = uint64_t(4) << 30;
  if (workers * per_worker > kMaxTotalLocalStore) {
    *err = "local stores of " + std::to_string(o.local_store_bytes) + " bytes for " + std::to_string(workers) +
           " workers exceed the 4 GiB total this renderer commits up front";
    return nullptr;
  }
  if (o.mode == RenderMode::Perm) {
    if (!o.catalog) {
      *err = "--mode perm needs a catalog (--permutations DIR, or blobs embedded in the executable)";
      return nullptr;
    }
    PermutationKey mode;
    mode.set(Feature::SpecSg, o.specular_sg);
    KernelIsa best;
    if (!o.catalog->chooseIsa(mode, &best)) {
      *err = "the catalog has no übershader " + keyToId(uberKey(mode)) + " for an ISA this CPU runs";
      return nullptr;
    }
    if (!o.isa_forced) o.isa = best;
  }
  auto r = std::make_unique<ThreadedFrameRenderer>(o, map);
  if (!r->start(err)) return nullptr;
  return r;
}

}  // namespace tileshade
