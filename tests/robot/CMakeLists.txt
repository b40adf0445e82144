# Robot descriptions (host_tools/robot): the paper's file reproduces the spec's model, and
# every malformed description is refused with its file, field and reason.
fmp_add_test(test_robot SOURCES test_robot.cpp LIBS fmp::robot fmp::sim)

# The whole chain for the second robot: models (the default configuration, about 80 s), a build
# of the planner tools against them, Table I on 200 tasks and a 1000-step HIL run
# (scripts/robot-chain.sh). It compiles the planners again (a few minutes on 2 cores), so the
# sanitizer build leaves it to the main one.
if(NOT FMP_SANITIZE AND TARGET build_models)
  find_program(FMP_BASH bash REQUIRED)
  add_test(NAME robot_chain.small_hopper
           COMMAND ${FMP_BASH} ${PROJECT_SOURCE_DIR}/scripts/robot-chain.sh ${PROJECT_SOURCE_DIR}/robots/small-hopper.json
                   ${PROJECT_BINARY_DIR}/robot-chain/small-hopper --config default --tasks 200 --hil-steps 1000
                   --host-build ${PROJECT_BINARY_DIR})
  set_tests_properties(robot_chain.small_hopper PROPERTIES LABELS "robot;hil" TIMEOUT 2400 PROCESSORS 2 COST 50)
endif()
