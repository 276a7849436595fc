// scene_import/model.h — a loaded model in world space: triangles, materials, textures, cameras, lights.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/lights.h"

namespace tileshade::import {

/// How a material's alpha is used (glTF alphaMode; MTL d / map_d give Mask).
enum class AlphaMode : uint8_t { Opaque, Mask, Blend };

/// A model material before it is mapped to tileshade's six ids (material_mapping.h).
struct ModelMaterial {
  std::string name;
  enum class Source : uint8_t { Gltf, Mtl, Default } source = Source::Default;
  glm::dvec3 base_color{0.5};   ///< linear; multiplies the base texture
  double alpha = 1.0;
  AlphaMode alpha_mode = AlphaMode::Opaque;
  double alpha_cutoff = 0.5;
  int base_texture = -1;        ///< index into Model::textures, or -1
  int normal_texture = -1;      ///< tangent-space normal map (glTF normalTexture), or -1
  double normal_scale = 1.0;
  int metal_rough_texture = -1;   ///< glTF metallicRoughnessTexture (linear; G roughness, B metallic), or -1
  int occlusion_texture = -1;     ///< glTF occlusionTexture (linear; R), or -1
  double occlusion_strength = 1.0;
  int emissive_texture = -1;      ///< glTF emissiveTexture (sRGB), or -1
  // glTF metallic-roughness
  double metallic = 0.0;
  double roughness = 1.0;
  // MTL Phong
  glm::dvec3 specular_color{0.0};  ///< Ks
  double shininess = 0.0;          ///< Ns
  glm::dvec3 emissive{0.0};        ///< linear radiance factor (glTF emissiveFactor x strength, MTL Ke)
};

/// A texture file referenced by the model, decoded on demand (texture.h).
struct ModelTexture {
  std::string path;       ///< resolved file path ("" for an embedded glTF image)
  bool srgb = true;       ///< colour data (base colour) vs linear data (normal maps)
  int gltf_image = -1;    ///< glTF: index of the already-decoded image
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;  ///< 8-bit RGBA when decoded by the loader (glTF), else empty
};

/// One triangle: three corners with position, normal and UV, and its material.
struct Triangle {
  glm::vec3 p[3];
  glm::vec3 n[3];   ///< vertex normals; zero when the model has none (the face normal is used)
  glm::vec2 uv[3];
  int material = 0;
};

/// A camera the model itself defines (glTF cameras).
struct ModelCamera {
  glm::dvec3 eye{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
  double vertical_fov_deg = 60.0;
  double z_near = 0.0, z_far = 0.0;  ///< 0: derived from the bounds
};

struct Model {
  std::string path;
  std::vector<Triangle> triangles;
  std::vector<ModelMaterial> materials;  ///< never empty after loading (a default is added)
  std::vector<std::string> material_groups;  ///< OBJ: the group name of each triangle's shape ("" if none)
  std::vector<int> triangle_group;           ///< OBJ: index into material_groups per triangle
  std::vector<ModelTexture> textures;
  std::optional<ModelCamera> camera;
  std::vector<Light> lights;  ///< KHR_lights_punctual
  std::vector<std::string> warnings;
  glm::dvec3 bounds_lo{0.0}, bounds_hi{0.0};
};

/// Loads an OBJ (+MTL), .gltf or .glb by extension and validates it (model_validation.h).
/// On failure returns false with *err = "<path>: <problem>".
bool loadModel(const std::string& path, Model* out, std::string* err);

}  // namespace tileshade::import
