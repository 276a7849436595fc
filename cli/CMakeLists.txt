# cli/ — the tileshade executable: one file per subcommand.
add_executable(tileshade
  main.cpp
  arguments.cpp
  scene_loading.cpp
  cmd_render.cpp
  render_settings.cpp
  cmd_export_scene.cpp
  cmd_compare.cpp
  cmd_bench.cpp
)
target_link_libraries(tileshade PRIVATE ts_runtime ts_reference ts_scene)
