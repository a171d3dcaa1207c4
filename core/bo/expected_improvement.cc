#include "core/bo/expected_improvement.h"

#include <cmath>

#include "core/common/logging.h"

namespace btrl::bo {
namespace {

constexpr double kInvSqrt2Pi = 0.39894228040143267793994605993438186848;
constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;
// Below this z, h(z) = phi(z) + z Phi(z) loses too many digits to cancellation; use the Mills ratio.
constexpr double kTailZ = -5.0;

double Phi(double z) { return 0.5 * std::erfc(-z * kInvSqrt2); }
double LogPhiDensity(double z) { return -0.5 * z * z - 0.91893853320467274178032973640561763986; }

// For t >= 5: g(t) = 1 - t R(t) with the Mills ratio R(t) = Phi(-t) / phi(t), so that
// h(-t) = phi(t) g(t). R's continued fraction R = 1/(t+ 1/(t+ 2/(t+ 3/(t+ ...)))) converges fast for
// t >= 5; it is evaluated bottom-up with a fixed depth (deterministic). For t > 1e3 the asymptotic
// series g = t^-2 - 3 t^-4 + 15 t^-6 is exact to double precision and avoids the cancellation in
// 1 - t R.
double TailG(double t, double* mills) {
  if (t > 1e3) {
    const double u = 1.0 / (t * t);
    *mills = (1.0 - u * (1.0 - 3.0 * u)) / t;
    return u * (1.0 - u * (3.0 - 15.0 * u));
  }
  double f = t;
  for (int k = 80; k >= 1; --k) f = t + k / f;
  *mills = 1.0 / f;
  return 1.0 - t * *mills;
}

}  // namespace

double LogH(double z) {
  if (z >= kTailZ) {
    return std::log(std::exp(LogPhiDensity(z)) + z * Phi(z));
  }
  double mills;
  const double g = TailG(-z, &mills);
  return LogPhiDensity(z) + std::log(g);
}

double DLogH(double z) {
  // h'(z) = Phi(z).
  if (z >= kTailZ) {
    return Phi(z) / (std::exp(LogPhiDensity(z)) + z * Phi(z));
  }
  // Phi(z) = phi(z) R(t), h(z) = phi(z) g(t): the ratio is R / g.
  double mills;
  const double g = TailG(-z, &mills);
  return mills / g;
}

double ExpectedImprovement(double mean, double sd, double best, double xi) {
  BTRL_CHECK(sd > 0) << "EI needs sd > 0, got " << sd;
  const double z = (mean - best - xi) / sd;
  return sd * (kInvSqrt2Pi * std::exp(-0.5 * z * z) + z * Phi(z));
}

LogEiValue LogExpectedImprovement(double mean, double sd, double best, double xi) {
  BTRL_CHECK(sd > 0) << "log EI needs sd > 0, got " << sd;
  const double z = (mean - best - xi) / sd;
  const double r = DLogH(z);
  LogEiValue out;
  out.value = std::log(sd) + LogH(z);
  // dz/dmean = 1/sd, dz/dsd = -z/sd.
  out.d_mean = r / sd;
  out.d_sd = 1.0 / sd - r * z / sd;
  return out;
}

}  // namespace btrl::bo
