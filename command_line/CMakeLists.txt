# command_line/ — the one option parser of both executables: tileshade (cli/) and tileshade-build
# (cli/build_main.cpp). Below every layer that has a command; depends on nothing of the project.
add_library(ts_args STATIC arguments.cpp closest_name.cpp)
target_link_libraries(ts_args PUBLIC tileshade_flags)
