// live_reload/live_reload_keys.cpp — the background half of LiveReload: which keys the frames use
// (by screen area), the queue of keys to rebuild, and the builder threads that compile, probe and
// publish them (live_reload.cpp: watching, scanning, the übershader and generations).
#include <algorithm>
#include <chrono>

#include "build_tools/blob_probe.h"
#include "build_tools/build_one.h"
#include "live_reload/live_reload.h"

namespace tileshade::build {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

void LiveReload::noteFrame(const std::vector<std::pair<uint32_t, uint64_t>>& subtiles_per_key,
                           uint64_t catalog_generation) {
  std::lock_guard<std::mutex> lock(mutex_);
  usage_.clear();
  for (const auto& [bits, count] : subtiles_per_key)
    if (PermutationKey{bits}.has(Feature::SpecSg) == config_.specular_sg) usage_[bits] = count;
  if (status_.last.published >= 0 && status_.last.first_frame < 0 && catalog_generation >= reload_generation_)
    status_.last.first_frame = since(reload_event_);
  // Done when a frame of this reload's generation (or later) finds every key it used rebuilt.
  const std::vector<uint32_t> used = usedKeys();
  if (!keys_reported_ && !states_.empty() && status_.last.first_frame >= 0 && catalog_generation >= generation_) {
    bool all = true;
    for (uint32_t bits : used) all = all && states_.back().done.count(bits);
    if (all) {
      status_.last.keys_done = since(reload_event_);
      keys_reported_ = true;
      ++status_.reloads;
    }
  }
  if (!states_.empty()) {
    size_t pending = 0;
    for (uint32_t bits : used) pending += !states_.back().done.count(bits);
    if (!config_.max_keys)
      for (PermutationKey k : config_.background_keys)
        pending += !states_.back().done.count(k.bits) && !usage_.count(k.bits);
    status_.pending = pending;
  }
}

std::vector<uint32_t> LiveReload::usedKeys() const {
  std::vector<std::pair<uint64_t, uint32_t>> by_area;
  for (const auto& [bits, count] : usage_) by_area.push_back({count, bits});
  std::sort(by_area.begin(), by_area.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  if (config_.max_keys && by_area.size() > config_.max_keys) by_area.resize(config_.max_keys);
  std::vector<uint32_t> keys;
  for (const auto& [count, bits] : by_area) keys.push_back(bits);
  return keys;
}

bool LiveReload::nextKey(PermutationKey* key) {
  if (states_.empty() || source_broken_) return false;
  const SourceState& s = states_.back();
  for (uint32_t bits : usedKeys())
    if (!s.done.count(bits) && !in_flight_.count(bits)) {
      *key = PermutationKey{bits};
      return true;
    }
  if (config_.max_keys) return false;
  for (PermutationKey k : config_.background_keys)
    if (!s.done.count(k.bits) && !in_flight_.count(k.bits)) {
      *key = k;
      return true;
    }
  return false;
}

void LiveReload::buildLoop(bool handles_reloads) {
  while (!stop_.load()) {
    PermutationKey key;
    std::chrono::steady_clock::time_point event;
    bool do_reload = false, do_key = false;
    std::string dir;
    uint64_t state_kernels = 0;
    std::string source;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      auto pick = [&] {
        if (stop_.load()) return true;
        if (change_pending_ || reloading_) {
          if (!handles_reloads || reloading_) return false;  // in-flight keys turn stale
          change_pending_ = false;
          reloading_ = true;
          event = change_event_;
          do_reload = true;
          return true;
        }
        if (nextKey(&key)) {
          do_key = true;
          dir = config_.work_dir + "/g" + std::to_string(dir_counter_);
          source = states_.back().snapshot;
          state_kernels = states_.back().kernels;
          in_flight_.insert(key.bits);
          return true;
        }
        return false;
      };
      wake_.wait_for(lock, std::chrono::milliseconds(100), pick);
      if (stop_.load()) break;
    }
    std::string err;
    if (do_reload) {
      reload(event, &err);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        reloading_ = false;
      }
      wake_.notify_all();
      continue;
    }
    if (!do_key) continue;
    std::string blob;
    bool compiled = false;
    const bool ok = buildKey(key, source, dir, &blob, &compiled, &err);
    // Catalog and generation in one order: two builders never publish out of turn.
    std::lock_guard<std::mutex> publishing(publish_mutex_);
    std::shared_ptr<Catalog> next;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A newer edit: this key's source state is stale (its blob may still serve a revert).
      if (states_.empty() || states_.back().kernels != state_kernels) {
        in_flight_.erase(key.bits);
        continue;
      }
      SourceState& s = states_.back();
      status_.last.compiles += compiled;
      if (ok) {
        next = std::make_shared<Catalog>(*s.catalog);
        if (next->addBlob(reinterpret_cast<const uint8_t*>(blob.data()), blob.size(), keyToId(key))) {
          s.catalog = next;
          ++status_.rebuilt;
        } else {
          next.reset();
        }
      } else {
        ++status_.refused;
        status_.last_error = err;
      }
      if (!next) {
        s.done.insert(key.bits);
        in_flight_.erase(key.bits);
      }
    }
    if (next) {
      publish(next, false);
      // Done only once published: a frame that finds every key done also runs their generation.
      std::lock_guard<std::mutex> lock(mutex_);
      in_flight_.erase(key.bits);
      if (!states_.empty() && states_.back().kernels == state_kernels) states_.back().done.insert(key.bits);
    }
    wake_.notify_all();
  }
}

}  // namespace tileshade::build
