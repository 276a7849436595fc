// scene_import/embree_raycast.h — primary visibility through Embree: one ray per pixel into G-buffer words.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "scene/gbuffer.h"
#include "scene_import/camera_framing.h"
#include "scene_import/material_mapping.h"
#include "scene_import/model.h"
#include "scene_import/texture.h"

namespace tileshade::import {

/// Ambient constants of imported scenes (docs/scene_import.md): the GB3 irradiance is
/// ambientSky() (scene/ambient_sky.h) * (0.15 + 0.85 * sky visibility), stored divided by
/// kImportIrradianceScale.
constexpr double kImportIrradianceScale = 0.25;

/// The model in an Embree BVH, built once and cast from any number of views.
class ModelRaycaster {
 public:
  ModelRaycaster();
  ~ModelRaycaster();
  ModelRaycaster(const ModelRaycaster&) = delete;
  ModelRaycaster& operator=(const ModelRaycaster&) = delete;

  /// `materials` is per model material (after overrides); `textures` per model texture (invalid
  /// ones sample as white). The model, materials and textures must outlive the raycaster.
  bool build(const Model& model, const std::vector<MappedMaterial>& materials,
             const std::vector<Texture>& textures, std::string* err);

  /// Fills every pixel of `out` (already sized, camera set): geometry from the nearest hit, sky
  /// where the ray escapes. Rows are shared among hardware threads; the bytes do not depend on them.
  void castView(const ViewCamera& view, GBuffer* out) const;

  struct Impl;  ///< Embree handles and the data the filter callback reads (embree_raycast.cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tileshade::import
