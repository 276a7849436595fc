# tileshade — permutation build system and overlay runtime for CPU tile-based deferred shading.
cmake_minimum_required(VERSION 3.25)

# Everything, host and kernels, is built by clang-19 so that the übershader linked into the host and
# the permutation blobs come from one compiler (their outputs must match bit for bit).
if(NOT CMAKE_C_COMPILER)
  set(CMAKE_C_COMPILER clang-19)
endif()
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER clang++-19)
endif()

project(tileshade LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Build type Check: the sanitizer trees of scripts/run_tests.sh. -O1 with line tables compiles in
# about two thirds of RelWithDebInfo's time and keeps sanitizer reports readable. Kernels keep
# their own -O3 (TILESHADE_KERNEL_FLAGS), so their bits do not change.
set(CMAKE_C_FLAGS_CHECK "-O1 -g1 -DNDEBUG")
set(CMAKE_CXX_FLAGS_CHECK "-O1 -g1 -DNDEBUG")
set(CMAKE_EXE_LINKER_FLAGS_CHECK "")
set(CMAKE_SHARED_LINKER_FLAGS_CHECK "")

option(TILESHADE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TILESHADE_WERROR "Treat warnings as errors" ON)
option(TILESHADE_FUZZ "Build the libFuzzer harnesses of tests/fuzz (ASan + UBSan + fuzzer coverage everywhere)" OFF)
option(TILESHADE_TSAN "Build with ThreadSanitizer" OFF)

# ==== Dependencies (Debian packages; see scripts/install_deps.sh) =================================
find_package(OpenEXR 3 REQUIRED CONFIG)
find_package(Catch2 REQUIRED CONFIG)
find_package(Threads REQUIRED)
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
find_path(NLOHMANN_JSON_INCLUDE_DIR nlohmann/json.hpp REQUIRED)

# ==== The tables: permutations/features.def and kernel_isas.def, expanded by the C preprocessor ====
# (no list kept in sync by hand and no regex over the tables: the same rows the C++ code expands).
set(TILESHADE_FEATURE_MACROS "")
set(TILESHADE_KERNEL_ISAS "")
macro(tileshade_feature_row macro kind)
  list(APPEND TILESHADE_FEATURE_MACROS ${macro})
  set(TILESHADE_FEATURE_KIND_${macro} ${kind})
endmacro()
macro(tileshade_isa_row name march)
  list(APPEND TILESHADE_KERNEL_ISAS ${name})
  set(TILESHADE_ISA_MARCH_${name} ${march})
endmacro()
set(tileshade_tables_cmake ${CMAKE_BINARY_DIR}/generated/permutations/tables.cmake)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/generated/permutations)
execute_process(COMMAND ${CMAKE_C_COMPILER} -E -P -x c -I${CMAKE_SOURCE_DIR}
                        ${CMAKE_SOURCE_DIR}/permutations/tables_for_cmake.h -o ${tileshade_tables_cmake}
                RESULT_VARIABLE tables_rc ERROR_VARIABLE tables_err)
if(NOT tables_rc EQUAL 0)
  message(FATAL_ERROR "expanding permutations/tables_for_cmake.h failed: ${tables_err}")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/permutations/features.def
             ${CMAKE_SOURCE_DIR}/permutations/kernel_isas.def ${CMAKE_SOURCE_DIR}/permutations/tables_for_cmake.h)
include(${tileshade_tables_cmake})

# ==== Common flags ===============================================================================
add_library(tileshade_flags INTERFACE)
# The project's own flags apply inside this build only ($<BUILD_INTERFACE>): the installed package
# (cmake/TileshadeInstall.cmake) hands its users nothing but the sanitizer runtime it was built with.
target_compile_options(tileshade_flags INTERFACE $<BUILD_INTERFACE:-Wall> $<BUILD_INTERFACE:-Wextra>
                       $<BUILD_INTERFACE:-Wshadow> $<BUILD_INTERFACE:-Wno-missing-field-initializers>)
if(TILESHADE_WERROR)
  target_compile_options(tileshade_flags INTERFACE $<BUILD_INTERFACE:-Werror>)
endif()
# The host runs on x86-64-v3 or better (AVX2 + F16C + FMA); AVX-512 kernels are chosen at run time.
target_compile_options(tileshade_flags INTERFACE $<BUILD_INTERFACE:-march=x86-64-v3>)
target_include_directories(tileshade_flags INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<BUILD_INTERFACE:${GLM_INCLUDE_DIR}>
                           $<BUILD_INTERFACE:${NLOHMANN_JSON_INCLUDE_DIR}>)
target_compile_definitions(tileshade_flags INTERFACE $<BUILD_INTERFACE:GLM_FORCE_CXX17> $<BUILD_INTERFACE:GLM_FORCE_SILENT_WARNINGS>)
# TS_DASSERT (permutations/contracts.h) is checked in the Debug and Check (sanitizer) builds.
target_compile_definitions(tileshade_flags INTERFACE $<BUILD_INTERFACE:$<$<CONFIG:Debug,Check>:TILESHADE_CHECK_CONTRACTS=1>>)
if(TILESHADE_SANITIZE)
  # -fno-sanitize=function: kernels are flat code copied into an overlay mapping at run time, without
  # the type-hash prologue that check reads before the entry (it would read before the mapping).
  target_compile_options(tileshade_flags INTERFACE -fsanitize=address,undefined -fno-sanitize=function
                                                   -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tileshade_flags INTERFACE -fsanitize=address,undefined)
endif()
if(TILESHADE_FUZZ)
  target_compile_options(tileshade_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                   -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(tileshade_flags INTERFACE -fsanitize=address,undefined)
endif()
if(TILESHADE_TSAN)
  target_compile_options(tileshade_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(tileshade_flags INTERFACE -fsanitize=thread)
  # Compiled into every executable (an INTERFACE source): reports inside the uninstrumented LLVM
  # libraries of the in-process compiler are suppressed, tileshade's own code stays checked.
  target_sources(tileshade_flags INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/build_tools/tsan_llvm_suppressions.cpp>)
endif()

# ==== Layers, in dependency order ================================================================
add_subdirectory(master_shader)    # the megashader, its kernel ABI, the host-linked übershaders
add_subdirectory(permutations)     # the feature table and permutation keys (shared by build and runtime)
add_subdirectory(scene)            # formats, built-in scene, image comparison
add_subdirectory(reference)        # double-precision reference shader (the oracle)
add_subdirectory(scene_import)     # OBJ / glTF models to G-buffers (Embree primary visibility)
add_subdirectory(command_line)     # the one option parser of tileshade and tileshade-build
add_subdirectory(overlay_runtime)  # workers, local stores, culling, classification, kernel dispatch
add_subdirectory(api)              # the public C++ API of include/tileshade/ (tileshade::runtime)
add_subdirectory(build_tools)      # host tools of the permutation build (libclang source scanner)
add_subdirectory(api_build)        # the public catalog build from a key list (tileshade::build)
add_subdirectory(live_reload)      # the hot-reload loop of `watch`: builds (build_tools) and publishes (overlay_runtime)
add_subdirectory(cli)              # the executables tileshade and tileshade-build

include(cmake/TileshadeInstall.cmake)  # install rules and the find_package(tileshade) config

enable_testing()
add_subdirectory(tests)
if(TILESHADE_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
