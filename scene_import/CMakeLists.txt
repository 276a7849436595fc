# scene_import/ — real models (OBJ+MTL, glTF 2.0) to G-buffers: loading, materials, textures,
# Embree primary visibility, camera framing and light placement (docs/scene_import.md).
find_package(tinyobjloader REQUIRED CONFIG)
find_package(TinyGLTF REQUIRED CONFIG)
find_package(embree 3 REQUIRED CONFIG)
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
add_library(ts_scene_import STATIC
  model.cpp
  model_validation.cpp
  obj_loader.cpp
  gltf_loader.cpp
  material_mapping.cpp
  material_overrides.cpp
  texture.cpp
  embree_raycast.cpp
  camera_framing.cpp
  light_placement.cpp
  scene_importer.cpp
)
target_include_directories(ts_scene_import PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(ts_scene_import PUBLIC ts_scene
  PRIVATE tinyobjloader::tinyobjloader TinyGLTF::TinyGLTF embree ${STB_LIBRARY})
