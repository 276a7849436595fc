# permutations/ — the bridge shared by the build tool and the runtime: the feature table and keys.
add_library(ts_permutations STATIC
  blob_format.cpp
  content_hash.cpp
  kernel_isa.cpp
  permutation_key.cpp
)
target_link_libraries(ts_permutations PUBLIC tileshade_flags ts_kernel_abi)
