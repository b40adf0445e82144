#include "export/exporter.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "train/rng.hpp"

namespace fmp::codegen {

std::string format_double(double v) {
  if (!std::isfinite(v)) throw std::invalid_argument("export: non-finite value");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// Comment text: one line per input line, each prefixed with "// ".
void comment(std::ostringstream& os, const std::string& text) {
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line)) os << "// " << line << '\n';
}

void values(std::ostringstream& os, const double* v, Eigen::Index n, const char* indent,
            int per_line) {
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i % per_line == 0) os << indent;
    os << format_double(v[i]) << ',';
    os << ((i % per_line == per_line - 1 || i == n - 1) ? "\n" : " ");
  }
}

std::string names_list(const std::vector<std::string>& names) {
  std::string s = "{";
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + quote(names[i]);
  return s + "}";
}

}  // namespace

std::string export_header(const train::Model& model, const ExportOptions& opt) {
  model.validate();
  if (!is_identifier(opt.struct_name))
    throw std::invalid_argument("export: struct_name is not a C++ identifier");
  for (const auto& kv : opt.constants) {
    if (!is_identifier(kv.first)) throw std::invalid_argument("export: constant name '" + kv.first + "' is not a C++ identifier");
    if (!std::isfinite(kv.second)) throw std::invalid_argument("export: constant '" + kv.first + "' is not finite");
  }
  {
    std::string ns = opt.name_space;
    std::size_t pos = 0;
    while (true) {
      const std::size_t next = ns.find("::", pos);
      if (!is_identifier(ns.substr(pos, next == std::string::npos ? std::string::npos : next - pos)))
        throw std::invalid_argument("export: bad namespace '" + ns + "'");
      if (next == std::string::npos) break;
      pos = next + 2;
    }
  }
  const int I = model.inputs, O = model.outputs;
  std::vector<std::string> in_names = opt.input_names, out_names = opt.output_names;
  if (in_names.empty())
    for (int j = 0; j < I; ++j) in_names.push_back("x" + std::to_string(j));
  if (out_names.empty())
    for (int k = 0; k < O; ++k) out_names.push_back("y" + std::to_string(k));
  if (static_cast<int>(in_names.size()) != I || static_cast<int>(out_names.size()) != O)
    throw std::invalid_argument("export: wrong number of input/output names");

  Eigen::MatrixXd Xst = opt.self_test_inputs;
  if (Xst.size() == 0) {
    if (opt.self_test_count < 1) throw std::invalid_argument("export: self_test_count < 1");
    std::mt19937_64 rng(opt.self_test_seed);
    Xst.resize(opt.self_test_count, I);
    for (int r = 0; r < opt.self_test_count; ++r)
      for (int j = 0; j < I; ++j)
        Xst(r, j) = model.in_offset(j) +
                    std::sqrt(3.0) * model.in_scale(j) * train::uniform(rng, -1.0, 1.0);
  }
  if (Xst.cols() != I || Xst.rows() < 1 || !Xst.allFinite())
    throw std::invalid_argument("export: self_test_inputs must be finite, N x inputs, N >= 1");
  const Eigen::MatrixXd Yst = model.predict(Xst);
  if (!Yst.allFinite()) throw std::invalid_argument("export: non-finite self-test output");

  std::vector<std::pair<std::string, std::string>> prov;
  prov.emplace_back("generator", "fmp codegen/export 1");
  for (const auto& kv : opt.provenance) prov.push_back(kv);

  const std::vector<double> params = model.firmware_params();
  std::ostringstream os;
  os << "// GENERATED FILE \xE2\x80\x94 do not edit.\n";
  if (!opt.regenerate_command.empty()) comment(os, "Regenerate with: " + opt.regenerate_command);
  if (!opt.description.empty()) {
    os << "//\n";
    comment(os, opt.description);
  }
  os << "//\n// Provenance:\n";
  for (const auto& kv : prov) comment(os, "  " + kv.first + " = " + kv.second);
  os << "//\n// Interface: see firmware/include/fmp/mlp.hpp, e.g.\n"
     << "//   fmp::Mlp<double, " << opt.name_space << "::" << opt.struct_name << "> net;\n"
     << "#pragma once\n#include \"fmp/mlp.hpp\"\n"
     << (opt.robot ? "#include \"fmp/robot.hpp\"\n" : "") << "\n"
     << "namespace " << opt.name_space << " {\n\n"
     << "struct " << opt.struct_name << " {\n"
     << "  static constexpr const char* name = " << quote(opt.model_name) << ";\n"
     << "  static constexpr int inputs = " << I << ";\n"
     << "  static constexpr int outputs = " << O << ";\n"
     << "  static constexpr int width = " << model.width << ";\n"
     << "  static constexpr int depth = " << model.depth << ";\n"
     << "  static constexpr fmp::Activation activation = fmp::Activation::"
     << to_string(model.activation) << ";\n"
     << "  using Shape = fmp::MlpShape<inputs, outputs, width, depth>;\n"
     << "  static constexpr int param_count = " << params.size() << ";\n"
     << "  static_assert(param_count == Shape::param_count, \"layout mismatch\");\n\n"
     << "  static constexpr const char* input_names[inputs] = " << names_list(in_names) << ";\n"
     << "  static constexpr const char* output_names[outputs] = " << names_list(out_names)
     << ";\n\n"
     << "  // x_s = (x - in_offset) / in_scale;  y = y_s * out_scale + out_offset\n";
  auto vec = [&](const char* name, const Eigen::VectorXd& v, const char* count) {
    os << "  static constexpr double " << name << "[" << count << "] = {\n";
    values(os, v.data(), v.size(), "      ", 4);
    os << "  };\n";
  };
  vec("in_offset", model.in_offset, "inputs");
  vec("in_scale", model.in_scale, "inputs");
  vec("out_offset", model.out_offset, "outputs");
  vec("out_scale", model.out_scale, "outputs");
  os << "\n  // Per layer l = 0..depth: W_l row-major (fan_out x fan_in), then b_l.\n"
     << "  static constexpr double params[param_count] = {\n";
  std::size_t off = 0;
  for (int l = 0; l <= model.depth; ++l) {
    const Eigen::Index fo = model.weights[l].rows(), fi = model.weights[l].cols();
    os << "      // W_" << l << " (" << fo << " x " << fi << ")\n";
    values(os, params.data() + off, fo * fi, "      ", 4);
    off += static_cast<std::size_t>(fo * fi);
    os << "      // b_" << l << " (" << fo << ")\n";
    values(os, params.data() + off, fo, "      ", 4);
    off += static_cast<std::size_t>(fo);
  }
  os << "  };\n\n";
  const Eigen::Index n = Xst.rows();
  os << "  // Self-test vectors: inputs and the outputs / Jacobians (outputs x inputs, row-major)\n"
     << "  // the host model computed in double.\n"
     << "  static constexpr int self_test_count = " << n << ";\n"
     << "  static constexpr double self_test_inputs[self_test_count][inputs] = {\n";
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::RowVectorXd x = Xst.row(r);
    os << "      {";
    for (int j = 0; j < I; ++j) os << (j ? ", " : "") << format_double(x(j));
    os << "},\n";
  }
  os << "  };\n  static constexpr double self_test_outputs[self_test_count][outputs] = {\n";
  for (Eigen::Index r = 0; r < n; ++r) {
    os << "      {";
    for (int k = 0; k < O; ++k) os << (k ? ", " : "") << format_double(Yst(r, k));
    os << "},\n";
  }
  os << "  };\n  static constexpr double self_test_jacobians[self_test_count][outputs * inputs] = {\n";
  for (Eigen::Index r = 0; r < n; ++r) {
    const Eigen::MatrixXd J = model.jacobian(Xst.row(r).transpose());
    if (!J.allFinite()) throw std::invalid_argument("export: non-finite self-test Jacobian");
    os << "      {";
    for (int k = 0; k < O; ++k)
      for (int j = 0; j < I; ++j) os << (k || j ? ", " : "") << format_double(J(k, j));
    os << "},\n";
  }
  os << "  };\n\n";
  if (opt.robot) {
    const RobotData& r = *opt.robot;
    if (opt.robot_name.empty()) throw std::invalid_argument("export: the robot has no name");
    auto range = [&](const Range& x) {
      if (!(x.lo < x.hi)) throw std::invalid_argument("export: empty robot range");
      return "{" + format_double(x.lo) + ", " + format_double(x.hi) + "}";
    };
    char hash[24];
    std::snprintf(hash, sizeof hash, "0x%016llxull", static_cast<unsigned long long>(r.hash));
    os << "  // The robot these weights were trained for (" << opt.robot_source << "), in model units:\n"
       << "  // name, description hash, state box (y, xd), action box (alpha, dL), goal tolerance,\n"
       << "  // objective weights, margin weights.\n";
    os << "  static constexpr fmp::RobotData robot = {\n"
       << "      " << quote(opt.robot_name) << ", " << hash << ",\n"
       << "      " << range(r.y) << ", " << range(r.xd) << ", " << range(r.alpha) << ", " << range(r.dL) << ",\n"
       << "      " << format_double(r.goal_tolerance_y) << ", " << format_double(r.goal_tolerance_xd) << ", "
       << format_double(r.objective_y) << ", " << format_double(r.objective_xd) << ",\n"
       << "      {";
    for (int i = 0; i < 4; ++i) os << (i ? ", " : "") << format_double(r.margin_weights[i]);
    os << "}};\n\n";
  }
  for (const auto& kv : opt.constants) os << "  static constexpr double " << kv.first << " = " << format_double(kv.second) << ";\n";
  if (!opt.constants.empty()) os << "\n";
  os << "  static constexpr int provenance_count = " << prov.size() << ";\n"
     << "  static constexpr const char* provenance[provenance_count][2] = {\n";
  for (const auto& kv : prov) os << "      {" << quote(kv.first) << ", " << quote(kv.second) << "},\n";
  os << "  };\n};\n\n}  // namespace " << opt.name_space << "\n";
  return os.str();
}

void write_file(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  {
    std::ifstream in(path, std::ios::binary);
    if (in) {
      std::ostringstream old;
      old << in.rdbuf();
      if (old.str() == text) return;
    }
  }
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out) throw std::runtime_error("error writing " + tmp);
  }
  fs::rename(tmp, p);
}

}  // namespace fmp::codegen
