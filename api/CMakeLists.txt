# api/ — the public C++ API (include/tileshade/): Renderer, Catalog, scene files. Installed with the
# runtime layers below it as tileshade::runtime (find_package(tileshade), docs/embedding.md).
add_library(ts_api STATIC
  catalog.cpp
  frame_recording.cpp
  light_conversion.cpp
  renderer.cpp
  scene_files.cpp
)
target_link_libraries(ts_api PUBLIC ts_runtime ts_reference)
target_include_directories(ts_api INTERFACE $<INSTALL_INTERFACE:include>)
set_target_properties(ts_api PROPERTIES EXPORT_NAME runtime)
add_library(tileshade::runtime ALIAS ts_api)
