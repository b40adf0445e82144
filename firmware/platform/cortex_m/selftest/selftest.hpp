// The self-test image framework: a table of checks (pass/fail against expectations
// computed on the host or known in closed form) and a table of measurements (instructions
// per call under QEMU -icount). Output goes over semihosting; the image's exit status is
// the number of failed checks (0 = all passed).
//
// Adding a check:   write `void my_check(fmp::selftest::Checker& c)` using c.expect(...),
//                   c.near(...), c.status(...); add {"area.name", my_check} to kChecks in
//                   selftest_main.cpp (declare it in checks.hpp).
// Adding a measurement: write `void my_measure(fmp::selftest::Meter& m)`; do the setup,
//                   then `m.measure("label", [&] { st = solver.solve(result); });` for the part to
//                   count (more than one measure() per function is fine; pass the result to
//                   fmp::selftest::keep() so the work cannot be optimised away); add
//                   {"area.name", my_measure} to kMeasurements.
#pragma once
#include <cstdint>

#include "fmp/cortex_m/insn_counter.hpp"
#include "fmp/cortex_m/text.hpp"
#include "fmp/status.hpp"

namespace fmp::selftest {

// Makes `value` observable to the compiler (the measured work is not dead code).
template <typename T>
inline void keep(const T& value) noexcept {
  __asm__ volatile("" : : "g"(&value) : "memory");
}

class Checker {
 public:
  explicit Checker(const char* check_name) noexcept : name_(check_name) {}

  bool expect(bool ok, const char* what) noexcept {
    ++count_;
    if (!ok) {
      ++failures_;
      cortex_m::Line line;
      line << "  FAIL " << name_ << ": " << what;
      line.flush();
    }
    return ok;
  }
  // |got - want| <= tol.
  bool near(double got, double want, double tol, const char* what) noexcept {
    const double err = got > want ? got - want : want - got;
    const bool ok = err <= tol;  // false for NaN
    ++count_;
    if (!ok) {
      ++failures_;
      cortex_m::Line line;
      line << "  FAIL " << name_ << ": " << what << " got ";
      line.sci(got, 9) << " want ";
      line.sci(want, 9) << " tol ";
      line.sci(tol, 2);
      line.flush();
    }
    return ok;
  }
  bool status(Status got, Status want, const char* what) noexcept {
    ++count_;
    if (got != want) {
      ++failures_;
      cortex_m::Line line;
      line << "  FAIL " << name_ << ": " << what << " status " << to_string(got) << ", want "
           << to_string(want);
      line.flush();
    }
    return got == want;
  }
  // Free-form note printed with the check (e.g. a value worth seeing in the log).
  cortex_m::Line note() const noexcept {
    cortex_m::Line line;
    line << "  note " << name_ << ": ";
    return line;
  }

  int count() const noexcept { return count_; }
  int failures() const noexcept { return failures_; }

 private:
  const char* name_;
  int count_ = 0;
  int failures_ = 0;
};

// How measurements are reported: raw 25 MHz timer ticks (CmsdkTimerCounter), converted to instructions when the image
// knows the -icount shift (see fmp/cortex_m/insn_counter.hpp).
struct MeterConfig {
  bool icount = false;          // run under -icount (instructions are meaningful)
  int icount_shift = 0;         // S in -icount shift=S
  std::uint32_t overhead = 0;   // ticks of an empty measure() (subtracted)
  int tasks = 0;                // tasks=K on the command line: task count of measurements that take one (0: theirs)
};

class Meter {
 public:
  Meter(const char* measurement_name, const MeterConfig& config) noexcept
      : name_(measurement_name), config_(config) {}

  // Runs f() once under the counter; prints and returns the instruction count (or the raw
  // ticks without -icount). Returns 0 and counts a failure if the counter overflowed.
  template <typename F>
  std::uint64_t measure(const char* label, F&& f) noexcept {
    const auto span = cortex_m::CmsdkTimerCounter::measure(f);
    cortex_m::Line line;
    line << "  measure " << name_ << '/' << label << ": ";
    if (span.overflow) {
      ++failures_;
      line << "OVERFLOW (> 2^32 ticks)";
      line.flush();
      return 0;
    }
    const std::uint32_t ticks = span.ticks > config_.overhead ? span.ticks - config_.overhead : 0;
    if (!config_.icount) {
      line << ticks << " SysTick ticks (no -icount: wall-clock based, not instructions)";
      line.flush();
      return ticks;
    }
    const std::uint64_t insns = ticks_to_instructions(ticks, config_.icount_shift);
    line << insns << " instructions (+-" << ticks_to_instructions(1, config_.icount_shift)
         << ", QEMU -icount shift=" << config_.icount_shift << ", not cycles)";
    line.flush();
    return insns;
  }

  // f() under the counter, nothing printed (for statistics over many runs): instructions
  // under -icount, raw ticks otherwise; 0 (and a failure) if the counter overflowed.
  template <typename F>
  std::uint64_t count(F&& f) noexcept {
    const auto span = cortex_m::CmsdkTimerCounter::measure(f);
    if (span.overflow) {
      ++failures_;
      return 0;
    }
    const std::uint32_t ticks = span.ticks > config_.overhead ? span.ticks - config_.overhead : 0;
    return config_.icount ? ticks_to_instructions(ticks, config_.icount_shift) : ticks;
  }
  bool icount() const noexcept { return config_.icount; }
  int icount_shift() const noexcept { return config_.icount_shift; }
  // tasks=K from the command line, else `fallback`.
  int tasks_or(int fallback) const noexcept { return config_.tasks > 0 ? config_.tasks : fallback; }
  const char* name() const noexcept { return name_; }
  // A measurement that could not run (e.g. its setup was refused): a failure, with a line.
  void fail(const char* what) noexcept {
    ++failures_;
    cortex_m::Line line;
    line << "  measure " << name_ << ": FAILED: " << what;
    line.flush();
  }

  // 25 MHz SysTick = 40 ns per tick; 2^shift ns per instruction.
  static std::uint64_t ticks_to_instructions(std::uint64_t ticks, int shift) noexcept {
    return (ticks * 40u) >> shift;
  }
  int failures() const noexcept { return failures_; }

 private:
  const char* name_;
  MeterConfig config_;
  int failures_ = 0;
};

struct Check {
  const char* name;
  void (*run)(Checker&);
};
struct Measurement {
  const char* name;
  void (*run)(Meter&);
};

}  // namespace fmp::selftest
