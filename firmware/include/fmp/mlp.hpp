// Fixed-size feed-forward networks: forward pass and input Jacobian, no heap.
//
// ## The network
//   x_s = (x - in_offset) ./ in_scale                       (input standardisation)
//   h_1 = f(W_0 x_s + b_0)            W_0: Width x In
//   h_l = f(W_{l-1} h_{l-1} + b_{l-1}) W_l: Width x Width,  l = 2..Depth
//   y_s = W_Depth h_Depth + b_Depth    W_Depth: Out x Width  (linear output layer)
//   y   = y_s .* out_scale + out_offset                      (output de-standardisation)
// f is one of fmp::Activation (fmp/mlp/activation.hpp). J = dy/dx is Out x In in the
// original, unscaled units. For ReLU the derivative at exactly z = 0 is taken as 0.
//
// ## Parameter layout (what the exporter writes)
// One flat array, layer after layer (l = 0..Depth): the weight matrix W_l stored row-major
// (rows = fan_out, cols = fan_in, i.e. W[row][col] at index row*fan_in + col), then the bias
// b_l (fan_out values). Total count: MlpShape<...>::param_count.
// The network reads the parameters in place through Eigen::Map (from flash on a
// microcontroller): nothing is copied into RAM, an Mlp object is five pointers.
//
// ## Generated model headers (codegen/, firmware/models/fmp/models/*.hpp)
// Each generated header defines, in namespace fmp::models, a struct such as
//
//   struct ReturnMapModel {
//     static constexpr int inputs = 4, outputs = 3, width = 64, depth = 2;
//     static constexpr fmp::Activation activation = fmp::Activation::tanh;
//     static constexpr int param_count = ...;
//     static constexpr double params[param_count] = {...};          // layout above
//     static constexpr double in_offset[inputs], in_scale[inputs];
//     static constexpr double out_offset[outputs], out_scale[outputs];
//     static constexpr int self_test_count = 16;
//     static constexpr double self_test_inputs[self_test_count][inputs];
//     static constexpr double self_test_outputs[self_test_count][outputs]; // host, double
//     static constexpr double self_test_jacobians[self_test_count][outputs * inputs];
//     static constexpr const char* name, *input_names[inputs], *output_names[outputs];
//     static constexpr int provenance_count; static constexpr const char* provenance[][2];
//   };
//
// Use it as
//   #include "fmp/mlp.hpp"
//   #include "fmp/models/return_map.hpp"
//   fmp::Mlp<double, fmp::models::ReturnMapModel> net;   // or float
//   decltype(net)::Input x;  decltype(net)::Output y;  decltype(net)::Jacobian J;
//   x << y0, xd0, alpha, dL;
//   fmp::Status st = net.evaluate(x, y);      // forward only
//   st = net.evaluate(x, y, J);               // forward + J = dy/dx (outputs x inputs)
// evaluate() returns Status::solved, bad_input (non-finite x) or numerical_failure
// (non-finite y); it never allocates, throws or touches global state, and is const
// (one network object may be shared by threads).
// Mlp<double, M> maps M::params directly; Mlp<float, M> maps a constexpr float copy
// (ModelData<float, M>, rounded to nearest at compile time), so both live in flash.
// The sizes are usable as template arguments: M::inputs, M::outputs, ..., or
// fmp::Mlp<S, M>::Network (= MlpNetwork<S, In, Out, Width, Depth, Act>). MlpNetwork can
// also be built directly over any parameter arrays in the layout above (e.g. to evaluate the
// same weights with another activation, or weights received at run time).
//
// Cost (4->64->64->3, double, one core of this machine): forward ~0.7 us, forward + Jacobian
// ~2.4 us with the default x86-64 (SSE2) flags and ~1.4 us with -march=x86-64-v3
// (benchmarks/mlp.cmake). The Jacobian is reverse mode, one sweep per output, so its cost
// grows with the number of outputs (the 1-output margin net is cheaper).
// On a target where Eigen has no SIMD (Cortex-M) the evaluations use scalar loop kernels
// instead (MlpNetwork::loop_kernels); Cortex-M7, float, QEMU -icount: forward ~13k
// instructions, + Jacobian ~32k, + Jacobian + Hessian ~50k, with the multiply-adds in the
// vldmia/vfma kernels of fmp/mlp/arm_kernels.hpp (the C++ loops alone: 19k, 46k, 72k;
// Eigen's products: 29k, 70k, 149k).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <type_traits>

#include "fmp/mlp/activation.hpp"
#include "fmp/mlp/arm_kernels.hpp"
#include "fmp/status.hpp"

namespace fmp {

namespace mlp_detail {
// Scalar kernels over the row-major weights. Written out because Eigen's coefficient-wise
// products on a target without SIMD (Cortex-M) reload every operand per multiply-add and
// keep one accumulator; here each loaded weight or input is used several times from a
// register. The sums run over k in order, as Eigen's scalar code does.

// y = W x + b, W: Rows x Cols (row-major). Four rows at a time: x(k) is loaded once for
// four multiply-adds.
template <int Rows, int Cols, typename S>
inline void affine(const S* __restrict W, const S* __restrict b, const S* __restrict x,
                   S* __restrict y) noexcept {
#ifdef FMP_ARM_VFP_KERNELS
  if constexpr (std::is_same<S, float>::value && Cols % 8 == 0 && Rows >= 2) {
    constexpr int pairs = Rows / 2 * 2;
    for (int i = 0; i < pairs; i += 2) {
      float r0, r1;
      arm::dot2<Cols>(W + i * Cols, W + (i + 1) * Cols, x, r0, r1);
      y[i] = r0 + b[i];
      y[i + 1] = r1 + b[i + 1];
    }
    for (int i = pairs; i < Rows; ++i) {
      const S* w = W + i * Cols;
      S s(0);
      for (int k = 0; k < Cols; ++k) s += w[k] * x[k];
      y[i] = s + b[i];
    }
    return;
  }
#endif
  constexpr int blocked = Rows / 4 * 4;
  for (int i = 0; i < blocked; i += 4) {
    const S* w = W + i * Cols;
    S s0(0), s1(0), s2(0), s3(0);
    for (int k = 0; k < Cols; ++k) {
      const S xk = x[k];
      s0 += w[k] * xk;
      s1 += w[Cols + k] * xk;
      s2 += w[2 * Cols + k] * xk;
      s3 += w[3 * Cols + k] * xk;
    }
    y[i] = s0 + b[i];
    y[i + 1] = s1 + b[i + 1];
    y[i + 2] = s2 + b[i + 2];
    y[i + 3] = s3 + b[i + 3];
  }
  for (int i = blocked; i < Rows; ++i) {  // remainder rows (and small output layers)
    const S* w = W + i * Cols;
    S s(0);
    for (int k = 0; k < Cols; ++k) s += w[k] * x[k];
    y[i] = s + b[i];
  }
}

// Y = W' G, W: Rows x Cols (row-major), G: Rows x N (row-major, N right-hand sides):
// dot products down four columns of W at a time, so each weight loaded from a row serves N
// multiply-adds and each G(i, n) four. Row j of Y (N values) goes to out(j, row) as soon as
// it is complete, so the caller can scale, store or consume it without a Y buffer.
template <int Rows, int Cols, int N, typename S, typename Sink>
inline void transposed(const S* __restrict W, const S* __restrict G, Sink&& out) noexcept {
#ifdef FMP_ARM_VFP_KERNELS
  if constexpr (std::is_same<S, float>::value && N == 1 && Rows % 2 == 0 && Cols % 8 == 0) {
    for (int j = 0; j < Cols; j += 8) {
      float col[8];
      arm::col_dot8<Rows, Cols>(W + j, G, col);
      for (int c = 0; c < 8; ++c) out(j + c, static_cast<const S*>(col + c));
    }
    return;
  } else if constexpr (std::is_same<S, float>::value && N == 3 && Rows % 2 == 0 && Cols % 4 == 0) {
    for (int j = 0; j < Cols; j += 4) {
      float col[12];
      arm::col_dot4x3<Rows, Cols>(W + j, G, col);
      for (int c = 0; c < 4; ++c) out(j + c, static_cast<const S*>(col + 3 * c));
    }
    return;
  }
#endif
  constexpr int blocked = Cols / 4 * 4;
  for (int j = 0; j < blocked; j += 4) {
    S s0[N] = {}, s1[N] = {}, s2[N] = {}, s3[N] = {};
    for (int i = 0; i < Rows; ++i) {
      const S* w = W + i * Cols + j;
      const S* g = G + i * N;
      for (int n = 0; n < N; ++n) {
        const S gn = g[n];
        s0[n] += w[0] * gn;
        s1[n] += w[1] * gn;
        s2[n] += w[2] * gn;
        s3[n] += w[3] * gn;
      }
    }
    out(j, static_cast<const S*>(s0));
    out(j + 1, static_cast<const S*>(s1));
    out(j + 2, static_cast<const S*>(s2));
    out(j + 3, static_cast<const S*>(s3));
  }
  for (int j = blocked; j < Cols; ++j) {
    S s[N] = {};
    for (int i = 0; i < Rows; ++i)
      for (int n = 0; n < N; ++n) s[n] += W[i * Cols + j] * G[i * N + n];
    out(j, static_cast<const S*>(s));
  }
}

// T = W B (B: Cols x N, T: Rows x N, both row-major) and, WithValue, z = W x + b in the same
// pass (forward-mode tangents). Two rows at a time: each loaded B(k, :) and x(k) serves two
// rows, each loaded weight N + 1 multiply-adds.
template <int Rows, int Cols, int N, bool WithValue = true, typename S>
inline void affine_tangent(const S* __restrict W, const S* __restrict b, const S* __restrict x,
                           const S* __restrict B, S* __restrict z, S* __restrict T) noexcept {
#ifdef FMP_ARM_VFP_KERNELS
  if constexpr (std::is_same<S, float>::value && (N == 4 || N == 2) && WithValue && Cols % 4 == 0) {
    float xb[Cols * (N + 1)];  // [x(k), B(k, 0..N-1)] per k: one vldmia per four k
    for (int k = 0; k < Cols; ++k) {
      xb[(N + 1) * k] = x[k];
      for (int n = 0; n < N; ++n) xb[(N + 1) * k + 1 + n] = B[k * N + n];
    }
    for (int i = 0; i < Rows; ++i) {
      float o[N + 1];
      if constexpr (N == 4) arm::row_dot5<Cols>(W + i * Cols, xb, o);
      else arm::row_dot3<Cols>(W + i * Cols, xb, o);
      z[i] = o[0] + b[i];
      for (int n = 0; n < N; ++n) T[i * N + n] = o[1 + n];
    }
    return;
  }
#endif
  constexpr int blocked = Rows / 2 * 2;
  for (int i = 0; i < blocked; i += 2) {
    const S* w0 = W + i * Cols;
    const S* w1 = w0 + Cols;
    S s0(0), s1(0);
    S t0[N] = {}, t1[N] = {};
    for (int k = 0; k < Cols; ++k) {
      const S a0 = w0[k], a1 = w1[k];
      if constexpr (WithValue) {
        s0 += a0 * x[k];
        s1 += a1 * x[k];
      }
      for (int n = 0; n < N; ++n) {
        t0[n] += a0 * B[k * N + n];
        t1[n] += a1 * B[k * N + n];
      }
    }
    if constexpr (WithValue) {
      z[i] = s0 + b[i];
      z[i + 1] = s1 + b[i + 1];
    }
    for (int n = 0; n < N; ++n) {
      T[i * N + n] = t0[n];
      T[(i + 1) * N + n] = t1[n];
    }
  }
  for (int i = blocked; i < Rows; ++i) {
    const S* w = W + i * Cols;
    S s(0);
    S t[N] = {};
    for (int k = 0; k < Cols; ++k) {
      if constexpr (WithValue) s += w[k] * x[k];
      for (int n = 0; n < N; ++n) t[n] += w[k] * B[k * N + n];
    }
    if constexpr (WithValue) z[i] = s + b[i];
    for (int n = 0; n < N; ++n) T[i * N + n] = t[n];
  }
}

}  // namespace mlp_detail

// Sizes and parameter offsets of a network shape.
template <int In, int Out, int Width, int Depth>
struct MlpShape {
  static_assert(In > 0 && Out > 0 && Width > 0 && Depth > 0, "MLP sizes must be positive");
  static constexpr int inputs = In;
  static constexpr int outputs = Out;
  static constexpr int width = Width;
  static constexpr int depth = Depth;
  static constexpr int layers = Depth + 1;  // weight matrices
  static constexpr int fan_in(int l) noexcept { return l == 0 ? In : Width; }
  static constexpr int fan_out(int l) noexcept { return l == Depth ? Out : Width; }
  // Offset of W_l in the flat parameter array; b_l follows at weight_offset(l) + fan_out*fan_in.
  static constexpr int weight_offset(int l) noexcept {
    int off = 0;
    for (int k = 0; k < l; ++k) off += fan_out(k) * (fan_in(k) + 1);
    return off;
  }
  static constexpr int bias_offset(int l) noexcept {
    return weight_offset(l) + fan_out(l) * fan_in(l);
  }
  static constexpr int param_count = weight_offset(Depth + 1);
};

// A network of fixed shape evaluating parameters it does not own (see the layout above).
template <typename Scalar, int In, int Out, int Width, int Depth, Activation Act>
class MlpNetwork {
 public:
  using Shape = MlpShape<In, Out, Width, Depth>;
  using Input = Eigen::Matrix<Scalar, In, 1>;
  using Output = Eigen::Matrix<Scalar, Out, 1>;
  using Jacobian = Eigen::Matrix<Scalar, Out, In>;
  static constexpr int inputs = In;
  static constexpr int outputs = Out;
  static constexpr int width = Width;
  static constexpr int depth = Depth;
  static constexpr Activation activation = Act;
  static constexpr int param_count = Shape::param_count;

  // All pointers must stay valid for the lifetime of the network (constexpr arrays do).
  constexpr MlpNetwork(const Scalar* params, const Scalar* in_offset, const Scalar* in_scale,
                       const Scalar* out_offset, const Scalar* out_scale) noexcept
      : params_(params), in_offset_(in_offset), in_scale_(in_scale), out_offset_(out_offset),
        out_scale_(out_scale) {}

  // Which implementation evaluate() uses: Eigen's (vectorised) products where Eigen has SIMD
  // for Scalar (x86-64, aarch64), the scalar loop kernels of mlp_detail where it has none
  // (Cortex-M: there the lazy products reload every operand per multiply-add, ~5-6
  // instructions per multiply-add, the loops ~2-3). Same formulas, same summation order up to
  // floating-point reassociation. FMP_MLP_LOOP_KERNELS=0/1 forces one (tests use 1 on the host
  // so that the loop kernels are exercised there too).
#ifdef FMP_MLP_LOOP_KERNELS
  static constexpr bool loop_kernels = FMP_MLP_LOOP_KERNELS != 0;
#else
  static constexpr bool loop_kernels = !Eigen::internal::packet_traits<Scalar>::Vectorizable;
#endif

  // Forward pass. Returns bad_input for a non-finite x (y is then still computed and may be
  // non-finite), numerical_failure if y is non-finite, solved otherwise.
  Status evaluate(const Input& x, Output& y) const noexcept {
    if constexpr (loop_kernels) return evaluate_loops(x, y);
    else return evaluate_eigen(x, y);
  }

  // Forward pass and J = dy/dx (reverse mode).
  Status evaluate(const Input& x, Output& y, Jacobian& J) const noexcept {
    if constexpr (loop_kernels) return evaluate_loops(x, y, J);
    else return evaluate_eigen(x, y, J);
  }

  // Forward pass, J = dy/dx, and the Hessian H = d^2 (w'y) / dx^2 of one weighted sum of
  // the outputs (what a Lagrangian needs: w = the multipliers of the rows that use y).
  // Forward mode: the tangents T_l = dz_l/dx_s of every hidden layer give J at once, and
  //   d^2 phi / dx_s^2 = sum_l T_l' diag(a_l .* f''(z_l)) T_l,   a_l = d phi / d h_l,
  // because between the elementwise nonlinearities everything is affine.
  // Cost: about Width * Width * In multiply-adds more than the forward pass (4->64->64,
  // double, this machine: ~3 us, vs ~1-2 us for forward + reverse-mode Jacobian).
  Status evaluate(const Input& x, Output& y, Jacobian& J, const Output& w,
                  Eigen::Matrix<Scalar, In, In>& H) const noexcept {
    if constexpr (loop_kernels) return evaluate_loops(x, y, J, w, H);
    else return evaluate_eigen(x, y, J, w, H);
  }

  // The same with the derivatives restricted to the last D inputs (the others held fixed):
  // J's other columns and H's other rows and columns are zero. For a caller whose leading
  // inputs are data (e.g. the planner's first step, where s_0 is given): the loop kernels
  // then carry D tangents instead of In (Cortex-M7, 4->64->64->3, D = 2: ~35 % fewer
  // instructions); the Eigen products compute all In and zero the rest.
  template <int D>
  Status evaluate_trailing(const Input& x, Output& y, Jacobian& J, const Output& w,
                           Eigen::Matrix<Scalar, In, In>& H) const noexcept {
    static_assert(D >= 1 && D <= In, "1 <= D <= In");
    Status st;
    if constexpr (loop_kernels) {
      st = hessian_loops<D>(x, y, J, w, H);
    } else {
      st = evaluate_eigen(x, y, J, w, H);
      for (int j = 0; j < In - D; ++j) {  // plain loops: Eigen's blocks of tiny fixed
        for (int k = 0; k < Out; ++k) J(k, j) = Scalar(0);  // matrices trip GCC 12's -Warray-bounds
        for (int i = 0; i < In; ++i) H(i, j) = H(j, i) = Scalar(0);
      }
    }
    return st;
  }

  const Scalar* params() const noexcept { return params_; }

 private:
  // Eigen products (see loop_kernels).
  Status evaluate_eigen(const Input& x, Output& y) const noexcept {
    Hidden h;
    Hidden z;
    Hidden unused;
    z.noalias() = first_weight().lazyProduct(scale_input(x));  // In is small: unrolled
    z += bias(0);
    mlp_detail::apply_activation<Act, false>(z.array(), h.array(), unused.array());
    for (int l = 1; l < Depth; ++l) {
      z.noalias() = hidden_weight(l).lazyProduct(h);
      z += bias(l);
      mlp_detail::apply_activation<Act, false>(z.array(), h.array(), unused.array());
    }
    Output ys;
    ys.noalias() = last_weight().lazyProduct(h);  // Out is small: dot products
    ys += last_bias();
    unscale_output(ys, y);
    return check(x, y);
  }

  Status evaluate_eigen(const Input& x, Output& y, Jacobian& J) const noexcept {
    Derivatives d;  // f'(z_l), column l for hidden layer l
    Hidden h;
    Hidden z;
    Hidden dl;
    z.noalias() = first_weight().lazyProduct(scale_input(x));  // In is small: unrolled
    z += bias(0);
    mlp_detail::apply_activation<Act, true>(z.array(), h.array(), dl.array());
    d.col(0) = dl;
    for (int l = 1; l < Depth; ++l) {
      z.noalias() = hidden_weight(l).lazyProduct(h);
      z += bias(l);
      mlp_detail::apply_activation<Act, true>(z.array(), h.array(), dl.array());
      d.col(l) = dl;
    }
    Output ys;
    ys.noalias() = last_weight().lazyProduct(h);  // Out is small: dot products
    ys += last_bias();
    unscale_output(ys, y);

    // Reverse sweep, one per output: g = d y_s(k) / d z_l (gemv with the transposed weights,
    // i.e. contiguous axpys over the rows of the row-major W_l).
    const auto w_last = last_weight();
    const auto w_first = first_weight();
    Hidden g;
    Hidden t;
    Input row;
    for (int k = 0; k < Out; ++k) {
      g = w_last.row(k).transpose().cwiseProduct(d.col(Depth - 1));
      for (int l = Depth - 1; l >= 1; --l) {
        t.noalias() = hidden_weight(l).transpose() * g;
        g = t.cwiseProduct(d.col(l - 1));
      }
      row.noalias() = w_first.transpose() * g;
      const Scalar os = out_scale_[k];
      for (int j = 0; j < In; ++j) J(k, j) = os * row(j) / in_scale_[j];
    }
    return check(x, y);
  }

  Status evaluate_eigen(const Input& x, Output& y, Jacobian& J, const Output& w,
                        Eigen::Matrix<Scalar, In, In>& H) const noexcept {
    using Tangent = Eigen::Matrix<Scalar, Width, In>;
    Tangent T[Depth];  // dz_l / dx_s
    Tangent DT;        // scratch: a diagonal scaling of some T_l
    Derivatives d1, d2;  // f'(z_l), f''(z_l)
    Hidden h, z, dl, ddl;
    z.noalias() = first_weight().lazyProduct(scale_input(x));
    z += bias(0);
    T[0] = first_weight();
    mlp_detail::apply_activation<Act, true>(z.array(), h.array(), dl.array());
    mlp_detail::second_derivative<Act>(z.array(), h.array(), dl.array(), ddl.array());
    d1.col(0) = dl;
    d2.col(0) = ddl;
    for (int l = 1; l < Depth; ++l) {
      // Coefficient-wise (lazy) product: contiguous dot products, no GEMM packing.
      DT = d1.col(l - 1).asDiagonal() * T[l - 1];
      T[l].noalias() = hidden_weight(l).lazyProduct(DT);
      z.noalias() = hidden_weight(l).lazyProduct(h);
      z += bias(l);
      mlp_detail::apply_activation<Act, true>(z.array(), h.array(), dl.array());
      mlp_detail::second_derivative<Act>(z.array(), h.array(), dl.array(), ddl.array());
      d1.col(l) = dl;
      d2.col(l) = ddl;
    }
    Output ys;
    ys.noalias() = last_weight().lazyProduct(h);
    ys += last_bias();
    unscale_output(ys, y);
    DT = d1.col(Depth - 1).asDiagonal() * T[Depth - 1];
    const Eigen::Matrix<Scalar, Out, In> Js = last_weight().lazyProduct(DT);
    for (int k = 0; k < Out; ++k)
      for (int j = 0; j < In; ++j) J(k, j) = out_scale_[k] * Js(k, j) / in_scale_[j];
    // Reverse sweep for a_l = d phi / d h_l, accumulating each layer's curvature.
    Output ws;
    for (int k = 0; k < Out; ++k) ws(k) = w(k) * out_scale_[k];
    Hidden a, g;
    a.noalias() = last_weight().transpose() * ws;
    Eigen::Matrix<Scalar, In, In> Hs = Eigen::Matrix<Scalar, In, In>::Zero();
    for (int l = Depth - 1; l >= 0; --l) {
      g = a.cwiseProduct(d2.col(l));
      DT = g.asDiagonal() * T[l];
      Hs.noalias() += T[l].transpose().lazyProduct(DT);
      if (l > 0) {
        g = a.cwiseProduct(d1.col(l));
        a.noalias() = hidden_weight(l).transpose() * g;
      }
    }
    for (int i = 0; i < In; ++i)
      for (int j = 0; j < In; ++j) H(i, j) = Hs(i, j) / (in_scale_[i] * in_scale_[j]);
    return check(x, y);
  }

  // The same three evaluations with the loop kernels of mlp_detail (see loop_kernels).
  Status evaluate_loops(const Input& x, Output& y) const noexcept {
    const Input xs = scale_input(x);
    Hidden h;
    Hidden z;
    Hidden unused;
    mlp_detail::affine<Width, In>(weight(0), bias_ptr(0), xs.data(), z.data());
    mlp_detail::apply_activation<Act, false>(z.array(), h.array(), unused.array());
    for (int l = 1; l < Depth; ++l) {
      mlp_detail::affine<Width, Width>(weight(l), bias_ptr(l), h.data(), z.data());
      mlp_detail::apply_activation<Act, false>(z.array(), h.array(), unused.array());
    }
    Output ys;
    mlp_detail::affine<Out, Width>(weight(Depth), bias_ptr(Depth), h.data(), ys.data());
    unscale_output(ys, y);
    return check(x, y);
  }

  // Jacobian: reverse mode as above, but all outputs in one sweep.
  Status evaluate_loops(const Input& x, Output& y, Jacobian& J) const noexcept {
    // One buffer holds h and z in the forward pass, then the adjoints G of the reverse sweep
    // (Width x Out, row-major: row i holds d y_s / d z_l(i) for every output); a second G
    // is needed only for Depth > 2.
    constexpr int adjoint_size = Width * Out;
    constexpr int forward_size = 2 * Width;
    constexpr int work_size = (adjoint_size > forward_size ? adjoint_size : forward_size) +
                              (Depth > 2 ? adjoint_size : 0);
    Scalar work[work_size];
    Eigen::Map<Hidden> h(work);
    Eigen::Map<Hidden> z(work + Width);
    const Input xs = scale_input(x);
    Derivatives d;  // f'(z_l), column l for hidden layer l
    mlp_detail::affine<Width, In>(weight(0), bias_ptr(0), xs.data(), z.data());
    mlp_detail::apply_activation<Act, true>(z.array(), h.array(), d.col(0).array());
    for (int l = 1; l < Depth; ++l) {
      mlp_detail::affine<Width, Width>(weight(l), bias_ptr(l), h.data(), z.data());
      mlp_detail::apply_activation<Act, true>(z.array(), h.array(), d.col(l).array());
    }
    Output ys;
    mlp_detail::affine<Out, Width>(weight(Depth), bias_ptr(Depth), h.data(), ys.data());
    unscale_output(ys, y);

    // Reverse sweep: each weight loaded serves Out multiply-adds. W_l' G is consumed row by
    // row as the transposed product delivers it: scaled by f'(z_{l-1}) into the next G, or
    // (l = 1) straight into R = W_0' G_0 = (d y_s / d x_s)'.
    Scalar* g = work;
    const Scalar* const w_last = weight(Depth);
    for (int i = 0; i < Width; ++i)
      for (int k = 0; k < Out; ++k) g[i * Out + k] = w_last[k * Width + i] * d(i, Depth - 1);
    Eigen::Matrix<Scalar, In, Out> R;
    if constexpr (Depth == 1) {
      mlp_detail::transposed<Width, In, Out>(weight(0), g, [&](int j, const Scalar* r) {
        for (int k = 0; k < Out; ++k) R(j, k) = r[k];
      });
    } else {
      for (int l = Depth - 1; l >= 2; --l) {  // Depth > 2 only
        Scalar* const next = g == work ? work + work_size - adjoint_size : work;
        mlp_detail::transposed<Width, Width, Out>(weight(l), g, [&](int j, const Scalar* r) {
          for (int k = 0; k < Out; ++k) next[j * Out + k] = r[k] * d(j, l - 1);
        });
        g = next;
      }
      R.setZero();
      const Scalar* const w0 = weight(0);
      mlp_detail::transposed<Width, Width, Out>(weight(1), g, [&](int j, const Scalar* r) {
        for (int k = 0; k < Out; ++k) {
          const Scalar g0 = r[k] * d(j, 0);
          for (int n = 0; n < In; ++n) R(n, k) += w0[j * In + n] * g0;
        }
      });
    }
    for (int k = 0; k < Out; ++k) {
      const Scalar os = out_scale_[k];
      for (int j = 0; j < In; ++j) J(k, j) = os * R(j, k) / in_scale_[j];
    }
    return check(x, y);
  }

  // Hessian: as above, with T_0 = W_0 read from the weights, and z_l computed in the same
  // pass over W_l as T_l = W_l diag(f'(z_{l-1})) T_{l-1}.
  Status evaluate_loops(const Input& x, Output& y, Jacobian& J, const Output& w,
                        Eigen::Matrix<Scalar, In, In>& H) const noexcept {
    return hessian_loops<In>(x, y, J, w, H);
  }
  // D tangent directions: the last D inputs (D = In: all of them).
  template <int D>
  Status hessian_loops(const Input& x, Output& y, Jacobian& J, const Output& w,
                       Eigen::Matrix<Scalar, In, In>& H) const noexcept {
    constexpr int j0 = In - D;  // first input with a direction
    // Row-major Width x D: row i is the gradient of z_l(i), D contiguous values.
    using Tangent =
        Eigen::Matrix<Scalar, Width, D, D == 1 ? Eigen::ColMajor : Eigen::RowMajor>;
    // T_0 = W_0 is read from the weights when D = In (T[l - 1] holds T_l), and is stored
    // (its last D columns) when D < In (T[l] holds T_l).
    constexpr int stored = D < In ? Depth : (Depth > 1 ? Depth - 1 : 1);
    constexpr int shift = D < In ? 0 : 1;
    Tangent T[stored];
    Tangent DT;          // diag(f'(z_{l-1})) T_{l-1}: the tangents of h_l
    Derivatives d1, d2;  // f'(z_l), f''(z_l)
    Hidden h, z;
    if constexpr (D < In) {
      const Scalar* w0 = weight(0);
      for (int i = 0; i < Width; ++i)
        for (int n = 0; n < D; ++n) T[0](i, n) = w0[i * In + j0 + n];
    }
    const auto tangent = [&](int l) -> const Scalar* {
      return l == 0 && D == In ? weight(0) : T[l - shift].data();
    };
    const auto scale_rows = [&](int l) {  // DT = diag(d1.col(l)) T_l
      const Scalar* t = tangent(l);
      for (int i = 0; i < Width; ++i)
        for (int n = 0; n < D; ++n) DT(i, n) = d1(i, l) * t[i * D + n];
    };
    const Input xs = scale_input(x);
    mlp_detail::affine<Width, In>(weight(0), bias_ptr(0), xs.data(), z.data());
    mlp_detail::apply_activation<Act, true>(z.array(), h.array(), d1.col(0).array());
    mlp_detail::second_derivative<Act>(z.array(), h.array(), d1.col(0).array(),
                                       d2.col(0).array());
    for (int l = 1; l < Depth; ++l) {
      scale_rows(l - 1);
      // One pass over W_l gives z_l and T_l = W_l DT together.
      mlp_detail::affine_tangent<Width, Width, D>(weight(l), bias_ptr(l), h.data(), DT.data(),
                                                  z.data(), T[l - shift].data());
      mlp_detail::apply_activation<Act, true>(z.array(), h.array(), d1.col(l).array());
      mlp_detail::second_derivative<Act>(z.array(), h.array(), d1.col(l).array(),
                                         d2.col(l).array());
    }
    Output ys;
    mlp_detail::affine<Out, Width>(weight(Depth), bias_ptr(Depth), h.data(), ys.data());
    unscale_output(ys, y);
    scale_rows(Depth - 1);
    Eigen::Matrix<Scalar, Out, D, D == 1 ? Eigen::ColMajor : Eigen::RowMajor> Js;
    mlp_detail::affine_tangent<Out, Width, D, false, Scalar>(
        weight(Depth), nullptr, nullptr, DT.data(), nullptr, Js.data());  // Js = W_last DT
    for (int k = 0; k < Out; ++k)
      for (int j = 0; j < In; ++j) J(k, j) = j < j0 ? Scalar(0) : out_scale_[k] * Js(k, j - j0) / in_scale_[j];
    // Reverse sweep for a_l = d phi / d h_l, accumulating each layer's curvature.
    Output ws;
    for (int k = 0; k < Out; ++k) ws(k) = w(k) * out_scale_[k];
    Hidden& a = h;  // h and z are free now
    Hidden& g = z;
    const auto store_a = [&](int j, const Scalar* r) { a(j) = r[0]; };
    mlp_detail::transposed<Out, Width, 1>(weight(Depth), ws.data(), store_a);
    Scalar Hs[D][D] = {};  // upper triangle
    for (int l = Depth - 1; l >= 0; --l) {
      // Hs += T_l' diag(a .* f''(z_l)) T_l, one rank-1 update per row of T_l.
      const Scalar* t = tangent(l);
      for (int i = 0; i < Width; ++i, t += D) {
        const Scalar gi = a(i) * d2(i, l);
        for (int q = 0; q < D; ++q) {
          const Scalar u = gi * t[q];
          for (int p = 0; p <= q; ++p) Hs[p][q] += t[p] * u;
        }
      }
      if (l > 0) {
        g = a.cwiseProduct(d1.col(l));
        mlp_detail::transposed<Width, Width, 1>(weight(l), g.data(), store_a);
      }
    }
    H.setZero();
    for (int i = 0; i < D; ++i)
      for (int j = i; j < D; ++j)
        H(j0 + i, j0 + j) = H(j0 + j, j0 + i) = Hs[i][j] / (in_scale_[j0 + i] * in_scale_[j0 + j]);
    return check(x, y);
  }

  using Hidden = Eigen::Matrix<Scalar, Width, 1>;
  using Derivatives = Eigen::Matrix<Scalar, Width, Depth>;

  // Row-major storage; Eigen wants single-column matrices declared column-major (same bytes).
  template <int R, int C>
  using RowMajorMap = Eigen::Map<const Eigen::Matrix<
      Scalar, R, C, (C == 1 && R != 1) ? Eigen::ColMajor : Eigen::RowMajor>>;
  using FirstW = RowMajorMap<Width, In>;
  using HiddenW = RowMajorMap<Width, Width>;
  using LastW = RowMajorMap<Out, Width>;
  using HiddenB = Eigen::Map<const Hidden>;
  using LastB = Eigen::Map<const Output>;

  FirstW first_weight() const noexcept { return FirstW(params_ + Shape::weight_offset(0)); }
  HiddenW hidden_weight(int l) const noexcept {
    return HiddenW(params_ + Shape::weight_offset(l));
  }
  LastW last_weight() const noexcept { return LastW(params_ + Shape::weight_offset(Depth)); }
  HiddenB bias(int l) const noexcept { return HiddenB(params_ + Shape::bias_offset(l)); }
  LastB last_bias() const noexcept { return LastB(params_ + Shape::bias_offset(Depth)); }

  // W_l (row-major, fan_out x fan_in) and b_l in the flat parameter array, for the loops.
  const Scalar* weight(int l) const noexcept { return params_ + Shape::weight_offset(l); }
  const Scalar* bias_ptr(int l) const noexcept { return params_ + Shape::bias_offset(l); }

  Input scale_input(const Input& x) const noexcept {
    Input xs;
    for (int j = 0; j < In; ++j) xs(j) = (x(j) - in_offset_[j]) / in_scale_[j];
    return xs;
  }
  void unscale_output(const Output& ys, Output& y) const noexcept {
    for (int k = 0; k < Out; ++k) y(k) = ys(k) * out_scale_[k] + out_offset_[k];
  }
  static Status check(const Input& x, const Output& y) noexcept {
    if (!x.allFinite()) return Status::bad_input;
    if (!y.allFinite()) return Status::numerical_failure;
    return Status::solved;
  }

  const Scalar* params_;
  const Scalar* in_offset_;
  const Scalar* in_scale_;
  const Scalar* out_offset_;
  const Scalar* out_scale_;
};

namespace mlp_detail {
template <typename To, std::size_t N, typename From>
constexpr std::array<To, N> cast_array(const From (&from)[N]) {
  std::array<To, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<To>(from[i]);
  return out;
}
}  // namespace mlp_detail

// The parameters of a generated model as Scalar arrays: double maps the model's own arrays,
// any other Scalar gets constexpr (flash) copies converted at compile time.
template <typename Scalar, typename Model>
struct ModelData {
  static constexpr auto params = mlp_detail::cast_array<Scalar>(Model::params);
  static constexpr auto in_offset = mlp_detail::cast_array<Scalar>(Model::in_offset);
  static constexpr auto in_scale = mlp_detail::cast_array<Scalar>(Model::in_scale);
  static constexpr auto out_offset = mlp_detail::cast_array<Scalar>(Model::out_offset);
  static constexpr auto out_scale = mlp_detail::cast_array<Scalar>(Model::out_scale);
  static constexpr const Scalar* p() noexcept { return params.data(); }
  static constexpr const Scalar* io() noexcept { return in_offset.data(); }
  static constexpr const Scalar* is() noexcept { return in_scale.data(); }
  static constexpr const Scalar* oo() noexcept { return out_offset.data(); }
  static constexpr const Scalar* os() noexcept { return out_scale.data(); }
};
template <typename Model>
struct ModelData<double, Model> {
  static constexpr const double* p() noexcept { return Model::params; }
  static constexpr const double* io() noexcept { return Model::in_offset; }
  static constexpr const double* is() noexcept { return Model::in_scale; }
  static constexpr const double* oo() noexcept { return Model::out_offset; }
  static constexpr const double* os() noexcept { return Model::out_scale; }
};

// The network of a generated model (see the top of this file).
template <typename Scalar, typename Model>
class Mlp : public MlpNetwork<Scalar, Model::inputs, Model::outputs, Model::width, Model::depth,
                              Model::activation> {
 public:
  using Network = MlpNetwork<Scalar, Model::inputs, Model::outputs, Model::width, Model::depth,
                             Model::activation>;
  using ModelType = Model;
  static_assert(Network::param_count == Model::param_count,
                "generated parameter count does not match the architecture");
  constexpr Mlp() noexcept
      : Network(ModelData<Scalar, Model>::p(), ModelData<Scalar, Model>::io(),
                ModelData<Scalar, Model>::is(), ModelData<Scalar, Model>::oo(),
                ModelData<Scalar, Model>::os()) {}
};

}  // namespace fmp
