// scene_import/material_mapping.h — a model's materials to tileshade's six material ids (docs/scene_import.md).
#pragma once
#include <string>

#include <glm/glm.hpp>

#include "scene_import/material_overrides.h"
#include "scene_import/model.h"

namespace tileshade::import {

/// What the ray caster writes for a material, before texturing.
struct MappedMaterial {
  int material_id = 0;         ///< TS_MATERIAL_*
  double parameter = 0.0;      ///< GB2 material parameter
  double smoothness = 0.0;     ///< GB0 byte 3
  double specular = 0.0;       ///< GB1 byte 3 (f0; metallic takes F0 from the albedo)
  glm::dvec3 albedo{0.5};      ///< linear factor, multiplied by the base texture
  int albedo_texture = -1;
  int normal_texture = -1;
  double normal_scale = 1.0;
  bool alpha_test = false;     ///< alpha-masked: texels below the cutoff are not hit
  double alpha_cutoff = 0.5;
};

/// Smoothness s of tileshade's Blinn-Phong power n = 2^(1 + 10 s) that matches a GGX roughness
/// (n = 2 / r^4 - 2, r = perceptual roughness), clamped to [0, 1].
double smoothnessFromRoughness(double roughness);
/// Smoothness for an MTL Phong exponent Ns (n = Ns), clamped to [0, 1].
double smoothnessFromShininess(double ns);

/// Maps one material; `o` (may be null) replaces fields afterwards.
MappedMaterial mapMaterial(const ModelMaterial& m, const MaterialOverride* o);

}  // namespace tileshade::import
