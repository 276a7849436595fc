// cli/bench_baselines.h — `tileshade bench`'s baseline table: the static übershader, the shipping
// übershader, perm and the plain float C++ peer, measured interleaved frame by frame in one run.
#pragma once
#include <memory>
#include <string>

#include "overlay_runtime/catalog.h"
#include "scene/default_scene.h"
#include "scene/hdr_image.h"

namespace tileshade::cli {

/// Median and spread of a set of frame times.
struct Spread {
  double median = 0, p25 = 0, p75 = 0, min = 0, max = 0;
};
Spread spreadOf(std::vector<double> v);

/// Prints the table; catalog may be null (then no perm row). False only when a frame fails.
bool runBaselineBench(const Scene& scene, const FloatImage& reference, std::shared_ptr<const Catalog> catalog,
                      long long frames, std::string* err);

}  // namespace tileshade::cli
