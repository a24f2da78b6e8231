// Chi-square quantiles chi2(d, p): the gate of every compatibility test
// (paper Eq. 15; SPEC §5). Computed, not tabulated, so any confidence level
// and any d up to 2·M_max is available; no heap and nothing beyond <cmath>.
#pragma once

#include <didslam/status.hpp>

namespace didslam {

/// P(X <= x) for X ~ chi2(dof): the regularised lower incomplete gamma
/// P(dof/2, x/2). dof >= 1, x >= 0 (x <= 0 gives 0). Relative accuracy about
/// 1e-14 in double. Returns NaN for dof < 1 or a NaN x.
double chiSquareCdf(int dof, double x);

/// The p-quantile of chi2(dof): the x with chiSquareCdf(dof, x) == p.
/// dof in 1..1000, p in (0, 1) (the validators use 0.95 by default and offer
/// 0.99). Writes *quantile and returns kOk; kInvalidArgument (and *quantile
/// untouched) outside those ranges. Relative accuracy better than 1e-12.
[[nodiscard]] Status chiSquareQuantile(int dof, double p, double* quantile);

}  // namespace didslam
