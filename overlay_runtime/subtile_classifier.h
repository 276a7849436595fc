// overlay_runtime/subtile_classifier.h — a subtile's permutation key from what it contains.
#pragma once
#include "overlay_runtime/subtile_scan.h"
#include "permutations/permutation_key.h"

namespace tileshade {

/// What the subtile's light lists contain (filled while the lists are built).
struct SubtileLightSummary {
  uint32_t count[TS_LIGHT_TYPES] = {};  // per light type (light_types.def)
  bool diffuse_only = false;   ///< some diffuse-only light
  bool specular = false;       ///< some diffuse + specular light
  bool clip_planes = false;    ///< some light whose clip planes cut the subtile (per-pixel test)
  bool stencil = false;        ///< some light whose mask matches some but not all pixels
};

/// Raw classification (every feature the subtile shows), before canonicalisation.
PermutationKey classifySubtile(const SubtileScan& scan, const SubtileLightSummary& lights,
                               bool specular_sg);

}  // namespace tileshade
