# cmake/TileshadeInstall.cmake — `cmake --install` rules and the package config, so that another
# project's find_package(tileshade) gives tileshade::runtime (the public API of include/tileshade/,
# with the runtime layers it stands on), tileshade::build (buildCatalog() of catalog_build.h, with
# the build layers), tileshade::tileshade-build and tileshade_add_permutations().
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(TILESHADE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tileshade)
# The static layers under the API, in link order; tileshade_flags and ts_kernel_abi carry nothing
# outside this build but a sanitized build's link options.
install(TARGETS ts_api ts_runtime ts_reference ts_scene ts_permutations ts_uber_kernels ts_kernel_abi tileshade_flags
                ts_api_build ts_build_tool ts_args tileshade-build
        EXPORT tileshadeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The in-process compiler module tileshade-build loads from <bin>/../<libdir>/tileshade/.
install(TARGETS ts_inprocess_compiler LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/tileshade)
install(EXPORT tileshadeTargets NAMESPACE tileshade:: DESTINATION ${TILESHADE_CMAKE_DIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/tileshade DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# tileshade-build compiles the master shader of the installed tree (--source/--include), so that
# the blobs a user embeds match the übershaders linked into the installed library.
install(DIRECTORY ${CMAKE_SOURCE_DIR}/master_shader DESTINATION ${CMAKE_INSTALL_DATADIR}/tileshade
        FILES_MATCHING PATTERN "*.c" PATTERN "*.h" PATTERN "*.inc" PATTERN "*.def")
install(FILES ${CMAKE_SOURCE_DIR}/build_tools/cmake/TileshadePermutations.cmake DESTINATION ${TILESHADE_CMAKE_DIR})

configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/tileshadeConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/tileshadeConfig.cmake
                              INSTALL_DESTINATION ${TILESHADE_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/tileshadeConfigVersion.cmake VERSION 0.1.0
                                 COMPATIBILITY ExactVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/tileshadeConfig.cmake ${CMAKE_BINARY_DIR}/cmake/tileshadeConfigVersion.cmake
        DESTINATION ${TILESHADE_CMAKE_DIR})
