# Robot descriptions (host_tools/robot): the paper's file reproduces the spec's model, and
# every malformed description is refused with its file, field and reason.
fmp_add_test(test_robot SOURCES test_robot.cpp LIBS fmp::robot fmp::sim)
