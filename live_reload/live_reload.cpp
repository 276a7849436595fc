// live_reload/live_reload.cpp — watching and scanning the sources, the übershader first, catalog generations (the key builders: live_reload_keys.cpp).
#include "live_reload/live_reload.h"

#include <algorithm>
#include <filesystem>

#include "build_tools/blob_probe.h"
#include "build_tools/build_one.h"
#include "build_tools/source_fingerprint.h"
#include "build_tools/source_scanner.h"
#include "permutations/content_hash.h"
#include "scene/atomic_file.h"

namespace tileshade::build {

namespace fs = std::filesystem;

namespace {

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// The first lines of a compiler's output (its file:line:col: error: lines come first).
std::string firstLines(const std::string& text, int lines) {
  size_t at = 0;
  for (int i = 0; i < lines && at != std::string::npos; ++i) {
    at = text.find('\n', at);
    if (at != std::string::npos) ++at;
  }
  std::string s = at == std::string::npos ? text : text.substr(0, at);
  while (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

/// The content hash of these files as they are now (names: the paths hashed instead, e.g. the
/// originals of a snapshot); false when one cannot be read.
bool contentHash(const std::vector<std::string>& files, uint64_t* out, std::string* err,
                 const std::vector<std::string>* names = nullptr) {
  ContentHash h;
  for (size_t i = 0; i < files.size(); ++i) {
    std::string bytes;
    if (!readFileBytes(files[i], 64u << 20, &bytes, err)) {
      *err = "cannot read " + files[i] + ": " + *err;
      return false;
    }
    h.add(names ? (*names)[i] : files[i]).add(bytes);
  }
  *out = h.value();
  return true;
}

/// Every occurrence of `from` in text replaced by `to`.
std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

/// Copies the source folder file by file (symbolic links to files followed: the copy holds what
/// the compiler would read); a file that cannot be read is named in *err.
bool copySourceTree(const std::string& from, const std::string& to, std::string* err) {
  std::error_code ec;
  fs::create_directories(to, ec);
  if (ec) {
    *err = "cannot create " + to + ": " + ec.message();
    return false;
  }
  for (fs::directory_iterator it(from, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string target = (fs::path(to) / it->path().filename()).string();
    std::error_code kind_ec;  // a link that cannot be followed is read below, which names it
    if (fs::is_directory(it->symlink_status(kind_ec))) {
      if (!copySourceTree(it->path().string(), target, err)) return false;
      continue;
    }
    std::string bytes;
    if (!readFileBytes(it->path().string(), 64u << 20, &bytes, err) ||  // the message names the file
        !writeBytesAtomically(target, bytes, err))
      return false;
  }
  if (ec) *err = "cannot list " + from + ": " + ec.message();
  return !ec;
}

}  // namespace

LiveReload::LiveReload(LiveReloadConfig config, CatalogPublisher publish)
    : config_(std::move(config)), publish_catalog_(std::move(publish)) {
  // The frames run one specular mode: the other mode's keys of the set are never built here, so
  // they are neither queued nor counted as pending.
  std::erase_if(config_.background_keys,
                [&](PermutationKey k) { return k.has(Feature::SpecSg) != config_.specular_sg; });
}

LiveReload::~LiveReload() { stop(); }

void LiveReload::stop() {
  stop_.store(true);
  wake_.notify_all();
  if (watch_thread_.joinable()) watch_thread_.join();
  for (std::thread& t : build_threads_)
    if (t.joinable()) t.join();
  build_threads_.clear();
}

bool LiveReload::start(std::string* err) {
  if (!watcher_.open(err)) return false;
  std::error_code ec;
  fs::create_directories(config_.work_dir, ec);
  if (!reload(std::chrono::steady_clock::now(), err)) return false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.reloads = 0;    // the initial build is not a reload:
    keys_reported_ = true;  // its keys finishing is not reported as one
  }
  if (!watcher_.watchFiles(graph_files_, err)) return false;
  watch_thread_ = std::thread([this] { watchLoop(); });
  for (size_t i = 0; i < std::max<size_t>(1, config_.builders); ++i)
    build_threads_.emplace_back([this, i] { buildLoop(i == 0); });
  return true;
}

bool LiveReload::scanSources(const std::string& source_dir, std::vector<std::string>* files, std::string* err) {
  const std::string source = source_dir + "/master_shader.c";
  const std::string root = fs::path(source_dir).parent_path().string();
  ScanResult r;
  if (!scanMasterShader(source, {root}, {}, &r, err)) return false;
  std::string problems;
  auto at = [&](const MacroUse& u) {
    std::string f = u.file.rfind(root + "/", 0) == 0 ? u.file.substr(root.size() + 1) : u.file;
    return f + ":" + std::to_string(u.line) + ":" + std::to_string(u.column);
  };
  for (const std::string& d : r.diagnostics) problems += d + "\n";
  for (const MacroUse& u : r.undeclared)
    problems += at(u) + ": error: " + u.macro + " is not in the feature table (permutations/features.def)" +
                (u.suggestion.empty() ? "" : "; did you mean " + u.suggestion + "?") + "\n";
  for (const MacroUse& u : r.definitions)
    problems += at(u) + ": error: " + u.macro + " is defined or undefined in the shader\n";
  if (!problems.empty()) {
    problems.pop_back();
    *err = problems;
    return false;
  }
  *files = r.includes;
  files->push_back(fs::absolute(source).lexically_normal().string());
  std::sort(files->begin(), files->end());
  files->erase(std::unique(files->begin(), files->end()), files->end());
  return true;
}

bool LiveReload::buildKey(PermutationKey key, const std::string& source_dir, const std::string& dir, std::string* blob,
                          bool* compiled, std::string* err, BuildTimes* times) {
  BlobCompileRequest req;
  req.key = key;
  req.isa = config_.isa;
  req.source = source_dir + "/master_shader.c";
  req.include_dir = fs::path(source_dir).parent_path().string();
  req.out_dir = dir;
  req.cache_dir = config_.cache_dir;
  req.compile_path = config_.compile_path;
  const BuildOneResult r = buildOne(req, config_.cache_dir);
  if (!r.ok()) {
    *err = replaceAll(r.error + (r.compile.diagnostics.empty() ? "" : "\n" + firstLines(r.compile.diagnostics, 3)),
                      req.include_dir + "/", "");  // snapshot paths shown as master_shader/...
    return false;
  }
  *compiled = !r.record.cached;
  if (times) times->compile = r.record.seconds;
  const std::string bin = dir + "/" + req.stem() + ".bin";
  if (!readFileBytes(bin, 64u << 20, blob, err)) return false;
  const auto known = std::make_pair(r.record.source_hash, req.stem());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (probed_good_.count(known)) return true;  // this very blob passed before: a revert
  }
  std::string uber_file;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    uber_file = key == uberKey(key) || states_.empty() ? bin : states_.back().uber_file;
  }
  // The übershader is probed against itself: a crash, hang or outside write still shows.
  const ProbeVerdict v = probeBlob(config_.probe_command, bin, uber_file, config_.probe_seconds);
  if (times) times->probe = v.seconds;
  if (!v.passed()) {
    *err = "key " + keyToId(key) + " (" + keyToNames(key) + ") refused by the probe (" + probeOutcomeName(v.outcome) +
           "): " + v.reason;
    return false;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  probed_good_.insert(known);
  return true;
}

void LiveReload::publish(std::shared_ptr<Catalog> catalog, bool reload_uber) {
  std::string err;
  uint64_t g;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    g = ++generation_;
    if (reload_uber) {  // before the renderer can see it: the first frame of g is timed from here
      reload_generation_ = g;
      status_.last.published = since(reload_event_);
    }
  }
  if (!publish_catalog_(std::move(catalog), g, &err)) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.last_error = "generation " + std::to_string(g) + " not published: " + err;
    return;
  }
  std::lock_guard<std::mutex> lock(mutex_);
  status_.generation = g;
}

bool LiveReload::reload(std::chrono::steady_clock::time_point event, std::string* err) {
  ReloadTimes t;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    t.detect = change_detect_;
    status_.busy = true;
    keys_reported_ = false;
    reload_event_ = event;
    status_.last = t;
  }
  auto finish = [&](const std::string& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.busy = false;
    status_.last_error = error;
    source_broken_ = !error.empty();  // no key builds from a source that does not scan or build
    if (!error.empty()) {
      keys_reported_ = true;  // nothing more will come of this reload
      ++status_.reloads;
    }
    *err = error;
    return error.empty();
  };
  if (reviveKnownState(event)) return finish("");
  // The übershader builds while libclang scans (two cores): its blob is used only if the scan
  // passes, so a scan error still leaves the last good generation rendering.
  PermutationKey mode;
  mode.set(Feature::SpecSg, config_.specular_sg);
  const std::string dir = config_.work_dir + "/g" + std::to_string(++dir_counter_);
  // A private snapshot of the sources: the scan, the content hash and every blob of this state
  // read the same bytes, however the files change meanwhile (an edit storm).
  const std::string snapshot_root = config_.work_dir + "/s" + std::to_string(dir_counter_);
  const std::string snapshot = snapshot_root + "/master_shader";
  {
    std::string copy_err;
    if (!copySourceTree(config_.source_dir, snapshot, &copy_err)) return finish(copy_err);
  }
  const std::string real_root = fs::path(config_.source_dir).parent_path().string();
  std::string blob, build_err;
  bool compiled = false, built = false;
  BuildTimes uber_times;
  std::thread uber_build([&] { built = buildKey(uberKey(mode), snapshot, dir, &blob, &compiled, &build_err, &uber_times); });
  std::vector<std::string> files, names;
  std::string scan_err;
  const bool scanned = scanSources(snapshot, &files, &scan_err);
  scan_err = replaceAll(scan_err, snapshot_root + "/", "");
  for (const std::string& f : files)
    names.push_back(f.rfind(snapshot_root + "/", 0) == 0 ? real_root + f.substr(snapshot_root.size()) : f);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.last.scan = since(event);  // when the scan passed or found the error
    if (scanned) {
      graph_files_ = names;
      graph_changed_ = true;
    } else {
      status_.last_error = scan_err;  // shown while the übershader compile runs out
    }
  }
  uber_build.join();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.last.uber_compile = uber_times.compile;
    status_.last.uber_probe = uber_times.probe;
  }
  if (!scanned) return finish(scan_err);
  if (!built) return finish(build_err);
  uint64_t content = 0;
  if (std::string e; !contentHash(files, &content, &e, &names)) return finish(e);
  auto catalog = std::make_shared<Catalog>();
  if (!catalog->addBlob(reinterpret_cast<const uint8_t*>(blob.data()), blob.size(), "übershader"))
    return finish("übershader blob refused: " + catalog->refusals().back().reason);
  std::lock_guard<std::mutex> publishing(publish_mutex_);  // no stale key publishes after this
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.last.uber = since(event);
    status_.last.compiles += compiled;
    SourceState s;
    s.content_hash = content;
    s.files = names;
    s.snapshot = snapshot;
    s.has_fingerprint = sourceFingerprint(files, &s.fingerprint, &names);
    s.kernels = content;
    s.catalog = catalog;
    s.done.insert(uberKey(mode).bits);
    s.uber_file = dir + "/" + blobStem(uberKey(mode), config_.isa) + ".bin";
    states_.push_back(s);
    status_.refused = 0;
    while (states_.size() > config_.keep_states) states_.erase(states_.begin());
  }
  publish(catalog, true);
  return finish("");
}

bool LiveReload::reviveKnownState(std::chrono::steady_clock::time_point event) {
  std::vector<SourceState> known;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    known = states_;
  }
  // Most recent first: a revert to an earlier state, else a comment-only edit of any of them.
  std::shared_ptr<Catalog> revived;
  std::lock_guard<std::mutex> publishing(publish_mutex_);  // no stale key publishes after this
  for (size_t pass = 0; pass < 2 && !revived; ++pass)
    for (size_t i = known.size(); i-- > 0 && !revived;) {
      SourceState& s = known[i];
      uint64_t content = 0, fingerprint = 0;
      std::string e;
      if (!contentHash(s.files, &content, &e)) return false;  // a file is gone: the scan reports it
      if (pass == 0 && content != s.content_hash) continue;
      if (pass == 1 && (!s.has_fingerprint || !sourceFingerprint(s.files, &fingerprint) || fingerprint != s.fingerprint))
        continue;
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = std::find_if(states_.begin(), states_.end(), [&](const SourceState& x) { return x.content_hash == s.content_hash; });
      if (it == states_.end()) return false;
      SourceState state = *it;
      if (pass == 0) {
        states_.erase(it);
      } else {  // same tokens, new bytes: one more state sharing these kernels
        state.content_hash = content;
        while (states_.size() + 1 > config_.keep_states) states_.erase(states_.begin());
      }
      states_.push_back(state);
      revived = state.catalog;
      graph_files_ = state.files;
      graph_changed_ = true;
      status_.last.uber = since(event);
    }
  if (!revived) return false;
  publish(revived, true);
  std::lock_guard<std::mutex> lock(mutex_);
  source_broken_ = false;
  return true;
}

void LiveReload::watchLoop() {
  while (!stop_.load()) {
    {
      std::vector<std::string> files;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (graph_changed_) files = graph_files_;
        graph_changed_ = false;
      }
      std::string err;
      if (!files.empty() && !watcher_.watchFiles(files, &err)) {
        std::lock_guard<std::mutex> lock(mutex_);
        status_.last_error = err;
      }
    }
    std::chrono::steady_clock::time_point first;
    const std::vector<std::string> changed = watcher_.waitForChange(100, config_.debounce_ms, 500, &first);
    if (changed.empty()) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      change_pending_ = true;
      change_event_ = first;
      change_detect_ = since(first);
    }
    wake_.notify_all();
  }
}

LiveReloadStatus LiveReload::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LiveReloadStatus s = status_;
  if (!states_.empty()) {
    s.rebuilt = states_.back().catalog->entries().size() - 1;
  }
  return s;
}

}  // namespace tileshade::build
