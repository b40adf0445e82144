// Single-precision multiply-add kernels for ARMv7E-M with an FPv5 FPU (Cortex-M7), used by the
// scalar loop kernels of fmp/mlp.hpp (mlp_detail::affine, transposed, affine_tangent) when
// Scalar is float and the sizes fit. Why assembly: GCC loads every float operand with its own
// vldr, so the C++ loops spend ~2.5 instructions per multiply-add there; one vldmia loads up
// to 20 consecutive weights or inputs, and the kernels below need ~1.2-1.4 instructions per
// multiply-add (QEMU -icount on mps2-an500, 4->64->64->3: forward pass 19.2k -> 13.0k instructions,
// with Jacobian and Hessian 72.1k -> 50.1k). -DFMP_NO_ARM_KERNELS keeps the C++ loops.
// Each kernel keeps two or more independent accumulators per output so that consecutive
// vfma do not wait on each other. Summation order differs from the C++ loops (a
// reassociation; the results agree to float rounding, checked by the self-test image).
// Everything here is inline assembly with the registers it uses declared clobbered; it reads
// memory only through its pointer operands (and writes only its output array).
#pragma once

#if defined(__ARM_ARCH_7EM__) && defined(__ARM_FP) && (__ARM_FP & 4) && !defined(FMP_NO_ARM_KERNELS)
#define FMP_ARM_VFP_KERNELS 1

namespace fmp::mlp_detail::arm {

// r0 = w0 . x, r1 = w1 . x over Cols values (Cols a multiple of 8, Cols >= 8).
template <int Cols>
inline void dot2(const float* w0, const float* w1, const float* x, float& r0, float& r1) noexcept {
  static_assert(Cols % 8 == 0 && Cols >= 8, "dot2: Cols must be a positive multiple of 8");
  int n = Cols / 8;
  float a0, a1;
  __asm__ volatile(
      "vldmia %[x]!, {s0-s7}\n\t"
      "vldmia %[w0]!, {s8-s15}\n\t"
      "vldmia %[w1]!, {s16-s23}\n\t"
      "vmul.f32 s24, s0, s8\n\t"
      "vmul.f32 s26, s0, s16\n\t"
      "vmul.f32 s25, s1, s9\n\t"
      "vmul.f32 s27, s1, s17\n\t"
      "vfma.f32 s24, s2, s10\n\t"
      "vfma.f32 s26, s2, s18\n\t"
      "vfma.f32 s25, s3, s11\n\t"
      "vfma.f32 s27, s3, s19\n\t"
      "vfma.f32 s24, s4, s12\n\t"
      "vfma.f32 s26, s4, s20\n\t"
      "vfma.f32 s25, s5, s13\n\t"
      "vfma.f32 s27, s5, s21\n\t"
      "vfma.f32 s24, s6, s14\n\t"
      "vfma.f32 s26, s6, s22\n\t"
      "vfma.f32 s25, s7, s15\n\t"
      "vfma.f32 s27, s7, s23\n\t"
      "subs %[n], %[n], #1\n\t"
      "beq 2f\n\t"
      "1:\n\t"
      "vldmia %[x]!, {s0-s7}\n\t"
      "vldmia %[w0]!, {s8-s15}\n\t"
      "vldmia %[w1]!, {s16-s23}\n\t"
      "vfma.f32 s24, s0, s8\n\t"
      "vfma.f32 s26, s0, s16\n\t"
      "vfma.f32 s25, s1, s9\n\t"
      "vfma.f32 s27, s1, s17\n\t"
      "vfma.f32 s24, s2, s10\n\t"
      "vfma.f32 s26, s2, s18\n\t"
      "vfma.f32 s25, s3, s11\n\t"
      "vfma.f32 s27, s3, s19\n\t"
      "vfma.f32 s24, s4, s12\n\t"
      "vfma.f32 s26, s4, s20\n\t"
      "vfma.f32 s25, s5, s13\n\t"
      "vfma.f32 s27, s5, s21\n\t"
      "vfma.f32 s24, s6, s14\n\t"
      "vfma.f32 s26, s6, s22\n\t"
      "vfma.f32 s25, s7, s15\n\t"
      "vfma.f32 s27, s7, s23\n\t"
      "subs %[n], %[n], #1\n\t"
      "bne 1b\n\t"
      "2:\n\t"
      "vadd.f32 %[a0], s24, s25\n\t"
      "vadd.f32 %[a1], s26, s27\n\t"
      : [x] "+r"(x), [w0] "+r"(w0), [w1] "+r"(w1), [n] "+r"(n), [a0] "=t"(a0), [a1] "=t"(a1)
      :
      : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "cc", "memory");
  r0 = a0;
  r1 = a1;
}

// out[c] = sum_k w[k] * B[5 k + c], c = 0..4, over Cols values of k (Cols a multiple of 4):
// one row of W times five right-hand sides stored interleaved (B: Cols x 5, row-major).
template <int Cols>
inline void row_dot5(const float* w, const float* b, float* out) noexcept {
  static_assert(Cols % 4 == 0 && Cols >= 4, "row_dot5: Cols must be a positive multiple of 4");
  int n = Cols / 4;
  __asm__ volatile(
      "vldmia %[w]!, {s0-s3}\n\t"
      "vldmia %[b]!, {s4-s23}\n\t"
      "vmul.f32 s24, s0, s4\n\t"
      "vmul.f32 s25, s0, s5\n\t"
      "vmul.f32 s26, s0, s6\n\t"
      "vmul.f32 s27, s0, s7\n\t"
      "vmul.f32 s28, s0, s8\n\t"
      "vfma.f32 s24, s1, s9\n\t"
      "vfma.f32 s25, s1, s10\n\t"
      "vfma.f32 s26, s1, s11\n\t"
      "vfma.f32 s27, s1, s12\n\t"
      "vfma.f32 s28, s1, s13\n\t"
      "vfma.f32 s24, s2, s14\n\t"
      "vfma.f32 s25, s2, s15\n\t"
      "vfma.f32 s26, s2, s16\n\t"
      "vfma.f32 s27, s2, s17\n\t"
      "vfma.f32 s28, s2, s18\n\t"
      "vfma.f32 s24, s3, s19\n\t"
      "vfma.f32 s25, s3, s20\n\t"
      "vfma.f32 s26, s3, s21\n\t"
      "vfma.f32 s27, s3, s22\n\t"
      "vfma.f32 s28, s3, s23\n\t"
      "subs %[n], %[n], #1\n\t"
      "beq 2f\n\t"
      "1:\n\t"
      "vldmia %[w]!, {s0-s3}\n\t"
      "vldmia %[b]!, {s4-s23}\n\t"
      "vfma.f32 s24, s0, s4\n\t"
      "vfma.f32 s25, s0, s5\n\t"
      "vfma.f32 s26, s0, s6\n\t"
      "vfma.f32 s27, s0, s7\n\t"
      "vfma.f32 s28, s0, s8\n\t"
      "vfma.f32 s24, s1, s9\n\t"
      "vfma.f32 s25, s1, s10\n\t"
      "vfma.f32 s26, s1, s11\n\t"
      "vfma.f32 s27, s1, s12\n\t"
      "vfma.f32 s28, s1, s13\n\t"
      "vfma.f32 s24, s2, s14\n\t"
      "vfma.f32 s25, s2, s15\n\t"
      "vfma.f32 s26, s2, s16\n\t"
      "vfma.f32 s27, s2, s17\n\t"
      "vfma.f32 s28, s2, s18\n\t"
      "vfma.f32 s24, s3, s19\n\t"
      "vfma.f32 s25, s3, s20\n\t"
      "vfma.f32 s26, s3, s21\n\t"
      "vfma.f32 s27, s3, s22\n\t"
      "vfma.f32 s28, s3, s23\n\t"
      "subs %[n], %[n], #1\n\t"
      "bne 1b\n\t"
      "2:\n\t"
      "vstmia %[out], {s24-s28}\n\t"
      : [w] "+r"(w), [b] "+r"(b), [n] "+r"(n)
      : [out] "r"(out)
      : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "s28", "cc", "memory");
}

// out[c] = sum_i W[i * Cols + c] * g[i], c = 0..7, over Rows values of i (Rows even): eight
// columns of W' g, W row-major with Cols columns (w points at the block's first column).
template <int Rows, int Cols>
inline void col_dot8(const float* w, const float* g, float* out) noexcept {
  static_assert(Rows % 2 == 0 && Rows >= 2, "col_dot8: Rows must be a positive even number");
  int n = Rows / 2;
  const int stride = Cols * static_cast<int>(sizeof(float));
  __asm__ volatile(
      "vldmia %[g]!, {s8-s9}\n\t"
      "vldm %[w], {s16-s23}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vldm %[w], {s24-s31}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vmul.f32 s0, s16, s8\n\t"
      "vmul.f32 s1, s17, s8\n\t"
      "vmul.f32 s2, s18, s8\n\t"
      "vmul.f32 s3, s19, s8\n\t"
      "vmul.f32 s4, s20, s8\n\t"
      "vmul.f32 s5, s21, s8\n\t"
      "vmul.f32 s6, s22, s8\n\t"
      "vmul.f32 s7, s23, s8\n\t"
      "vfma.f32 s0, s24, s9\n\t"
      "vfma.f32 s1, s25, s9\n\t"
      "vfma.f32 s2, s26, s9\n\t"
      "vfma.f32 s3, s27, s9\n\t"
      "vfma.f32 s4, s28, s9\n\t"
      "vfma.f32 s5, s29, s9\n\t"
      "vfma.f32 s6, s30, s9\n\t"
      "vfma.f32 s7, s31, s9\n\t"
      "subs %[n], %[n], #1\n\t"
      "beq 2f\n\t"
      "1:\n\t"
      "vldmia %[g]!, {s8-s9}\n\t"
      "vldm %[w], {s16-s23}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vldm %[w], {s24-s31}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vfma.f32 s0, s16, s8\n\t"
      "vfma.f32 s1, s17, s8\n\t"
      "vfma.f32 s2, s18, s8\n\t"
      "vfma.f32 s3, s19, s8\n\t"
      "vfma.f32 s4, s20, s8\n\t"
      "vfma.f32 s5, s21, s8\n\t"
      "vfma.f32 s6, s22, s8\n\t"
      "vfma.f32 s7, s23, s8\n\t"
      "vfma.f32 s0, s24, s9\n\t"
      "vfma.f32 s1, s25, s9\n\t"
      "vfma.f32 s2, s26, s9\n\t"
      "vfma.f32 s3, s27, s9\n\t"
      "vfma.f32 s4, s28, s9\n\t"
      "vfma.f32 s5, s29, s9\n\t"
      "vfma.f32 s6, s30, s9\n\t"
      "vfma.f32 s7, s31, s9\n\t"
      "subs %[n], %[n], #1\n\t"
      "bne 1b\n\t"
      "2:\n\t"
      "vstmia %[out], {s0-s7}\n\t"
      : [w] "+r"(w), [g] "+r"(g), [n] "+r"(n)
      : [out] "r"(out), [stride] "r"(stride)
      : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "s28", "s29", "s30", "s31", "cc", "memory");
}

// out[3 c + n] = sum_i W[i * Cols + c] * G[3 i + n], c = 0..3, n = 0..2, over Rows values of i
// (Rows even): four columns of W' G for three right-hand sides (G: Rows x 3, row-major).
template <int Rows, int Cols>
inline void col_dot4x3(const float* w, const float* g, float* out) noexcept {
  static_assert(Rows % 2 == 0 && Rows >= 2, "col_dot4x3: Rows must be a positive even number");
  int n = Rows / 2;
  const int stride = Cols * static_cast<int>(sizeof(float));
  __asm__ volatile(
      "vldmia %[g]!, {s12-s17}\n\t"
      "vldm %[w], {s20-s23}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vldm %[w], {s24-s27}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vmul.f32 s0, s20, s12\n\t"
      "vmul.f32 s1, s20, s13\n\t"
      "vmul.f32 s2, s20, s14\n\t"
      "vmul.f32 s3, s21, s12\n\t"
      "vmul.f32 s4, s21, s13\n\t"
      "vmul.f32 s5, s21, s14\n\t"
      "vmul.f32 s6, s22, s12\n\t"
      "vmul.f32 s7, s22, s13\n\t"
      "vmul.f32 s8, s22, s14\n\t"
      "vmul.f32 s9, s23, s12\n\t"
      "vmul.f32 s10, s23, s13\n\t"
      "vmul.f32 s11, s23, s14\n\t"
      "vfma.f32 s0, s24, s15\n\t"
      "vfma.f32 s1, s24, s16\n\t"
      "vfma.f32 s2, s24, s17\n\t"
      "vfma.f32 s3, s25, s15\n\t"
      "vfma.f32 s4, s25, s16\n\t"
      "vfma.f32 s5, s25, s17\n\t"
      "vfma.f32 s6, s26, s15\n\t"
      "vfma.f32 s7, s26, s16\n\t"
      "vfma.f32 s8, s26, s17\n\t"
      "vfma.f32 s9, s27, s15\n\t"
      "vfma.f32 s10, s27, s16\n\t"
      "vfma.f32 s11, s27, s17\n\t"
      "subs %[n], %[n], #1\n\t"
      "beq 2f\n\t"
      "1:\n\t"
      "vldmia %[g]!, {s12-s17}\n\t"
      "vldm %[w], {s20-s23}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vldm %[w], {s24-s27}\n\t"
      "add %[w], %[w], %[stride]\n\t"
      "vfma.f32 s0, s20, s12\n\t"
      "vfma.f32 s1, s20, s13\n\t"
      "vfma.f32 s2, s20, s14\n\t"
      "vfma.f32 s3, s21, s12\n\t"
      "vfma.f32 s4, s21, s13\n\t"
      "vfma.f32 s5, s21, s14\n\t"
      "vfma.f32 s6, s22, s12\n\t"
      "vfma.f32 s7, s22, s13\n\t"
      "vfma.f32 s8, s22, s14\n\t"
      "vfma.f32 s9, s23, s12\n\t"
      "vfma.f32 s10, s23, s13\n\t"
      "vfma.f32 s11, s23, s14\n\t"
      "vfma.f32 s0, s24, s15\n\t"
      "vfma.f32 s1, s24, s16\n\t"
      "vfma.f32 s2, s24, s17\n\t"
      "vfma.f32 s3, s25, s15\n\t"
      "vfma.f32 s4, s25, s16\n\t"
      "vfma.f32 s5, s25, s17\n\t"
      "vfma.f32 s6, s26, s15\n\t"
      "vfma.f32 s7, s26, s16\n\t"
      "vfma.f32 s8, s26, s17\n\t"
      "vfma.f32 s9, s27, s15\n\t"
      "vfma.f32 s10, s27, s16\n\t"
      "vfma.f32 s11, s27, s17\n\t"
      "subs %[n], %[n], #1\n\t"
      "bne 1b\n\t"
      "2:\n\t"
      "vstmia %[out], {s0-s11}\n\t"
      : [w] "+r"(w), [g] "+r"(g), [n] "+r"(n)
      : [out] "r"(out), [stride] "r"(stride)
      : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "s19", "s20", "s21", "s22", "s23", "s24", "s25", "s26", "s27", "cc", "memory");
}

// out[c] = sum_k w[k] * B[3 k + c], c = 0..2, over Cols values of k (Cols a multiple of 4):
// row_dot5 for three interleaved right-hand sides.
template <int Cols>
inline void row_dot3(const float* w, const float* b, float* out) noexcept {
  static_assert(Cols % 4 == 0 && Cols >= 4, "row_dot3: Cols must be a positive multiple of 4");
  int n = Cols / 4;
  __asm__ volatile(
      "vldmia %[w]!, {s0-s3}\n\t"
      "vldmia %[b]!, {s4-s15}\n\t"
      "vmul.f32 s16, s0, s4\n\t"
      "vmul.f32 s17, s0, s5\n\t"
      "vmul.f32 s18, s0, s6\n\t"
      "vfma.f32 s16, s1, s7\n\t"
      "vfma.f32 s17, s1, s8\n\t"
      "vfma.f32 s18, s1, s9\n\t"
      "vfma.f32 s16, s2, s10\n\t"
      "vfma.f32 s17, s2, s11\n\t"
      "vfma.f32 s18, s2, s12\n\t"
      "vfma.f32 s16, s3, s13\n\t"
      "vfma.f32 s17, s3, s14\n\t"
      "vfma.f32 s18, s3, s15\n\t"
      "subs %[n], %[n], #1\n\t"
      "beq 2f\n\t"
      "1:\n\t"
      "vldmia %[w]!, {s0-s3}\n\t"
      "vldmia %[b]!, {s4-s15}\n\t"
      "vfma.f32 s16, s0, s4\n\t"
      "vfma.f32 s17, s0, s5\n\t"
      "vfma.f32 s18, s0, s6\n\t"
      "vfma.f32 s16, s1, s7\n\t"
      "vfma.f32 s17, s1, s8\n\t"
      "vfma.f32 s18, s1, s9\n\t"
      "vfma.f32 s16, s2, s10\n\t"
      "vfma.f32 s17, s2, s11\n\t"
      "vfma.f32 s18, s2, s12\n\t"
      "vfma.f32 s16, s3, s13\n\t"
      "vfma.f32 s17, s3, s14\n\t"
      "vfma.f32 s18, s3, s15\n\t"
      "subs %[n], %[n], #1\n\t"
      "bne 1b\n\t"
      "2:\n\t"
      "vstmia %[out], {s16-s18}\n\t"
      : [w] "+r"(w), [b] "+r"(b), [n] "+r"(n)
      : [out] "r"(out)
      : "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7", "s8", "s9", "s10", "s11", "s12", "s13", "s14", "s15", "s16", "s17", "s18", "cc", "memory");
}

}  // namespace fmp::mlp_detail::arm

#endif
