# Install rules: the header-only firmware (fmp::firmware, fmp::firmware_strict) as a CMake
# package (find_package(fmp 0.2)) and a pkg-config file. The host tools are not installed; the
# Python module installs itself (python/CMakeLists.txt, component python).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(FMP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fmp CACHE STRING "Where fmpConfig.cmake goes")

install(DIRECTORY ${PROJECT_SOURCE_DIR}/firmware/include/fmp ${FMP_MODELS_DIR}/fmp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/firmware/generated/fmp/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fmp)
install(FILES ${PROJECT_SOURCE_DIR}/firmware/can/fmp_hopper.dbc DESTINATION ${CMAKE_INSTALL_DATADIR}/fmp)

install(TARGETS fmp_firmware fmp_firmware_strict EXPORT fmpTargets)
install(EXPORT fmpTargets NAMESPACE fmp:: DESTINATION ${FMP_INSTALL_CMAKEDIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fmpConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fmpConfig.cmake INSTALL_DESTINATION ${FMP_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fmpConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/fmpConfig.cmake ${PROJECT_BINARY_DIR}/fmpConfigVersion.cmake
        DESTINATION ${FMP_INSTALL_CMAKEDIR})

configure_file(${PROJECT_SOURCE_DIR}/cmake/fmp.pc.in ${PROJECT_BINARY_DIR}/fmp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/fmp.pc DESTINATION ${CMAKE_INSTALL_DATADIR}/pkgconfig)
