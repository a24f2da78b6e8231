// Chi-square CDF and quantile through the regularised incomplete gamma
// function. Everything is double, whatever the validator's scalar: the
// thresholds are computed once per configuration, not per frame.
#include <didslam/chi_square.hpp>

#include <cmath>

namespace didslam {
namespace {

constexpr double kLogPi = 1.1447298858494002;  // log(pi)
constexpr int kMaxDof = 1000;
constexpr int kMaxSeriesTerms = 2000;

// log Gamma(dof / 2), exact for integer dof by the recurrences
// Gamma(n) = (n-1)! and Gamma(n + 1/2) = sqrt(pi) prod_{k<n} (k + 1/2), so no
// lgamma (whose accuracy varies between C libraries) is needed.
double logGammaHalf(int dof) {
  double s = 0.0;
  if (dof % 2 == 0) {
    for (int k = 2; k < dof / 2; ++k) s += std::log(double(k));
  } else {
    s = 0.5 * kLogPi;
    for (int k = 0; k < dof / 2; ++k) s += std::log(double(k) + 0.5);
  }
  return s;
}

// log of the common prefactor x^a e^-x / Gamma(a) of both expansions.
double logPrefactor(double a, double x, double logGammaA) {
  return a * std::log(x) - x - logGammaA;
}

// P(a, x) by its power series; converges fast for x < a + 1.
double lowerSeries(double a, double x, double logGammaA) {
  double term = 1.0 / a;
  double sum = term;
  for (int n = 1; n < kMaxSeriesTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::fabs(term) < std::fabs(sum) * 1e-17) break;
  }
  return sum * std::exp(logPrefactor(a, x, logGammaA));
}

// Q(a, x) = 1 - P(a, x) by its continued fraction (modified Lentz); converges
// fast for x >= a + 1, and keeps the small upper tail accurate.
double upperFraction(double a, double x, double logGammaA) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < kMaxSeriesTerms; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-17) break;
  }
  return std::exp(logPrefactor(a, x, logGammaA)) * h;
}

// chi2 density at x (x > 0).
double chiSquarePdf(int dof, double x, double logGammaA) {
  const double a = 0.5 * dof;
  return 0.5 * std::exp((a - 1.0) * std::log(0.5 * x) - 0.5 * x - logGammaA);
}

// Standard normal quantile, Abramowitz & Stegun 26.2.23 (|error| < 4.5e-4):
// only the starting point of the Newton iteration below.
double roughNormalQuantile(double p) {
  const double q = p < 0.5 ? p : 1.0 - p;
  const double t = std::sqrt(-2.0 * std::log(q));
  const double z =
      t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
              (1.0 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  return p < 0.5 ? -z : z;
}

}  // namespace

double chiSquareCdf(int dof, double x) {
  if (dof < 1 || std::isnan(x)) return std::nan("");
  if (x <= 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  const double a = 0.5 * dof;
  const double hx = 0.5 * x;
  const double lg = logGammaHalf(dof);
  if (hx < a + 1.0) return lowerSeries(a, hx, lg);
  return 1.0 - upperFraction(a, hx, lg);
}

Status chiSquareQuantile(int dof, double p, double* quantile) {
  if (quantile == nullptr || dof < 1 || dof > kMaxDof || !(p > 0.0) || !(p < 1.0))
    return Status::kInvalidArgument;
  const double lg = logGammaHalf(dof);
  const double a = 0.5 * dof;

  // F(x) - p, evaluated on the upper tail where that is the accurate side.
  auto residual = [&](double x) {
    const double hx = 0.5 * x;
    if (hx < a + 1.0) return lowerSeries(a, hx, lg) - p;
    return (1.0 - p) - upperFraction(a, hx, lg);
  };

  // Bracket [lo, hi] with residual(lo) < 0 <= residual(hi): F is increasing.
  double lo = 0.0;
  double hi = dof > 1 ? double(dof) : 1.0;
  while (residual(hi) < 0.0) {
    lo = hi;
    hi *= 2.0;
  }

  // Wilson–Hilferty start, then Newton steps, each replaced by bisection
  // when it leaves the bracket, so the iteration cannot diverge.
  const double k = 2.0 / (9.0 * dof);
  const double wh = 1.0 - k + roughNormalQuantile(p) * std::sqrt(k);
  double x = dof * wh * wh * wh;
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  for (int it = 0; it < 200; ++it) {
    const double f = residual(x);
    if (f < 0.0) lo = x; else hi = x;
    const double pdf = chiSquarePdf(dof, x, lg);
    double next = pdf > 0.0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::fabs(next - x);
    x = next;
    if (step <= 1e-15 * x || hi - lo <= 1e-15 * x) break;
  }
  *quantile = x;
  return Status::kOk;
}

}  // namespace didslam
