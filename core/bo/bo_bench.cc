// bo_bench: BT-BO cost and quality on known functions.
//   bo_bench [--runs N] [--seed S] [BoOptions knobs, see --help]
// stderr: seconds per 200-evaluation run on the 6-D Hartmann function (the GP dominates: a real
// objective, a BT rollout, costs ~0.1 ms), with the fit / acquisition split and the best value.
// stdout: the Branin regret curve as CSV, "evaluation,best_so_far,regret" (regret = best-so-far
// branin minus its optimum 0.397887), 200 evaluations, seed S.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/bo/bayesian_optimiser.h"
#include "core/bo/testing/test_functions.h"

namespace {

using btrl::bo::BayesianOptimiser;
using btrl::bo::BoOptions;

int Run(int runs, uint64_t seed, const BoOptions& options) {
  namespace t = btrl::bo::testing;
  double total = 0, total_cpu = 0;
  for (int r = 0; r < runs; ++r) {
    auto bo = BayesianOptimiser::Create(t::Hartmann6Dims(), options, btrl::Rng(seed + r));
    if (!bo.ok()) {
      std::fprintf(stderr, "%s\n", bo.status().ToString().c_str());
      return 1;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const auto res = bo->Maximise(t::NegHartmann6, 200);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    if (!res.ok()) {
      std::fprintf(stderr, "%s\n", res.status().ToString().c_str());
      return 1;
    }
    total += sec;
    total_cpu += cpu;
    const auto s = bo->stats();
    std::fprintf(stderr,
                 "hartmann6 seed %llu: %.3f s wall, %.3f s cpu / 200 evals (fit %.3f s, %d fits, %d appends, %d lml evals; "
                 "acquisition %.3f s, %d posterior evals); best %.5f of %.5f (%.3f%%) at evaluation %d; jitter events %d\n",
                 static_cast<unsigned long long>(seed + r), sec, cpu, s.fit_seconds, s.gp.fits, s.gp.appends,
                 s.gp.likelihood_evaluations, s.acquisition_seconds, s.acquisition_evaluations, res->best_y, t::kHartmann6Maximum,
                 100 * (t::kHartmann6Maximum - res->best_y) / t::kHartmann6Maximum, res->best_evaluation,
                 s.gp.jitter_events);
  }
  std::fprintf(stderr, "mean seconds per 200-evaluation 6-D context: %.3f wall, %.3f cpu over %d runs\n",
               total / runs, total_cpu / runs, runs);

  auto bo = BayesianOptimiser::Create(t::BraninDims(), options, btrl::Rng(seed));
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
  BoOptions o;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* v = argv[i + 1];
    if (flag == "--runs") {
      runs = std::atoi(v);
    } else if (flag == "--seed") {
      seed = std::strtoull(v, nullptr, 10);
    } else if (flag == "--refit-every-until") {  // the BoOptions knobs, for tuning
      o.refit_every_until = std::atoi(v);
    } else if (flag == "--refit-growth") {
      o.refit_growth = std::atof(v);
    } else if (flag == "--gp-random-restarts") {
      o.gp.random_restarts = std::atoi(v);
    } else if (flag == "--gp-local-starts") {
      o.gp.local_starts = std::atoi(v);
    } else if (flag == "--random-candidates") {
      o.acquisition.random_candidates = std::atoi(v);
    } else if (flag == "--local-candidates") {
      o.acquisition.local_candidates = std::atoi(v);
    } else if (flag == "--acq-local-starts") {
      o.acquisition.local_starts = std::atoi(v);
    } else if (flag == "--max-length-scale") {
      o.gp.max_length_scale = std::atof(v);
    } else if (flag == "--ls-prior") {  // shape,rate
      std::sscanf(v, "%lf,%lf", &o.gp.length_scale_prior.shape, &o.gp.length_scale_prior.rate);
    } else if (flag == "--xi") {
      o.acquisition.xi = std::atof(v);
    } else if (flag == "--acq-max-iterations") {
      o.acquisition.minimiser.max_iterations = std::atoi(v);
    } else {
      std::fprintf(stderr,
                   "usage: bo_bench [--runs N] [--seed S] [--refit-every-until N] [--refit-growth F]\n"
                   "  [--gp-random-restarts N] [--gp-local-starts N] [--random-candidates N]\n"
                   "  [--local-candidates N] [--acq-local-starts N] [--acq-max-iterations N] [--xi F]\n"
                   "  [--max-length-scale F] [--ls-prior SHAPE,RATE]\n");
      return 2;
    }
  }
  return Run(runs < 1 ? 1 : runs, seed, o);
}
