// pivoting_bench: the pivoting scene's real-time factor at 1 kHz (simulated seconds per wall
// second) and the wall cost of whole pivoting-sim episodes with a fixed theta.
//
//   pivoting_bench [--episodes N] [--box L] [--theta x2,z2,x3,z3,z4] [--trace]
//
// --trace prints the per-tick trace of one episode instead (CSV), for tuning by hand.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/tasks/pivoting_rules.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/pivoting_world.h"
#include "workers/sim/task.h"

namespace btrl::sim {
namespace {

// The hand-found theta of docs/pivoting.md (pivots the mid-size box).
const std::vector<double> kHandTheta = {0.02, 0.09, 0.10, 0.05, 0.0};

int Main(int argc, char** argv) {
  int episodes = 20;
  double box = tasks::pivoting::kBoxLengths[8];
  std::vector<double> theta = kHandTheta;
  bool trace = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--episodes" && i + 1 < argc) {
      episodes = std::atoi(argv[++i]);
    } else if (a == "--box" && i + 1 < argc) {
      box = std::atof(argv[++i]);
    } else if (a == "--theta" && i + 1 < argc) {
      theta.clear();
      std::stringstream ss(argv[++i]);
      for (std::string v; std::getline(ss, v, ',');) theta.push_back(std::atof(v.c_str()));
    } else if (a == "--trace") {
      trace = true;
    } else {
      std::fprintf(stderr, "usage: pivoting_bench [--episodes N] [--box L] [--theta x2,z2,x3,z3,z4] [--trace]\n");
      return 2;
    }
  }
  if (theta.size() != 5) {
    std::fprintf(stderr, "--theta needs 5 values, got %zu\n", theta.size());
    return 2;
  }

  // 1. The bare scene: control steps with a fixed goal pressing the box.
  {
    PivotingScene scene;
    scene.Reset(box, tasks::pivoting::BoxMass(box), {tasks::pivoting::kStartX, tasks::pivoting::kStartZ});
    (void)scene.Command({.goal = {tasks::pivoting::kWallX - box + 0.01, tasks::pivoting::kStartZ}});
    const int steps = 20000;
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    for (int k = 0; k < steps; ++k) scene.Step();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const double sim = steps * scene.physics().dt;
    std::printf("scene: %d control steps (%.1f s simulated) in %.3f s wall, %.3f s CPU: %.1f us/step "
                "(CPU), real-time factor %.1f (wall) %.1f (CPU)\n",
                steps, sim, wall, cpu, cpu / steps * 1e6, sim / wall, sim / cpu);
  }

  // 2. Whole episodes through the tree.
  auto task = MakeTask({.name = "pivoting-sim"});
  if (!task.ok()) {
    std::fprintf(stderr, "%s\n", task.status().ToString().c_str());
    return 1;
  }
  auto world_base = (*task)->NewWorld();
  auto* world = static_cast<PivotingWorld*>(world_base.get());
  world->RecordTrace(trace);
  if (trace) episodes = 1;
  double wall_total = 0, sim_total = 0;
  const std::clock_t c0 = std::clock();
  int successes = 0;
  for (int e = 0; e < episodes; ++e) {
    const auto t0 = std::chrono::steady_clock::now();
    Status s = world->Reset({box});
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.ToString().c_str());
      return 1;
    }
    rollout::FixedThetaSource source((*task)->tree().parameter_space(), theta);
    auto inst = (*task)->tree().Instantiate({.host = world, .params = &source, .clock = &world->clock()});
    if (!inst.ok()) {
      std::fprintf(stderr, "%s\n", inst.status().ToString().c_str());
      return 1;
    }
    auto summary = rollout::RunEpisode(**inst, *world);
    wall_total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!summary.ok()) {
      std::fprintf(stderr, "%s\n", summary.status().ToString().c_str());
      return 1;
    }
    sim_total += world->clock().NowMicros() * 1e-6;
    successes += summary->outcome == tasks::Outcome::kSuccess;
    if (e == 0) {
      std::printf("episode: box L = %.3f, x_1 = %.4f, outcome %s%s%s, return %.3f, max tilt %.1f deg, "
                  "final tilt %.1f deg, %.2f s simulated\n",
                  box, world->context()[0], std::string(tasks::OutcomeName(summary->outcome)).c_str(),
                  summary->reason.empty() ? "" : ": ", summary->reason.c_str(),
                  world->episode_return(), world->max_box_tilt() * 180 / M_PI,
                  world->box_tilt() * 180 / M_PI, world->clock().NowMicros() * 1e-6);
    }
  }
  if (trace) {
    const rollout::TraceTable t = world->Trace();
    for (size_t c = 0; c < t.columns.size(); ++c) std::printf("%s%s", c ? "," : "", t.columns[c].c_str());
    std::printf("\n");
    for (const auto& row : t.rows) {
      for (size_t c = 0; c < row.size(); ++c) std::printf("%s%.5g", c ? "," : "", row[c]);
      std::printf("\n");
    }
    return 0;
  }
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("episodes: %d in %.3f s wall, %.3f s CPU: %.1f ms wall, %.1f ms CPU per episode, "
              "%.2f s simulated each, real-time factor %.1f (wall) %.1f (CPU), %d successes\n",
              episodes, wall_total, cpu, wall_total / episodes * 1e3, cpu / episodes * 1e3,
              sim_total / episodes, sim_total / wall_total, sim_total / cpu, successes);
  return 0;
}

}  // namespace
}  // namespace btrl::sim

int main(int argc, char** argv) { return btrl::sim::Main(argc, argv); }
