#include "services/train/learning_curve.h"

#include <algorithm>
#include <cmath>

namespace btrl::train {

std::optional<int> ConvergenceEpisode(const std::vector<CurvePoint>& curve, int window,
                                      double threshold) {
  std::vector<double> best(curve.size());
  for (size_t j = 0; j < curve.size(); ++j) {
    best[j] = j == 0 ? curve[0].mean_return : std::max(best[j - 1], curve[j].mean_return);
  }
  for (size_t j = 0; j < curve.size(); ++j) {
    int ref = -1;
    for (size_t i = 0; i < j; ++i) {
      if (curve[i].episode <= curve[j].episode - window) ref = static_cast<int>(i);
    }
    if (ref < 0) continue;
    const double scale = std::abs(best[ref]);
    if (scale == 0) continue;
    if ((best[j] - best[ref]) / scale < threshold) return curve[j].episode;
  }
  return std::nullopt;
}

}  // namespace btrl::train
