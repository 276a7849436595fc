// scene_import/material_overrides.cpp — strict reader of the --materials overrides JSON.
#include "scene_import/material_overrides.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "scene/atomic_file.h"

namespace tileshade::import {

namespace {

using json = nlohmann::json;

const char* const kIdNames[] = {"standard", "metallic", "skin", "translucent", "foliage", "emissive"};

bool unit(const json& v, const std::string& where, double* out, std::string* err) {
  if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < 0.0 || v.get<double>() > 1.0) {
    *err = where + ": must be a number in [0, 1]";
    return false;
  }
  *out = v.get<double>();
  return true;
}

bool parseOne(const json& j, const std::string& where, MaterialOverride* o, std::string* err) {
  if (!j.is_object()) {
    *err = where + ": must be an object";
    return false;
  }
  for (const auto& [key, v] : j.items()) {
    const std::string w = where + ": field '" + key + "'";
    double d = 0;
    if (key == "material") {
      int id = -1;
      if (v.is_string()) {
        for (int i = 0; i < 6; ++i)
          if (v.get<std::string>() == kIdNames[i]) id = i;
      } else if (v.is_number_integer() && v.get<int64_t>() >= 0 && v.get<int64_t>() <= 5) {
        id = int(v.get<int64_t>());
      }
      if (id < 0) {
        *err = w + ": expected standard, metallic, skin, translucent, foliage, emissive or 0..5";
        return false;
      }
      o->material_id = id;
    } else if (key == "smoothness" || key == "specular" || key == "parameter") {
      if (!unit(v, w, &d, err)) return false;
      (key == "smoothness" ? o->smoothness : key == "specular" ? o->specular : o->parameter) = d;
    } else if (key == "albedo") {
      if (!v.is_array() || v.size() != 3) {
        *err = w + ": must be an array of 3 numbers in [0, 1]";
        return false;
      }
      glm::dvec3 a;
      for (int i = 0; i < 3; ++i)
        if (!unit(v[size_t(i)], w, &a[i], err)) return false;
      o->albedo = a;
    } else {
      *err = w + ": unknown field (expected material, smoothness, specular, parameter, albedo)";
      return false;
    }
  }
  return true;
}

}  // namespace

bool parseMaterialOverrides(const std::string& text, const std::string& name, MaterialOverrides* out,
                            std::string* err) {
  *out = MaterialOverrides{};
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded()) {
    *err = name + ": not valid JSON";
    return false;
  }
  if (!j.is_object()) {
    *err = name + ": the top level must be an object";
    return false;
  }
  for (const auto& [key, v] : j.items()) {
    if (key == "materials") {
      if (!v.is_object()) {
        *err = name + ": 'materials' must be an object of material name -> override";
        return false;
      }
      for (const auto& [mname, mv] : v.items())
        if (!parseOne(mv, name + ": material '" + mname + "'", &out->materials[mname], err)) return false;
    } else if (key == "groups") {
      if (!v.is_object()) {
        *err = name + ": 'groups' must be an object of OBJ group name -> material name";
        return false;
      }
      for (const auto& [g, gv] : v.items()) {
        if (!gv.is_string()) {
          *err = name + ": group '" + g + "': must be a material name (string)";
          return false;
        }
        out->groups[g] = gv.get<std::string>();
      }
    } else {
      *err = name + ": unknown top-level field '" + key + "' (expected materials, groups)";
      return false;
    }
  }
  return true;
}

bool readMaterialOverrides(const std::string& path, MaterialOverrides* out, std::string* err) {
  std::string text;
  if (!readFileBytes(path, 16u << 20, &text, err)) return false;
  return parseMaterialOverrides(text, path, out, err);
}

}  // namespace tileshade::import
