# master_shader/ — the megashader and its kernel ABI. The übershaders (every presence feature on)
# are compiled here per ISA and specular mode and linked into the host, with exactly the flags the
# permutation build uses (master_shader/kernel_flags.h is generated from the same list).

# The feature macros, read from the one table (no list kept in sync by hand).
file(STRINGS ${CMAKE_SOURCE_DIR}/permutations/features.def feature_rows REGEX "^PERM_FEATURE\\(")
set(TILESHADE_FEATURE_MACROS "")
foreach(row IN LISTS feature_rows)
  string(REGEX REPLACE "^PERM_FEATURE\\( *([A-Za-z0-9_]+), *([0-9]+), *([A-Z0-9_]+), *([A-Z]+),.*" "\\3;\\4" parts "${row}")
  list(GET parts 0 macro)
  list(GET parts 1 kind)
  list(APPEND TILESHADE_FEATURE_MACROS ${macro})
  set(TILESHADE_FEATURE_KIND_${macro} ${kind})
endforeach()

# Flags of every kernel compile (host-linked übershader and blobs alike).
set(TILESHADE_KERNEL_FLAGS
  -std=c11 -O3 -fPIC -ffreestanding -nostdlib -fno-builtin -fno-asynchronous-unwind-tables
  -fno-stack-protector -fno-exceptions -ffp-contract=off -fno-math-errno -fvisibility=hidden
  -mprefer-vector-width=512 -Wall -Wextra -Wundef -Wno-psabi -Werror)
set(TILESHADE_KERNEL_ISAS avx2 avx512)
set(TILESHADE_ISA_MARCH_avx2 x86-64-v3)
set(TILESHADE_ISA_MARCH_avx512 x86-64-v4)
set(TILESHADE_KERNEL_FLAGS ${TILESHADE_KERNEL_FLAGS} PARENT_SCOPE)

string(REPLACE ";" "\", \"" kernel_flags_c "${TILESHADE_KERNEL_FLAGS}")
set(TILESHADE_KERNEL_FLAGS_C "\"${kernel_flags_c}\"")
configure_file(kernel_flags.h.in ${CMAKE_BINARY_DIR}/generated/master_shader/kernel_flags.h @ONLY)

add_library(ts_kernel_abi INTERFACE)
target_include_directories(ts_kernel_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                   $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)

# Host-linked übershaders: one object per (ISA, specular mode), entry ts_uber_<mode>_<isa>.
add_library(ts_uber_kernels STATIC uber_kernels_archive.c)
foreach(isa IN LISTS TILESHADE_KERNEL_ISAS)
  foreach(mode exact sg)
    set(target ts_uber_${mode}_${isa})
    add_library(${target} OBJECT master_shader.c)
    set(defs "")
    foreach(macro IN LISTS TILESHADE_FEATURE_MACROS)
      if(TILESHADE_FEATURE_KIND_${macro} STREQUAL "PRESENCE")
        list(APPEND defs ${macro}=1)
      elseif(macro STREQUAL "PERM_SPEC_SG" AND mode STREQUAL "sg")
        list(APPEND defs ${macro}=1)
      else()
        list(APPEND defs ${macro}=0)
      endif()
    endforeach()
    list(APPEND defs TS_KERNEL_ENTRY=ts_uber_${mode}_${isa})
    target_compile_definitions(${target} PRIVATE ${defs})
    target_compile_options(${target} PRIVATE ${TILESHADE_KERNEL_FLAGS} -march=${TILESHADE_ISA_MARCH_${isa}})
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
    target_sources(ts_uber_kernels PRIVATE $<TARGET_OBJECTS:${target}>)
  endforeach()
endforeach()
target_link_libraries(ts_uber_kernels PUBLIC ts_kernel_abi)
