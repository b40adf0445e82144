// Helpers shared by the libFuzzer harnesses: a byte cursor over the fuzz input, a check that
// crashes (so a violated invariant is a finding), and a per-process scratch file for the
// readers that only take a path.
#pragma once
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace fmp::fuzz {

// Prints the violated invariant, then aborts: libFuzzer saves the input as a crash.
[[noreturn]] inline void invariant_failed(const char* what, const char* file, int line) {
  std::fprintf(stderr, "fuzz invariant violated: %s (%s:%d)\n", what, file, line);
  std::abort();
}
#define FMP_FUZZ_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::fmp::fuzz::invariant_failed(#cond, __FILE__, __LINE__))

// Reads the input front to back; past the end every read yields zero, so a short input is
// still a complete (if dull) scenario.
class ByteCursor {
 public:
  ByteCursor(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return empty() ? 0 : size_ - pos_; }
  std::uint8_t u8() { return empty() ? 0 : data_[pos_++]; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(u16()) | (static_cast<std::uint32_t>(u16()) << 16); }
  // A value in [lo, hi] (inclusive) from one 16-bit read.
  double unit_range(double lo, double hi) { return lo + (hi - lo) * (u16() / 65535.0); }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

// A file that holds the current input, for APIs that take a path. One per process (libFuzzer
// workers are processes), in $TMPDIR, else /dev/shm (memory: fuzz_model_file ran 3x faster
// than on disk), else /tmp; removed at exit.
class ScratchFile {
 public:
  explicit ScratchFile(const char* suffix) {
    const char* dir = std::getenv("TMPDIR");
    std::string base = dir && *dir ? dir : "";
    if (base.empty()) base = ::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    // The pid keeps concurrent runs apart; zero-padded, so the path (which error messages
    // quote) has the same length in every run and a seeded run takes the same branches.
    char pid[16];
    std::snprintf(pid, sizeof pid, "%010ld", static_cast<long>(::getpid()));
    path_ = base + "/fmp_fuzz_" + pid + suffix;
  }
  ~ScratchFile() { std::remove(path_.c_str()); }
  const std::string& write(const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) invariant_failed("scratch file could not be written", __FILE__, __LINE__);
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace fmp::fuzz
