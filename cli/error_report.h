// cli/error_report.h — `tileshade error-report`: every approximation's speed and error per scene, the Pareto front, and the report files.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "overlay_runtime/catalog.h"
#include "overlay_runtime/render_options.h"
#include "reference/rounding_bound.h"
#include "scene/default_scene.h"
#include "scene/flip.h"
#include "scene/image_compare.h"

namespace tileshade::cli {

/// The shipping accuracy target: max relative error per channel (beyond it: the rounding bound).
constexpr double kShippingMaxRel = 4e-3;

/// One setting of the approximations: a name, what it changes, and the render options.
struct ReportSetting {
  std::string name;
  std::string what;
  RenderOptions options;
  bool shipping = false;  ///< the default `render` setting
  /// The documented error bound of the setting (docs/error_report.md, "Settings"), which every
  /// scene, hard cases included, must keep (tests `pareto: error-report bounds ...`):
  /// exact_bound: the shipping accuracy (every channel within 4e-3 relative or the per-pixel
  /// light-vector rounding bound, reference/rounding_bound.h; p99 <= 1e-3); else p99 rel at most
  /// p99_bound and HDR-FLIP mean at most hdr_flip_bound above the shipping setting's of the scene.
  bool exact_bound = true;
  double p99_bound = 1e-3;
  double hdr_flip_bound = 1.0;
};

/// Every approximation alone (on and off against the shipping setting) and the shipping
/// combinations (exact and SG specular), in report order; the first is the shipping one.
std::vector<ReportSetting> errorReportSettings();

/// A pixel with one of the largest relative errors of a setting.
struct WorstPixel {
  int x = 0, y = 0;
  double rel = 0;            ///< max over R, G, B of |t - r| / max(|r|, floor)
  float reference[3] = {0, 0, 0}, test[3] = {0, 0, 0};
  int material = 0;          ///< G-buffer material id (gb2 >> 24)
  std::string key;           ///< the subtile's canonical permutation key (names)
};

struct ReportPoint {
  ReportSetting setting;
  // Speed: frames interleaved with every other setting's.
  std::vector<double> frame_ms;  ///< one per round (frame_ms.size() repetitions)
  double median_ms = 0, q1_ms = 0, q3_ms = 0, min_ms = 0, max_ms = 0;
  /// Against the shipping setting, round by round (the two frames of a round ran back to back):
  /// median and quartiles of this frame minus the shipping frame. Resolved when that IQR excludes
  /// 0; else the difference is smaller than the spread ("not resolved").
  double vs_shipping_ms = 0, vs_shipping_q1 = 0, vs_shipping_q3 = 0;
  bool speed_resolved = false;
  uint64_t lit_light_pixels = 0;
  int workers = 0;
  double ns_per_lit_px_core = 0;  ///< median frame x workers / lit light-pixels (of this setting)
  // Error against the double-precision reference (exact specular) of the scene.
  CompareResult compare;
  double ldr_flip_mean = 0, hdr_flip_mean = 0, hdr_flip_p99 = 0, hdr_flip_max = 0;
  std::vector<WorstPixel> worst;
  int64_t perm_pixels_differing = -1;  ///< perm (embedded catalog) vs uber, -1 when not checked
  /// exact_bound settings: the per-pixel check against 4e-3 + the rounding bound.
  RoundingBoundCheck bound;
  bool within_bound = false;  ///< the setting's documented bound holds on this scene
  bool on_front = false;
};

struct SceneReport {
  std::string name;   ///< short id, used in file names
  std::string label;  ///< what the scene is
  int width = 0, height = 0;
  size_t lights = 0;
  double reference_seconds = 0;
  FlipExposures exposures;
  std::vector<ReportPoint> points;
  FlipMap shipping_map, worst_map;  ///< HDR-FLIP maps of the shipping and the worst setting
  std::string worst_name;
};

/// A scene of the report: short id (file names), what it is, the scene.
struct NamedScene {
  std::string name, label;
  Scene scene;
};

/// The hard cases (SHADING_REFERENCE §5, issue 11): "seed11", the built-in scene with seed 11
/// through its export files (the EXR's float camera), "far_origin", `base` 20 km from the world
/// origin, each at most max_width x max_height (seed11: exactly that size, 640x360 is the issue's),
/// then the synthetic ones of errorReportSyntheticHardCases at max_width x max_height.
bool errorReportHardCases(const DefaultSceneParams& base, int max_width, int max_height,
                          std::vector<NamedScene>* out, std::string* err);

/// The synthetic §5 scenes at width x height: "grazing" (§5.2, §5.16), "max_specular" (§5.4, 5,
/// 19), "lights_on_surface" (§5.1, 3, 15), "degenerate_lights" (§5.13, 14, 17).
void errorReportSyntheticHardCases(int width, int height, std::vector<NamedScene>* out);

/// Renders the scene's reference once, then every setting `frames` times interleaved (after one
/// warm-up frame each), and computes each setting's errors, worst pixels and, with catalogs
/// (perm_catalogs[0] exact, [1] sg specular; null = not checked), perm against uber.
bool measureScene(const Scene& scene, const std::vector<ReportSetting>& settings, int frames,
                  const std::shared_ptr<const Catalog> perm_catalogs[2], SceneReport* out, std::string* err);

/// One setting across every scene of a report (the summary of the page and the console).
struct SettingSummary {
  std::string setting;
  int scenes = 0;                          ///< scenes that measured it
  bool on_front_everywhere = true;         ///< on the Pareto front of every one of them
  std::vector<std::string> over_bound_in;  ///< scenes where it exceeds its documented bound
  double default_hdr_flip = 0, default_p99 = 0;  ///< on the first scene (the default one)
  double worst_hdr_flip = 0, worst_p99 = 0;      ///< the largest over the scenes, and where
  std::string worst_hdr_flip_scene, worst_p99_scene;
  /// The largest HDR-FLIP mean the setting adds to the shipping one of the same scene (the
  /// approximation's own error, without the float path's), and where.
  double worst_added_hdr_flip = 0;
  std::string worst_added_scene;
};

/// Per setting of the first scene (report order): its figures across all scenes.
std::vector<SettingSummary> summarizeSettings(const std::vector<SceneReport>& scenes);

/// Marks the points on the Pareto front of (median_ms, hdr_flip_mean): no other point is at least
/// as fast and at least as accurate, and strictly better in one.
void markParetoFront(std::vector<ReportPoint>* points);

/// The inline SVG chart of one scene (time on x, HDR-FLIP mean on y, front highlighted, labels).
std::string paretoSvg(const SceneReport& scene);

/// Writes DIR/report.json, DIR/points.csv, DIR/index.html, DIR/<scene>_pareto.svg and the FLIP
/// map PNGs, all or nothing.
bool writeErrorReport(const std::string& dir, const std::vector<SceneReport>& scenes,
                      const std::vector<std::string>& notes, std::string* err);

}  // namespace tileshade::cli
