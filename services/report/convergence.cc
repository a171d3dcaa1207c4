#include "services/report/convergence.h"

#include <algorithm>
#include <cmath>

namespace btrl::report {

std::optional<int> ConvergenceEpisode(const std::vector<CurveSample>& curve, int window,
                                      double threshold) {
  // The running best, so that an early dip during exploration does not read as "no improvement".
  std::vector<double> best(curve.size());
  for (size_t j = 0; j < curve.size(); ++j) {
    best[j] = j == 0 ? curve[0].value : std::max(best[j - 1], curve[j].value);
  }
  for (size_t j = 0; j < curve.size(); ++j) {
    // The latest earlier point at or before episode(j) - window.
    std::optional<size_t> ref;
    for (size_t i = 0; i < j; ++i) {
      if (curve[i].episode <= curve[j].episode - window) ref = i;
    }
    if (!ref) continue;
    const double scale = std::abs(best[*ref]);
    if (scale == 0) continue;
    if ((best[j] - best[*ref]) / scale < threshold) return curve[j].episode;
  }
  return std::nullopt;
}

}  // namespace btrl::report
