// Known optimisation benchmarks for BO tests and bo_bench, written as functions to MAXIMISE (the
// negated textbook minimisation problems), with their domains and optima.
//
// Thread safety: pure functions.
#pragma once

#include <cmath>
#include <vector>

#include "core/bo/bayesian_optimiser.h"

namespace btrl::bo::testing {

// Branin-Hoo on x1 in [-5, 10], x2 in [0, 15]; min 0.397887 at (-pi, 12.275), (pi, 2.275),
// (9.42478, 2.475). Returns -branin(x).
inline double NegBranin(const std::vector<double>& x) {
  constexpr double kPi = 3.14159265358979323846;
  const double b = 5.1 / (4 * kPi * kPi), c = 5 / kPi, t = 1 / (8 * kPi);
  const double u = x[1] - b * x[0] * x[0] + c * x[0] - 6;
  return -(u * u + 10 * (1 - t) * std::cos(x[0]) + 10);
}
inline constexpr double kBraninMinimum = 0.397887357729738;
inline std::vector<BoDimension> BraninDims() { return {{"x1", -5, 10}, {"x2", 0, 15}}; }

// Hartmann 6-D on [0, 1]^6; min -3.32237 at (0.20169, 0.150011, 0.476874, 0.275332, 0.311652,
// 0.6573). Returns -hartmann6(x) (so the maximum is +3.32237).
inline double NegHartmann6(const std::vector<double>& x) {
  static constexpr double kAlpha[4] = {1.0, 1.2, 3.0, 3.2};
  static constexpr double kA[4][6] = {{10, 3, 17, 3.5, 1.7, 8},
                                      {0.05, 10, 17, 0.1, 8, 14},
                                      {3, 3.5, 1.7, 10, 17, 8},
                                      {17, 8, 0.05, 10, 0.1, 14}};
  static constexpr double kP[4][6] = {{0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886},
                                      {0.2329, 0.4135, 0.8307, 0.3736, 0.1004, 0.9991},
                                      {0.2348, 0.1451, 0.3522, 0.2883, 0.3047, 0.6650},
                                      {0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381}};
  double s = 0;
  for (int i = 0; i < 4; ++i) {
    double e = 0;
    for (int j = 0; j < 6; ++j) e += kA[i][j] * (x[j] - kP[i][j]) * (x[j] - kP[i][j]);
    s += kAlpha[i] * std::exp(-e);
  }
  return s;
}
inline constexpr double kHartmann6Maximum = 3.32236801141551;
inline std::vector<BoDimension> Hartmann6Dims() {
  return std::vector<BoDimension>(6, BoDimension{"", 0.0, 1.0});
}

}  // namespace btrl::bo::testing
