// ContextSpace: the named, bounded dimensions of a task's episodic context c (the task variation:
// obstacle size and position, box length), and Latin hypercube sampling of contexts over it.
//
// Thread safety: values.
#pragma once

#include <string>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"

namespace btrl::tasks {

using Context = std::vector<double>;

struct ContextDim {
  std::string name;  // e.g. "h_o"
  double lo;
  double hi;
};

class ContextSpace {
 public:
  ContextSpace() = default;
  explicit ContextSpace(std::vector<ContextDim> dims) : dims_(std::move(dims)) {}

  int size() const { return static_cast<int>(dims_.size()); }
  const std::vector<ContextDim>& dims() const { return dims_; }

  // OK when c has size() finite values each within its [lo, hi]; otherwise names the dimension.
  Status Validate(const Context& c) const;

  // n points, one per stratum in every dimension: for each dimension an independent random
  // permutation of the n equal-width strata, with a uniform position inside each stratum.
  std::vector<Context> LatinHypercube(int n, Rng& rng) const;

 private:
  std::vector<ContextDim> dims_;
};

// "h_o=0.2 w_o=0.1 x_o=0.4".
std::string FormatContext(const ContextSpace& space, const Context& c);

}  // namespace btrl::tasks
