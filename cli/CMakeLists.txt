# cli/ — the tileshade executable: one file per subcommand.
# The one option parser of both executables (tileshade and tileshade-build, whose build commands
# live in build_tools/ and link it; CMake resolves this target when build_tools/ names it first).
add_library(ts_args STATIC arguments.cpp)
target_link_libraries(ts_args PUBLIC tileshade_flags)
# The PNG line chart of `tileshade bench` (its own library so tests/test_png_plot.cpp links it).
find_package(ZLIB REQUIRED)
add_library(ts_png_plot STATIC png_plot.cpp)
target_link_libraries(ts_png_plot PUBLIC ts_scene ZLIB::ZLIB)

add_executable(tileshade
  main.cpp
  scene_loading.cpp
  cmd_render.cpp
  render_settings.cpp
  cmd_export_scene.cpp
  cmd_compare.cpp
  cmd_bench.cpp
  cmd_scan.cpp
  cmd_build.cpp
  cmd_watch.cpp
  cmd_keygen.cpp
  catalog_loading.cpp
  bench_perm.cpp
  bench_measure.cpp
  bench_sweep.cpp
)
target_link_libraries(tileshade PRIVATE ts_args ts_runtime ts_reference ts_scene ts_source_scanner ts_build_tool ts_live_reload ts_png_plot)
target_compile_definitions(tileshade PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Embedded catalog (build_tools/embedded_blobs.h): the übershaders of both specular modes plus the
# default scene's most frequent keys (permutations/default_scene_keys.txt), for both ISAs, so the
# default `--mode perm` has specialised kernels without a --permutations directory.
file(STRINGS ${CMAKE_SOURCE_DIR}/permutations/default_scene_keys.txt default_keys ENCODING UTF-8 REGEX "^[A-Za-z]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/permutations/default_scene_keys.txt)
tileshade_add_permutations(TARGET tileshade NAME tileshade_embedded KEYS uber ${default_keys} ISA avx2 avx512)
