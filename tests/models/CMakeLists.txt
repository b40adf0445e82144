fmp_add_test(test_models SOURCES test_aggregation.cpp LIBS fmp::models fmp::planner_instances LABELS models)
