// Test helper: a small results database with two sweeps whose every number is known, built
// through storage's ResultStore API (the same path the trainer writes by).
//
// Sweep "table1-fixture" (obstacle2d, K = 3, config: bt-sac and sac x n in {1, 5} x 3 seeds, a
// "# commit: 0123abcd" line):
//   bt-sac n=1  seeds 0-2 finished: validation means 1000, 1100, 1200; collisions 2, 1, 3
//   bt-sac n=5  seeds 0-1 finished: 1500, 1540; collisions 0, 1; seed 2 FAILED ("worker lost")
//   sac    n=1  seeds 0-2 finished: 600, 700, 950; collisions 4, 3, 4
//   sac    n=5  seeds 0-1 finished: 1400, 1460; collisions 1, 1; seed 2 still RUNNING
//   bt-sac n=4  trained on the validation set (training contexts = validation contexts),
//               seeds 0-2: 1580, 1590, 1600; no collisions
//   bt-bo-on-validation n=4 (by its name only: its training contexts are not the validation
//               ones) seeds 0-2: 1610, 1612, 1614; no collisions; no learning curve
// Every run has 4 validation contexts. Curves every 20 episodes over [0, 400]: a linear rise from
// 100 to a plateau reached at episode P, flat after: bt-sac P = 100 + 20 * seed, plateau
// 1000 + 10 * seed (each seed converges at P + 160); sac P = 200 + 40 * seed, plateau 700 (seed 2
// never converges within 400 episodes).
//
// Sweep "fig4b-fixture" (obstacle2d-forbidden, bt-sac and bt-sac-episode, n = 4, K in {3, 4},
// 2 seeds, all finished): validation means (bt-sac) 1300 + 10 * seed - 50 * (K - 3),
// (episode) 900 + 10 * seed - 200 * (K - 3); collisions 0 (bt-sac) and K - 2 (episode).
//
// Sweep "sac30-fixture" (obstacle2d, K = 3, sac n = 30, 2 seeds, finished, no commit line), a
// column run apart: validation means 1700, 1800; no collisions; curves as sac's above.
//
// BuildPivotingFixture's database has three sweeps of Table 2 (pivoting-sim, bt-sac, n = 4, K = 3,
// 2 seeds each, every run's validation contexts the 16 boxes):
//   "table2-pi_i"  (no training_set in its config: the default, pi_i; its runs have no stored
//                  context sets, so the config names their set)
//                  seed 0 succeeds on every box but 12.5 and 20.5 cm (14 of 16); seed 1 on every
//                  box but 12.5 cm (15)
//   "table2-pi_es" (runs store pi_es's 4 boxes as training contexts)
//                  seed 0 succeeds on the 10 shortest boxes, 12.2 .. 15.7 cm; seed 1 FAILED
//                  ("worker lost")
//   "table2-pi_el" (runs store pi_el's boxes)
//                  seed 0 succeeds on 14.0 .. 20.5 cm (12); seed 1 is "finished" with only 12
//                  validation rows (boxes 12.2 .. 16.5, all successes): an evaluation cut short
// The boxes a run does not succeed on end in "failure". Curves every 20 episodes over [0, 400]
// (the failed run's to 200): from 100 up to 400 + 50 * seed at episode 100 + 20 * seed. The
// pi_es sweep is not finished; the others are.
//
// Thread safety: test code.
#pragma once

#include <cstdint>
#include <string>

namespace btrl::report::testing {

struct ReportFixture {
  int64_t table1_sweep = 0;
  int64_t fig4b_sweep = 0;
  int64_t sac_column_sweep = 0;
};

struct PivotingFixture {
  int64_t pi_i_sweep = 0;
  int64_t pi_es_sweep = 0;
  int64_t pi_el_sweep = 0;
};

// Each creates the database at db_path (which must not exist) and dies on any storage error.
ReportFixture BuildReportFixture(const std::string& db_path);
PivotingFixture BuildPivotingFixture(const std::string& db_path);

}  // namespace btrl::report::testing
