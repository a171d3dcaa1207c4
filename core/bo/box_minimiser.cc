#include "core/bo/box_minimiser.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "core/common/logging.h"

namespace btrl::bo {
namespace {

Eigen::VectorXd Project(const Eigen::VectorXd& x, const Eigen::VectorXd& lo,
                        const Eigen::VectorXd& hi) {
  return x.cwiseMax(lo).cwiseMin(hi);
}

// Components that may move: not at a bound with the gradient pushing further out of the box.
Eigen::VectorXd FreeMask(const Eigen::VectorXd& x, const Eigen::VectorXd& g, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi) {
  Eigen::VectorXd m(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool stuck = (x(i) <= lo(i) && g(i) > 0) || (x(i) >= hi(i) && g(i) < 0) || lo(i) == hi(i);
    m(i) = stuck ? 0.0 : 1.0;
  }
  return m;
}

}  // namespace

BoxMinimum MinimiseInBox(const BoxObjective& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, const BoxMinimiserOptions& options) {
  BTRL_CHECK(x0.size() == lo.size() && x0.size() == hi.size()) << "size mismatch";
  BTRL_CHECK((lo.array() <= hi.array()).all()) << "lo must not exceed hi";
  const Eigen::Index n = x0.size();

  BoxMinimum out;
  out.x = Project(x0, lo, hi);
  Eigen::VectorXd g(n);
  out.value = f(out.x, &g);
  out.evaluations = 1;
  if (!std::isfinite(out.value) || !g.allFinite()) return out;

  struct Pair {
    Eigen::VectorXd s, y;
    double rho;
  };
  std::deque<Pair> pairs;
  const double box_scale = std::max((hi - lo).maxCoeff(), 1e-300);

  for (int iter = 0; iter < options.max_iterations; ++iter) {
    const Eigen::VectorXd free = FreeMask(out.x, g, lo, hi);
    const Eigen::VectorXd gf = g.cwiseProduct(free);
    if (gf.lpNorm<Eigen::Infinity>() < options.gradient_tolerance) {
      out.converged = true;
      return out;
    }

    // Two-loop recursion over the free subspace.
    Eigen::VectorXd q = gf;
    std::vector<double> a(pairs.size());
    for (int i = static_cast<int>(pairs.size()) - 1; i >= 0; --i) {
      a[i] = pairs[i].rho * pairs[i].s.cwiseProduct(free).dot(q);
      q -= a[i] * pairs[i].y.cwiseProduct(free);
    }
    if (!pairs.empty()) {
      const Pair& last = pairs.back();
      q *= last.s.dot(last.y) / last.y.squaredNorm();
    }
    for (size_t i = 0; i < pairs.size(); ++i) {
      const double b = pairs[i].rho * pairs[i].y.cwiseProduct(free).dot(q);
      q += (a[i] - b) * pairs[i].s.cwiseProduct(free);
    }
    Eigen::VectorXd d = -q.cwiseProduct(free);
    if (!(d.dot(gf) < 0)) {  // not a descent direction (or NaN): restart from steepest descent
      pairs.clear();
      d = -gf;
    }
    double step = 1.0;
    if (pairs.empty()) step = std::min(1.0, options.initial_step_fraction * box_scale / d.norm());

    // Backtracking along the projected path.
    bool accepted = false;
    Eigen::VectorXd x_new, g_new(n);
    double f_new = 0;
    for (int ls = 0; ls < options.max_line_search_steps; ++ls) {
      x_new = Project(out.x + step * d, lo, hi);
      f_new = f(x_new, &g_new);
      ++out.evaluations;
      if (std::isfinite(f_new) && g_new.allFinite() &&
          f_new <= out.value + 1e-4 * g.dot(x_new - out.x)) {
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    if (!accepted) {
      if (!pairs.empty()) {  // the quasi-Newton model may be stale: retry once from steepest descent
        pairs.clear();
        continue;
      }
      return out;
    }

    const Eigen::VectorXd s = x_new - out.x;
    const Eigen::VectorXd y = g_new - g;
    const double sy = s.dot(y);
    const double decrease = out.value - f_new;
    out.x = x_new;
    out.value = f_new;
    g = g_new;
    ++out.iterations;
    if (sy > 1e-12 * s.norm() * y.norm() && sy > 0) {
      pairs.push_back({s, y, 1.0 / sy});
      if (static_cast<int>(pairs.size()) > options.memory) pairs.pop_front();
    }
    if (decrease <= options.relative_tolerance * std::max(1.0, std::abs(out.value))) {
      out.converged = true;
      return out;
    }
  }
  return out;
}

}  // namespace btrl::bo
