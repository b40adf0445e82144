// Checks and measurements of the self-test image (tables in selftest_main.cpp).
#pragma once
#include "selftest.hpp"

namespace fmp::selftest {

void check_status_strings(Checker& c);
void check_fpu(Checker& c);
void check_eigen_ldlt_float(Checker& c);
void check_eigen_ldlt_double(Checker& c);
void check_mlp_float(Checker& c);
void check_mlp_double(Checker& c);
void measure_mlp_float(Meter& m);
void measure_mlp_double(Meter& m);

#if __has_include("fmp/qp.hpp")
#define FMP_SELFTEST_HAVE_QP 1
void check_qp_float(Checker& c);
void check_qp_double(Checker& c);
void measure_qp_float(Meter& m);
void measure_qp_double(Meter& m);
void measure_qp_random_float(Meter& m);
void measure_qp_random_double(Meter& m);
#endif

#if __has_include("fmp/models/return_map.hpp") && __has_include("fmp/models/failure_margin.hpp")
#define FMP_SELFTEST_HAVE_MODELS 1
void check_return_map_float(Checker& c);
void check_return_map_double(Checker& c);
void check_failure_margin_float(Checker& c);
void check_failure_margin_double(Checker& c);
#endif

#if __has_include("fmp/footstep_planner.hpp")
#define FMP_SELFTEST_HAVE_PLANNER 1
void check_planner_n3_float(Checker& c);
void check_planner_n3_double(Checker& c);
void check_planner_n4_float(Checker& c);
void check_planner_n4_double(Checker& c);
void measure_planner_n3_float(Meter& m);
void measure_planner_n3_double(Meter& m);
void measure_planner_n4_float(Meter& m);
void measure_planner_n4_double(Meter& m);
#endif

}  // namespace fmp::selftest
