#include "core/bo/acquisition.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "core/bo/expected_improvement.h"
#include "core/common/logging.h"

namespace btrl::bo {
namespace {

// A variance floor (relative to the output scale) so that sd > 0 at observed points.
double VarianceFloor(const GaussianProcess& gp) {
  return 1e-14 * gp.output_scale() * gp.output_scale();
}

}  // namespace

double LogExpectedImprovementAt(const GaussianProcess& gp, const Eigen::VectorXd& x, double best,
                                double xi_raw, Eigen::VectorXd* grad) {
  Eigen::VectorXd d_mean, d_var;
  const GpPosterior post = gp.PredictWithGradient(x, grad ? &d_mean : nullptr, grad ? &d_var : nullptr);
  const double floor = VarianceFloor(gp);
  const bool floored = post.variance <= floor;
  const double sd = std::sqrt(std::max(post.variance, floor));
  const LogEiValue v = LogExpectedImprovement(post.mean, sd, best, xi_raw);
  if (grad) {
    *grad = v.d_mean * d_mean;
    if (!floored) *grad += (v.d_sd / (2.0 * sd)) * d_var;
  }
  return v.value;
}

AcquisitionResult MaximiseExpectedImprovement(const GaussianProcess& gp, double best,
                                              const AcquisitionOptions& options, Rng& rng) {
  BTRL_CHECK(gp.size() >= 1) << "acquisition needs a GP with data";
  BTRL_CHECK(options.random_candidates >= 0 && options.local_candidates >= 0 &&
             options.random_candidates + options.local_candidates >= 1 && options.anchors >= 0 &&
             options.local_starts >= 0)
      << "bad AcquisitionOptions";
  const int dim = gp.dim();
  const int n = gp.size();

  // Anchors: the best observed points, ties broken by index (deterministic).
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&gp](int a, int b) { return gp.outputs()(a) > gp.outputs()(b); });
  const int anchors = std::max(1, std::min(options.anchors, n));

  const int m_random = options.random_candidates;
  const int m_local = options.local_candidates;
  Eigen::MatrixXd Q(dim, m_random + m_local);
  for (int j = 0; j < m_random; ++j) {
    for (int d = 0; d < dim; ++d) Q(d, j) = rng.Uniform01();
  }
  static constexpr double kScales[] = {0.005, 0.03, 0.15};
  for (int j = 0; j < m_local; ++j) {
    const Eigen::VectorXd centre = gp.inputs().col(order[j % anchors]);
    const double scale = kScales[(j / anchors) % 3];
    for (int d = 0; d < dim; ++d) {
      Q(d, m_random + j) = std::clamp(centre(d) + scale * rng.Normal(), 0.0, 1.0);
    }
  }

  Eigen::VectorXd mean, var;
  gp.PredictBatch(Q, &mean, &var);
  const double floor = VarianceFloor(gp);
  std::vector<double> score(Q.cols());
  for (Eigen::Index j = 0; j < Q.cols(); ++j) {
    score[j] = LogExpectedImprovement(mean(j), std::sqrt(std::max(var(j), floor)), best,
                                      options.xi * gp.output_scale()).value;
  }

  AcquisitionResult out;
  out.evaluations = static_cast<int>(Q.cols());
  std::vector<int> cand(Q.cols());
  std::iota(cand.begin(), cand.end(), 0);
  std::stable_sort(cand.begin(), cand.end(), [&score](int a, int b) { return score[a] > score[b]; });
  out.x = Q.col(cand[0]);
  out.log_ei = score[cand[0]];

  // Starts: the best candidates overall, plus the best of the incumbent's neighbourhood.
  std::vector<int> starts(cand.begin(), cand.begin() + std::min<size_t>(options.local_starts, cand.size()));
  if (m_local > 0 && options.local_starts > 0) {
    int best_local = m_random;
    for (int j = m_random; j < m_random + m_local; ++j) {
      if (score[j] > score[best_local]) best_local = j;
    }
    if (std::find(starts.begin(), starts.end(), best_local) == starts.end()) starts.push_back(best_local);
  }

  const Eigen::VectorXd lo = Eigen::VectorXd::Zero(dim), hi = Eigen::VectorXd::Ones(dim);
  const double xi = options.xi * gp.output_scale();
  const BoxObjective negative_log_ei = [&gp, best, xi, &out](const Eigen::VectorXd& x,
                                                             Eigen::VectorXd* g) {
    ++out.evaluations;
    const double v = LogExpectedImprovementAt(gp, x, best, xi, g);
    if (g) *g = -*g;
    return -v;
  };
  for (int s : starts) {
    const BoxMinimum m = MinimiseInBox(negative_log_ei, Q.col(s), lo, hi, options.minimiser);
    if (std::isfinite(m.value) && -m.value > out.log_ei) {
      out.log_ei = -m.value;
      out.x = m.x;
    }
  }
  return out;
}

}  // namespace btrl::bo
