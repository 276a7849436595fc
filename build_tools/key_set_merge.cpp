// build_tools/key_set_merge.cpp — merging rare keys into cheap supersets (see key_set_merge.h).
#include "build_tools/key_set_merge.h"

#include <algorithm>
#include <map>

#include <nlohmann/json.hpp>

#include "overlay_runtime/catalog.h"

namespace tileshade::build {

namespace {

uint64_t cost(PermutationKey k) { return estimatedKernelCost(k); }

/// Extra estimated work of running `into` instead of `k` on k's uses.
uint64_t extraCost(PermutationKey k, uint64_t uses, PermutationKey into) {
  const uint64_t a = cost(k), b = cost(into);
  return b > a ? uses * (b - a) : 0;
}

struct Candidate {
  bool found = false;
  PermutationKey partner, merged;  ///< merged == the übershader: drop the key
  uint64_t extra = 0;
};

bool better(const Candidate& c, uint64_t extra, PermutationKey merged) {
  if (!c.found || extra != c.extra) return !c.found || extra < c.extra;
  const uint64_t a = cost(merged), b = cost(c.merged);
  return a != b ? a < b : merged.bits < c.merged.bits;
}

}  // namespace

PermutationKey servingKey(const std::vector<PermutationKey>& built, PermutationKey key, PermutationKey mode) {
  const PermutationKey uber = uberKey(mode);
  if (key == uber || std::find(built.begin(), built.end(), key) != built.end()) return key;
  const uint64_t uber_cost = cost(uber);
  bool found = false;
  PermutationKey best;
  for (PermutationKey b : built) {  // ascending, so a tie keeps the lower key
    if (!canServe(b, key) || cost(b) >= uber_cost) continue;
    if (!found || cost(b) < cost(best)) best = b, found = true;
  }
  return found ? best : uber;
}

MergedKeySet mergeKeySet(const std::vector<KeyUse>& requested, size_t max_keys, PermutationKey mode) {
  MergedKeySet out;
  out.mode = mode;
  const PermutationKey uber = uberKey(mode);
  std::map<uint32_t, uint64_t> set;  // key bits -> uses it serves
  for (const KeyUse& u : requested)
    if (u.key != uber) set[canonicalize(u.key).bits] += u.uses;
  while (set.size() > max_keys) {
    // The rarest key (ties: the costlier one first, whose merge loses least by comparison).
    auto rare = set.begin();
    for (auto it = set.begin(); it != set.end(); ++it)
      if (it->second < rare->second ||
          (it->second == rare->second && cost(PermutationKey{it->first}) > cost(PermutationKey{rare->first})))
        rare = it;
    const PermutationKey a{rare->first};
    const uint64_t a_uses = rare->second;
    Candidate best;
    if (canServe(uber, a)) best = {true, uber, uber, extraCost(a, a_uses, uber)};
    for (const auto& [bits, uses] : set) {
      const PermutationKey b{bits};
      if (b == a) continue;
      const PermutationKey m = canonicalize(PermutationKey{a.bits | b.bits});
      if (!canServe(m, a) || !canServe(m, b)) continue;  // modes that differ where specular code runs
      const uint64_t extra = extraCost(a, a_uses, m) + extraCost(b, uses, m);
      if (better(best, extra, m)) best = {true, b, m, extra};
    }
    if (!best.found) break;  // cannot happen: the übershader of the mode serves every key of it
    set.erase(a.bits);
    if (best.merged == uber) continue;
    const uint64_t b_uses = set[best.partner.bits];
    set.erase(best.partner.bits);
    set[best.merged.bits] += a_uses + b_uses;
  }
  for (const auto& [bits, uses] : set) out.keys.push_back(PermutationKey{bits});
  for (const KeyUse& u : requested) {
    const PermutationKey k = canonicalize(u.key);
    auto it = std::find_if(out.map.begin(), out.map.end(), [&](const KeyMapping& m) { return m.requested == k; });
    if (it == out.map.end()) out.map.push_back({k, u.uses, servingKey(out.keys, k, mode)});
    else it->uses += u.uses;
  }
  std::sort(out.map.begin(), out.map.end(), [](const KeyMapping& x, const KeyMapping& y) {
    return x.uses != y.uses ? x.uses > y.uses : x.requested.bits < y.requested.bits;
  });
  for (const KeyMapping& m : out.map) out.added_cost += extraCost(m.requested, m.uses, m.served_by);
  return out;
}

std::string keyMapJson(const std::vector<MergedKeySet>& sets, size_t max_keys) {
  nlohmann::ordered_json j;
  j["format"] = "tileshade-key-map";
  j["version"] = 1;
  j["max_keys"] = max_keys;
  nlohmann::ordered_json modes = nlohmann::ordered_json::array();
  for (const MergedKeySet& s : sets) {
    nlohmann::ordered_json m;
    m["mode"] = s.mode.has(Feature::SpecSg) ? "sg" : "exact";
    m["uber"] = keyToId(uberKey(s.mode));
    m["requested"] = s.map.size();
    m["built"] = s.keys.size();
    m["added_cost"] = s.added_cost;
    nlohmann::ordered_json keys = nlohmann::ordered_json::array();
    for (const KeyMapping& k : s.map)
      keys.push_back({{"key", keyToId(k.requested)},
                      {"features", keyToNames(k.requested)},
                      {"uses", k.uses},
                      {"served_by", keyToId(k.served_by)},
                      {"served_by_features", keyToNames(k.served_by)}});
    m["keys"] = keys;
    modes.push_back(m);
  }
  j["modes"] = modes;
  return j.dump(2) + "\n";
}

}  // namespace tileshade::build
