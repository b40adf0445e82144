fmp_add_tool(plan SOURCES plan.cpp LIBS fmp::planning fmp::robot)
