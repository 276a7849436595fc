// scene_import/scene_importer.h — a model file to one or more G-buffer + lights frames (`tileshade import-scene`).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/default_scene.h"
#include "scene_import/camera_framing.h"

namespace tileshade::import {

struct ImportOptions {
  int width = 1280;
  int height = 720;
  std::optional<ViewCamera> camera;  ///< --camera; else the model's camera; else framed
  int views = 0;                     ///< 0: one frame in DIR; K >= 1: K frames along `path`
  ViewPath path = ViewPath::Orbit;
  int num_lights = 256;              ///< used when the model has no lights and no lights_file
  std::string lights_file;           ///< --lights FILE.json
  uint64_t seed = 1;
  std::string materials_file;        ///< --materials overrides.json
};

struct ImportResult {
  std::vector<Scene> frames;
  std::vector<std::string> warnings;
  size_t triangles = 0, materials = 0, textures = 0;
  std::string lights_source;  ///< "model (KHR_lights_punctual)", "file", "placed (seed S)"
};

/// Loads, maps, textures and ray-casts. Fails with *err = "<file>: <problem>" and no frames.
bool importScene(const std::string& model_path, const ImportOptions& options, ImportResult* out,
                 std::string* err);

}  // namespace tileshade::import
