#include "core/bo/latin_hypercube.h"

#include <numeric>
#include <utility>
#include <vector>

#include "core/common/logging.h"

namespace btrl::bo {

Eigen::MatrixXd LatinHypercube(int n, int dim, Rng& rng) {
  BTRL_CHECK(n >= 0 && dim >= 1) << "LatinHypercube(n=" << n << ", dim=" << dim << ")";
  Eigen::MatrixXd points(dim, n);
  std::vector<int> perm(n);
  // Dimension by dimension so the draw order (and hence the design) is fixed by (n, dim, rng).
  for (int d = 0; d < dim; ++d) {
    std::iota(perm.begin(), perm.end(), 0);
    for (int i = n - 1; i > 0; --i) {  // Fisher-Yates
      const int j = static_cast<int>(rng.UniformInt(static_cast<uint64_t>(i) + 1));
      std::swap(perm[i], perm[j]);
    }
    for (int i = 0; i < n; ++i) points(d, i) = (perm[i] + rng.Uniform01()) / n;
  }
  return points;
}

}  // namespace btrl::bo
