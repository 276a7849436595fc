# build_tools/ — host-side tools of the permutation build.

# ---- ts_source_scanner: libclang scan of the master shader's PERM_* macros (tileshade scan) ----
find_library(LIBCLANG NAMES clang-19 clang PATHS /usr/lib/llvm-19/lib NO_DEFAULT_PATH REQUIRED)
execute_process(COMMAND ${CMAKE_C_COMPILER} -print-resource-dir
                OUTPUT_VARIABLE TS_CLANG_RESOURCE_DIR OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
add_library(ts_source_scanner STATIC source_scanner.cpp)
target_include_directories(ts_source_scanner SYSTEM PRIVATE /usr/lib/llvm-19/include)
target_link_libraries(ts_source_scanner PUBLIC ts_permutations PRIVATE ${LIBCLANG})
if(TS_CLANG_RESOURCE_DIR)
  # libclang must see the compiler's own headers (stdint.h of -ffreestanding) like clang-19 does.
  target_compile_definitions(ts_source_scanner PRIVATE TS_CLANG_RESOURCE_DIR="${TS_CLANG_RESOURCE_DIR}")
endif()

# ---- ts_inprocess_compiler: clang's and lld's libraries as a module (docs/permutation_build.md,
# "Compile paths"), dlopen'ed by build_tools/inprocess_compiler.cpp on the first compile, so that a
# build that compiles nothing, and `tileshade render`, never load LLVM (about 0.1 s per process).
include(GNUInstallDirs)
find_library(TS_LIBCLANG_CPP NAMES clang-cpp libclang-cpp.so.19.1 PATHS /usr/lib/llvm-19/lib NO_DEFAULT_PATH REQUIRED)
find_library(TS_LIBLLVM NAMES LLVM-19 LLVM PATHS /usr/lib/llvm-19/lib NO_DEFAULT_PATH REQUIRED)
find_library(TS_LIBLLD_ELF NAMES lldELF PATHS /usr/lib/llvm-19/lib NO_DEFAULT_PATH REQUIRED)
find_library(TS_LIBLLD_COMMON NAMES lldCommon PATHS /usr/lib/llvm-19/lib NO_DEFAULT_PATH REQUIRED)
add_library(ts_inprocess_compiler MODULE inprocess/inprocess_module.cpp)
target_include_directories(ts_inprocess_compiler SYSTEM PRIVATE /usr/lib/llvm-19/include)
target_link_libraries(ts_inprocess_compiler PRIVATE tileshade_flags ${TS_LIBLLD_ELF} ${TS_LIBLLD_COMMON}
                      ${TS_LIBCLANG_CPP} ${TS_LIBLLVM})
# LLVM is built without RTTI: classes derived from its own need -fno-rtti (and so no vptr check).
target_compile_options(ts_inprocess_compiler PRIVATE -fno-rtti)
if(TILESHADE_SANITIZE OR TILESHADE_FUZZ)
  target_compile_options(ts_inprocess_compiler PRIVATE -fno-sanitize=vptr)
endif()

# ---- ts_build_tool: the permutation build (tileshade build / build-one), docs/permutation_build.md ----
add_library(ts_build_tool STATIC
  blob_cache.cpp
  blob_compiler.cpp
  blob_probe.cpp
  blob_object.cpp
  cache_authentication.cpp
  build_command.cpp
  key_set_merge.cpp
  build_one.cpp
  build_outputs.cpp
  build_record.cpp
  build_report.cpp
  catalog_writer.cpp
  compile_server.cpp
  direct_hash.cpp
  elf_verifier.cpp
  inprocess_compiler.cpp
  key_selection.cpp
  local_build.cpp
  ninja_runner.cpp
  ninja_writer.cpp
  process.cpp
  profile_keys.cpp
  source_fingerprint.cpp
  toolchain.cpp
)
target_link_libraries(ts_build_tool PUBLIC ts_permutations ts_runtime ts_scene ts_args)
target_compile_definitions(ts_build_tool PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                           TS_INPROCESS_MODULE_BUILD_PATH="$<TARGET_FILE:ts_inprocess_compiler>"
                           TS_INPROCESS_MODULE_INSTALL_DIR="../${CMAKE_INSTALL_LIBDIR}/tileshade"
                           TS_LIBCLANG_CPP_PATH="${TS_LIBCLANG_CPP}" TS_LIBLLVM_PATH="${TS_LIBLLVM}")
target_link_libraries(ts_build_tool PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(ts_build_tool ts_inprocess_compiler)

# ---- ts_live_reload: the hot-reload loop of `tileshade watch` (docs/hot_reload.md) ----
add_library(ts_live_reload STATIC live_reload.cpp live_reload_keys.cpp shader_watcher.cpp)
target_link_libraries(ts_live_reload PUBLIC ts_build_tool ts_source_scanner ts_runtime)

# The standalone tool: tileshade itself embeds blobs built by it (tileshade_add_permutations).
add_executable(tileshade-build build_main.cpp)
target_link_libraries(tileshade-build PRIVATE ts_build_tool)

include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/TileshadePermutations.cmake)

# nlohmann/json is parsed once for the library, not once per source (10 of its sources include it;
# about 2 s of parsing each, more instrumented).
target_precompile_headers(ts_build_tool PRIVATE <nlohmann/json.hpp>)
