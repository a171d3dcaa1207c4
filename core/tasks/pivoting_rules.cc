#include "core/tasks/pivoting_rules.h"

#include <cstdio>

namespace btrl::tasks::pivoting {

double BoxMass(double length) {
  const double lo = kBoxLengths.front(), hi = kBoxLengths.back();
  return kMinBoxMass + (length - lo) / (hi - lo) * (kMaxBoxMass - kMinBoxMass);
}

const ContextSpace& SetupSpace() {
  static const ContextSpace* space =
      new ContextSpace({{"L", kBoxLengths.front(), kBoxLengths.back()}});
  return *space;
}

const ContextSpace& ObservedSpace() {
  static const ContextSpace* space = new ContextSpace({{"x_1", kStartX, kStartX + kApproachDx}});
  return *space;
}

StatusOr<int> BoxIndex(double length) {
  for (size_t i = 0; i < kBoxLengths.size(); ++i) {
    if (std::fabs(kBoxLengths[i] - length) <= 1e-6) return static_cast<int>(i);
  }
  std::string known;
  for (double l : kBoxLengths) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "%s%.3f", known.empty() ? "" : " ", l);
    known += buf;
  }
  char buf[64];
  std::snprintf(buf, sizeof(buf), "box length L = %.6g m is not in the dataset", length);
  return InvalidArgumentError(std::string(buf) + " (lengths: " + known + ")");
}

std::span<const TrainingSet> TrainingSets() {
  static constexpr TrainingSet kSets[] = {
      {"pi_i", {0.122, 0.147, 0.170, 0.205}},
      {"pi_es", {0.122, 0.125, 0.128, 0.130}},
      {"pi_el", {0.178, 0.186, 0.195, 0.205}},
  };
  return kSets;
}

StatusOr<std::vector<Context>> TrainingContexts(const std::string& name) {
  std::string known;
  for (const TrainingSet& s : TrainingSets()) {
    if (name == s.name) {
      std::vector<Context> out;
      for (double l : s.lengths) out.push_back({l});
      return out;
    }
    known += (known.empty() ? "" : ", ") + std::string(s.name);
  }
  return InvalidArgumentError("unknown pivoting training set '" + name + "' (known: " + known + ")");
}

std::vector<Context> AllBoxes() {
  std::vector<Context> out;
  for (double l : kBoxLengths) out.push_back({l});
  return out;
}

}  // namespace btrl::tasks::pivoting
