# reference/ — the double-precision scalar reference shader (--mode reference).
add_library(ts_reference STATIC
  reference_shader.cpp
  reference_lights.cpp
  rounding_bound.cpp
)
target_link_libraries(ts_reference PUBLIC ts_scene)
