// live_reload/live_reload.h — the hot-reload loop behind `tileshade watch`: on a change of the
// master shader's include graph it re-scans (libclang), builds the übershader as a blob first
// and publishes it at once (keys not yet rebuilt run on it: bit-exact), then rebuilds the keys
// the last frames used, largest screen area first, probes each in a child process and publishes
// a catalog generation per key; then the rest in the background. A failed scan, compile or
// probe leaves the last good generation rendering and is reported with file:line.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "build_tools/inprocess_compiler.h"
#include "live_reload/shader_watcher.h"
#include "overlay_runtime/catalog.h"

namespace tileshade::build {

struct LiveReloadConfig {
  std::string source_dir;    ///< the watched master_shader/ folder (absolute)
  std::string cache_dir;     ///< the content cache (a revert is a hit: nothing compiles)
  std::string work_dir;      ///< private scratch (blobs of each generation); removed by the caller
  std::vector<std::string> probe_command;  ///< the executable answering probe-blob
  KernelIsa isa = KernelIsa::Avx512;
  bool specular_sg = false;
  double probe_seconds = 2.0;   ///< a probe still running then is a hang
  int debounce_ms = 40;         ///< quiet time that ends a burst of saves
  size_t keep_states = 4;       ///< source states whose catalogs stay for an instant revert
  /// Rebuilt after the used keys (e.g. the embedded set); those of the other specular mode are dropped.
  std::vector<PermutationKey> background_keys;
  size_t max_keys = 0;          ///< >0: only the N keys of most screen area (no background keys)
  size_t builders = 2;          ///< keys built (and probed) at once
  CompilePath compile_path = CompilePath::Auto;  ///< how blobs compile (auto: in process when available)
};

/// Timings of one reload, seconds from the first file event.
struct ReloadTimes {
  double detect = 0;          ///< event -> debounced change handed to the builder
  double scan = 0;            ///< libclang scan
  double uber = 0;            ///< übershader blob built (cache hit or compile) and probed
  double uber_compile = 0;    ///< of which: its build (hash, cache or compile, link, verify), seconds
  double uber_probe = 0;      ///< of which: its probe in a child process, seconds
  double published = -1;      ///< übershader generation published (-1: not, e.g. an error)
  double first_frame = -1;    ///< first frame rendered with it
  double keys_done = -1;      ///< every key the frames used rebuilt (or refused)
  size_t compiles = 0;        ///< blobs actually compiled in this reload (cache misses)
};

struct LiveReloadStatus {
  uint64_t generation = 0;      ///< last published
  uint64_t reloads = 0;         ///< reloads finished (used keys done, or stopped by an error)
  size_t rebuilt = 0, pending = 0, refused = 0;  ///< keys of the current source state
  std::string last_error;       ///< "file:line:col: error: ..." or a probe's reason; empty when fine
  ReloadTimes last;             ///< of the last reload
  bool busy = false;
};

/// Hands a catalog generation to the renderer (watch: tileshade::api::Renderer::setCatalog);
/// false with *err when it was not taken.
using CatalogPublisher = std::function<bool(std::shared_ptr<const Catalog> catalog, uint64_t generation, std::string* err)>;

class LiveReload {
 public:
  LiveReload(LiveReloadConfig config, CatalogPublisher publish);
  ~LiveReload();
  /// Scans and builds the übershader of the source as it is now and publishes generation 1
  /// (synchronously), then starts the watcher and the builder threads.
  bool start(std::string* err);
  /// Stops both threads (an in-flight compile or probe runs to its end first).
  void stop();
  /// After every frame: which keys it used (canonical bits, subtiles), and its generation.
  void noteFrame(const std::vector<std::pair<uint32_t, uint64_t>>& subtiles_per_key, uint64_t catalog_generation);
  LiveReloadStatus status() const;

 private:
  struct SourceState {  ///< what one content of the include graph has produced so far
    uint64_t content_hash = 0;
    std::vector<std::string> files;        ///< its include graph (sorted, absolute)
    uint64_t fingerprint = 0;              ///< sourceFingerprint of files (comments ignored)
    bool has_fingerprint = false;          ///< false: some file could not be judged
    std::string snapshot;                  ///< the private copy of master_shader/ its blobs build from
    uint64_t kernels = 0;                  ///< same for states of one fingerprint (their blobs are equal)
    std::shared_ptr<Catalog> catalog;      ///< übershader + keys that passed
    std::set<uint32_t> done;               ///< keys rebuilt or refused
    std::string uber_file;                 ///< its übershader blob (the probes' reference)
  };
  void watchLoop();
  void buildLoop(bool handles_reloads);  ///< one builder; the first also runs the reloads
  bool reload(std::chrono::steady_clock::time_point event, std::string* err);
  bool scanSources(const std::string& source_dir, std::vector<std::string>* files, std::string* err);
  /// Before any scan: a state whose files hash as they are now (a revert), or whose
  /// comment-free fingerprint they match (a comment-only edit): it is live again, nothing built.
  bool reviveKnownState(std::chrono::steady_clock::time_point event);
  /// Builds and (unless known good) probes one key; on success *blob is its .bin bytes.
  struct BuildTimes {
    double compile = 0, probe = 0;  ///< seconds
  };
  bool buildKey(PermutationKey key, const std::string& source_dir, const std::string& dir, std::string* blob,
                bool* compiled, std::string* err, BuildTimes* times = nullptr);
  /// A new generation; reload_uber: the one a reload's übershader (or revived state) lands in.
  void publish(std::shared_ptr<Catalog> catalog, bool reload_uber);
  bool nextKey(PermutationKey* key);  ///< the pending key of most screen area (under mutex_)
  std::vector<uint32_t> usedKeys() const;  ///< the keys to rebuild, most screen area first (under mutex_)

  LiveReloadConfig config_;
  CatalogPublisher publish_catalog_;
  ShaderWatcher watcher_;
  std::thread watch_thread_;
  std::vector<std::thread> build_threads_;
  std::mutex publish_mutex_;               ///< a key's catalog and its generation, in one order
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool change_pending_ = false;
  bool reloading_ = false;                 ///< a reload runs: no key starts
  std::set<uint32_t> in_flight_;           ///< keys a builder is building now
  std::chrono::steady_clock::time_point change_event_;
  double change_detect_ = 0;
  std::vector<std::string> graph_files_;
  std::map<uint32_t, uint64_t> usage_;     ///< key -> subtile passes in the last frame
  std::vector<SourceState> states_;        ///< most recent last; states_.back() is current
  std::set<std::pair<uint64_t, std::string>> probed_good_;  ///< (source_hash, stem) that passed
  uint64_t generation_ = 0;
  uint64_t dir_counter_ = 0;
  LiveReloadStatus status_;
  bool keys_reported_ = true;              ///< status_.last.keys_done set for this reload
  std::chrono::steady_clock::time_point reload_event_;
  uint64_t reload_generation_ = 0;         ///< the generation that published this reload's übershader
  bool source_broken_ = false;             ///< the last reload failed: build nothing until the next
  bool graph_changed_ = false;             ///< graph_files_ changed: the watcher re-arms
};

}  // namespace tileshade::build
