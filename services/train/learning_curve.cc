#include "services/train/learning_curve.h"

#include <cmath>

namespace btrl::train {

std::optional<int> ConvergenceEpisode(const std::vector<CurvePoint>& curve, int window,
                                      double threshold) {
  for (size_t j = 0; j < curve.size(); ++j) {
    const CurvePoint* ref = nullptr;
    for (size_t i = 0; i < j; ++i) {
      if (curve[i].episode <= curve[j].episode - window) ref = &curve[i];
    }
    if (ref == nullptr) continue;
    const double scale = std::abs(ref->mean_return);
    if (scale == 0) continue;
    if ((curve[j].mean_return - ref->mean_return) / scale < threshold) return curve[j].episode;
  }
  return std::nullopt;
}

}  // namespace btrl::train
