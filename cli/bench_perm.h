// cli/bench_perm.h — the perm rows of `tileshade bench`: perm against uber (also on a
// diffuse-dominant variant), overlay-cache figures, eviction and grouping rows, and an
// overlay-size sweep printed as a table (and drawn as an SVG with --plot).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "overlay_runtime/catalog.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

double benchMedian(std::vector<double> v);

enum class BenchCatalog { Loaded, None, Error };

/// The catalog of the perm rows: --permutations DIR, else the blobs embedded in the executable
/// when they hold more than the übershaders. None: *message says why there are no perm rows;
/// Error: *message is the error (the directory cannot be read).
BenchCatalog loadBenchCatalog(const Arguments& args, std::shared_ptr<const Catalog>* out,
                              std::string* label, std::string* message);

struct PermBenchInput {
  const Scene* scene = nullptr;
  const FloatImage* reference = nullptr;  ///< exact-specular reference of *scene
  std::shared_ptr<const Catalog> catalog;
  std::string catalog_label;
  long long frames = 7;
  bool quick = false;     ///< fewer rows: no eviction/grouping rows, a 3-point sweep
  std::string plot_path;  ///< the overlay-size sweep chart (SVG); empty: none
};

/// Measures and prints the perm tables; returns the command's exit status.
int runPermBench(const PermBenchInput& in);

}  // namespace tileshade::cli
