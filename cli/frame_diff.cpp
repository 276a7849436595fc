// cli/frame_diff.cpp — subtile-by-subtile comparison of two --stats recordings.
#include "cli/frame_diff.h"

#include <algorithm>
#include <cstdio>
#include <map>

namespace tileshade::cli {

namespace {
bool recordingOf(const nlohmann::json& j, const std::string& name, const nlohmann::json** out, std::string* err) {
  if (!j.is_object() || !j.contains("recording") || !j["recording"].is_object()) {
    *err = name + ": no per-subtile recording (write it with tileshade render --record --stats FILE)";
    return false;
  }
  const nlohmann::json& r = j["recording"];
  for (const char* k : {"width", "height", "tiles_x", "subtile_key", "subtile_run_key", "subtile_cost_ns"})
    if (!r.contains(k)) {
      *err = name + ": recording lacks '" + k + "'";
      return false;
    }
  const size_t n = r["subtile_key"].size();
  if (!r["subtile_key"].is_array() || r["subtile_run_key"].size() != n || r["subtile_cost_ns"].size() != n ||
      n != size_t(r["tiles_x"].get<int>()) * size_t((r["height"].get<int>() + 63) / 64) * 8) {
    *err = name + ": recording arrays do not match its frame size";
    return false;
  }
  *out = &r;
  return true;
}
}  // namespace

bool diffRecordedFrames(const nlohmann::json& a, const std::string& a_name, const nlohmann::json& b,
                        const std::string& b_name, double threshold, uint64_t min_ns, FrameDiff* d, std::string* err) {
  const nlohmann::json *ra = nullptr, *rb = nullptr;
  try {
    if (!recordingOf(a, a_name, &ra, err) || !recordingOf(b, b_name, &rb, err)) return false;
    d->width = (*ra)["width"];
    d->height = (*ra)["height"];
    if ((*rb)["width"] != d->width || (*rb)["height"] != d->height) {
      *err = b_name + ": frame is " + (*rb)["width"].dump() + "x" + (*rb)["height"].dump() + ", " + a_name + " is " +
             std::to_string(d->width) + "x" + std::to_string(d->height) + ": subtiles cannot be compared";
      return false;
    }
    const int tiles_x = (*ra)["tiles_x"];
    std::map<std::string, uint64_t> transitions;
    const size_t n = (*ra)["subtile_key"].size();
    for (size_t i = 0; i < n; ++i) {
      SubtileChange c;
      c.key_a = (*ra)["subtile_key"][i];
      c.key_b = (*rb)["subtile_key"][i];
      if (c.key_a.empty() && c.key_b.empty()) continue;
      c.run_a = (*ra)["subtile_run_key"][i];
      c.run_b = (*rb)["subtile_run_key"][i];
      c.cost_a = (*ra)["subtile_cost_ns"][i];
      c.cost_b = (*rb)["subtile_cost_ns"][i];
      c.tile = int(i / 8);
      c.subtile = int(i % 8);
      c.x = (c.tile % tiles_x) * 64 + (c.subtile & 1) * 32;
      c.y = (c.tile / tiles_x) * 64 + (c.subtile >> 1) * 16;
      ++d->subtiles;
      d->cost_a += c.cost_a;
      d->cost_b += c.cost_b;
      const bool key = c.key_a != c.key_b, kernel = c.run_a != c.run_b;
      const uint64_t hi = std::max(c.cost_a, c.cost_b), lo = std::min(c.cost_a, c.cost_b);
      const bool cost = hi - lo >= min_ns && double(hi - lo) > threshold * double(hi);
      d->key_changed += key;
      d->kernel_changed += kernel;
      d->cost_changed += cost;
      if (key) ++transitions[(c.key_a.empty() ? "sky" : c.key_a) + " -> " + (c.key_b.empty() ? "sky" : c.key_b)];
      if (key || kernel || cost) d->changes.push_back(c);
    }
    d->transitions.assign(transitions.begin(), transitions.end());
    std::sort(d->transitions.begin(), d->transitions.end(),
              [](const auto& x, const auto& y) { return x.second != y.second ? x.second > y.second : x.first < y.first; });
  } catch (const nlohmann::json::exception& e) {
    *err = a_name + " / " + b_name + ": malformed recording (" + e.what() + ")";
    return false;
  }
  return true;
}

std::string frameDiffText(const FrameDiff& d, size_t limit) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line,
                "%dx%d, %llu subtiles shaded in either frame\n"
                "key changed: %llu subtiles; kernel changed: %llu; cost changed: %llu\n"
                "summed subtile cost: %.3f ms -> %.3f ms (%+.1f%%)\n",
                d.width, d.height, (unsigned long long)d.subtiles, (unsigned long long)d.key_changed,
                (unsigned long long)d.kernel_changed, (unsigned long long)d.cost_changed, double(d.cost_a) / 1e6,
                double(d.cost_b) / 1e6, d.cost_a ? (double(d.cost_b) / double(d.cost_a) - 1.0) * 100.0 : 0.0);
  s += line;
  if (!d.transitions.empty()) s += "key transitions (A -> B: subtiles):\n";
  for (size_t i = 0; i < d.transitions.size() && i < limit; ++i) {
    std::snprintf(line, sizeof line, "  %-20s %llu\n", d.transitions[i].first.c_str(), (unsigned long long)d.transitions[i].second);
    s += line;
  }
  if (!d.changes.empty()) s += "changed subtiles (tile, subtile, pixel: key A -> B, kernel A -> B, cost ns A -> B):\n";
  for (size_t i = 0; i < d.changes.size() && i < limit; ++i) {
    const SubtileChange& c = d.changes[i];
    std::snprintf(line, sizeof line, "  tile %d subtile %d (%d,%d): %s -> %s, %s -> %s, %llu -> %llu\n", c.tile, c.subtile,
                  c.x, c.y, c.key_a.empty() ? "sky" : c.key_a.c_str(), c.key_b.empty() ? "sky" : c.key_b.c_str(),
                  c.run_a.empty() ? "-" : c.run_a.c_str(), c.run_b.empty() ? "-" : c.run_b.c_str(),
                  (unsigned long long)c.cost_a, (unsigned long long)c.cost_b);
    s += line;
  }
  if (d.changes.size() > limit) s += "  ... " + std::to_string(d.changes.size() - limit) + " more (--limit N, or --json)\n";
  return s;
}

nlohmann::json frameDiffJson(const FrameDiff& d) {
  nlohmann::json changes = nlohmann::json::array(), transitions = nlohmann::json::array();
  for (const SubtileChange& c : d.changes)
    changes.push_back({{"tile", c.tile}, {"subtile", c.subtile}, {"x", c.x}, {"y", c.y}, {"key_a", c.key_a},
                       {"key_b", c.key_b}, {"kernel_a", c.run_a}, {"kernel_b", c.run_b}, {"cost_ns_a", c.cost_a},
                       {"cost_ns_b", c.cost_b}});
  for (const auto& [t, n] : d.transitions) transitions.push_back({{"transition", t}, {"subtiles", n}});
  return {{"width", d.width}, {"height", d.height}, {"subtiles", d.subtiles}, {"key_changed", d.key_changed},
          {"kernel_changed", d.kernel_changed}, {"cost_changed", d.cost_changed}, {"cost_ns_a", d.cost_a},
          {"cost_ns_b", d.cost_b}, {"transitions", transitions}, {"changes", changes}};
}

}  // namespace tileshade::cli
