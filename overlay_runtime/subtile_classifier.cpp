// overlay_runtime/subtile_classifier.cpp — subtile classification into a permutation key.
#include "overlay_runtime/subtile_classifier.h"

namespace tileshade {

PermutationKey classifySubtile(const SubtileScan& scan, const SubtileLightSummary& lights,
                               bool specular_sg) {
  PermutationKey k{scan.material_bits};
#define TS_LIGHT_TYPE(Name, UPPER, Id, Feature_, json, Desc) k.set(Feature::Feature_, lights.count[Id] > 0);
#include "master_shader/light_types.def"
  k.set(Feature::DiffuseOnlyLights, lights.diffuse_only);
  k.set(Feature::SpecularLights, lights.specular);
  k.set(Feature::ClipPlanes, lights.clip_planes);
  k.set(Feature::StencilMask, lights.stencil);
  k.set(Feature::SpecularAlbedo, scan.any_specular);
  k.set(Feature::Sky, scan.any_sky);
  k.set(Feature::SpecSg, specular_sg);
  return k;
}

}  // namespace tileshade
