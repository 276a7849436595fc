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
  // glTF textures that change the mapping per pixel (see surfaceAt); -1 when absent.
  int metal_rough_texture = -1;  ///< G = roughness, B = metallic (x the factors); linear
  int emissive_texture = -1;     ///< sRGB, x emissiveFactor
  int occlusion_texture = -1;    ///< R = ambient occlusion; linear
  double occlusion_strength = 1.0;
  const ModelMaterial* source = nullptr;      ///< the material mapped (for surfaceAt); null: none
  /// Its override, kept by value (for surfaceAt; the caller's override may not outlive the mapping).
  MaterialOverride override_{};
  bool has_override = false;
  bool perPixel() const { return metal_rough_texture >= 0 || emissive_texture >= 0; }
};

/// Texels sampled at a pixel for the textures of a MappedMaterial (1 where it has none).
struct SurfaceSamples {
  glm::dvec4 metal_rough{1.0};
  glm::dvec3 emissive{1.0};
};

/// Smoothness s of tileshade's Blinn-Phong power n = 2^(1 + 10 s) that matches a GGX roughness
/// (n = 2 / r^4 - 2, r = perceptual roughness), clamped to [0, 1].
double smoothnessFromRoughness(double roughness);
/// Smoothness for an MTL Phong exponent Ns (n = Ns), clamped to [0, 1].
double smoothnessFromShininess(double ns);

/// Maps one material; `o` (may be null) replaces fields afterwards. `m` and `o` must outlive the
/// result when it has per-pixel textures (surfaceAt maps them again).
MappedMaterial mapMaterial(const ModelMaterial& m, const MaterialOverride* o);

/// The mapping at one pixel of a material with a metallic-roughness or emissive texture: the
/// material mapped again with metallic x B, roughness x G and emission x the emissive texel, so
/// a texel can turn a pixel metallic, standard or emissive exactly as a factor would (overrides
/// still win). Without such textures it returns `m` unchanged.
MappedMaterial surfaceAt(const MappedMaterial& m, const SurfaceSamples& s);

/// glTF ambient occlusion at a pixel: 1 + strength x (R - 1), in [0, 1] (multiplies sky visibility).
double occlusionAt(double r, double strength);

}  // namespace tileshade::import
