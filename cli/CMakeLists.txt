# cli/ — the tileshade executable: one file per subcommand.
# The PNG line chart of `tileshade bench` (its own library so tests/test_png_plot.cpp links it).
find_package(ZLIB REQUIRED)
add_library(ts_png_plot STATIC png_plot.cpp)
target_link_libraries(ts_png_plot PUBLIC ts_scene ZLIB::ZLIB)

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
  cmd_build.cpp
  bench_perm.cpp
  bench_measure.cpp
  bench_sweep.cpp
)
target_link_libraries(tileshade PRIVATE ts_runtime ts_reference ts_scene ts_source_scanner ts_build_tool ts_png_plot)
target_compile_definitions(tileshade PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The übershader blobs of both specular modes, for both ISAs, embedded (build_tools/embedded_blobs.h).
tileshade_add_permutations(TARGET tileshade NAME tileshade_embedded KEYS uber ISA avx2 avx512)
