# tests/ — Catch2 (v2) unit and integration tests, registered with CTest.
include(Catch)

# One Catch2 main for every test executable, compiled once (it alone took 20-35 s per executable),
# and catch.hpp as a precompiled header for every test source (3-4 s of parsing per file). The
# header is INTERFACE: main.cpp itself must see CATCH_CONFIG_MAIN before catch.hpp.
add_library(ts_test_main STATIC main.cpp)
target_link_libraries(ts_test_main PUBLIC Catch2::Catch2)
target_precompile_headers(ts_test_main INTERFACE <catch2/catch.hpp>)

add_library(ts_test_support STATIC
  support/synthetic_scene.cpp
  support/test_paths.cpp
)
target_link_libraries(ts_test_support PUBLIC ts_scene ts_test_main)
target_compile_definitions(ts_test_support PUBLIC
  TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TILESHADE_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Format and robustness tests: small, fast, and also run under ASan+UBSan in CI.
add_executable(format_tests
  test_atomic_file.cpp
  test_atomic_file_safety.cpp
  test_gbuffer_exr.cpp
  test_exr_limits.cpp
  test_fuzz_regressions.cpp
  test_lights_json.cpp
  test_lights_json_limits.cpp
  test_hdr_image.cpp
  test_third_party_exr.cpp
  test_image_compare.cpp
  test_flip.cpp
)
target_link_libraries(format_tests PRIVATE ts_test_support)
catch_discover_tests(format_tests TEST_PREFIX "format: " PROPERTIES TIMEOUT 120 SKIP_REGULAR_EXPRESSION "SKIPPED: ")

add_executable(unit_tests
  test_camera.cpp
  test_default_scene.cpp
  test_reference_lambert.cpp
  test_reference_specular.cpp
  test_reference_lights.cpp
  test_reference_masks.cpp
  test_reference_symmetry.cpp
)
target_link_libraries(unit_tests PRIVATE ts_test_support ts_reference)
catch_discover_tests(unit_tests PROPERTIES TIMEOUT 300)

# Conservative light-culling geometry (overlay_runtime/cull_volume.h): brute-force conservativeness.
add_executable(cull_tests
  test_cull_volume.cpp
  test_cull_cones.cpp
  test_light_bounds_batch.cpp
  test_subtile_scan.cpp
)
target_link_libraries(cull_tests PRIVATE ts_test_support ts_runtime)
catch_discover_tests(cull_tests TEST_PREFIX "cull: " PROPERTIES TIMEOUT 120)

# The kernel: its math, its exactness against the übershader, its accuracy against the reference.
add_executable(kernel_tests
  test_kernel_counters.cpp
  test_kernel_math.cpp
  test_simd_paths.cpp
)
target_link_libraries(kernel_tests PRIVATE ts_test_support ts_runtime ts_reference)
# -ffp-contract=off: the kernel math the tests call is compiled as the kernels compile it.
target_compile_options(kernel_tests PRIVATE -Wno-psabi -ffp-contract=off)
# simd.h's paths are chosen by the preprocessor: one probe object per kernel ISA, compiled as the
# kernels are (their flags and -march), for test_simd_paths.cpp.
foreach(isa IN LISTS TILESHADE_KERNEL_ISAS)
  add_library(ts_simd_probe_${isa} OBJECT support/simd_probe.c)
  target_compile_options(ts_simd_probe_${isa} PRIVATE ${TILESHADE_KERNEL_FLAGS} -march=${TILESHADE_ISA_MARCH_${isa}})
  target_compile_definitions(ts_simd_probe_${isa} PRIVATE TS_PROBE_ISA=${isa})
  target_include_directories(ts_simd_probe_${isa} PRIVATE ${CMAKE_SOURCE_DIR})
  target_sources(kernel_tests PRIVATE $<TARGET_OBJECTS:ts_simd_probe_${isa}>)
endforeach()
catch_discover_tests(kernel_tests TEST_PREFIX "kernel: " PROPERTIES TIMEOUT 300)

# The bench's baseline rows (static übershader, float C++ peer) render the right image.
add_executable(bench_tests
  test_bench_baselines.cpp
  test_light_loop_subtile.cpp
)
target_link_libraries(bench_tests PRIVATE ts_test_support ts_runtime ts_reference ts_bench_peer)
catch_discover_tests(bench_tests TEST_PREFIX "bench: " PROPERTIES TIMEOUT 120)

# The tile pipeline end to end: accuracy against the reference, exactness across options, hard cases.
add_executable(pipeline_tests
  test_uber_accuracy.cpp
  test_uber_exactness.cpp
  test_hard_cases.cpp
  test_hard_cases_lights.cpp
  test_clip_plane_scale.cpp
  test_extension_tables.cpp
  test_light_bins.cpp
  test_frame_setup_reuse.cpp
  test_tile_phase_switches.cpp
  embedded_key_set.cpp
)
# Every uber render of these tests is repeated in perm mode (pipeline_helpers.h renderUber).
target_link_libraries(pipeline_tests PRIVATE ts_test_support ts_runtime ts_reference ts_build_tool)
target_compile_options(pipeline_tests PRIVATE -Wno-psabi)
catch_discover_tests(pipeline_tests TEST_PREFIX "pipeline: " PROPERTIES TIMEOUT 300)

# The overlay runtime: blob validation, W^X code memory, the per-worker code cache.
add_executable(overlay_tests
  test_blob_format.cpp
  test_executable_memory.cpp
  test_overlay_cache.cpp
  test_overlay_stats.cpp
  test_key_parsing.cpp
  test_key_rules.cpp
  test_superset_rule.cpp
  test_contracts.cpp
  test_content_hash.cpp
  test_local_store_plan.cpp
)
target_link_libraries(overlay_tests PRIVATE ts_test_support ts_runtime)
catch_discover_tests(overlay_tests TEST_PREFIX "overlay: " PROPERTIES TIMEOUT 120)

# --mode perm against the übershader: parity, per-key equivalence, corrupted catalogs. Builds small
# catalogs through the content cache in the build tree (fast after the first run).
add_executable(perm_tests
  test_perm_parity.cpp
  test_perm_corrupt.cpp
  test_perm_keys.cpp
  test_catalog_generations.cpp
  test_catalog_trust.cpp
  embedded_key_set.cpp
)
target_link_libraries(perm_tests PRIVATE ts_test_support ts_runtime ts_reference ts_build_tool)
target_compile_options(perm_tests PRIVATE -Wno-psabi)
catch_discover_tests(perm_tests TEST_PREFIX "perm: " PROPERTIES TIMEOUT 600)

# Speed against error (cli/error_report.h): its figures against separate computations, the Pareto
# front, the files; and the accuracy sweep of uber against the reference (seeds, sizes, lines).
add_executable(pareto_tests
  test_error_report.cpp
  test_report_settings.cpp
  test_accuracy_sweep.cpp
)
target_link_libraries(pareto_tests PRIVATE ts_test_support ts_error_report)
catch_discover_tests(pareto_tests TEST_PREFIX "pareto: " PROPERTIES TIMEOUT 300)

# The one option parser of tileshade and tileshade-build (command_line/arguments.h).
add_executable(args_tests
  test_arguments.cpp
)
target_link_libraries(args_tests PRIVATE ts_args ts_test_main)
catch_discover_tests(args_tests TEST_PREFIX "args: " PROPERTIES TIMEOUT 60)
add_test(NAME "args: tileshade and tileshade-build agree on --out --help, ranges and help layout"
         COMMAND ${CMAKE_SOURCE_DIR}/tests/parser_agreement_test.sh $<TARGET_FILE:tileshade> $<TARGET_FILE:tileshade-build>)
set_tests_properties("args: tileshade and tileshade-build agree on --out --help, ranges and help layout" PROPERTIES TIMEOUT 60)

# End-to-end checks of the tileshade command line (exit codes, no partial output).
add_test(NAME "cli: commands answer --help and reject bad input"
         COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_tests.sh $<TARGET_FILE:tileshade> ${CMAKE_SOURCE_DIR}
                 $<IF:$<OR:$<BOOL:${TILESHADE_SANITIZE}>,$<BOOL:${TILESHADE_TSAN}>>,1,0>)
set_tests_properties("cli: commands answer --help and reject bad input" PROPERTIES TIMEOUT 300)

# The layer order of README "Layout": no include of a layer above (tests/test_layering.cpp).
add_executable(layering_tests
  test_layering.cpp
)
target_link_libraries(layering_tests PRIVATE ts_test_support)
catch_discover_tests(layering_tests TEST_PREFIX "layers: " PROPERTIES TIMEOUT 60)

# The public API (include/tileshade/, api/).
add_executable(api_tests
  test_api.cpp
  test_api_approximations.cpp
  test_api_modes.cpp
)
target_link_libraries(api_tests PRIVATE ts_api ts_test_main)
# Catalog::embedded() of the option tests: the tileshade executable's keys (grouping and the resident
# slack change overlay traffic only with several permutations; the content cache holds them already).
file(STRINGS ${CMAKE_SOURCE_DIR}/permutations/default_scene_keys.txt api_test_keys ENCODING UTF-8 REGEX "^[A-Za-z]")
tileshade_add_permutations(TARGET api_tests NAME api_tests_embedded ISA ${TILESHADE_KERNEL_ISAS} KEYS uber ${api_test_keys})
catch_discover_tests(api_tests TEST_PREFIX "api: " PROPERTIES TIMEOUT 120)
# tileshade::build: buildCatalog() from a key list (compiles through the tree's content cache).
add_executable(api_build_tests
  test_catalog_build.cpp
)
target_link_libraries(api_build_tests PRIVATE ts_api_build ts_test_support)
# The content cache the embedded blobs are built through (the sanitizer trees share the Release tree's).
target_compile_definitions(api_build_tests PRIVATE TILESHADE_BLOB_CACHE="${TILESHADE_BLOB_CACHE}")
catch_discover_tests(api_build_tests TEST_PREFIX "api: " PROPERTIES TIMEOUT 300)

# The public API as another project sees it: install, find_package(tileshade), examples/embed_render.
add_test(NAME "embed: the example built against the installed package writes the bytes tileshade render writes"
         COMMAND ${CMAKE_SOURCE_DIR}/tests/embed_install_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
                 $<TARGET_FILE:tileshade> ${TILESHADE_BLOB_CACHE})
set_tests_properties("embed: the example built against the installed package writes the bytes tileshade render writes"
                     PROPERTIES TIMEOUT 300)

# `tileshade scan`: the libclang scan of the master shader's PERM_* macros (build_tools/source_scanner.h).
add_executable(scan_tests
  test_source_scanner.cpp
)
target_link_libraries(scan_tests PRIVATE ts_test_support ts_source_scanner)
catch_discover_tests(scan_tests TEST_PREFIX "scan: " PROPERTIES TIMEOUT 120)

# The permutation build (build_tools/): verified blobs, the content cache, ninja, distcc, embedding.
add_executable(build_tests
  test_blob_build.cpp
  test_blob_build_cli.cpp
  test_blob_distcc.cpp
  test_blob_probe.cpp
  test_ninja_injection.cpp
  test_cache_trust.cpp
  test_trust_cli.cpp
  test_source_fingerprint.cpp
  test_inprocess_build.cpp
  test_compile_server.cpp
  test_canonical_code.cpp
  test_key_set_merge.cpp
  test_keys_file.cpp
  test_max_keys_cli.cpp
)
target_link_libraries(build_tests PRIVATE ts_build_tool ts_test_support)
target_compile_definitions(build_tests PRIVATE TILESHADE_BUILD_TOOL="$<TARGET_FILE:tileshade-build>"
                                               TILESHADE_CLI="$<TARGET_FILE:tileshade>")
add_dependencies(build_tests tileshade-build tileshade)
tileshade_add_permutations(TARGET build_tests NAME build_tests_embedded KEYS uber ISA ${TILESHADE_KERNEL_ISAS})
catch_discover_tests(build_tests TEST_PREFIX "build: " PROPERTIES TIMEOUT 600)

# The SVG charts of the HTML report and `tileshade bench --plot` (cli/svg_chart.h).
add_executable(plot_tests
  test_svg_chart.cpp
)
target_link_libraries(plot_tests PRIVATE ts_test_support ts_svg_chart)
catch_discover_tests(plot_tests TEST_PREFIX "plot: " PROPERTIES TIMEOUT 60)

# The frame recorder and render's debug outputs (EXR layers, trace, culling validation).
add_executable(viz_tests
  test_frame_recording.cpp
  test_recorded_phases.cpp
  embedded_key_set.cpp
)
target_link_libraries(viz_tests PRIVATE ts_test_support ts_runtime ts_reference ts_build_tool ts_debug_outputs)
target_compile_options(viz_tests PRIVATE -Wno-psabi)
catch_discover_tests(viz_tests TEST_PREFIX "viz: " PROPERTIES TIMEOUT 300)

# The HTML report in real headless Chromium (skipped, with a message, when /usr/bin/chromium is absent).
find_package(PNG REQUIRED)
add_executable(report_browser_tests
  test_report_browser.cpp
)
target_link_libraries(report_browser_tests PRIVATE ts_test_support PNG::PNG)
target_compile_definitions(report_browser_tests PRIVATE TILESHADE_EXECUTABLE="$<TARGET_FILE:tileshade>")
add_dependencies(report_browser_tests tileshade)
catch_discover_tests(report_browser_tests TEST_PREFIX "viz: " PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "SKIPPED: /usr/bin/chromium is absent")
# Real scenes (scene_import/): tiny OBJ/glTF files with analytic G-buffers, bad input, and the
# imported third-party scenes of ../shared/data through perm, uber and the reference.
add_executable(import_tests
  test_scene_import_models.cpp
  test_scene_import_parity.cpp
  test_scene_import_gltf.cpp
  embedded_key_set.cpp
)
find_package(TinyGLTF REQUIRED CONFIG)
target_link_libraries(import_tests PRIVATE ts_scene_import ts_test_support ts_runtime ts_reference ts_build_tool TinyGLTF::TinyGLTF)
target_compile_options(import_tests PRIVATE -Wno-psabi)
catch_discover_tests(import_tests TEST_PREFIX "import: " PROPERTIES TIMEOUT 600)
add_test(NAME "import: import-scene command line: exit codes, messages, no partial output, views"
         COMMAND ${CMAKE_SOURCE_DIR}/tests/cli_import_tests.sh $<TARGET_FILE:tileshade>)
set_tests_properties("import: import-scene command line: exit codes, messages, no partial output, views"
                     PROPERTIES TIMEOUT 120)

# `tileshade watch` end to end (real inotify, compiles, probe children, signals). The sanitizer
# tree of scripts/run_tests.sh leaves them out (TILESHADE_WATCH_TESTS=OFF): instrumented, they
# spend their time in timeouts.
option(TILESHADE_WATCH_TESTS "Build the watch tests" ON)
if(TILESHADE_WATCH_TESTS)
add_executable(watch_tests
  test_watch.cpp
  test_watch_live.cpp
)
target_link_libraries(watch_tests PRIVATE ts_build_tool ts_test_support ${CPP_HTTPLIB})
target_compile_definitions(watch_tests PRIVATE TILESHADE_BUILD_TOOL="$<TARGET_FILE:tileshade-build>"
                                               TILESHADE_EXE="$<TARGET_FILE:tileshade>")
add_dependencies(watch_tests tileshade tileshade-build)
catch_discover_tests(watch_tests TEST_PREFIX "watch: " PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
