fmp_add_tool(qp_solve SOURCES qp_solve.cpp LIBS fmp::qp_io fmp::firmware)
