if(TARGET fmp::socketcan)  # fmp::hil (host_tools/hil) exists exactly when this does
  fmp_add_tool(candump_decode SOURCES candump_decode.cpp LIBS fmp::hil)
endif()
