// Fuzzes the CSV reader (host_tools/common/csv.hpp): run_csv_filter against a plain
// CsvNumberReader loop over the same text, plus split_fields and parse_finite on every line.
//
// Input: one control byte (column count 1-4, thread count 1-2), then the CSV text.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "common/csv.hpp"
#include "fuzz_support.hpp"

using namespace fmp::host;

namespace {

std::string format_row(const std::vector<double>& row) {
  std::vector<std::string> parts;
  for (double v : row) parts.push_back(format_double(v));
  return join(parts);
}

void check_fields(const std::string& line, std::size_t line_no) {
  const std::vector<std::string> fields = split_fields(line);
  std::size_t commas = 0;
  for (char c : line) commas += c == ',' ? 1 : 0;
  FMP_FUZZ_CHECK(fields.size() == commas + 1);
  for (const std::string& f : fields) {
    FMP_FUZZ_CHECK(f.find(',') == std::string::npos);
    try {
      const double v = parse_finite(f, line_no, "x");
      FMP_FUZZ_CHECK(std::isfinite(v));
      // Accepted text is a number and nothing else: strtod reads all of it.
      char* end = nullptr;
      const double again = std::strtod(f.c_str(), &end);
      FMP_FUZZ_CHECK(end == f.c_str() + f.size());
      FMP_FUZZ_CHECK(again == v);
    } catch (const CsvError& e) {
      FMP_FUZZ_CHECK(e.line() == line_no && e.field() == "x");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const std::vector<std::string> kAllNames{"y", "xd", "alpha", "dL"};
  const std::vector<std::string> names(kAllNames.begin(), kAllNames.begin() + 1 + (data[0] & 3u));
  const unsigned threads = 1 + ((data[0] >> 2) & 1u);
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);

  // What the filter must produce: the rows a reader returns before its first error.
  std::string expected = "out\n";
  bool reader_failed = false;
  std::string reader_error;
  {
    std::istringstream in(text);
    CsvNumberReader reader(in, names);
    std::vector<double> row;
    try {
      while (reader.next(row)) {
        FMP_FUZZ_CHECK(row.size() == names.size());
        for (double v : row) FMP_FUZZ_CHECK(std::isfinite(v));
        expected += format_row(row) + '\n';
      }
    } catch (const CsvError& e) {
      reader_failed = true;
      reader_error = e.what();
      FMP_FUZZ_CHECK(e.line() >= 1 && e.line() == reader.line());
    }
  }

  std::istringstream in(text);
  std::ostringstream out, err;
  const int rc = run_csv_filter(in, out, err, "fuzz", names, "out", format_row, threads);
  FMP_FUZZ_CHECK(rc == (reader_failed ? 1 : 0));
  FMP_FUZZ_CHECK(out.str() == expected);
  FMP_FUZZ_CHECK(err.str() == (reader_failed ? "fuzz: " + reader_error + "\n" : std::string()));

  std::istringstream lines(text);
  std::size_t line_no = 0;
  for (std::string line; std::getline(lines, line);) check_fields(line, ++line_no);
  return 0;
}
