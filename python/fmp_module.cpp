// The Python module `fmp`: the firmware footstep planner, the aSLIP simulator step and the
// committed learned models, on numpy arrays. Every argument is converted here, by hand, so
// that a bad one raises TypeError / ValueError naming it (pybind11's own overload errors
// only list the signature).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fmp/footstep_planner.hpp"
#include "fmp/mlp.hpp"
#include "fmp/models/failure_margin.hpp"
#include "fmp/models/return_map.hpp"
#include "fmp/version.hpp"
#include "planning/planning.hpp"
#include "robot/description.hpp"
#include "sim/aslip.hpp"

namespace py = pybind11;

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string type_name(const py::handle& obj) { return Py_TYPE(obj.ptr())->tp_name; }

std::string number_text(double v) { return py::str(py::float_(v)); }

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) {
    if (d > 0) s += ", ";
    s += std::to_string(a.shape(d));
  }
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// ---- Scalar arguments ----

// bool and str are rejected although Python could convert them: True as a tolerance or "4"
// as a horizon is a caller's mistake, not a value.
long long to_integer(const py::handle& obj, const char* name, long long lo, long long hi) {
  if (py::isinstance<py::bool_>(obj) || !PyIndex_Check(obj.ptr()))
    throw py::type_error(std::string(name) + " must be an integer, got " + type_name(obj));
  const auto index = py::reinterpret_steal<py::object>(PyNumber_Index(obj.ptr()));
  if (!index) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(index.ptr(), &overflow);
  if (v == -1 && PyErr_Occurred()) throw py::error_already_set();
  if (overflow != 0 || v < lo || v > hi) {
    const std::string range = hi == std::numeric_limits<long long>::max()
                                  ? ">= " + std::to_string(lo)
                                  : "in " + std::to_string(lo) + ".." + std::to_string(hi);
    throw py::value_error(std::string(name) + " must be " + range + ", got " + std::string(py::str(obj)));
  }
  return v;
}

double to_number(const py::handle& obj, const char* name) {
  if (py::isinstance<py::bool_>(obj) || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) ||
      !PyNumber_Check(obj.ptr()))
    throw py::type_error(std::string(name) + " must be a number, got " + type_name(obj));
  const double v = PyFloat_AsDouble(obj.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();  // e.g. a complex number: report it as this argument's type error
    throw py::type_error(std::string(name) + " must be a real number, got " + type_name(obj));
  }
  return v;
}

bool to_flag(const py::handle& obj, const char* name) {
  if (!py::isinstance<py::bool_>(obj))
    throw py::type_error(std::string(name) + " must be True or False, got " + type_name(obj));
  return obj.cast<bool>();
}

std::string to_choice(const py::handle& obj, const char* name, std::initializer_list<const char*> choices) {
  std::string allowed;
  for (const char* c : choices) allowed += (allowed.empty() ? "'" : " or '") + std::string(c) + "'";
  if (!py::isinstance<py::str>(obj))
    throw py::type_error(std::string(name) + " must be a string (" + allowed + "), got " + type_name(obj));
  const std::string v = obj.cast<std::string>();
  for (const char* c : choices)
    if (v == c) return v;
  throw py::value_error(std::string(name) + " must be " + allowed + ", got '" + v + "'");
}

// ---- Array arguments ----

// np.asarray(obj) as float64, accepting only numbers (not bool, str or object arrays).
DoubleArray to_double_array(const py::handle& obj, const char* name) {
  const std::string expected = " must be a number or an array of numbers, got ";
  if (obj.is_none() || py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj))
    throw py::type_error(std::string(name) + expected + type_name(obj));
  const py::array any = py::array::ensure(obj);
  if (!any) throw py::type_error(std::string(name) + expected + type_name(obj));
  const char kind = any.dtype().kind();
  if (kind != 'i' && kind != 'u' && kind != 'f')
    throw py::type_error(std::string(name) + expected + "an array of dtype " + std::string(py::str(any.dtype())));
  DoubleArray values = DoubleArray::ensure(any);
  if (!values) throw py::type_error(std::string(name) + " cannot be converted to float64");
  return values;
}

// A state (y, xd): any two numbers (tuple, list, array).
std::pair<double, double> to_state(const py::handle& obj, const char* name) {
  const DoubleArray a = to_double_array(obj, name);
  if (a.ndim() != 1 || a.shape(0) != 2)
    throw py::value_error(std::string(name) + " must hold two numbers (y, xd), got shape " + shape_text(a));
  return {a.data()[0], a.data()[1]};
}

// One argument of step / predict: a scalar (0-d) or a 1-D array of rows.
struct Column {
  DoubleArray values;
  const char* name;
  const double* data;
  bool scalar;
  double at(py::ssize_t row) const noexcept { return data[scalar ? 0 : row]; }
};

Column to_column(const py::handle& obj, const char* name) {
  Column c{to_double_array(obj, name), name, nullptr, false};
  if (c.values.ndim() > 1)
    throw py::value_error(std::string(name) + " must be a scalar or a 1-D array, got shape " + shape_text(c.values));
  c.scalar = c.values.ndim() == 0;
  c.data = c.values.data();
  return c;
}

// Scalars broadcast against the 1-D arrays, which must all have the same length.
// Returns that length, or nullopt when every argument is a scalar.
std::optional<py::ssize_t> common_rows(const std::vector<Column>& cols) {
  const Column* first = nullptr;
  for (const Column& c : cols) {
    if (c.scalar) continue;
    if (!first) {
      first = &c;
    } else if (c.values.shape(0) != first->values.shape(0)) {
      throw py::value_error(std::string(c.name) + " has " + std::to_string(c.values.shape(0)) + " rows but " +
                            first->name + " has " + std::to_string(first->values.shape(0)) +
                            " (1-D arguments must have equal lengths; scalars broadcast)");
    }
  }
  if (!first) return std::nullopt;
  return first->values.shape(0);
}

// The row results of step / predict: one array per output, or plain values for scalar input.
class Outputs {
 public:
  explicit Outputs(std::optional<py::ssize_t> rows) : rows_(rows) {}
  py::ssize_t count() const noexcept { return rows_ ? *rows_ : 1; }

  double* add(const char* key) {
    arrays_.emplace_back(key, py::array_t<double>(count()));
    return arrays_.back().second.mutable_data();
  }

  // Adds the outputs to `d` (after what the caller put first).
  py::dict finish(py::dict d = py::dict()) const {
    for (const auto& [key, array] : arrays_) {
      if (rows_) d[key] = array;
      else d[key] = py::float_(array.data()[0]);
    }
    return d;
  }

  bool scalar() const noexcept { return !rows_; }

 private:
  std::optional<py::ssize_t> rows_;
  std::vector<std::pair<const char*, py::array_t<double>>> arrays_;
};

// ---- step ----

// The state-action box of the robot the module's models were trained for.
const fmp::robot::Model& box_of_models() {
  static const fmp::robot::Model m = fmp::robot::nondimensional(fmp::robot::builtin());
  return m;
}

const fmp::sim::Params& default_params() { return box_of_models().params; }

// Status names as a numpy unicode array (dtype U<longest name>), so `status == "valid"` works.
py::array step_status_names(const std::vector<fmp::sim::StepStatus>& codes) {
  std::size_t width = 1;
  for (int i = 0; i < fmp::sim::kStepStatusCount; ++i)
    width = std::max(width, std::strlen(fmp::sim::to_string(static_cast<fmp::sim::StepStatus>(i))));
  const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(codes.size())};
  py::array names(py::dtype("U" + std::to_string(width)), shape);
  auto* chars = static_cast<std::uint32_t*>(names.mutable_data());  // UCS-4, zero padded
  std::fill(chars, chars + codes.size() * width, std::uint32_t(0));
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const char* name = fmp::sim::to_string(codes[i]);
    for (std::size_t k = 0; name[k] != '\0'; ++k) chars[i * width + k] = static_cast<unsigned char>(name[k]);
  }
  return names;
}

py::dict step(const py::object& y, const py::object& xd, const py::object& alpha, const py::object& dL) {
  const std::vector<Column> cols{to_column(y, "y"), to_column(xd, "xd"), to_column(alpha, "alpha"),
                                 to_column(dL, "dL")};
  Outputs out(common_rows(cols));
  const py::ssize_t n = out.count();
  double* dx = out.add("dx");
  double* y1 = out.add("y1");
  double* xd1 = out.add("xd1");
  std::vector<fmp::sim::StepStatus> status(static_cast<std::size_t>(n));
  std::vector<std::uint8_t> outside(static_cast<std::size_t>(n));
  {
    // Pure function of its arguments: other Python threads may run meanwhile.
    py::gil_scoped_release release;
    for (py::ssize_t i = 0; i < n; ++i) {
      const fmp::sim::StepResult r =
          fmp::sim::step(default_params(), cols[0].at(i), cols[1].at(i), cols[2].at(i), cols[3].at(i));
      const bool valid = r.status == fmp::sim::StepStatus::valid;
      status[static_cast<std::size_t>(i)] = r.status;
      outside[static_cast<std::size_t>(i)] =
          box_of_models().contains(cols[0].at(i), cols[1].at(i), cols[2].at(i), cols[3].at(i)) ? 0 : 1;
      dx[i] = valid ? r.dx : kNaN;
      y1[i] = valid ? r.y1 : kNaN;
      xd1[i] = valid ? r.xd1 : kNaN;
    }
  }
  py::dict d;
  if (out.scalar()) {
    d["status"] = py::str(fmp::sim::to_string(status[0]));
    out.finish(d);
    d["outside_box"] = py::bool_(outside[0] != 0);
  } else {
    d["status"] = step_status_names(status);
    out.finish(d);
    py::array_t<bool> flags(n);
    bool* flag = flags.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) flag[i] = outside[static_cast<std::size_t>(i)] != 0;
    d["outside_box"] = flags;
  }
  return d;
}

// ---- predict ----

template <typename Scalar>
void predict_rows(const std::vector<Column>& cols, py::ssize_t n, double* dx, double* y1, double* xd1,
                  double* margin) {
  using ReturnMap = fmp::Mlp<Scalar, fmp::models::ReturnMapModel>;
  using FailureMargin = fmp::Mlp<Scalar, fmp::models::FailureMarginModel>;
  const ReturnMap return_map;
  const FailureMargin failure_margin;
  typename ReturnMap::Input x;
  typename ReturnMap::Output next;
  typename FailureMargin::Output m;
  for (py::ssize_t i = 0; i < n; ++i) {
    x << Scalar(cols[0].at(i)), Scalar(cols[1].at(i)), Scalar(cols[2].at(i)), Scalar(cols[3].at(i));
    // Non-finite input or output: NaN, like the simulator's invalid rows.
    const bool next_ok = return_map.evaluate(x, next) == fmp::Status::solved;
    const bool margin_ok = failure_margin.evaluate(x, m) == fmp::Status::solved;
    dx[i] = next_ok ? double(next(0)) : kNaN;
    y1[i] = next_ok ? double(next(1)) : kNaN;
    xd1[i] = next_ok ? double(next(2)) : kNaN;
    margin[i] = margin_ok ? double(m(0)) : kNaN;
  }
}

py::dict predict(const py::object& y, const py::object& xd, const py::object& alpha, const py::object& dL,
                 const py::object& precision) {
  const bool use_float = to_choice(precision, "precision", {"double", "float"}) == "float";
  const std::vector<Column> cols{to_column(y, "y"), to_column(xd, "xd"), to_column(alpha, "alpha"),
                                 to_column(dL, "dL")};
  Outputs out(common_rows(cols));
  double* dx = out.add("dx");
  double* y1 = out.add("y1");
  double* xd1 = out.add("xd1");
  double* margin = out.add("margin");
  {
    py::gil_scoped_release release;
    if (use_float) predict_rows<float>(cols, out.count(), dx, y1, xd1, margin);
    else predict_rows<double>(cols, out.count(), dx, y1, xd1, margin);
  }
  return out.finish();
}

// ---- plan ----

// plan()'s keyword settings, checked for type here and for range per precision below.
struct PlanOptions {
  int horizon = 4;
  fmp::PlannerObjective objective = fmp::PlannerObjective::state;
  bool use_float = false;
  bool margin = true;
  bool warm = false;
  std::optional<double> epsilon, tol_opt, tol_feas, precheck_slack;
  std::optional<int> max_iter;
  std::optional<fmp::SqpHessian> hessian;
  std::optional<std::uint64_t> time_budget_us;
  std::optional<bool> restart_on_infeasible;
};

template <typename Scalar>
fmp::PlannerSettings<Scalar> make_settings(const PlanOptions& o) {
  fmp::PlannerSettings<Scalar> s;
  s.objective = o.objective;
  s.margin_constraints = o.margin;
  // The checks after the conversion to Scalar: a tolerance that is positive in double may
  // round to 0 in float.
  if (o.epsilon) {
    s.epsilon = Scalar(*o.epsilon);
    if (!(std::isfinite(s.epsilon) && s.epsilon >= Scalar(-1) && s.epsilon <= Scalar(1)))
      throw py::value_error("epsilon must be a finite number in [-1, 1], got " + number_text(*o.epsilon));
  }
  if (o.tol_opt) {
    s.sqp.tol_opt = Scalar(*o.tol_opt);
    if (!(std::isfinite(s.sqp.tol_opt) && s.sqp.tol_opt > Scalar(0)))
      throw py::value_error("tol_opt must be a finite number > 0 (in the chosen precision), got " +
                            number_text(*o.tol_opt));
  }
  if (o.tol_feas) {
    s.sqp.tol_feas = Scalar(*o.tol_feas);
    if (!(std::isfinite(s.sqp.tol_feas) && s.sqp.tol_feas > Scalar(0)))
      throw py::value_error("tol_feas must be a finite number > 0 (in the chosen precision), got " +
                            number_text(*o.tol_feas));
  }
  if (o.precheck_slack) {
    s.precheck_slack = Scalar(*o.precheck_slack);
    if (std::isnan(s.precheck_slack)) throw py::value_error("precheck_slack must not be NaN (negative disables it)");
  }
  if (o.max_iter) s.sqp.max_iter = *o.max_iter;
  if (o.hessian) s.sqp.hessian = *o.hessian;
  if (o.time_budget_us) s.sqp.time_budget_us = *o.time_budget_us;
  if (o.restart_on_infeasible) s.restart_on_infeasible = *o.restart_on_infeasible;
  // The fields above are checked one by one; this catches what is left (combinations).
  if (fmp::validate(s) != fmp::Status::solved)
    throw py::value_error("the planner settings were rejected by fmp::validate()");
  return s;
}

struct PlanResult {
  std::string status;
  std::string precision;
  int horizon = 0;
  py::array_t<double> actions, states, margins, footsteps;
  int iterations = 0;
  double min_margin = 0, max_violation = 0, objective = 0;
  std::uint64_t solve_us = 0;
};

PlanResult to_result(const fmp::host::PlanRecord& r, bool use_float) {
  PlanResult p;
  p.status = fmp::to_string(r.status);
  p.precision = use_float ? "float" : "double";
  p.horizon = r.horizon;
  const py::ssize_t n = r.horizon;
  p.actions = py::array_t<double>({n, py::ssize_t(2)});
  p.states = py::array_t<double>({n + 1, py::ssize_t(2)});
  p.margins = py::array_t<double>(n);
  p.footsteps = py::array_t<double>(n);
  auto actions = p.actions.mutable_unchecked<2>();
  auto states = p.states.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i <= n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    states(i, 0) = r.y[k];
    states(i, 1) = r.xd[k];
    if (i == n) break;
    actions(i, 0) = r.alpha[k];
    actions(i, 1) = r.dL[k];
    p.margins.mutable_data()[i] = r.margins[k];
    p.footsteps.mutable_data()[i] = r.footsteps[k];
  }
  p.iterations = r.iterations;
  p.min_margin = r.min_margin;
  p.max_violation = r.max_violation;
  p.objective = r.objective;
  p.solve_us = r.solve_us;
  return p;
}

PlanResult plan(const py::object& s0, const py::object& goal, const py::object& horizon, const py::object& objective,
                const py::object& precision, const py::object& margin, const py::object& epsilon,
                const py::object& max_iter, const py::object& hessian, const py::object& time_budget_us,
                const py::object& tol_opt, const py::object& tol_feas, const py::object& precheck_slack,
                const py::object& restart_on_infeasible, const py::object& warm) {
  const auto [y0, xd0] = to_state(s0, "s0");
  const auto [yg, xdg] = to_state(goal, "goal");
  PlanOptions o;
  o.horizon = static_cast<int>(to_integer(horizon, "horizon", 1, fmp::host::kMaxHorizon));
  o.objective = to_choice(objective, "objective", {"state", "none"}) == "state" ? fmp::PlannerObjective::state
                                                                                : fmp::PlannerObjective::none;
  o.use_float = to_choice(precision, "precision", {"double", "float"}) == "float";
  o.margin = to_flag(margin, "margin");
  o.warm = to_flag(warm, "warm");
  if (!epsilon.is_none()) o.epsilon = to_number(epsilon, "epsilon");
  if (!tol_opt.is_none()) o.tol_opt = to_number(tol_opt, "tol_opt");
  if (!tol_feas.is_none()) o.tol_feas = to_number(tol_feas, "tol_feas");
  if (!precheck_slack.is_none()) o.precheck_slack = to_number(precheck_slack, "precheck_slack");
  if (!max_iter.is_none()) o.max_iter = static_cast<int>(to_integer(max_iter, "max_iter", 1, 100000));
  if (!hessian.is_none())
    o.hessian = to_choice(hessian, "hessian", {"exact", "bfgs"}) == "exact" ? fmp::SqpHessian::exact
                                                                             : fmp::SqpHessian::bfgs;
  if (!time_budget_us.is_none())
    o.time_budget_us = static_cast<std::uint64_t>(
        to_integer(time_budget_us, "time_budget_us", 0, std::numeric_limits<long long>::max()));
  if (!restart_on_infeasible.is_none()) o.restart_on_infeasible = to_flag(restart_on_infeasible, "restart_on_infeasible");

  fmp::host::PlanRecord record;
  if (o.use_float) {
    const auto settings = make_settings<float>(o);
    py::gil_scoped_release release;  // the planner is per thread (planning.cpp)
    record = fmp::host::plan_task<float>(o.horizon, settings, y0, xd0, yg, xdg, o.warm);
  } else {
    const auto settings = make_settings<double>(o);
    py::gil_scoped_release release;
    record = fmp::host::plan_task<double>(o.horizon, settings, y0, xd0, yg, xdg, o.warm);
  }
  return to_result(record, o.use_float);
}

std::string plan_result_repr(const PlanResult& p) {
  return "PlanResult(status='" + p.status + "', horizon=" + std::to_string(p.horizon) + ", precision='" +
         p.precision + "', iterations=" + std::to_string(p.iterations) + ", min_margin=" +
         std::string(py::str(py::float_(p.min_margin))) + ", solve_us=" + std::to_string(p.solve_us) + ")";
}

}  // namespace

PYBIND11_MODULE(fmp, m) {
  // The signatures are written into the docstrings: every argument is taken as an object
  // (for the error messages), which pybind11 would print as "object".
  py::options options;
  options.disable_function_signatures();

  m.doc() = R"doc(fmp: the failure-margin footstep planner of the aSLIP hopper, from Python.

plan(s0, goal, ...)            the firmware planner (fmp::FootstepPlanner), horizon 1..6
step(y, xd, alpha, dL)         the true aSLIP simulator, one apex-to-apex step
predict(y, xd, alpha, dL)      the committed learned models: return map and failure margin

States are apex states (y, xd): height and forward speed. Actions are (alpha, dL): touchdown
leg angle and rest-length change. step and predict take scalars or 1-D arrays of rows (equal
lengths; scalars broadcast) and return a dict of arrays, or of plain values for scalar input.
Bad arguments raise TypeError or ValueError naming the argument.)doc";
  m.attr("__version__") = fmp::version_string;
  m.attr("MAX_HORIZON") = fmp::host::kMaxHorizon;

  py::class_<PlanResult>(m, "PlanResult", "The result of fmp.plan(); arrays are float64 copies.")
      .def_readonly("status", &PlanResult::status,
                    "'solved', 'infeasible', 'iteration_limit', 'time_limit', 'bad_input', ... (fmp::Status)")
      .def_readonly("precision", &PlanResult::precision, "'double' or 'float': the planner's scalar type")
      .def_readonly("horizon", &PlanResult::horizon, "N, the number of steps")
      .def_readonly("actions", &PlanResult::actions, "N x 2 array: (alpha, dL) of a_0..a_{N-1}")
      .def_readonly("states", &PlanResult::states, "(N+1) x 2 array: (y, xd) of s_0..s_N (s_N is the goal)")
      .def_readonly("margins", &PlanResult::margins, "N array: the learned failure margin M(s_n, a_n)")
      .def_readonly("footsteps", &PlanResult::footsteps, "N array: foot x at touchdown n, from apex x_0 = 0")
      .def_readonly("iterations", &PlanResult::iterations, "SQP iterations")
      .def_readonly("min_margin", &PlanResult::min_margin, "smallest of margins")
      .def_readonly("max_violation", &PlanResult::max_violation, "largest constraint violation")
      .def_readonly("objective", &PlanResult::objective, "objective value (0 for objective='none')")
      .def_readonly("solve_us", &PlanResult::solve_us, "solve time in microseconds (steady clock)")
      .def("__repr__", &plan_result_repr);

  m.def("plan", &plan, py::arg("s0"), py::arg("goal"), py::arg("horizon") = 4, py::arg("objective") = "state",
        py::arg("precision") = "double", py::kw_only(), py::arg("margin") = true, py::arg("epsilon") = py::none(),
        py::arg("max_iter") = py::none(), py::arg("hessian") = py::none(), py::arg("time_budget_us") = py::none(),
        py::arg("tol_opt") = py::none(), py::arg("tol_feas") = py::none(), py::arg("precheck_slack") = py::none(),
        py::arg("restart_on_infeasible") = py::none(), py::arg("warm") = false,
        R"doc(plan(s0, goal, horizon=4, objective='state', precision='double', *, margin=True,
     epsilon=None, max_iter=None, hessian=None, time_budget_us=None, tol_opt=None,
     tol_feas=None, precheck_slack=None, restart_on_infeasible=None, warm=False) -> PlanResult

Plans N = horizon steps from apex state s0 = (y, xd) to goal = (y, xd) with the firmware
planner. A task the planner cannot solve is not an error: it returns its status (e.g.
'infeasible', or 'bad_input' for a non-finite state).

horizon        1..6
objective      'state' (smooth state changes) or 'none' (feasibility only)
precision      'double' or 'float' (the planner's scalar type; float is what the MCU runs)
margin         False drops the failure-margin constraints M(s_n, a_n) >= epsilon
warm           True warm-starts from the previous plan of this horizon and precision made on
               this thread (receding horizon); s0 should then be the previous plan's s_1
The other keywords override fmp::PlannerSettings; None keeps the firmware default:
epsilon (margin threshold, [-1, 1]; default: the margin model's calibrated planner_epsilon), max_iter (SQP iterations >= 1),
hessian ('exact' or 'bfgs'), time_budget_us (0: none), tol_opt and tol_feas (> 0),
precheck_slack (negative disables the infeasibility pre-check), restart_on_infeasible.
An invalid value raises ValueError naming the field.)doc");

  m.def("step", &step, py::arg("y"), py::arg("xd"), py::arg("alpha"), py::arg("dL"),
        R"doc(step(y, xd, alpha, dL) -> dict

One apex-to-apex step of the true aSLIP simulator (fmp::sim::step, default Params) from apex
(y, xd) with action (alpha, dL). Scalars or 1-D arrays of rows (equal lengths; scalars
broadcast). Returns a dict:
  status       step status name: 'valid', 'no_touchdown', 'unloaded_at_touchdown', 'slip',
               'body_hits_ground', 'stance_timeout', 'no_apex' or 'bad_input'
               (a str, or a numpy unicode array)
  dx, y1, xd1  the next apex relative to this one; NaN where the step is not valid
  outside_box  the input lies outside the state-action box (simulated anyway))doc");

  m.def("predict", &predict, py::arg("y"), py::arg("xd"), py::arg("alpha"), py::arg("dL"),
        py::kw_only(), py::arg("precision") = "double",
        R"doc(predict(y, xd, alpha, dL, *, precision='double') -> dict

The committed learned models (firmware/models) at (y, xd, alpha, dL): the return map P and
the failure margin M, evaluated as the planner does ('double' or 'float' weights). Scalars or
1-D arrays of rows (equal lengths; scalars broadcast). Returns a dict:
  dx, y1, xd1  the predicted next apex (relative dx)
  margin       the predicted failure margin: positive where the step is predicted valid
Non-finite inputs give NaN.)doc");
}
