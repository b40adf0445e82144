#include "data/npy.hpp"

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace fmp::data {

namespace {
const char kMagic[] = "\x93NUMPY";

void write_header(std::ofstream& f, const std::string& descr, const std::string& shape) {
  std::string dict = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
  // Magic (6) + version (2) + length (2) + dict + '\n' must be a multiple of 64.
  std::size_t total = 10 + dict.size() + 1;
  dict.append((64 - total % 64) % 64, ' ');
  dict += '\n';
  f.write(kMagic, 6);
  const char version[2] = {1, 0};
  f.write(version, 2);
  const std::uint16_t len = static_cast<std::uint16_t>(dict.size());
  const char le[2] = {static_cast<char>(len & 0xff), static_cast<char>(len >> 8)};
  f.write(le, 2);
  f.write(dict.data(), static_cast<std::streamsize>(dict.size()));
}

std::ofstream open_out(const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw NpyError(path + ": cannot open for writing");
  return f;
}

struct Header {
  std::string descr;
  bool fortran = false;
  std::vector<std::size_t> shape;
  std::size_t data_offset = 0;
};

Header read_header(std::ifstream& f, const std::string& path) {
  char magic[6];
  if (!f.read(magic, 6) || std::memcmp(magic, kMagic, 6) != 0)
    throw NpyError(path + ": not a .npy file (bad magic)");
  char version[2];
  if (!f.read(version, 2)) throw NpyError(path + ": truncated header");
  std::size_t len = 0, prefix = 0;
  if (version[0] == 1) {
    unsigned char b[2];
    if (!f.read(reinterpret_cast<char*>(b), 2)) throw NpyError(path + ": truncated header");
    len = b[0] | (b[1] << 8);
    prefix = 10;
  } else if (version[0] == 2 || version[0] == 3) {
    unsigned char b[4];
    if (!f.read(reinterpret_cast<char*>(b), 4)) throw NpyError(path + ": truncated header");
    len = b[0] | (b[1] << 8) | (b[2] << 16) | (std::size_t(b[3]) << 24);
    prefix = 12;
  } else {
    throw NpyError(path + ": unsupported .npy version " + std::to_string(int(version[0])));
  }
  // The length is read from the file: check it against the file before allocating for it.
  const std::streampos after_prefix = f.tellg();
  f.seekg(0, std::ios::end);
  const auto file_size = static_cast<std::size_t>(f.tellg());
  f.seekg(after_prefix);
  if (len > file_size - prefix) throw NpyError(path + ": truncated header");
  std::string dict(len, '\0');
  if (!f.read(dict.data(), static_cast<std::streamsize>(len))) throw NpyError(path + ": truncated header");
  Header h;
  h.data_offset = prefix + len;
  auto value_of = [&](const std::string& key) {
    const auto k = dict.find("'" + key + "'");
    if (k == std::string::npos) throw NpyError(path + ": header has no '" + key + "'");
    const auto colon = dict.find(':', k);
    return dict.substr(colon + 1);
  };
  std::string d = value_of("descr");
  const auto q1 = d.find('\''), q2 = d.find('\'', q1 + 1);
  h.descr = d.substr(q1 + 1, q2 - q1 - 1);
  h.fortran = value_of("fortran_order").find("True") < value_of("fortran_order").find(',');
  std::string s = value_of("shape");
  const auto p1 = s.find('('), p2 = s.find(')');
  std::stringstream ss(s.substr(p1 + 1, p2 - p1 - 1));
  for (std::string tok; std::getline(ss, tok, ',');) {
    const auto first = tok.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) continue;
    // Digits only, at most 18 (< 1e18): std::stoull would throw its own exception types on
    // garbage and on overflow, and would take "-1" for 2^64 - 1.
    const std::string digits = tok.substr(first, tok.find_last_not_of(" \t\r\n") - first + 1);
    if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos)
      throw NpyError(path + ": bad shape entry '" + digits + "'");
    h.shape.push_back(std::stoull(digits));
  }
  return h;
}

template <typename T>
std::vector<T> read_body(const std::string& path, const char* descr, const char* descr_alt,
                         std::size_t cols, std::size_t expected_rows, std::size_t* rows_out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw NpyError(path + ": cannot open");
  const Header h = read_header(f, path);
  if (h.descr != descr && h.descr != descr_alt)
    throw NpyError(path + ": dtype is '" + h.descr + "', expected '" + descr + "'");
  if (h.fortran) throw NpyError(path + ": Fortran-ordered arrays are not supported");
  const std::size_t want_dims = cols == 0 ? 1 : 2;
  if (h.shape.size() != want_dims)
    throw NpyError(path + ": array has " + std::to_string(h.shape.size()) + " dimensions, expected " +
                   std::to_string(want_dims));
  if (cols != 0 && h.shape[1] != cols)
    throw NpyError(path + ": array has " + std::to_string(h.shape[1]) + " columns, expected " +
                   std::to_string(cols));
  const std::size_t rows = h.shape[0];
  if (expected_rows != std::numeric_limits<std::size_t>::max() && rows != expected_rows)
    throw NpyError(path + ": array has " + std::to_string(rows) + " rows, expected " +
                   std::to_string(expected_rows) + " (files of one dataset do not match)");
  const std::size_t width = cols == 0 ? 1 : cols;
  // A shape whose byte count wraps around would pass the size check below as a small array.
  if (rows > (std::numeric_limits<std::size_t>::max() - h.data_offset) / sizeof(T) / width)
    throw NpyError(path + ": array of " + std::to_string(rows) + " rows is too large");
  const std::size_t n = rows * width;
  f.seekg(0, std::ios::end);
  const std::size_t size = static_cast<std::size_t>(f.tellg());
  const std::size_t need = h.data_offset + n * sizeof(T);
  if (size != need)
    throw NpyError(path + ": " + (size < need ? "truncated" : "trailing bytes") + ": expected " +
                   std::to_string(need) + " bytes, found " + std::to_string(size));
  f.seekg(static_cast<std::streamoff>(h.data_offset));
  std::vector<T> v(n);
  f.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!f) throw NpyError(path + ": read error");
  if (rows_out) *rows_out = rows;
  return v;
}
}  // namespace

void write_npy(const std::string& path, const double* values, std::size_t rows, std::size_t cols) {
  auto f = open_out(path);
  write_header(f, "<f8", "(" + std::to_string(rows) + ", " + std::to_string(cols) + ")");
  f.write(reinterpret_cast<const char*>(values), static_cast<std::streamsize>(rows * cols * sizeof(double)));
  if (!f) throw NpyError(path + ": write error");
}

void write_npy(const std::string& path, const std::uint8_t* values, std::size_t n) {
  auto f = open_out(path);
  write_header(f, "|u1", "(" + std::to_string(n) + ",)");
  f.write(reinterpret_cast<const char*>(values), static_cast<std::streamsize>(n));
  if (!f) throw NpyError(path + ": write error");
}

std::vector<double> read_npy_f8(const std::string& path, std::size_t cols, std::size_t expected_rows,
                                std::size_t* rows_out) {
  return read_body<double>(path, "<f8", "<f8", cols, expected_rows, rows_out);
}

std::vector<std::uint8_t> read_npy_u1(const std::string& path, std::size_t expected_rows) {
  return read_body<std::uint8_t>(path, "|u1", "<u1", 0, expected_rows, nullptr);
}

std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace fmp::data
