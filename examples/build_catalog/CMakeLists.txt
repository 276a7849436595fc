# examples/build_catalog/CMakeLists.txt — an application that builds its permutation catalog at run
# time (tileshade::build), built against the *installed* package:
#   cmake -S examples/build_catalog -B B -DCMAKE_PREFIX_PATH=<tileshade prefix>
cmake_minimum_required(VERSION 3.25)
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER clang++-19)
endif()
project(tileshade_build_catalog_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tileshade REQUIRED CONFIG)

add_executable(build_catalog main.cpp)
target_compile_options(build_catalog PRIVATE -Wall -Wextra -Werror)
target_link_libraries(build_catalog PRIVATE tileshade::runtime tileshade::build)
# The installed master shader: the blobs are compiled from the source the installed übershaders were.
target_compile_definitions(build_catalog PRIVATE TILESHADE_SHADER_ROOT="${tileshade_SHADER_ROOT}")
