// cli/frame_diff.h — two recorded frames compared subtile by subtile (`tileshade report A B`):
// which subtiles changed key, kernel or cost, from the "recording" section of --stats files.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tileshade::cli {

struct SubtileChange {
  int tile = 0, subtile = 0, x = 0, y = 0;  ///< tile index, slot, and the subtile's top-left pixel
  std::string key_a, key_b, run_a, run_b;
  uint64_t cost_a = 0, cost_b = 0;
};

struct FrameDiff {
  int width = 0, height = 0;
  uint64_t subtiles = 0;           ///< shaded in A or in B
  uint64_t key_changed = 0, kernel_changed = 0, cost_changed = 0;
  uint64_t cost_a = 0, cost_b = 0;  ///< summed subtile cost (cull + shade), ns
  std::vector<std::pair<std::string, uint64_t>> transitions;  ///< "kA -> kB" and count, most first
  std::vector<SubtileChange> changes;  ///< key or kernel changed, or cost beyond the threshold
};

/// Compares B against A. A subtile's cost "changed" when |b - a| > threshold * max(a, b) and by at
/// least min_ns. Fails (naming a_name / b_name) when a file has no recording or the frames differ
/// in size.
bool diffRecordedFrames(const nlohmann::json& a, const std::string& a_name, const nlohmann::json& b,
                        const std::string& b_name, double threshold, uint64_t min_ns, FrameDiff* out, std::string* err);
std::string frameDiffText(const FrameDiff& d, size_t list_limit);
nlohmann::json frameDiffJson(const FrameDiff& d);

}  // namespace tileshade::cli
