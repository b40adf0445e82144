fmp_add_tool(predict SOURCES predict.cpp)
