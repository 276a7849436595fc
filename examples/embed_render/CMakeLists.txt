# examples/embed_render/CMakeLists.txt — an application embedding tileshade, built against the
# *installed* package: cmake -S examples/embed_render -B B -DCMAKE_PREFIX_PATH=<tileshade prefix>
cmake_minimum_required(VERSION 3.25)
if(NOT CMAKE_CXX_COMPILER)
  set(CMAKE_CXX_COMPILER clang++-19)
endif()
project(tileshade_embed_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(tileshade REQUIRED CONFIG)

add_executable(embed_render main.cpp)
target_compile_options(embed_render PRIVATE -Wall -Wextra -Werror)
target_link_libraries(embed_render PRIVATE tileshade::runtime)
# The übershaders (always) and three kernels frequent in the built-in street scene, compiled at
# build time by the installed tileshade-build and linked into embed_render (Catalog::embedded()).
tileshade_add_permutations(TARGET embed_render NAME embed_render_blobs
  KEYS "MatStandard|LightPoint|DiffuseOnlyLights|Sky"
       "MatStandard|LightPoint|LightSpot|DiffuseOnlyLights|SpecularLights|SpecularAlbedo"
       "MatStandard|LightPoint|LightSpot|DiffuseOnlyLights|SpecularLights|SpecularAlbedo|Sky")
