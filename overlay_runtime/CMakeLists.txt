# overlay_runtime/ — the runtime: frame setup, workers and local stores, culling, classification,
# kernel dispatch.
add_library(ts_runtime STATIC
  blob_probe_child.cpp
  cull_volume.cpp
  frame_recording.cpp
  frame_renderer.cpp
  frame_setup.cpp
  frame_stats.cpp
  light_bounds_batch.cpp
  catalog.cpp
  catalog_directory.cpp
  catalog_embedded.cpp
  executable_memory-posix.cpp
  local_store.cpp
  overlay_cache.cpp
  normal_cone.cpp
  optimisations.cpp
  scene_key_counts.cpp
  stats_json.cpp
  subtile_classifier.cpp
  subtile_scan.cpp
  tile_debug_passes.cpp
  synthetic_subtile.cpp
  tile_light_bins.cpp
  tile_passes.cpp
  tile_worker.cpp
  uber_kernels.cpp
)
# The batch's lanes must round as the scalar lightTouchesRegion does: neither file contracts a
# multiply and an add into one (a future a * b + c in cull_volume.cpp would otherwise fuse there alone).
set_source_files_properties(light_bounds_batch.cpp cull_volume.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(ts_runtime PUBLIC ts_scene ts_permutations ts_uber_kernels ts_args Threads::Threads)
