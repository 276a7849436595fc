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
  cmd_scan.cpp
)
target_link_libraries(tileshade PRIVATE ts_runtime ts_reference ts_scene ts_source_scanner)
target_compile_definitions(tileshade PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
