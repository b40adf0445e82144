# Platform code: what a given target needs around the header-only firmware.
#   fmp::socketcan  Linux SocketCAN transport for fmp::can::Frame (Linux only)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(fmp_socketcan STATIC linux/socketcan.cpp)
  add_library(fmp::socketcan ALIAS fmp_socketcan)
  target_include_directories(fmp_socketcan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/linux/include)
  target_link_libraries(fmp_socketcan PUBLIC fmp_firmware)
  fmp_warnings(fmp_socketcan)
endif()

# Bare-metal Cortex-M7 (mps2-an500): startup, linker script, no-heap check, self-test image.
if(CMAKE_SYSTEM_NAME STREQUAL "Generic" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cortex_m/CMakeLists.txt)
  add_subdirectory(cortex_m)
endif()
