// The self-test image: every check (platform, Status, Eigen, MLP, QP, models, planner),
// then (under -icount) every measurement; see runner.cpp for the command line and
// selftest.hpp for adding checks. Exit status = number of failures.
#include "checks.hpp"
#include "runner.hpp"

namespace {

using namespace fmp::selftest;

constexpr Check kChecks[] = {
    {"status.strings", check_status_strings},
    {"platform.fpu", check_fpu},
    {"eigen.ldlt.float", check_eigen_ldlt_float},
    {"eigen.ldlt.double", check_eigen_ldlt_double},
    {"mlp.4x64x64x3.double", check_mlp_double},
    {"mlp.4x64x64x3.float", check_mlp_float},
#ifdef FMP_SELFTEST_HAVE_QP
    {"qp.closed_form.float", check_qp_float},
    {"qp.closed_form.double", check_qp_double},
#endif
#ifdef FMP_SELFTEST_HAVE_MODELS
    {"models.return_map.float", check_return_map_float},
    {"models.return_map.double", check_return_map_double},
    {"models.failure_margin.float", check_failure_margin_float},
    {"models.failure_margin.double", check_failure_margin_double},
#endif
#ifdef FMP_SELFTEST_HAVE_PLANNER
    {"planner.n3.float", check_planner_n3_float},
    {"planner.n3.double", check_planner_n3_double},
    {"planner.n4.float", check_planner_n4_float},
    {"planner.n4.double", check_planner_n4_double},
#endif
};

constexpr Measurement kMeasurements[] = {
    {"mlp.4x64x64x3.float", measure_mlp_float},
    {"mlp.4x64x64x3.double", measure_mlp_double},
#ifdef FMP_SELFTEST_HAVE_QP
    {"qp.nw16_4.float", measure_qp_float},
    {"qp.nw16_4.double", measure_qp_double},
    {"qp.random.float", measure_qp_random_float},
    {"qp.random.double", measure_qp_random_double},
#endif
#ifdef FMP_SELFTEST_HAVE_PLANNER
    {"planner.n3.float", measure_planner_n3_float},
    {"planner.n3.double", measure_planner_n3_double},
    {"planner.n4.float", measure_planner_n4_float},
    {"planner.n4.double", measure_planner_n4_double},
#endif
};

}  // namespace

int main() {
  return run_image("fmp self-test: Cortex-M7 (mps2-an500), fpv5-d16, no heap", kChecks, kMeasurements);
}
