// bo_bench: BT-BO cost and quality on known functions.
//   bo_bench [--runs N] [--seed S]
// stderr: seconds per 200-evaluation run on the 6-D Hartmann function (the GP dominates: a real
// objective, a BT rollout, costs ~0.1 ms), with the fit / acquisition split and the best value.
// stdout: the Branin regret curve as CSV, "evaluation,best_so_far,regret" (regret = best-so-far
// branin minus its optimum 0.397887), 200 evaluations, seed S.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/bo/bayesian_optimiser.h"
#include "core/bo/testing/test_functions.h"

namespace {

using btrl::bo::BayesianOptimiser;
using btrl::bo::BoOptions;

int Run(int runs, uint64_t seed) {
  namespace t = btrl::bo::testing;
  double total = 0;
  for (int r = 0; r < runs; ++r) {
    auto bo = BayesianOptimiser::Create(t::Hartmann6Dims(), BoOptions{}, btrl::Rng(seed + r));
    if (!bo.ok()) {
      std::fprintf(stderr, "%s\n", bo.status().ToString().c_str());
      return 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = bo->Maximise(t::NegHartmann6, 200);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!res.ok()) {
      std::fprintf(stderr, "%s\n", res.status().ToString().c_str());
      return 1;
    }
    total += sec;
    const auto s = bo->stats();
    std::fprintf(stderr,
                 "hartmann6 seed %llu: %.3f s / 200 evals (fit %.3f s, %d fits, %d appends, %d lml evals; "
                 "acquisition %.3f s); best %.5f of %.5f (%.3f%%) at evaluation %d; jitter events %d\n",
                 static_cast<unsigned long long>(seed + r), sec, s.fit_seconds, s.gp.fits, s.gp.appends,
                 s.gp.likelihood_evaluations, s.acquisition_seconds, res->best_y, t::kHartmann6Maximum,
                 100 * (t::kHartmann6Maximum - res->best_y) / t::kHartmann6Maximum, res->best_evaluation,
                 s.gp.jitter_events);
  }
  std::fprintf(stderr, "mean seconds per 200-evaluation 6-D context: %.3f over %d runs\n", total / runs, runs);

  auto bo = BayesianOptimiser::Create(t::BraninDims(), BoOptions{}, btrl::Rng(seed));
  const auto res = bo->Maximise(t::NegBranin, 200);
  if (!res.ok()) {
    std::fprintf(stderr, "%s\n", res.status().ToString().c_str());
    return 1;
  }
  std::printf("evaluation,best_so_far,regret\n");
  double best = -1e300;
  for (size_t i = 0; i < res->ys.size(); ++i) {
    best = std::max(best, res->ys[i]);
    std::printf("%zu,%.9g,%.9g\n", i + 1, -best, -best - t::kBraninMinimum);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  uint64_t seed = 1;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--runs")) {
      runs = std::atoi(argv[i + 1]);
    } else if (!std::strcmp(argv[i], "--seed")) {
      seed = std::strtoull(argv[i + 1], nullptr, 10);
    } else {
      std::fprintf(stderr, "usage: bo_bench [--runs N] [--seed S]\n");
      return 2;
    }
  }
  return Run(runs < 1 ? 1 : runs, seed);
}
