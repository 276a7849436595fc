# api_build/ — tileshade::api::buildCatalog() (include/tileshade/catalog_build.h): a catalog built at
# run time from a key list by the permutation build's own steps. A component of its own
# (tileshade::build) so that an application which only renders links no build code.
add_library(ts_api_build STATIC catalog_build.cpp)
target_link_libraries(ts_api_build PUBLIC ts_api PRIVATE ts_build_tool)
target_compile_definitions(ts_api_build PRIVATE TILESHADE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_include_directories(ts_api_build INTERFACE $<INSTALL_INTERFACE:include>)
set_target_properties(ts_api_build PROPERTIES EXPORT_NAME build)
add_library(tileshade::build ALIAS ts_api_build)
