// Sampling, boundary sampling, k-d tree margin labels and dataset storage.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "data/dataset.hpp"
#include "data/npy.hpp"

using namespace fmp;
using namespace fmp::data;

namespace {
double weighted_distance(const Pair& a, const Pair& b) {
  double s = 0;
  for (int d = 0; d < 4; ++d) s += kMarginWeights[d] * (a[d] - b[d]) * (a[d] - b[d]);
  return std::sqrt(s);
}
std::string temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("fmp_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}
}  // namespace

TEST_CASE("uniform samples are seeded and independent of the thread count", "[data]") {
  const sim::Params p;
  const Dataset a = sample_uniform(3000, 7, p, 1), b = sample_uniform(3000, 7, p, 2);
  REQUIRE(a.hash() == b.hash());
  const Dataset c = sample_uniform(3000, 8, p, 2);
  REQUIRE(a.hash() != c.hash());
  for (const auto& x : a.inputs) REQUIRE(sim::Box::contains(x[0], x[1], x[2], x[3]));
  // Labels follow the simulator.
  for (std::size_t i = 0; i < 50; ++i) {
    const auto r = sim::step(p, a.inputs[i][0], a.inputs[i][1], a.inputs[i][2], a.inputs[i][3]);
    REQUIRE(static_cast<int>(a.status[i]) == static_cast<int>(r.status));
    if (a.valid(i)) REQUIRE(a.next[i][1] == r.y1);
  }
}

TEST_CASE("k-d tree margins agree with a brute-force search", "[data]") {
  Dataset ds = sample_uniform(1500, 3, sim::Params{}, 2);
  label_margins(ds, 2);
  for (std::size_t i = 0; i < ds.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < ds.size(); ++j)
      if (ds.valid(j) != ds.valid(i)) best = std::min(best, weighted_distance(ds.inputs[i], ds.inputs[j]));
    const double expect = ds.valid(i) ? best : -best;
    REQUIRE(ds.margin[i] == Approx(expect).margin(1e-12));
  }
}

TEST_CASE("boundary samples land near the boundary and are deterministic", "[data]") {
  const sim::Params p;
  Dataset a = sample_uniform(4000, 5, p, 1);
  Dataset b = sample_uniform(4000, 5, p, 2);
  add_boundary_samples(a, 2000, 5, p, 1);
  add_boundary_samples(b, 2000, 5, p, 2);
  REQUIRE(a.size() == 6000);
  REQUIRE(a.adaptive_count == 2000);
  REQUIRE(a.hash() == b.hash());
  label_margins(a, 2);
  double uniform_abs = 0, adaptive_abs = 0;
  for (std::size_t i = 0; i < a.uniform_count; ++i) uniform_abs += std::fabs(a.margin[i]);
  for (std::size_t i = a.uniform_count; i < a.size(); ++i) adaptive_abs += std::fabs(a.margin[i]);
  uniform_abs /= double(a.uniform_count);
  adaptive_abs /= double(a.adaptive_count);
  // The boundary points sit much closer to the other class than uniform ones do.
  CHECK(adaptive_abs < 0.2 * uniform_abs);
  // Both classes are represented among them (bisection straddles the boundary).
  std::size_t valid = 0;
  for (std::size_t i = a.uniform_count; i < a.size(); ++i) valid += a.valid(i);
  CHECK(valid > 300);
  CHECK(valid < 1700);
}

TEST_CASE("datasets round-trip through .npy + JSON and bad files are refused", "[data]") {
  const std::string dir = temp_dir("dataset");
  Dataset ds = sample_uniform(500, 9, sim::Params{}, 2);
  label_margins(ds, 2);
  save_dataset(dir, ds, sim::Params{});
  const Dataset back = load_dataset(dir);
  REQUIRE(back.hash() == ds.hash());
  REQUIRE(back.seed == 9);
  REQUIRE(back.margin.size() == 500);

  SECTION("truncated array") {
    const auto path = dir + "/inputs.npy";
    std::filesystem::resize_file(path, std::filesystem::file_size(path) - 8);
    try {
      load_dataset(dir);
      FAIL("truncated file accepted");
    } catch (const std::exception& e) {
      CHECK(std::string(e.what()).find("inputs.npy: truncated") != std::string::npos);
    }
  }
  SECTION("arrays of different datasets") {
    Dataset other = sample_uniform(400, 9, sim::Params{}, 2);
    write_npy(dir + "/status.npy", other.status.data(), other.size());
    try {
      load_dataset(dir);
      FAIL("mismatched file accepted");
    } catch (const std::exception& e) {
      CHECK(std::string(e.what()).find("status.npy: array has 400 rows, expected 500") != std::string::npos);
    }
  }
  SECTION("same shape, different content") {
    Dataset other = sample_uniform(500, 10, sim::Params{}, 2);
    write_npy(dir + "/inputs.npy", other.inputs.data()->data(), 500, 4);
    try {
      load_dataset(dir);
      FAIL("modified file accepted");
    } catch (const std::exception& e) {
      CHECK(std::string(e.what()).find("does not match dataset.json") != std::string::npos);
    }
  }
  SECTION("wrong dtype") {
    std::vector<double> wrong(500, 0.0);
    write_npy(dir + "/status.npy", wrong.data(), 500, 1);
    CHECK_THROWS_WITH(load_dataset(dir), Catch::Contains("dtype is '<f8', expected '|u1'"));
  }
  SECTION("not a dataset") { CHECK_THROWS_WITH(load_dataset(dir + "/nope"), Catch::Contains("cannot open")); }
  std::filesystem::remove_all(dir);
}

TEST_CASE("npy files carry a numpy-readable header", "[data]") {
  const std::string dir = temp_dir("npy");
  std::filesystem::create_directories(dir);
  const double v[6] = {1, 2, 3, 4, 5, 6};
  write_npy(dir + "/a.npy", v, 2, 3);
  std::ifstream f(dir + "/a.npy", std::ios::binary);
  std::string head(128, '\0');
  f.read(head.data(), 128);
  CHECK(head.substr(1, 5) == "NUMPY");
  CHECK(head.find("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }") != std::string::npos);
  CHECK(head[127] == '\n');  // header padded to 128 bytes
  std::size_t rows = 0;
  const auto back = read_npy_f8(dir + "/a.npy", 3, SIZE_MAX, &rows);
  CHECK(rows == 2);
  CHECK(back == std::vector<double>(v, v + 6));
  std::filesystem::remove_all(dir);
}
