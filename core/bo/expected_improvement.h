// Expected improvement (EI) for maximisation, and its logarithm computed stably far into the tail,
// the acquisition function of BT-BO (SPEC.md §3).
//
// For a Gaussian posterior f(x) ~ N(mean, sd^2), the incumbent `best` and a margin xi >= 0:
//   z  = (mean - best - xi) / sd
//   EI = sd * h(z),  h(z) = phi(z) + z Phi(z)
// (phi, Phi: standard normal density and distribution). EI underflows to 0 a few standard deviations
// below the incumbent, which leaves a local optimiser no gradient; log EI = log sd + log h(z) stays
// finite and smooth there (h is evaluated through the Mills ratio for z < -5), and has the same
// maximisers. sd must be > 0.
//
// Thread safety: pure functions.
#pragma once

namespace btrl::bo {

struct LogEiValue {
  double value = 0.0;   // log EI
  double d_mean = 0.0;  // d log EI / d mean
  double d_sd = 0.0;    // d log EI / d sd
};

// EI itself (may underflow to 0).
double ExpectedImprovement(double mean, double sd, double best, double xi = 0.0);

// log EI and its partial derivatives.
LogEiValue LogExpectedImprovement(double mean, double sd, double best, double xi = 0.0);

// log h(z) alone, and h'(z) / h(z) = Phi(z) / h(z); exposed for tests.
double LogH(double z);
double DLogH(double z);

}  // namespace btrl::bo
