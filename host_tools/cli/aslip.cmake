fmp_add_tool(aslip SOURCES aslip.cpp LIBS fmp::sim fmp::robot)
