// Cortex-M7 startup for the mps2-an500 images: vector table, reset handler, fault
// handlers and the few C/C++ runtime hooks a no-heap, no-exceptions image needs.
//
// Reset sequence (Reset_Handler, in assembly because nothing may run before the FPU is on):
//   1. enable CP10/CP11 (the FPU) in CPACR, DSB + ISB
//   2. paint the whole main stack with kStackPaint (for the high-water mark)
//   3. fmp_cortex_m_init(): copy .data from flash, zero .bss, run the init arrays
//   4. main(); its return value is the exit status (semihosting SYS_EXIT_EXTENDED)
// The startup writes memory no C++ object owns yet (.data, .bss, the stack): this is the
// one documented exception to "no global mutable state".
#include <cstdint>

#include "fmp/cortex_m/semihosting.hpp"
#include "fmp/cortex_m/stack.hpp"
#include "fmp/cortex_m/text.hpp"

extern "C" {
// Linker script symbols.
extern std::uint32_t __data_load__[];
extern std::uint32_t __data_start__[];
extern std::uint32_t __data_end__[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];
using InitFn = void (*)();
extern InitFn __preinit_array_start[];
extern InitFn __preinit_array_end[];
extern InitFn __init_array_start[];
extern InitFn __init_array_end[];

void Reset_Handler();
void fmp_cortex_m_init();
[[noreturn]] void fmp_cortex_m_exit(int status);
void Default_Handler();
}

namespace {

[[noreturn]] void fatal(const char* what, std::uint32_t detail) noexcept {
  fmp::cortex_m::Line line;
  line << "FATAL: " << what << ' ';
  line.hex(detail);
  line.flush();
  fmp::cortex_m::semihosting::exit(134);
}

std::uint32_t ipsr() noexcept {
  std::uint32_t v;
  __asm__ volatile("mrs %0, ipsr" : "=r"(v));
  return v;
}

struct VectorTable {
  const void* initial_sp;
  void (*handlers[15 + 32])();  // 15 system exceptions, then the first 32 interrupts
};

constexpr int kSystemVectors = 15;
constexpr int kIrqVectors = 32;

template <int... I>
struct Seq {};
template <int N, int... I>
struct MakeSeq : MakeSeq<N - 1, N - 1, I...> {};
template <int... I>
struct MakeSeq<0, I...> {
  using type = Seq<I...>;
};
template <int... I>
constexpr VectorTable make_table(Seq<I...>) {
  // 1: Reset; all others: Default_Handler (reports the exception number and exits).
  return VectorTable{__stack_top__, {(I == 0 ? Reset_Handler : Default_Handler)...}};
}

}  // namespace

// The vector table at address 0 (VTOR reset value): initial MSP, then the handlers.
extern const VectorTable fmp_vector_table;
__attribute__((section(".isr_vector"), used)) const VectorTable fmp_vector_table =
    make_table(MakeSeq<kSystemVectors + kIrqVectors>::type{});

extern "C" {

__attribute__((naked, noreturn)) void Reset_Handler() {
  __asm__ volatile(
      // 1. FPU: CPACR |= CP10, CP11 full access.
      "movw r0, #0xED88\n\t"
      "movt r0, #0xE000\n\t"
      "ldr r1, [r0]\n\t"
      "orr r1, r1, #(0xF << 20)\n\t"
      "str r1, [r0]\n\t"
      "dsb\n\t"
      "isb\n\t"
      // 2. Paint [__stack_limit__, sp) (sp = __stack_top__ at reset).
      "movw r0, #:lower16:__stack_limit__\n\t"
      "movt r0, #:upper16:__stack_limit__\n\t"
      "mov r1, sp\n\t"
      "movw r2, #:lower16:%c0\n\t"
      "movt r2, #:upper16:%c0\n\t"
      "1:\n\t"
      "cmp r0, r1\n\t"
      "bhs 2f\n\t"
      "str r2, [r0], #4\n\t"
      "b 1b\n\t"
      "2:\n\t"
      // 3, 4.
      "bl fmp_cortex_m_init\n\t"
      "bl main\n\t"
      "b fmp_cortex_m_exit\n\t"
      :
      : "i"(fmp::cortex_m::kStackPaint));
}

void fmp_cortex_m_init() {
  const volatile std::uint32_t* src = __data_load__;
  for (volatile std::uint32_t* dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (volatile std::uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0;
  for (InitFn* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (InitFn* f = __init_array_start; f < __init_array_end; ++f) (*f)();
}

void fmp_cortex_m_exit(int status) { fmp::cortex_m::semihosting::exit(status); }

void Default_Handler() {
  // CFSR (configurable fault status) helps with Hard/Mem/Bus/Usage faults.
  const std::uint32_t cfsr = *reinterpret_cast<volatile std::uint32_t*>(0xE000ED28u);
  fmp::cortex_m::Line line;
  line << "FATAL: exception " << ipsr() << " CFSR ";
  line.hex(cfsr);
  line.flush();
  fmp::cortex_m::semihosting::exit(135);
}

// ---- C / C++ runtime hooks (newlib's versions would pull in stdio, signals or a heap) ----
[[noreturn]] void abort() { fatal("abort", 0); }
[[noreturn]] void _exit(int status) { fmp::cortex_m::semihosting::exit(status); }
[[noreturn]] void __assert_func(const char* file, int line, const char*, const char* expr) {
  fmp::cortex_m::Line out;
  out << "FATAL: assertion failed: " << expr << " at " << file << ':' << line;
  out.flush();
  fmp::cortex_m::semihosting::exit(134);
}
[[noreturn]] void __cxa_pure_virtual() { fatal("pure virtual call", 0); }
// Static destructors are never registered or run (the image ends through semihosting).
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
int __aeabi_atexit(void*, void (*)(void*), void*) { return 0; }
int atexit(void (*)()) { return 0; }
void* const __dso_handle = nullptr;

}  // extern "C"
