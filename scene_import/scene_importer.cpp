// scene_import/scene_importer.cpp — importScene: load, override, map materials, decode textures, cast views, lights.
#include "scene_import/scene_importer.h"

#include <map>

#include "scene_import/embree_raycast.h"
#include "scene_import/light_placement.h"
#include "scene_import/material_mapping.h"
#include "scene_import/material_overrides.h"
#include "scene_import/model.h"
#include "scene_import/texture.h"

namespace tileshade::import {

namespace {

/// OBJ groups named in the overrides take the named material (Sponza assigns materials this way).
bool assignGroups(const MaterialOverrides& o, const std::string& file, Model* m, std::string* err) {
  if (o.groups.empty()) return true;
  std::map<std::string, int> by_name;
  for (size_t i = 0; i < m->materials.size(); ++i) by_name.emplace(m->materials[i].name, int(i));
  std::vector<int> group_material(m->material_groups.size(), -1);
  for (const auto& [group, material] : o.groups) {
    auto it = by_name.find(material);
    if (it == by_name.end()) {
      *err = file + ": group '" + group + "': no material named '" + material + "' in the model";
      return false;
    }
    bool found = false;
    for (size_t g = 0; g < m->material_groups.size(); ++g)
      if (m->material_groups[g] == group) {
        group_material[g] = it->second;
        found = true;
      }
    if (!found) m->warnings.push_back(file + ": group '" + group + "' is not in the model; ignored");
  }
  for (size_t t = 0; t < m->triangles.size() && t < m->triangle_group.size(); ++t) {
    const int gm = group_material[size_t(m->triangle_group[t])];
    if (gm >= 0) m->triangles[t].material = gm;
  }
  return true;
}

}  // namespace

bool importScene(const std::string& model_path, const ImportOptions& opt, ImportResult* out, std::string* err) {
  *out = ImportResult{};
  if (opt.width < 1 || opt.height < 1 || int64_t(opt.width) * opt.height > kMaxPixels) {
    *err = "image size " + std::to_string(opt.width) + "x" + std::to_string(opt.height) + " out of range";
    return false;
  }
  Model model;
  if (!loadModel(model_path, &model, err)) return false;
  MaterialOverrides overrides;
  if (!opt.materials_file.empty()) {
    if (!readMaterialOverrides(opt.materials_file, &overrides, err)) return false;
    if (!assignGroups(overrides, opt.materials_file, &model, err)) return false;
    for (const auto& [name, o] : overrides.materials) {
      bool found = name == "*";
      for (const ModelMaterial& m : model.materials) found |= m.name == name;
      if (!found) model.warnings.push_back(opt.materials_file + ": material '" + name + "' is not in the model; ignored");
    }
  }
  std::vector<MappedMaterial> mapped;
  for (const ModelMaterial& m : model.materials) {
    MaterialOverride merged;
    if (auto it = overrides.materials.find("*"); it != overrides.materials.end()) merged = it->second;
    if (auto it = overrides.materials.find(m.name); it != overrides.materials.end()) {
      const MaterialOverride& s = it->second;
      if (s.material_id) merged.material_id = s.material_id;
      if (s.smoothness) merged.smoothness = s.smoothness;
      if (s.specular) merged.specular = s.specular;
      if (s.parameter) merged.parameter = s.parameter;
      if (s.albedo) merged.albedo = s.albedo;
    }
    mapped.push_back(mapMaterial(m, &merged));
  }
  std::vector<Texture> textures(model.textures.size());
  for (size_t i = 0; i < model.textures.size(); ++i) {
    std::string terr;
    if (!textures[i].load(model.textures[i], &terr)) model.warnings.push_back(terr + "; using the material colour");
  }

  LightList lights;
  if (!opt.lights_file.empty()) {
    if (!readLightsJson(opt.lights_file, &lights, err)) return false;
    out->lights_source = "file " + opt.lights_file;
  } else if (!model.lights.empty()) {
    lights.lights = model.lights;
    out->lights_source = "model (KHR_lights_punctual)";
  } else {
    lights = placeLights(model, opt.num_lights, opt.seed);
    out->lights_source = "placed (seed " + std::to_string(opt.seed) + ")";
  }

  const double aspect = double(opt.width) / double(opt.height);
  std::vector<ViewCamera> views;
  if (opt.views >= 1) {
    views = framedViews(model.bounds_lo, model.bounds_hi, opt.views, opt.path, aspect);
  } else if (opt.camera) {
    views.push_back(*opt.camera);
  } else if (model.camera) {
    views.push_back({model.camera->eye, model.camera->target, model.camera->up, model.camera->vertical_fov_deg});
  } else {
    views = framedViews(model.bounds_lo, model.bounds_hi, 1, opt.path, aspect);
  }

  ModelRaycaster caster;
  if (!caster.build(model, mapped, textures, err)) {
    *err = model_path + ": " + *err;
    return false;
  }
  for (const ViewCamera& v : views) {
    Scene s;
    s.gbuffer.resize(opt.width, opt.height);
    double zn = 0, zf = 0;
    s.gbuffer.camera = viewMatrices(v, model.bounds_lo, model.bounds_hi, aspect, &zn, &zf);
    s.gbuffer.irradiance_scale = kImportIrradianceScale;
    caster.castView(v, &s.gbuffer);
    s.lights = lights;
    out->frames.push_back(std::move(s));
  }
  out->warnings = model.warnings;
  out->triangles = model.triangles.size();
  out->materials = model.materials.size();
  out->textures = model.textures.size();
  return true;
}

}  // namespace tileshade::import
