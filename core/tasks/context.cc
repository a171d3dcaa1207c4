#include "core/tasks/context.h"

#include <cmath>
#include <cstdio>
#include <numeric>

namespace btrl::tasks {

Status ContextSpace::Validate(const Context& c) const {
  if (static_cast<int>(c.size()) != size()) {
    return InvalidArgumentError("context has " + std::to_string(c.size()) + " values, expected " +
                                std::to_string(size()));
  }
  for (int i = 0; i < size(); ++i) {
    const ContextDim& d = dims_[i];
    if (!std::isfinite(c[i]) || c[i] < d.lo || c[i] > d.hi) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), "context %s = %g is outside [%g, %g]", d.name.c_str(), c[i],
                    d.lo, d.hi);
      return OutOfRangeError(buf);
    }
  }
  return Status::Ok();
}

std::vector<Context> ContextSpace::LatinHypercube(int n, Rng& rng) const {
  std::vector<Context> points(n, Context(size()));
  std::vector<int> perm(n);
  for (int d = 0; d < size(); ++d) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) {  // Fisher-Yates
      const int j = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(i) + 1));
      std::swap(perm[i], perm[j]);
    }
    const ContextDim& dim = dims_[d];
    for (int i = 0; i < n; ++i) {
      const double u = (perm[i] + rng.Uniform01()) / n;
      points[i][d] = dim.lo + u * (dim.hi - dim.lo);
    }
  }
  return points;
}

std::string FormatContext(const ContextSpace& space, const Context& c) {
  std::string s;
  for (int i = 0; i < space.size() && i < static_cast<int>(c.size()); ++i) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%s%s=%.4f", i ? " " : "", space.dims()[i].name.c_str(), c[i]);
    s += buf;
  }
  return s;
}

}  // namespace btrl::tasks
