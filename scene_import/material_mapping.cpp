// scene_import/material_mapping.cpp — glTF metallic-roughness, MTL Phong, emissive and alpha to G-buffer fields.
#include "scene_import/material_mapping.h"

#include <algorithm>
#include <cmath>

#include "master_shader/shading_constants.h"

namespace tileshade::import {

namespace {

double sat(double x) { return std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0); }
double maxc(const glm::dvec3& v) { return std::max(v.x, std::max(v.y, v.z)); }
/// Dielectric Fresnel base of glTF's metallic-roughness model (IOR 1.5).
constexpr double kDielectricF0 = 0.04;

double smoothnessFromPower(double n) {
  if (!(n > 2.0)) return 0.0;
  return sat((std::log2(n) - TS_SPEC_POWER_MIN_LOG2) / TS_SPEC_POWER_RANGE_LOG2);
}

}  // namespace

double smoothnessFromRoughness(double roughness) {
  const double r = std::max(sat(roughness), 1e-3);
  return smoothnessFromPower(2.0 / (r * r * r * r) - 2.0);
}

double smoothnessFromShininess(double ns) { return smoothnessFromPower(std::isfinite(ns) ? ns : 0.0); }

MappedMaterial mapMaterial(const ModelMaterial& m, const MaterialOverride* o) {
  MappedMaterial r;
  r.albedo = glm::clamp(m.base_color, glm::dvec3(0.0), glm::dvec3(1.0));
  r.albedo_texture = m.base_texture;
  r.normal_texture = m.normal_texture;
  r.normal_scale = m.normal_scale;
  r.metal_rough_texture = m.metal_rough_texture;
  r.emissive_texture = m.emissive_texture;
  r.occlusion_texture = m.occlusion_texture;
  r.occlusion_strength = m.occlusion_strength;
  r.source = &m;
  if (o) {
    r.override_ = *o;
    r.has_override = true;
  }
  switch (m.source) {
    case ModelMaterial::Source::Gltf: {
      const double metal = sat(m.metallic);
      r.smoothness = smoothnessFromRoughness(m.roughness);
      if (metal >= 0.5) {
        r.material_id = TS_MATERIAL_METALLIC;  // F0 = albedo; no diffuse
        r.specular = 1.0;
      } else {
        // Partly metallic dielectrics: the metallic fraction leaves the diffuse and raises f0 toward grey.
        r.specular = kDielectricF0 + (maxc(r.albedo) - kDielectricF0) * metal;
        r.albedo *= 1.0 - metal;
      }
      break;
    }
    case ModelMaterial::Source::Mtl:
      r.specular = sat(maxc(m.specular_color));
      r.smoothness = smoothnessFromShininess(m.shininess);
      break;
    case ModelMaterial::Source::Default:
      r.specular = kDielectricF0;
      r.smoothness = smoothnessFromRoughness(0.6);
      break;
  }
  const double e = maxc(m.emissive);
  if (e > 0.0 && std::isfinite(e)) {
    // emission = albedo * m * TS_EMISSIVE_SCALE: the albedo carries the hue, m the strength.
    r.material_id = TS_MATERIAL_EMISSIVE;
    r.albedo = glm::clamp(m.emissive / e, glm::dvec3(0.0), glm::dvec3(1.0));
    r.albedo_texture = -1;
    r.parameter = sat(e / TS_EMISSIVE_SCALE);
  } else if (m.alpha_mode == AlphaMode::Mask) {
    r.material_id = TS_MATERIAL_FOLIAGE;  // thin, alpha-cut surfaces: leaves, fences, cloth
    r.parameter = 0.5;                    // transmission of light from behind
    r.alpha_test = true;
    r.alpha_cutoff = m.source == ModelMaterial::Source::Mtl ? 0.5 : sat(m.alpha_cutoff);
  }
  if (o) {
    if (o->material_id) r.material_id = *o->material_id;
    if (o->smoothness) r.smoothness = *o->smoothness;
    if (o->specular) r.specular = *o->specular;
    if (o->parameter) r.parameter = *o->parameter;
    if (o->albedo) r.albedo = *o->albedo;
  }
  return r;
}

MappedMaterial surfaceAt(const MappedMaterial& m, const SurfaceSamples& s) {
  if (!m.perPixel() || !m.source) return m;
  ModelMaterial at = *m.source;
  if (m.metal_rough_texture >= 0) {
    at.roughness *= s.metal_rough.g;
    at.metallic *= s.metal_rough.b;
  }
  if (m.emissive_texture >= 0) at.emissive *= s.emissive;
  at.metal_rough_texture = at.emissive_texture = -1;
  MappedMaterial r = mapMaterial(at, m.has_override ? &m.override_ : nullptr);
  r.source = m.source;  // `at` is this function's copy: keep pointing at the model's material
  return r;
}

double occlusionAt(double r, double strength) {
  return sat(1.0 + sat(strength) * (sat(r) - 1.0));
}

}  // namespace tileshade::import
