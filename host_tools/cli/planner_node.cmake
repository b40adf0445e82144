if(TARGET fmp::socketcan)
  fmp_add_tool(planner_node SOURCES planner_node.cpp LIBS fmp::socketcan fmp::planner_instances fmp::robot)
endif()
