# cli/ — the executables: tileshade (one file per subcommand) and tileshade-build (build_main.cpp).
# SVG charts (the HTML report's charts, `tileshade bench --plot`): a library so tests/test_svg_chart.cpp links it.
add_library(ts_svg_chart STATIC svg_chart.cpp)
target_link_libraries(ts_svg_chart PUBLIC tileshade_flags)

# The HTML report's page, embedded as raw string literals (cli/report_html.cpp).
foreach(asset html css js)
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/report_page.${asset} content)
  string(TOUPPER ${asset} upper)
  set(REPORT_${upper} "${content}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report_page.${asset})
endforeach()
configure_file(report_page_assets.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/report_page_assets.h @ONLY)

# Recorded-frame outputs of `render` (EXR layers, trace, HTML report, PNG views): a library so the
# tests read back exactly what the command writes.
find_package(PNG REQUIRED)
add_library(ts_debug_outputs STATIC
  public_scene.cpp
  png_image.cpp
  flip_png.cpp
  debug_views.cpp
  debug_exr.cpp
  trace_json.cpp
  report_data.cpp
  report_html.cpp
  report_charts.cpp
  render_debug_outputs.cpp
  frame_diff.cpp
)
target_include_directories(ts_debug_outputs PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ts_debug_outputs PUBLIC ts_api ts_runtime ts_reference ts_scene ts_svg_chart PNG::PNG)

# `tileshade error-report`: settings, interleaved measurement, Pareto front, report files (a
# library so tests/test_error_report.cpp checks its figures against its own computation).
add_library(ts_error_report STATIC error_report_measure.cpp error_report_output.cpp error_report_scenes.cpp
  error_report_hard_cases.cpp error_report_summary.cpp)
target_link_libraries(ts_error_report PUBLIC ts_debug_outputs ts_runtime ts_reference ts_scene)

# The bench's peer row: plain float C++ tiled deferred shading compiled the way a user would
# (-O3 -march=native); a library so tests/test_bench_peer.cpp checks it against the reference.
add_library(ts_bench_peer STATIC bench_peer.cpp)
target_compile_options(ts_bench_peer PRIVATE -O3 -march=native)
target_link_libraries(ts_bench_peer PUBLIC ts_runtime ts_reference ts_scene)

add_executable(tileshade
  main.cpp
  scene_loading.cpp
  cmd_render.cpp
  render_settings.cpp
  cmd_export_scene.cpp
  cmd_import_scene.cpp
  cmd_compare.cpp
  cmd_report.cpp
  render_debug_options.cpp
  cmd_bench.cpp
  cmd_scan.cpp
  cmd_build.cpp
  cmd_watch.cpp
  watch_server.cpp
  cmd_keygen.cpp
  catalog_loading.cpp
  bench_perm.cpp
  bench_measure.cpp
  bench_sweep.cpp
  bench_recording.cpp
  bench_scenes.cpp
  bench_key_sets.cpp
  bench_baselines.cpp
  bench_fixed_phases.cpp
  bench_feature_cost.cpp
  bench_divider_floor.cpp
  bench_machine_moment.cpp
  bench_scaling.cpp
  cmd_error_report.cpp
  cmd_math_accuracy.cpp
)
# cpp-httplib (libcpp-httplib-dev): the live page of `watch --serve` (cli/watch_server.cpp).
find_library(CPP_HTTPLIB NAMES cpp-httplib REQUIRED)
target_link_libraries(tileshade PRIVATE ${CPP_HTTPLIB})
target_link_libraries(tileshade PRIVATE ts_args ts_api ts_bench_peer ts_error_report ts_scene_import ts_runtime ts_reference ts_scene ts_source_scanner ts_build_tool ts_live_reload ts_svg_chart ts_debug_outputs)
target_compile_definitions(tileshade PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The standalone build tool: the build commands (build_tools/) and the children it answers for
# `watch`, probe-blob (overlay_runtime/blob_probe_child.h) and compile-server. Written where it
# always was, <build>/build_tools/, which scripts and benchmarks name.
add_executable(tileshade-build build_main.cpp)
target_link_libraries(tileshade-build PRIVATE ts_build_tool ts_runtime)
set_target_properties(tileshade-build PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/build_tools)
# Embedded catalog (include/tileshade/embedded_blobs.h): the übershaders of both specular modes plus the
# default scene's keys merged by `build --max-keys 3` (permutations/default_scene_keys.txt), for both ISAs, so the
# default `--mode perm` has specialised kernels without a --permutations directory.
file(STRINGS ${CMAKE_SOURCE_DIR}/permutations/default_scene_keys.txt default_keys ENCODING UTF-8 REGEX "^[A-Za-z]")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/permutations/default_scene_keys.txt)
tileshade_add_permutations(TARGET tileshade NAME tileshade_embedded KEYS uber ${default_keys} ISA ${TILESHADE_KERNEL_ISAS})
# The kernel's 16-lane math compiled into the host (x86-64-v3) for `tileshade math-accuracy`.
set_source_files_properties(cmd_math_accuracy.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)

# nlohmann/json parsed once per target, not once per source (6 sources in each use it).
target_precompile_headers(ts_debug_outputs PRIVATE <nlohmann/json.hpp>)
target_precompile_headers(tileshade PRIVATE <nlohmann/json.hpp>)
