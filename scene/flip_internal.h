// scene/flip_internal.h — FLIP's per-image stage (filtered Hunt-Lab, feature magnitudes) and the per-pixel combination.
#pragma once
#include <vector>

#include "scene/flip.h"

namespace tileshade::flip {

/// One image after FLIP's per-image work: CSF-filtered, clamped, Hunt-adjusted Lab, and the
/// magnitudes of its edge and point responses (each a 2-vector of x and y filter outputs).
struct PreparedFlipImage {
  int width = 0, height = 0;
  std::vector<float> lab_l, lab_a, lab_b, edge, point;
};

/// `linear` is linear RGB (clamped to [0, 1]).
PreparedFlipImage prepareFlipImage(const RgbPlanes& linear, double pixels_per_degree);

/// The colour error of a HyAB distance: ^0.7, then the paper's redistribution (pc 0.4, pt 0.95)
/// against cmax = HyAB(green, blue)^0.7.
double flipColorError(double hyab_distance);

/// Per pixel: colour error ^ (1 - feature error), feature error = (max(|d edge|, |d point|) / sqrt 2)^0.5.
void combineFlip(const PreparedFlipImage& reference, const PreparedFlipImage& test, FlipMap* out);

}  // namespace tileshade::flip
