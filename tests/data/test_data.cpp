// Sampling, boundary sampling, k-d tree margin labels and dataset storage.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <sys/resource.h>
#include <unistd.h>

#include "data/dataset.hpp"
#include "data/npy.hpp"
#include "../support/address_space_cap.hpp"

using namespace fmp;
using namespace fmp::data;

namespace {
const robot::Model kPaper = robot::nondimensional(robot::builtin());
// The paper's W (spec §6), written out: the labels must use the robot's weights.
constexpr std::array<double, 4> kPaperWeights{6.25, 0.25, 0.309, 2.5};
double weighted_distance(const Pair& a, const Pair& b) {
  double s = 0;
  for (int d = 0; d < 4; ++d) s += kPaperWeights[d] * (a[d] - b[d]) * (a[d] - b[d]);
  return std::sqrt(s);
}
// The NpyError a read throws ("no error" / "not an NpyError: ..." otherwise).
template <class F>
std::string npy_error_of(F read) {
  try {
    read();
  } catch (const NpyError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not an NpyError: ") + e.what();
  }
  return "no error";
}
std::string temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("fmp_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  return p.string();
}
}  // namespace

TEST_CASE("uniform samples are seeded and independent of the thread count", "[data]") {
  const robot::Model& p = kPaper;
  const Dataset a = sample_uniform(3000, 7, p, 1), b = sample_uniform(3000, 7, p, 2);
  REQUIRE(a.hash() == b.hash());
  const Dataset c = sample_uniform(3000, 8, p, 2);
  REQUIRE(a.hash() != c.hash());
  for (const auto& x : a.inputs) REQUIRE(kPaper.contains(x[0], x[1], x[2], x[3]));
  // Labels follow the simulator.
  for (std::size_t i = 0; i < 50; ++i) {
    const auto r = sim::step(p.params, a.inputs[i][0], a.inputs[i][1], a.inputs[i][2], a.inputs[i][3]);
    REQUIRE(static_cast<int>(a.status[i]) == static_cast<int>(r.status));
    if (a.valid(i)) REQUIRE(a.next[i][1] == r.y1);
  }
}

TEST_CASE("k-d tree margins agree with a brute-force search", "[data]") {
  Dataset ds = sample_uniform(1500, 3, kPaper, 2);
  label_margins(ds, kPaper.margin_weights, 2);
  for (std::size_t i = 0; i < ds.size(); ++i) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < ds.size(); ++j)
      if (ds.valid(j) != ds.valid(i)) best = std::min(best, weighted_distance(ds.inputs[i], ds.inputs[j]));
    const double expect = ds.valid(i) ? best : -best;
    REQUIRE(ds.margin[i] == Approx(expect).margin(1e-12));
  }
}

TEST_CASE("boundary samples land near the boundary and are deterministic", "[data]") {
  const robot::Model& p = kPaper;
  Dataset a = sample_uniform(4000, 5, p, 1);
  Dataset b = sample_uniform(4000, 5, p, 2);
  add_boundary_samples(a, 2000, 5, p, 1);
  add_boundary_samples(b, 2000, 5, p, 2);
  REQUIRE(a.size() == 6000);
  REQUIRE(a.adaptive_count == 2000);
  REQUIRE(a.hash() == b.hash());
  label_margins(a, kPaper.margin_weights, 2);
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
  Dataset ds = sample_uniform(500, 9, kPaper, 2);
  label_margins(ds, kPaper.margin_weights, 2);
  save_dataset(dir, ds, robot::builtin());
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
    Dataset other = sample_uniform(400, 9, kPaper, 2);
    write_npy(dir + "/status.npy", other.status.data(), other.size());
    try {
      load_dataset(dir);
      FAIL("mismatched file accepted");
    } catch (const std::exception& e) {
      CHECK(std::string(e.what()).find("status.npy: array has 400 rows, expected 500") != std::string::npos);
    }
  }
  SECTION("same shape, different content") {
    Dataset other = sample_uniform(500, 10, kPaper, 2);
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

TEST_CASE("npy readers refuse malformed headers with NpyError, before allocating", "[data]") {
  // Found by fuzz_npy (tests/fuzz/corpus/npy/regression_*): shape entries went through
  // std::stoull (std::invalid_argument on garbage, "-1" read as 2^64 - 1), a header length
  // from the file sized a string before it was checked against the file, and a shape whose
  // byte count wraps around 2^64 passed the size check as a small array.
  const std::string dir = temp_dir("npy_bad");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/bad.npy";
  auto write_file = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  };
  auto v1_file = [&](const std::string& shape, const std::string& descr, std::size_t data_bytes) {
    const std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }\n";
    std::string f = std::string("\x93NUMPY\x01\x00", 8);
    f += static_cast<char>(dict.size() & 0xFF);
    f += static_cast<char>(dict.size() >> 8);
    return write_file(f + dict + std::string(data_bytes, '\0'));
  };
  for (const char* shape : {"(abc,)", "(-1,)", "(99999999999999999999,)", "(3 x,)"}) {
    v1_file(shape, "|u1", 3);
    CHECK_THAT(npy_error_of([&] { read_npy_u1(path, SIZE_MAX); }), Catch::Contains("bad shape entry"));
  }
  // (329406144173384851, 7) float64: 2^64 + 40 bytes, i.e. 40 modulo 2^64.
  v1_file("(329406144173384851, 7)", "<f8", 40);
  CHECK_THAT(npy_error_of([&] { read_npy_f8(path, 7, SIZE_MAX); }), Catch::Contains("is too large"));
  // Version 2: a 4-byte header length, here 4 GB in a 16-byte file.
  write_file(std::string("\x93NUMPY\x02\x00\x00\xff\xff\xff{'de", 16));
  fmp::test::with_address_space_cap([&] {
    CHECK_THAT(npy_error_of([&] { read_npy_u1(path, SIZE_MAX); }), Catch::Contains("truncated header"));
  });
  std::filesystem::remove_all(dir);
}
