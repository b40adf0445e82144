# The firmware: header-only, templated on Scalar and sizes; depends on Eigen only.
include(GNUInstallDirs)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/fmp/version.hpp @ONLY)

add_library(fmp_firmware INTERFACE)
add_library(fmp::firmware ALIAS fmp_firmware)
set_target_properties(fmp_firmware PROPERTIES EXPORT_NAME firmware)
target_include_directories(fmp_firmware INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${FMP_MODELS_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fmp_firmware INTERFACE Eigen3::Eigen)
target_compile_definitions(fmp_firmware INTERFACE EIGEN_MPL2_ONLY)
target_compile_features(fmp_firmware INTERFACE cxx_std_17)

# What firmware tests and embedded images link: EIGEN_NO_MALLOC reports any dynamic allocation
# inside Eigen through eigen_assert, which NDEBUG removes; tests/planner/test_eigen_checks.cpp
# defines eigen_assert so the check runs in every build type. (Host tools that also use dynamic
# Eigen, e.g. training, link fmp::firmware instead.)
add_library(fmp_firmware_strict INTERFACE)
add_library(fmp::firmware_strict ALIAS fmp_firmware_strict)
set_target_properties(fmp_firmware_strict PROPERTIES EXPORT_NAME firmware_strict)
target_link_libraries(fmp_firmware_strict INTERFACE fmp_firmware)
target_compile_definitions(fmp_firmware_strict INTERFACE EIGEN_NO_MALLOC)

# Compiled planners for the project's own host tools and tests (not installed, not bare metal,
# not built for a project that only consumes the firmware).
if(NOT CMAKE_SYSTEM_NAME STREQUAL "Generic" AND (FMP_BUILD_TESTS OR FMP_BUILD_HOST_TOOLS))
  add_subdirectory(instances)
endif()

# Platform code (Linux SocketCAN transport, Cortex-M startup) lives in platform/.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/platform/CMakeLists.txt)
  add_subdirectory(platform)
endif()
