# permutations/ — the bridge shared by the build tool and the runtime: the feature table and keys.
add_library(ts_permutations STATIC
  blob_format.cpp
  catalog_crypto.cpp
  catalog_index.cpp
  content_hash.cpp
  kernel_isa.cpp
  local_store_plan.cpp
  permutation_key.cpp
  superset_rule.cpp
  trusted_files.cpp
)
find_library(SODIUM_LIBRARY sodium REQUIRED)
find_path(SODIUM_INCLUDE_DIR sodium.h REQUIRED)
target_include_directories(ts_permutations PRIVATE ${SODIUM_INCLUDE_DIR})
target_link_libraries(ts_permutations PUBLIC tileshade_flags ts_kernel_abi ts_args ${SODIUM_LIBRARY})
