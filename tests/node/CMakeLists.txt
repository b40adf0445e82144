# The firmware planner node (firmware/include/fmp/node.hpp): frames in, outbox out.
# fmp::sim gives the independent check (the true simulator) of the actions the node sends.
fmp_add_test(test_node SOURCES test_node.cpp LIBS fmp::planner_instances fmp::sim)
