// Search of the action box for the action of largest failure margin M(s, a) at a fixed state:
// a coarse grid over (alpha, dL) and two local refinements around the best grid point (at 1/4
// then 1/16 of the grid spacing). Deterministic, no heap; the cost is
// GA * GD + 2 * (R * R - 1) margin evaluations. The result is a lower bound of max_a M(s, a)
// that is close to it when M is smooth at the grid scale.
#pragma once
#include <Eigen/Core>
#include <limits>

namespace fmp {

// margin: callable (const Vec2& s, const Vec2& a) -> Scalar. Box: HopperBox-like limits.
// admissible: callable (const Vec2& s, const Vec2& a) -> bool, asked only about a candidate
// that would improve the best so far (a few times per search, not at every grid point): an
// inadmissible one is passed over while any admissible one exists. When none is admissible
// the result is the best margin overall and *found_admissible (optional) is false.
// Returns the best action; *best_margin (optional) receives its margin.
template <typename Scalar, class Box, int GA, int GD, int R, class MarginFn, class AdmissibleFn>
Eigen::Matrix<Scalar, 2, 1> max_margin_action_grid(const MarginFn& margin, const AdmissibleFn& admissible,
                                                   const Eigen::Matrix<Scalar, 2, 1>& s, Scalar* best_margin = nullptr,
                                                   bool* found_admissible = nullptr) {
  static_assert(GA >= 2 && GD >= 2 && R >= 1, "grid sizes");
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  auto clamp = [](Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); };
  const Scalar da = (Box::alpha_max() - Box::alpha_min()) / Scalar(GA - 1);
  const Scalar dd = (Box::dL_max() - Box::dL_min()) / Scalar(GD - 1);
  const Scalar ninf = -std::numeric_limits<Scalar>::infinity();
  Vec2 best(Scalar(0), Scalar(0.034)), best_any = best;
  Scalar bm = ninf, bm_any = ninf;
  auto consider = [&](const Vec2& a) {
    const Scalar m = margin(s, a);
    if (!(m > bm)) return;  // also passes over NaN
    if (m > bm_any) {
      bm_any = m;
      best_any = a;
    }
    if (admissible(s, a)) {
      bm = m;
      best = a;
    }
  };
  for (int i = 0; i < GA; ++i)
    for (int j = 0; j < GD; ++j)
      // Clamped: the last grid point must not round past the box edge.
      consider(Vec2(clamp(Box::alpha_min() + Scalar(i) * da, Box::alpha_min(), Box::alpha_max()),
                    clamp(Box::dL_min() + Scalar(j) * dd, Box::dL_min(), Box::dL_max())));
  const bool any = bm > ninf;
  if (!any) {
    best = best_any;
    bm = bm_any;
  }
  Scalar scale = Scalar(0.25);
  for (int r = 0; r < 2; ++r, scale *= Scalar(0.25)) {
    const Vec2 centre = best;
    const int h = R / 2;
    for (int i = -h; i <= h; ++i)
      for (int j = -h; j <= h; ++j) {
        if (i == 0 && j == 0) continue;
        Vec2 a(centre(0) + Scalar(i) * da * scale, centre(1) + Scalar(j) * dd * scale);
        a(0) = clamp(a(0), Box::alpha_min(), Box::alpha_max());
        a(1) = clamp(a(1), Box::dL_min(), Box::dL_max());
        if (any) {
          consider(a);
        } else {
          const Scalar m = margin(s, a);
          if (m > bm) {
            bm = m;
            best = a;
          }
        }
      }
  }
  if (best_margin) *best_margin = bm;
  if (found_admissible) *found_admissible = any;
  return best;
}

// Every action admissible: the action of largest margin.
template <typename Scalar, class Box, int GA, int GD, int R, class MarginFn>
Eigen::Matrix<Scalar, 2, 1> max_margin_action_grid(const MarginFn& margin, const Eigen::Matrix<Scalar, 2, 1>& s,
                                                   Scalar* best_margin = nullptr) {
  return max_margin_action_grid<Scalar, Box, GA, GD, R>(
      margin, [](const Eigen::Matrix<Scalar, 2, 1>&, const Eigen::Matrix<Scalar, 2, 1>&) { return true; }, s,
      best_margin);
}

}  // namespace fmp
