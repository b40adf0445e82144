// The runner of the bare-metal test images (the self-test image and the planner-only image):
// parses the semihosting command line, runs the selected checks, then (under -icount) the
// calibration and the selected measurements, prints the stack high-water mark and returns
// the number of failures (the image's exit status).
//
// Command line (semihosting, QEMU: -semihosting-config enable=on,target=native,arg=...):
//   icount=S       the image runs under `-icount shift=S`: calibrate the instruction counter
//                  and run the measurements (otherwise only the checks run)
//   only=PREFIX    run only the checks whose name starts with PREFIX (e.g. only=planner)
//   skip=PREFIX    skip the checks whose name starts with PREFIX
//   nochecks       run no checks (with icount=S: calibration and measurements only)
//   tasks=K        task count for the measurements that take one (e.g. the deadline sweep)
#include "runner.hpp"

#include <cstring>

#include "fmp/cortex_m/insn_counter.hpp"
#include "fmp/cortex_m/semihosting.hpp"
#include "fmp/cortex_m/stack.hpp"
#include "fmp/cortex_m/text.hpp"

namespace fmp::selftest {
namespace {

using fmp::cortex_m::Line;

struct Options {
  int icount_shift = -1;  // -1: no icount=
  bool checks = true;
  char only[32] = {};
  char skip[32] = {};
};

// Copies the value of "key=" (up to the next space) into out; false if key= is absent.
bool option_value(const char* cmdline, const char* key, char* out, std::size_t size) {
  const char* p = std::strstr(cmdline, key);
  if (p == nullptr) return false;
  p += std::strlen(key);
  std::size_t n = 0;
  while (*p != '\0' && *p != ' ' && n + 1 < size) out[n++] = *p++;
  out[n] = '\0';
  return true;
}

bool starts_with(const char* s, const char* prefix) {
  return std::strncmp(s, prefix, std::strlen(prefix)) == 0;
}

bool selected(const Options& o, const char* name) {
  if (o.only[0] != '\0' && !starts_with(name, o.only)) return false;
  if (o.skip[0] != '\0' && starts_with(name, o.skip)) return false;
  return true;
}

// icount=S on the command line; -1 if absent.
int icount_shift_from_cmdline(const char* cmdline) {
  const char* p = std::strstr(cmdline, "icount=");
  if (p == nullptr) return -1;
  p += 7;
  int s = 0;
  bool any = false;
  while (*p >= '0' && *p <= '9') {
    s = s * 10 + (*p++ - '0');
    any = true;
  }
  return any && s <= 10 ? s : -1;
}

// Exactly 2 * n instructions (subs + bne per iteration).
__attribute__((noinline)) void spin(std::uint32_t n) {
  __asm__ volatile(
      "1: subs %0, %0, #1\n\t"
      "bne 1b"
      : "+r"(n)
      :
      : "cc");
}

// Measures the counter's own overhead and checks it against a loop of known length.
int calibrate(MeterConfig& config) {
  const auto empty = fmp::cortex_m::CmsdkTimerCounter::measure([] {});
  config.overhead = empty.ticks;
  constexpr std::uint32_t kIterations = 100000;
  const auto span = fmp::cortex_m::CmsdkTimerCounter::measure([] { spin(kIterations); });
  const std::uint32_t ticks = span.ticks - config.overhead;
  const std::uint64_t measured = Meter::ticks_to_instructions(ticks, config.icount_shift);
  const std::uint64_t expected = 2u * kIterations;
  const std::uint64_t diff = measured > expected ? measured - expected : expected - measured;
  // Allowed: a tick of quantisation either way and the call/return of spin().
  const std::uint64_t allowed = 2 * Meter::ticks_to_instructions(1, config.icount_shift) + 16;
  // The same loop on SysTick (24 bit), to show the two 25 MHz counters agree.
  const auto systick = fmp::cortex_m::SysTickCounter::measure([] { spin(kIterations); });
  const bool ok = !span.overflow && !empty.overflow && diff <= allowed;
  Line line;
  line << (ok ? "PASS" : "FAIL") << " icount.calibration: " << measured
       << " instructions measured for a loop of " << expected << " (overhead " << config.overhead
       << " ticks, allowed error " << allowed << "); SysTick: "
       << Meter::ticks_to_instructions(systick.ticks, config.icount_shift);
  line.flush();
  return ok ? 0 : 1;
}

}  // namespace

int run_image(const char* banner, const Check* checks, std::size_t check_count,
              const Measurement* measurements, std::size_t measurement_count) {
  char cmdline[160];
  if (!fmp::cortex_m::semihosting::get_cmdline(cmdline, sizeof cmdline)) cmdline[0] = '\0';
  Options options;
  options.icount_shift = icount_shift_from_cmdline(cmdline);
  options.checks = std::strstr(cmdline, "nochecks") == nullptr;
  option_value(cmdline, "only=", options.only, sizeof options.only);
  option_value(cmdline, "skip=", options.skip, sizeof options.skip);

  Line line;
  line << banner << "; args: " << cmdline;
  line.flush();

  int failures = 0;
  int count = 0;
  for (std::size_t i = 0; i < check_count; ++i) {
    const Check& check = checks[i];
    if (!options.checks || !selected(options, check.name)) continue;
    Checker c(check.name);
    check.run(c);
    failures += c.failures();
    count += c.count();
    line << (c.failures() == 0 ? "PASS " : "FAIL ") << check.name << " (" << c.count()
         << " expectations, " << c.failures() << " failed)";
    line.flush();
  }

  const int shift = options.icount_shift;
  if (shift >= 0) {
    fmp::cortex_m::SysTickCounter::enable();
    fmp::cortex_m::CmsdkTimerCounter::enable();
    line << "icount mode: -icount shift=" << shift << ", SysTick at 25 MHz = "
         << static_cast<unsigned>(Meter::ticks_to_instructions(1, shift))
         << " instructions per tick (TIMER0, 32 bit); DWT CYCCNT "
         << (fmp::cortex_m::dwt_cycle_counter_works() ? "counts" : "does not count (QEMU)");
    line.flush();
    MeterConfig config;
    config.icount = true;
    config.icount_shift = shift;
    char tasks[12] = {};
    if (option_value(cmdline, "tasks=", tasks, sizeof tasks)) {
      int k = 0;
      bool digits = tasks[0] != '\0';
      for (const char* c = tasks; *c != '\0'; ++c) {
        if (*c < '0' || *c > '9' || k > 100000000) digits = false;
        else k = 10 * k + (*c - '0');
      }
      if (!digits || k == 0) {
        ++failures;
        line << "FAIL options: tasks=" << tasks << " is not a positive integer";
        line.flush();
      } else {
        config.tasks = k;
      }
    }
    failures += calibrate(config);
    ++count;
    for (std::size_t i = 0; i < measurement_count; ++i) {
      const Measurement& measurement = measurements[i];
      if (!selected(options, measurement.name)) continue;
      Meter m(measurement.name, config);
      measurement.run(m);
      failures += m.failures();
    }
  }

  const std::size_t high_water = fmp::cortex_m::stack_high_water_bytes();
  const std::size_t reserved = fmp::cortex_m::stack_size_bytes();
  line << "stack: high-water " << static_cast<unsigned>(high_water) << " of "
       << static_cast<unsigned>(reserved) << " bytes";
  line.flush();
  // No painted word left: the stack reached its limit and (growing down from the top, right
  // after .bss) has most likely overwritten static data; every result above is suspect.
  ++count;
  if (high_water >= reserved) {
    ++failures;
    line << "FAIL stack: overflow (high-water mark = the reserved " << static_cast<unsigned>(reserved)
         << " bytes; raise STACK_SIZE in fmp_cortex_m_image())";
    line.flush();
  }
  line << "RESULT: " << (failures == 0 ? "PASS" : "FAIL") << " (" << count << " expectations, "
       << failures << " failed)";
  line.flush();
  return failures > 125 ? 125 : failures;
}

}  // namespace fmp::selftest
