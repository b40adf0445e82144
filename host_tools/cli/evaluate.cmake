fmp_add_tool(evaluate SOURCES evaluate.cpp LIBS fmp::eval)
