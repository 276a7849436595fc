# live_reload/ — the hot-reload loop of `tileshade watch` (docs/hot_reload.md): it builds with
# build_tools/ and publishes catalogs to overlay_runtime/, so it is a layer above both.
add_library(ts_live_reload STATIC live_reload.cpp live_reload_keys.cpp shader_watcher.cpp)
target_link_libraries(ts_live_reload PUBLIC ts_build_tool ts_source_scanner ts_runtime)
