// The one CSV reader/writer every command-line tool uses, with the same error rules:
// an optional header line with exactly the expected names, comma-separated finite
// numbers, and on the first malformed row an error naming the line and the field.
#pragma once
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

namespace fmp::host {

// A malformed input row. what() reads "line L, field 'NAME': why" (or "line L: why").
class CsvError : public std::runtime_error {
 public:
  CsvError(std::size_t line, std::string field, const std::string& why);
  std::size_t line() const noexcept { return line_; }
  const std::string& field() const noexcept { return field_; }

 private:
  std::size_t line_;
  std::string field_;
};

// Reads rows of finite numbers with fixed column names from a stream.
class CsvNumberReader {
 public:
  CsvNumberReader(std::istream& in, std::vector<std::string> names);
  // Reads the next data row into `row`. Returns false at end of input; throws CsvError on a
  // malformed row (wrong field count, not a number, NaN or infinite, wrong header).
  bool next(std::vector<double>& row);
  std::size_t line() const noexcept { return line_; }
  const std::vector<std::string>& names() const noexcept { return names_; }

 private:
  std::istream& in_;
  std::vector<std::string> names_;
  std::size_t line_ = 0;
  bool seen_data_or_header_ = false;
  std::string text_;
};

// Splits "a,b,c" into fields (no quoting: the tools exchange numbers only).
std::vector<std::string> split_fields(const std::string& line);
// Parses one field as a finite double; throws CsvError naming `line` and `name`.
double parse_finite(const std::string& text, std::size_t line, const std::string& name);
// Shortest text that round-trips the double exactly ("%.17g").
std::string format_double(double v);
// Joins strings with commas.
std::string join(const std::vector<std::string>& parts);

// Streams rows through `fn` in chunks, in parallel for large inputs, output in input order.
// Writes `out_header` first. On a malformed row, every row before it is written, the error
// goes to `err` prefixed with `tool`, and the return value is 1; otherwise 0.
// `fn` must be thread-safe; it returns one output line without the newline.
int run_csv_filter(std::istream& in, std::ostream& out, std::ostream& err,
                   const std::string& tool, const std::vector<std::string>& in_names,
                   const std::string& out_header,
                   const std::function<std::string(const std::vector<double>&)>& fn,
                   unsigned threads = 0);

// Number of worker threads to use: `requested`, or the hardware's when 0 (at least 1).
unsigned resolve_threads(unsigned requested);

// Runs fn(i) for i in [0, n) over `threads` workers, each taking contiguous blocks.
// Results must be written into per-index slots by fn, so the outcome is independent of the
// thread count.
void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn);

}  // namespace fmp::host
