// Fuzzes the .npy readers (host_tools/data/npy.hpp) through their path API: the input is the
// file, written to a per-process scratch file, read as float64 (1-D and with a few column
// counts) and as uint8. Bad files must be refused with NpyError; any other exception escapes
// and is a finding. An array that reads must have the size its shape says and survive a
// write/read round trip bit for bit.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "data/npy.hpp"
#include "fuzz_support.hpp"

using namespace fmp::data;

namespace {
constexpr std::size_t kAnyRows = std::numeric_limits<std::size_t>::max();

void check_f8(const std::string& path, fmp::fuzz::ScratchFile& out, std::size_t cols) {
  std::vector<double> v;
  std::size_t rows = 0;
  try {
    v = read_npy_f8(path, cols, kAnyRows, &rows);
  } catch (const NpyError&) {
    return;
  }
  const std::size_t width = cols == 0 ? 1 : cols;
  // Division, not rows * width: a shape whose element count wraps must not pass as small.
  FMP_FUZZ_CHECK(v.size() % width == 0 && v.size() / width == rows);
  if (cols == 0) return;  // the writer makes 2-D float64 arrays only
  write_npy(out.path(), v.data(), rows, cols);
  std::size_t rows_again = 0;
  const std::vector<double> again = read_npy_f8(out.path(), cols, rows, &rows_again);
  FMP_FUZZ_CHECK(rows_again == rows && again.size() == v.size());
  FMP_FUZZ_CHECK(v.empty() || std::memcmp(again.data(), v.data(), v.size() * sizeof(double)) == 0);
}

void check_u1(const std::string& path, fmp::fuzz::ScratchFile& out) {
  std::vector<std::uint8_t> v;
  try {
    v = read_npy_u1(path, kAnyRows);
  } catch (const NpyError&) {
    return;
  }
  write_npy(out.path(), v.data(), v.size());
  FMP_FUZZ_CHECK(read_npy_u1(out.path(), v.size()) == v);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fmp::fuzz::ScratchFile input(".npy");
  static fmp::fuzz::ScratchFile rewritten(".rewritten.npy");
  const std::string& path = input.write(data, size);
  for (std::size_t cols : {0, 1, 2, 3, 4, 7}) check_f8(path, rewritten, cols);
  check_u1(path, rewritten);
  return 0;
}
