fmp_add_tool(build_models SOURCES build_models.cpp LIBS fmp::models)
