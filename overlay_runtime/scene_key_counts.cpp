// overlay_runtime/scene_key_counts.cpp — one übershader frame of a scene, its subtiles per key.
#include "overlay_runtime/scene_key_counts.h"

#include "overlay_runtime/frame_renderer.h"

namespace tileshade {

bool countSceneKeys(const Scene& scene, PermutationKey mode, std::map<uint32_t, uint64_t>* subtiles_per_key,
                    std::string* err) {
  RenderOptions o;
  o.specular_sg = mode.has(Feature::SpecSg);
  auto renderer = FrameRenderer::create(o, err);
  if (!renderer) return false;
  HdrImage image;
  FrameStats stats;
  if (!renderer->render(scene.gbuffer, scene.lights, &image, &stats, err)) return false;
  for (const auto& [bits, count] : stats.subtiles_per_key) (*subtiles_per_key)[bits] += count;
  return true;
}

}  // namespace tileshade
