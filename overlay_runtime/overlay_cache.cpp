// overlay_runtime/overlay_cache.cpp — per-worker overlay code cache (see overlay_cache.h).
#include "overlay_runtime/overlay_cache.h"

#include <algorithm>

#include "overlay_runtime/elapsed_ns.h"
#include "permutations/superset_rule.h"

namespace tileshade {

void OverlayStats::add(const OverlayStats& o) {
#define OVERLAY_COUNTER(Name, Desc) Name += o.Name;
#define OVERLAY_MAXIMUM(Name, Desc) Name = std::max(Name, o.Name);
#include "overlay_runtime/overlay_stats.def"
  if (o.strict_violations) last_strict_key = o.last_strict_key;
}

OverlayCache::OverlayCache(const Catalog* catalog, KernelIsa isa, bool specular_sg, size_t overlay_bytes,
                           EvictionPolicy policy, float resident_slack)
    : catalog_(catalog), isa_(isa), specular_sg_(specular_sg), capacity_(overlay_bytes), policy_(policy),
      resident_slack_(resident_slack),
      resolution_(kKeySpace, -1), resident_of_(catalog->entries().size(), -1) {}

bool OverlayCache::accepts(const Catalog& catalog, std::string* err) const {
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular_sg_);
  const int uber = catalog.find(uberKey(mode), isa_);
  if (uber < 0) {
    *err = std::string("the catalog has no übershader (") + keyToId(uberKey(mode)) + ") for " + isaName(isa_);
    return false;
  }
  const uint32_t uber_size = catalog.entries()[size_t(uber)].info.code_size;
  if (uber_size > capacity_) {
    *err = "the overlay area (" + std::to_string(capacity_) + " bytes) cannot hold the übershader (" +
           std::to_string(uber_size) + " bytes)";
    return false;
  }
  return true;
}

bool OverlayCache::init(std::string* err) {
  if (!accepts(*catalog_, err)) return false;
  if (!memory_.create(capacity_, err)) return false;
  return pinUber(err);
}

bool OverlayCache::pinUber(std::string* err) {
  PermutationKey mode;
  mode.set(Feature::SpecSg, specular_sg_);
  uber_entry_ = catalog_->find(uberKey(mode), isa_);
  const int r = place(uber_entry_);
  if (r < 0) {
    *err = "could not load the übershader";
    return false;
  }
  residents_[r].pinned = true;
  stats_ = OverlayStats{};
  stats_.resident_high_water = used_bytes_;
  return true;
}

bool OverlayCache::rebind(const Catalog* catalog, std::string* err) {
  if (!accepts(*catalog, err)) return false;
  resident_count_ = 0;
  used_bytes_ = 0;
  uber_entry_ = -1;
  catalog_ = catalog;
  std::fill(resolution_.begin(), resolution_.end(), -1);
  resident_of_.assign(catalog->entries().size(), -1);
  const uint64_t high_water = stats_.resident_high_water;
  if (!pinUber(err)) return false;
  stats_.resident_high_water = std::max(high_water, stats_.resident_high_water);
  return true;
}

int OverlayCache::resolveEntry(PermutationKey key, KernelResolution* kind) const {
  const auto& entries = catalog_->entries();
  SupersetChoice choice(key, entries[size_t(uber_entry_)].cost);  // permutations/superset_rule.h
  for (size_t i = 0; i < entries.size(); ++i) {
    const CatalogEntry& e = entries[i];
    if (e.info.isa == isa_ && choice.offer(int(i), e.info.key, e.cost, e.info.code_size)) break;
  }
  if (choice.exact()) {
    *kind = KernelResolution::Exact;
    return choice.index();
  }
  if (choice.index() < 0 || choice.index() == uber_entry_) {
    *kind = KernelResolution::Uber;
    return uber_entry_;
  }
  *kind = KernelResolution::Superset;
  return choice.index();
}

bool OverlayCache::findGap(uint32_t size, uint32_t* offset) const {
  // residents_ is kept sorted by offset.
  uint32_t at = 0;
  for (int i = 0; i < resident_count_; ++i) {
    if (residents_[i].offset >= at + size) break;
    at = std::max(at, (residents_[i].offset + residents_[i].size + kAlign - 1) / kAlign * kAlign);
  }
  if (uint64_t(at) + size > capacity_) return false;
  *offset = at;
  return true;
}

void OverlayCache::evict(int r) {
  resident_of_[size_t(residents_[r].entry)] = -1;
  used_bytes_ -= residents_[r].size;
  for (int i = r; i + 1 < resident_count_; ++i) {
    residents_[i] = residents_[i + 1];
    resident_of_[size_t(residents_[i].entry)] = int16_t(i);
  }
  --resident_count_;
  ++stats_.evictions;
}

int OverlayCache::place(int entry) {
  const CatalogEntry& e = catalog_->entries()[size_t(entry)];
  const uint32_t size = e.info.code_size;
  if (uber_entry_ >= 0 && entry != uber_entry_) {  // can never fit beside the pinned übershader:
    const uint64_t pinned = (uint64_t(catalog_->entries()[size_t(uber_entry_)].info.code_size) + kAlign - 1) / kAlign * kAlign;
    if (pinned + size > capacity_) return -1;  // fail without evicting anything
  }
  uint32_t offset = 0;
  while (!findGap(size, &offset) || resident_count_ == kMaxResident) {
    if (policy_ == EvictionPolicy::FlushAll) {
      bool any = false;
      for (int i = resident_count_ - 1; i >= 0; --i)
        if (!residents_[i].pinned) {
          evict(i);
          any = true;
        }
      if (!any) return -1;
      continue;
    }
    int victim = -1;
    for (int i = 0; i < resident_count_; ++i)
      if (!residents_[i].pinned && (victim < 0 || residents_[i].last_use < residents_[victim].last_use)) victim = i;
    if (victim < 0) return -1;
    evict(victim);
  }
  const auto t0 = Clock::now();
  memory_.load(offset, e.code.data(), size);
  stats_.load_ns += nsSince(t0);
  stats_.bytes_loaded += size;
  int at = resident_count_;
  while (at > 0 && residents_[at - 1].offset > offset) {
    residents_[at] = residents_[at - 1];
    resident_of_[size_t(residents_[at].entry)] = int16_t(at);
    --at;
  }
  residents_[at] = Resident{entry, offset, size, ++clock_, false};
  resident_of_[size_t(entry)] = int16_t(at);
  ++resident_count_;
  used_bytes_ += size;
  stats_.resident_high_water = std::max<uint64_t>(stats_.resident_high_water, used_bytes_);
  return at;
}

int OverlayCache::residentSubstitute(PermutationKey key, int wanted) const {
  if (resident_slack_ < 0.0f) return -1;
  const auto& entries = catalog_->entries();
  const float limit = float(entries[size_t(wanted)].cost) * (1.0f + resident_slack_);
  int best = -1;
  for (int i = 0; i < resident_count_; ++i) {
    const CatalogEntry& e = entries[size_t(residents_[i].entry)];
    if (residents_[i].entry == uber_entry_ || float(e.cost) > limit || !canServe(e.info.key, key)) continue;
    if (best < 0 || e.cost < entries[size_t(residents_[best].entry)].cost) best = i;
  }
  return best;
}

KernelChoice OverlayCache::resolve(PermutationKey key) {
  // Slot encoding: entry << 3 | too_large << 2 | kind.
  int32_t& slot = resolution_[keyIndex(key)];
  if (slot < 0) {
    KernelResolution kind;
    const int e = resolveEntry(key, &kind);
    slot = int32_t(e) << 3 | int32_t(kind);
  }
  int entry = slot >> 3;
  KernelResolution kind = KernelResolution(slot & 3);
  const uint64_t evictions_before = stats_.evictions;
  bool substitute = false;
  CacheEvent event = CacheEvent::Hit;
  const bool exact_in_catalog = kind == KernelResolution::Exact;
  int r = -1;
  if (slot & 4) {  // known never to fit beside the übershader: a fallback, neither hit nor miss
    ++stats_.too_large;
    event = CacheEvent::TooLarge;
    r = resident_of_[size_t(uber_entry_)];
  } else {
    r = resident_of_[size_t(entry)];
    if (r < 0 && entry != uber_entry_) {
      const int sub = residentSubstitute(key, entry);
      if (sub >= 0) {  // a resident superset within the slack: no load (exact bits either way)
        r = sub;
        entry = residents_[r].entry;
        kind = KernelResolution::Superset;
        substitute = true;
        ++stats_.resident_substitutes;
      }
    }
    if (r >= 0) {
      ++stats_.hits;
    } else {
      ++stats_.misses;
      event = CacheEvent::Miss;
      r = place(entry);
      if (r < 0) {  // can never fit beside the pinned übershader: serve with the übershader
        ++stats_.too_large;
        event = CacheEvent::TooLarge;
        slot = int32_t(uber_entry_) << 3 | 4 | int32_t(KernelResolution::Uber);
        entry = uber_entry_;
        kind = KernelResolution::Uber;
        r = resident_of_[size_t(entry)];
      }
    }
  }
  if (slot & 4) {
    entry = uber_entry_;
    kind = KernelResolution::Uber;
  }
  residents_[r].last_use = ++clock_;
  switch (kind) {
    case KernelResolution::Exact: ++stats_.resolved_exact; break;
    case KernelResolution::Superset: ++stats_.resolved_superset; break;
    case KernelResolution::Uber: ++stats_.resolved_uber; break;
  }
  // --strict asks whether the catalog has the exact key (substitution is off under --strict).
  if (!exact_in_catalog || (slot & 4)) {
    ++stats_.strict_violations;
    stats_.last_strict_key = key.bits;
  }
  const CatalogEntry& e = catalog_->entries()[size_t(entry)];
  return {reinterpret_cast<ts_KernelEntry>(const_cast<uint8_t*>(memory_.executable()) + residents_[r].offset +
                                           e.info.entry_offset),
          kind, substitute, event, uint16_t(std::min<uint64_t>(stats_.evictions - evictions_before, 0xFFFF)),
          e.info.key.bits};
}

}  // namespace tileshade
