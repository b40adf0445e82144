// Test support: run a reader with the address space capped, so that a file whose header asks
// for a huge allocation fails at once instead of taking the machine's memory.
#pragma once
#include <catch2/catch.hpp>
#include <cstddef>
#include <fstream>
#include <sys/resource.h>
#include <unistd.h>

namespace fmp::test {

// Runs fn with the address space capped 1 GiB above what is mapped now, so that a reader that
// sizes an allocation from a file's header fails at once (bad_alloc) instead of taking the
// machine's memory. AddressSanitizer reserves terabytes for its shadow: there, no cap.
template <class F>
void with_address_space_cap(F fn) {
#if defined(__SANITIZE_ADDRESS__)
  fn();
#else
  rlimit old{};
  REQUIRE(getrlimit(RLIMIT_AS, &old) == 0);
  std::size_t pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  rlimit cap = old;
  cap.rlim_cur = pages * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{1} << 30);
  if (old.rlim_cur != RLIM_INFINITY && old.rlim_cur < cap.rlim_cur) cap.rlim_cur = old.rlim_cur;
  REQUIRE(setrlimit(RLIMIT_AS, &cap) == 0);
  struct Restore {
    rlimit r;
    ~Restore() { setrlimit(RLIMIT_AS, &r); }
  } restore{old};
  fn();
#endif
}

}  // namespace fmp::test
