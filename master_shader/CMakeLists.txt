# master_shader/ — the megashader and its kernel ABI. The übershaders (every presence feature on)
# are compiled here per ISA and specular mode and linked into the host, with exactly the flags the
# permutation build uses (master_shader/kernel_flags.h is generated from the same list).

# TILESHADE_FEATURE_MACROS / _KIND_<macro>, TILESHADE_KERNEL_ISAS / _ISA_MARCH_<isa>: from the tables
# (features.def, kernel_isas.def), expanded in the top-level CMakeLists.txt.

# Flags of every kernel compile (host-linked übershader and blobs alike).
set(TILESHADE_KERNEL_FLAGS
  -std=c11 -O3 -fPIC -ffreestanding -nostdlib -fno-builtin -fno-asynchronous-unwind-tables
  -fno-stack-protector -fno-exceptions -ffp-contract=off -fno-math-errno -fvisibility=hidden -falign-functions=64
  -mprefer-vector-width=512 -Wall -Wextra -Wundef -Wno-psabi -Werror)
set(TILESHADE_KERNEL_FLAGS ${TILESHADE_KERNEL_FLAGS} PARENT_SCOPE)

string(REPLACE ";" "\", \"" kernel_flags_c "${TILESHADE_KERNEL_FLAGS}")
set(TILESHADE_KERNEL_FLAGS_C "\"${kernel_flags_c}\"")
configure_file(kernel_flags.h.in ${CMAKE_BINARY_DIR}/generated/master_shader/kernel_flags.h @ONLY)

add_library(ts_kernel_abi INTERFACE)
target_include_directories(ts_kernel_abi INTERFACE $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                   $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)

# Host-linked übershaders: one object per (ISA, specular mode), entry ts_uber_<mode>_<isa>; mode
# `static` is the bench's static übershader (exact specular, TS_STATIC_UBER: no runtime
# specialisation), never a permutation; and the accuracy-tier variants of the exact one
# (kernel_math.h: TS_MATH_*; measured by `tileshade error-report`, übershader only: blobs and the
# shipping entries keep kernel_math.h's defaults), entry ts_uber_exact_<variant>_<isa>. The variant
# list is overlay_runtime/uber_kernels.cpp's.
set(TILESHADE_MATH_VARIANTS "rsqrt3:TS_MATH_RSQRT_STEPS=3" "rsqrt2:TS_MATH_RSQRT_STEPS=2" "rsqrt1:TS_MATH_RSQRT_STEPS=1"
                            "fastexplog:TS_MATH_FAST_EXP_LOG=1" "prevexplog:TS_MATH_PREV_EXP_LOG=1")
add_library(ts_uber_kernels STATIC uber_kernels_archive.c)
foreach(isa IN LISTS TILESHADE_KERNEL_ISAS)
  set(variants "exact:" "sg:" "static:")
  foreach(v IN LISTS TILESHADE_MATH_VARIANTS)
    list(APPEND variants "exact_${v}")
  endforeach()
  foreach(variant IN LISTS variants)
    string(REPLACE ":" ";" parts "${variant}")
    list(GET parts 0 name)
    list(LENGTH parts nparts)
    set(math_def "")
    if(nparts GREATER 1)
      list(GET parts 1 math_def)
    endif()
    set(target ts_uber_${name}_${isa})
    add_library(${target} OBJECT master_shader.c)
    set(defs ${math_def})
    foreach(macro IN LISTS TILESHADE_FEATURE_MACROS)
      if(TILESHADE_FEATURE_KIND_${macro} STREQUAL "PRESENCE")
        list(APPEND defs ${macro}=1)
      elseif(macro STREQUAL "PERM_SPEC_SG" AND name STREQUAL "sg")
        list(APPEND defs ${macro}=1)
      else()
        list(APPEND defs ${macro}=0)
      endif()
    endforeach()
    if(name STREQUAL "static")
      list(APPEND defs TS_STATIC_UBER=1)
    endif()
    list(APPEND defs TS_KERNEL_ENTRY=ts_uber_${name}_${isa})
    target_compile_definitions(${target} PRIVATE ${defs})
    target_compile_options(${target} PRIVATE ${TILESHADE_KERNEL_FLAGS} -march=${TILESHADE_ISA_MARCH_${isa}})
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR})
    target_sources(ts_uber_kernels PRIVATE $<TARGET_OBJECTS:${target}>)
  endforeach()
endforeach()
target_link_libraries(ts_uber_kernels PUBLIC ts_kernel_abi)
