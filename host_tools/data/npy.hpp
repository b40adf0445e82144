// Minimal NumPy .npy (format 1.0) reading and writing for C-order float64 and uint8 arrays,
// so that datasets open directly in numpy. Readers refuse truncated files, wrong dtypes and
// wrong shapes with an error naming the file and what is wrong.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fmp::data {

struct NpyError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes rows x cols float64 values (row-major).
void write_npy(const std::string& path, const double* values, std::size_t rows, std::size_t cols);
// Writes n uint8 values as a 1-D array.
void write_npy(const std::string& path, const std::uint8_t* values, std::size_t n);

// Reads a float64 array; `cols` = 0 expects a 1-D array, otherwise (rows, cols).
// `expected_rows` = SIZE_MAX accepts any row count.
std::vector<double> read_npy_f8(const std::string& path, std::size_t cols, std::size_t expected_rows,
                                std::size_t* rows_out = nullptr);
std::vector<std::uint8_t> read_npy_u1(const std::string& path, std::size_t expected_rows);

// 64-bit FNV-1a over bytes, for data provenance.
std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h = 0xcbf29ce484222325ULL);

}  // namespace fmp::data
