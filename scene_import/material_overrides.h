// scene_import/material_overrides.h — the --materials JSON: per-name material overrides and OBJ group assignment.
#pragma once
#include <map>
#include <optional>
#include <string>

#include <glm/glm.hpp>

namespace tileshade::import {

/// Replaces what the mapping derives from the model, field by field (docs/scene_import.md).
struct MaterialOverride {
  std::optional<int> material_id;       ///< 0..5 ("standard", "metallic", ... or the number)
  std::optional<double> smoothness;     ///< 0..1
  std::optional<double> specular;       ///< 0..1 (specular albedo f0)
  std::optional<double> parameter;      ///< 0..1 (material parameter m)
  std::optional<glm::dvec3> albedo;     ///< linear, 0..1; replaces the base colour factor
};

struct MaterialOverrides {
  std::map<std::string, MaterialOverride> materials;  ///< by material name; "*" applies to all
  std::map<std::string, std::string> groups;          ///< OBJ group name -> MTL material name
};

/// Parses and validates the overrides document; unknown fields and out-of-range values are errors
/// naming the field. `name` is used in messages.
bool parseMaterialOverrides(const std::string& text, const std::string& name, MaterialOverrides* out,
                            std::string* err);
bool readMaterialOverrides(const std::string& path, MaterialOverrides* out, std::string* err);

}  // namespace tileshade::import
