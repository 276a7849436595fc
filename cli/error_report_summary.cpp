// cli/error_report_summary.cpp — the cross-scene summary of `tileshade error-report`: per setting, front everywhere, bound everywhere, its worst scene.
#include <algorithm>

#include "cli/error_report.h"

namespace tileshade::cli {

std::vector<SettingSummary> summarizeSettings(const std::vector<SceneReport>& scenes) {
  std::vector<SettingSummary> out;
  if (scenes.empty()) return out;
  for (const ReportPoint& first : scenes[0].points) {
    SettingSummary s;
    s.setting = first.setting.name;
    s.default_hdr_flip = first.hdr_flip_mean;
    s.default_p99 = first.compare.p99_rel;
    s.worst_hdr_flip = -1;
    s.worst_p99 = -1;
    s.worst_added_hdr_flip = -1e300;
    for (const SceneReport& scene : scenes) {
      double shipping_flip = 0;
      for (const ReportPoint& p : scene.points)
        if (p.setting.shipping) shipping_flip = p.hdr_flip_mean;
      for (const ReportPoint& p : scene.points) {
        if (p.setting.name != s.setting) continue;
        ++s.scenes;
        if (!p.on_front) s.on_front_everywhere = false;
        if (!p.within_bound) s.over_bound_in.push_back(scene.name);
        if (p.hdr_flip_mean > s.worst_hdr_flip) {
          s.worst_hdr_flip = p.hdr_flip_mean;
          s.worst_hdr_flip_scene = scene.name;
        }
        if (p.compare.p99_rel > s.worst_p99) {
          s.worst_p99 = p.compare.p99_rel;
          s.worst_p99_scene = scene.name;
        }
        if (p.hdr_flip_mean - shipping_flip > s.worst_added_hdr_flip) {
          s.worst_added_hdr_flip = p.hdr_flip_mean - shipping_flip;
          s.worst_added_scene = scene.name;
        }
      }
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace tileshade::cli
