# scene/ — formats (G-buffer EXR, lights JSON, HDR output), the built-in scene, image comparison.
add_library(ts_scene STATIC
  atomic_file.cpp
  camera.cpp
  gbuffer_exr.cpp
  exr_io.cpp
  exr_util.cpp
  lights_json.cpp
  light_builders.cpp
  printable_text.cpp
  hdr_image.cpp
  default_scene.cpp
  default_scene_buildings.cpp
  default_scene_geometry.cpp
  default_scene_lights.cpp
  default_scene_props.cpp
  default_scene_surface.cpp
  image_compare.cpp
  flip.cpp
  flip_color.cpp
)
target_link_libraries(ts_scene PUBLIC tileshade_flags ts_args OpenEXR::OpenEXR Threads::Threads)
