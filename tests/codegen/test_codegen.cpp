// Exporter: byte-identical regeneration from the same seed, exact number round trip,
// header content (banner, provenance, self-tests), refusal of invalid input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "export/exporter.hpp"
#include "export/presets.hpp"
#include "train/rng.hpp"
#include "train/train.hpp"

namespace cg = fmp::codegen;
namespace tr = fmp::train;

namespace {

std::string train_and_export(std::uint64_t seed) {
  Eigen::MatrixXd X, Y;
  cg::synthetic_data(1500, seed, false, X, Y);
  tr::TrainConfig cfg;
  cfg.width = 8;
  cfg.depth = 2;
  cfg.max_epochs = 5;
  cfg.batch = 128;
  cfg.seed = seed;
  cfg.progress = false;
  cfg.threads = 2;
  cfg.output_weights = Eigen::Vector3d(0.25, 6.25, 0.25);
  const tr::TrainResult r = tr::train(X, Y, cfg);
  cg::ExportOptions opt;
  opt.struct_name = "SmallNet";
  opt.model_name = "small";
  opt.regenerate_command = "test_codegen";
  opt.provenance = {{"seed", std::to_string(seed)},
                    {"data_hash", cg::fnv1a64_hex(X)},
                    {"note", "quote \" and backslash \\ survive"}};
  return cg::export_header(r.model, opt);
}

}  // namespace

TEST_CASE("Same seed gives a byte-identical header", "[codegen]") {
  const std::string a = train_and_export(5);
  const std::string b = train_and_export(5);
  CHECK(a == b);
  CHECK(a != train_and_export(6));
  CHECK(a.rfind("// GENERATED FILE \xE2\x80\x94 do not edit.\n", 0) == 0);
  CHECK(a.find("// Regenerate with: test_codegen\n") != std::string::npos);
  CHECK(a.find("struct SmallNet {") != std::string::npos);
  CHECK(a.find("{\"seed\", \"5\"},") != std::string::npos);
  CHECK(a.find(R"({"note", "quote \" and backslash \\ survive"},)") != std::string::npos);
  CHECK(a.find("static constexpr int self_test_count = 16;") != std::string::npos);
}

TEST_CASE("The preset test models regenerate identically", "[codegen]") {
  const auto a = cg::make_test_models("cmd", "0.0.0");
  const auto b = cg::make_test_models("cmd", "0.0.0");
  REQUIRE(a.size() == 2);
  REQUIRE(b.size() == 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].path == b[i].path);
    CHECK(a[i].text == b[i].text);
  }
}

TEST_CASE("Numbers are printed so that they round-trip", "[codegen]") {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 2000; ++i) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string s = cg::format_double(v);
    CHECK(std::strtod(s.c_str(), nullptr) == v);
    CHECK(s.find_first_of(".eE") != std::string::npos);
  }
  CHECK(cg::format_double(1.0) == "1.0");
  CHECK(cg::format_double(-0.0) == "-0.0");
  CHECK(cg::format_double(0.1) == "0.10000000000000001");
  CHECK_THROWS(cg::format_double(std::nan("")));
}

TEST_CASE("Self-test vectors are the host model's outputs", "[codegen]") {
  tr::Model m = tr::make_model(2, 1, 3, 1, fmp::Activation::tanh, 4);
  m.in_offset << 1.0, 2.0;
  m.in_scale << 0.5, 4.0;
  m.out_offset << -1.0;
  m.out_scale << 3.0;
  cg::ExportOptions opt;
  opt.struct_name = "Two";
  opt.self_test_inputs.resize(2, 2);
  opt.self_test_inputs << 1.25, 0.0, 0.5, 3.0;
  const std::string h = cg::export_header(m, opt);
  const Eigen::MatrixXd y = m.predict(opt.self_test_inputs);
  const std::string row0 = "{" + cg::format_double(y(0, 0)) + "},";
  const std::string row1 = "{" + cg::format_double(y(1, 0)) + "},";
  CHECK(h.find("self_test_outputs[self_test_count][outputs] = {\n      " + row0 + "\n      " +
               row1 + "\n  };") != std::string::npos);
  CHECK(h.find("{1.25, 0.0},") != std::string::npos);
  // Parameters in the documented order: W_0 row-major, b_0, W_1, b_1.
  std::string params;
  for (double p : m.firmware_params()) params += cg::format_double(p) + ",";
  std::string printed;
  const auto start = h.find("params[param_count] = {");
  const auto end = h.find("};", start);
  std::istringstream is(h.substr(start, end - start));
  std::string line;
  std::getline(is, line);
  while (std::getline(is, line)) {
    if (line.find("//") != std::string::npos) continue;
    for (char c : line)
      if (c != ' ') printed += c;
  }
  CHECK(printed == params);
}

TEST_CASE("Invalid models and options are refused", "[codegen]") {
  tr::Model m = tr::make_model(2, 1, 3, 1, fmp::Activation::relu, 4);
  cg::ExportOptions opt;
  opt.struct_name = "9bad";
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
  opt.struct_name = "Good";
  opt.name_space = "a::b c";
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
  opt.name_space = "fmp::models";
  opt.input_names = {"only_one"};
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
  opt.input_names.clear();
  opt.constants = {{"bad name", 1.0}};
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
  opt.constants = {{"planner_epsilon", std::numeric_limits<double>::quiet_NaN()}};
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
  opt.constants.clear();
  m.weights[0](0, 0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(cg::export_header(m, opt), std::invalid_argument);
}

TEST_CASE("Named constants are written as constexpr doubles that round-trip", "[codegen]") {
  const tr::Model m = tr::make_model(2, 1, 3, 1, fmp::Activation::tanh, 4);
  cg::ExportOptions opt;
  opt.struct_name = "WithConstants";
  opt.constants = {{"planner_epsilon", 0.0125}, {"third", 1.0 / 3.0}};
  const std::string h = cg::export_header(m, opt);
  CHECK(h.find("  static constexpr double planner_epsilon = 0.012500000000000001;\n") != std::string::npos);
  const auto at = h.find("static constexpr double third = ");
  REQUIRE(at != std::string::npos);
  CHECK(std::strtod(h.c_str() + at + std::strlen("static constexpr double third = "), nullptr) == 1.0 / 3.0);
  opt.constants.clear();
  CHECK(cg::export_header(m, opt).find("planner_epsilon") == std::string::npos);
}

TEST_CASE("write_file writes and leaves identical content alone", "[codegen]") {
  const std::string dir = std::string(FMP_BINARY_DIR) + "/test_codegen_out/sub";
  const std::string path = dir + "/x.hpp";
  cg::write_file(path, "hello\n");
  cg::write_file(path, "hello\n");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == "hello\n");
  cg::write_file(path, "bye\n");
  std::ifstream in2(path);
  std::stringstream ss2;
  ss2 << in2.rdbuf();
  CHECK(ss2.str() == "bye\n");
}
