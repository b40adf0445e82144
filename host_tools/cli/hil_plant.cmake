if(TARGET fmp::socketcan)  # fmp::hil (host_tools/hil) exists exactly when this does
  fmp_add_tool(hil_plant SOURCES hil_plant.cpp LIBS fmp::hil)
endif()
