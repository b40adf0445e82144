#include "common/csv.hpp"

#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <istream>
#include <ostream>
#include <thread>

namespace fmp::host {

namespace {
std::string describe(std::size_t line, const std::string& field, const std::string& why) {
  std::string s = "line " + std::to_string(line);
  if (!field.empty()) s += ", field '" + field + "'";
  return s + ": " + why;
}

void strip(std::string& s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  s.erase(0, i);
}

bool looks_numeric(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end != s.c_str();
}
}  // namespace

CsvError::CsvError(std::size_t line, std::string field, const std::string& why)
    : std::runtime_error(describe(line, field, why)), line_(line), field_(std::move(field)) {}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    std::string f = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    strip(f);
    out.push_back(std::move(f));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double parse_finite(const std::string& text, std::size_t line, const std::string& name) {
  if (text.empty()) throw CsvError(line, name, "empty field, expected a number");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  // strtod stops at an embedded NUL as at the end: compare with the real end of the field.
  if (end == text.c_str() || end != text.c_str() + text.size())
    throw CsvError(line, name, "'" + text + "' is not a number");
  if (std::isnan(v)) throw CsvError(line, name, "NaN is not allowed");
  if (std::isinf(v)) throw CsvError(line, name, "'" + text + "' is not finite");
  return v;
}

std::string format_double(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string join(const std::vector<std::string>& parts) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i) s += ',';
    s += parts[i];
  }
  return s;
}

CsvNumberReader::CsvNumberReader(std::istream& in, std::vector<std::string> names)
    : in_(in), names_(std::move(names)) {}

bool CsvNumberReader::next(std::vector<double>& row) {
  while (std::getline(in_, text_)) {
    ++line_;
    strip(text_);
    if (text_.empty()) continue;  // blank lines carry nothing
    std::vector<std::string> fields = split_fields(text_);
    if (!seen_data_or_header_) {
      seen_data_or_header_ = true;
      if (!looks_numeric(fields[0])) {
        if (fields != names_)
          throw CsvError(line_, "",
                         "header must be exactly '" + join(names_) + "', found '" + text_ + "'");
        continue;
      }
    }
    if (fields.size() != names_.size())
      throw CsvError(line_, "",
                     "expected " + std::to_string(names_.size()) + " fields (" + join(names_) +
                         "), found " + std::to_string(fields.size()));
    row.resize(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) row[i] = parse_finite(fields[i], line_, names_[i]);
    return true;
  }
  return false;
}

unsigned resolve_threads(unsigned requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? hw : 1;
}

void parallel_for(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& fn) {
  threads = resolve_threads(threads);
  if (threads <= 1 || n < 2) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  constexpr std::size_t kBlock = 256;
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (;;) {
      const std::size_t begin = next.fetch_add(kBlock);
      if (begin >= n) return;
      const std::size_t end = begin + kBlock < n ? begin + kBlock : n;
      for (std::size_t i = begin; i < end; ++i) fn(i);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

int run_csv_filter(std::istream& in, std::ostream& out, std::ostream& err, const std::string& tool,
                   const std::vector<std::string>& in_names, const std::string& out_header,
                   const std::function<std::string(const std::vector<double>&)>& fn,
                   unsigned threads) {
  constexpr std::size_t kChunk = 16384;
  CsvNumberReader reader(in, in_names);
  out << out_header << '\n';
  std::vector<std::vector<double>> rows;
  std::vector<std::string> results;
  std::vector<double> row;
  bool failed = false;
  std::string error;
  while (!failed) {
    rows.clear();
    try {
      while (rows.size() < kChunk && reader.next(row)) rows.push_back(row);
    } catch (const CsvError& e) {
      failed = true;
      error = e.what();
    }
    if (rows.empty() && !failed) break;
    results.assign(rows.size(), std::string());
    // Small inputs stay on one thread: spawning costs more than it saves.
    const unsigned use = rows.size() < 512 ? 1u : threads;
    parallel_for(rows.size(), use, [&](std::size_t i) { results[i] = fn(rows[i]); });
    for (const auto& r : results) out << r << '\n';
    if (rows.size() < kChunk && !failed) break;
  }
  out.flush();
  if (failed) {
    err << tool << ": " << error << '\n';
    return 1;
  }
  return 0;
}

}  // namespace fmp::host
