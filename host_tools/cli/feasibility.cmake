fmp_add_tool(feasibility SOURCES feasibility.cpp LIBS fmp::feasibility)
