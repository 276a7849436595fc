# build_tools/cmake/TileshadePermutations.cmake — tileshade_add_permutations(): builds permutation
# blobs of the master shader at build time (with tileshade-build) and links them into a target.
#
#   tileshade_add_permutations(TARGET <tgt> [KEYS <key>...] [ISA <isa>...] [NAME <catalog name>])
#
# KEYS are written like `tileshade build --keys` lines: feature names joined by '|'
# ("MatStandard|LightPoint"), numbers, ids (k0241), or `uber` / `uber-exact` / `uber-sg`; the
# übershader keys of both specular modes are always included, so no KEYS = the übershaders. ISA
# defaults to avx2 avx512. The blobs are rebuilt when the master shader, the feature table, the
# key list or tileshade-build changes (through the content cache shared by every call). The
# target gets a generated source defining tileshade::embeddedBlobs()
# (include/tileshade/embedded_blobs.h) and links the archive of the blobs' .o files.
#
# Inside this project the tool is the tileshade-build target and the shader the source tree's; an
# installed package's config (cmake/tileshadeConfig.cmake.in) points both at the installed ones.
get_property(_tileshade_tool_set GLOBAL PROPERTY TILESHADE_BUILD_TOOL SET)
if(NOT _tileshade_tool_set)
  set_property(GLOBAL PROPERTY TILESHADE_BUILD_TOOL tileshade-build)
  get_filename_component(_tileshade_root "${CMAKE_CURRENT_LIST_DIR}/../.." ABSOLUTE)
  set_property(GLOBAL PROPERTY TILESHADE_SHADER_ROOT "${_tileshade_root}")
endif()

function(tileshade_add_permutations)
  cmake_parse_arguments(TSP "" "TARGET;NAME" "KEYS;ISA" ${ARGN})
  if(NOT TSP_TARGET OR NOT TARGET ${TSP_TARGET})
    message(FATAL_ERROR "tileshade_add_permutations: TARGET <existing target> is required")
  endif()
  if(TSP_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "tileshade_add_permutations: unexpected arguments ${TSP_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT TSP_NAME)
    set(TSP_NAME ${TSP_TARGET})
  endif()
  if(NOT TSP_ISA)
    set(TSP_ISA avx2 avx512)
  endif()
  set(root ${CMAKE_BINARY_DIR}/embedded_blobs)
  # The content cache of the blob compiles. Build trees of one checkout can share one (CI points the
  # sanitizer trees at the Release tree's: the kernels are compiled the same in every tree).
  set(TILESHADE_BLOB_CACHE "${root}/.cache" CACHE PATH "content cache of the embedded permutation blobs")
  set(out ${root}/${TSP_NAME})
  set(keys_file ${root}/${TSP_NAME}.keys)
  string(REPLACE ";" "\n" keys_text "${TSP_KEYS}")
  file(CONFIGURE OUTPUT ${keys_file} CONTENT "# keys of tileshade_add_permutations(${TSP_NAME})\n${keys_text}\n" @ONLY)
  string(REPLACE ";" "," isa_list "${TSP_ISA}")
  get_property(tool GLOBAL PROPERTY TILESHADE_BUILD_TOOL)
  get_property(shader_root GLOBAL PROPERTY TILESHADE_SHADER_ROOT)
  get_target_property(tool_imported ${tool} IMPORTED)
  set(tool_dependency ${tool})
  if(tool_imported)
    set(tool_dependency $<TARGET_FILE:${tool}>)  # an installed tool: depend on its file
  endif()
  file(GLOB shader_inputs CONFIGURE_DEPENDS
       ${shader_root}/master_shader/*.c ${shader_root}/master_shader/*.h ${shader_root}/master_shader/*.inc
       ${shader_root}/master_shader/*.def)
  if(EXISTS ${shader_root}/permutations/features.def)  # the source tree (its tool is built from it)
    list(APPEND shader_inputs ${shader_root}/permutations/features.def)
  endif()
  set(cpp ${out}/embedded_catalog.cpp)
  set(archive ${out}/libts_blobs_${TSP_NAME}.a)
  add_custom_command(
    OUTPUT ${cpp} ${archive}
    COMMAND ${tool} build --keys ${keys_file} --isa ${isa_list} --out ${out}
            --source ${shader_root}/master_shader/master_shader.c --include ${shader_root}
            --cache ${TILESHADE_BLOB_CACHE} --name ${TSP_NAME} -j 2 --embed-cpp ${cpp} --archive ${archive}
    DEPENDS ${tool_dependency} ${shader_inputs} ${keys_file}
    COMMENT "Building permutation blobs '${TSP_NAME}' (${isa_list})"
    VERBATIM)
  target_sources(${TSP_TARGET} PRIVATE ${cpp})
  target_link_libraries(${TSP_TARGET} PRIVATE ${archive})
endfunction()
