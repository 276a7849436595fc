# command_line/ — the one option parser of both executables: tileshade (cli/) and tileshade-build
# (build_tools/). Below every layer that has a main; depends on nothing of the project.
add_library(ts_args STATIC arguments.cpp)
target_link_libraries(ts_args PUBLIC tileshade_flags)
