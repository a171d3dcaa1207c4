// pivoting_bench: the pivoting scene's real-time factor at 1 kHz (simulated seconds per wall
// second) and the wall cost of whole pivoting-sim episodes with a fixed theta.
//
//   pivoting_bench [--episodes N] [--box L] [--theta x2,z2,x3,z3,z4] [--trace]
//   pivoting_bench --landscape N [--boxes pi_i|pi_es|pi_el|all|L,L,..] [--seed S]
//                  [--physics name=value,..] [--tree FILE] [--csv FILE]
//
// --trace prints the per-tick trace of one episode instead (CSV), for tuning by hand.
// --landscape runs N thetas drawn uniformly in the tree's bounds (seeded) on each box and prints
// how many succeed, drop, stop for safety or fail otherwise per box: how rare success is for a
// policy's uniform warm-up. --physics overrides PivotingPhysics fields (finger_friction,
// box_friction, table_friction, wall_friction, max_control_force) to see how the landscape moves
// with the scene; --tree samples in another tree's bounds; --csv writes one row per theta and box.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "core/tasks/pivoting_rules.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/pivoting_world.h"
#include "workers/sim/task.h"

namespace btrl::sim {
namespace {

// The hand-found theta of docs/pivoting.md (pivots the mid-size box).
const std::vector<double> kHandTheta = {0.02, 0.09, 0.10, 0.05, 0.0};

std::vector<double> SplitDoubles(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string v; std::getline(ss, v, ',');) out.push_back(std::atof(v.c_str()));
  return out;
}

StatusOr<std::vector<double>> BoxesNamed(const std::string& name) {
  if (name == "all") {
    return std::vector<double>(tasks::pivoting::kBoxLengths.begin(), tasks::pivoting::kBoxLengths.end());
  }
  for (const tasks::pivoting::TrainingSet& t : tasks::pivoting::TrainingSets()) {
    if (name == t.name) return std::vector<double>(t.lengths.begin(), t.lengths.end());
  }
  std::vector<double> boxes = SplitDoubles(name);
  for (double L : boxes) BTRL_RETURN_IF_ERROR(tasks::pivoting::BoxIndex(L).status());
  return boxes;
}

Status SetPhysics(const std::string& assignments, PivotingPhysics* p) {
  std::stringstream ss(assignments);
  for (std::string kv; std::getline(ss, kv, ',');) {
    const size_t eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    if (eq == std::string::npos) return InvalidArgumentError("--physics: '" + kv + "' is not name=value");
    const double v = std::atof(kv.c_str() + eq + 1);
    if (key == "finger_friction") p->finger_friction = v;
    else if (key == "box_friction") p->box_friction = v;
    else if (key == "table_friction") p->table_friction = v;
    else if (key == "wall_friction") p->wall_friction = v;
    else if (key == "max_control_force") p->max_control_force = v;
    else return InvalidArgumentError("--physics: no field '" + key + "' (finger_friction, box_friction, table_friction, wall_friction, max_control_force)");
  }
  return Status::Ok();
}

// Runs `thetas` on every box of `boxes` and prints the outcome counts per box.
int Landscape(int thetas, const std::vector<double>& boxes, uint64_t seed, const PivotingPhysics& physics,
              const std::string& tree_file, const std::string& csv_path) {
  auto task = MakeTask({.name = "pivoting-sim", .tree_file = tree_file});
  if (!task.ok()) {
    std::fprintf(stderr, "%s\n", task.status().ToString().c_str());
    return 1;
  }
  const bt::ParameterSpace& space = (*task)->tree().parameter_space();
  PivotingWorld world(PivotingOptions{.physics = physics});
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (!csv_path.empty() && csv == nullptr) {
    std::fprintf(stderr, "cannot write %s\n", csv_path.c_str());
    return 1;
  }
  if (csv != nullptr) {
    for (const std::string& n : space.ComponentNames()) std::fprintf(csv, "%s,", n.c_str());
    std::fprintf(csv, "box,outcome,reason,return,max_tilt_deg\n");
  }
  Rng rng(seed);
  struct Counts {
    int success = 0, drop = 0, safety = 0, other = 0;
  };
  std::vector<Counts> counts(boxes.size());
  int any_success = 0;
  const std::clock_t c0 = std::clock();
  for (int k = 0; k < thetas; ++k) {
    std::vector<double> theta;
    for (const bt::ParameterizedAction& a : space.actions()) {
      for (const bt::ParamComponent& c : a.components) theta.push_back(rng.Uniform(c.lo, c.hi));
    }
    bool succeeded = false;
    for (size_t b = 0; b < boxes.size(); ++b) {
      if (Status s = world.Reset({boxes[b]}); !s.ok()) {
        std::fprintf(stderr, "%s\n", s.ToString().c_str());
        return 1;
      }
      rollout::FixedThetaSource source(space, theta);
      auto inst = (*task)->tree().Instantiate({.host = &world, .params = &source, .clock = &world.clock()});
      if (!inst.ok()) {
        std::fprintf(stderr, "%s\n", inst.status().ToString().c_str());
        return 1;
      }
      auto summary = rollout::RunEpisode(**inst, world);
      if (!summary.ok()) {
        std::fprintf(stderr, "%s\n", summary.status().ToString().c_str());
        return 1;
      }
      const std::string outcome(tasks::OutcomeName(summary->outcome));
      Counts& c = counts[b];
      if (summary->outcome == tasks::Outcome::kSuccess) {
        ++c.success;
        succeeded = true;
      } else if (outcome == "safety_stop") {
        ++c.safety;
      } else if (summary->reason.find("drop") != std::string::npos) {
        ++c.drop;
      } else {
        ++c.other;
      }
      if (csv != nullptr) {
        for (double v : theta) std::fprintf(csv, "%.5f,", v);
        std::string reason = summary->reason;
        for (char& ch : reason) ch = ch == ',' ? ';' : ch;
        std::fprintf(csv, "%.3f,%s,%s,%.3f,%.1f\n", boxes[b], outcome.c_str(), reason.c_str(),
                     world.episode_return(), world.max_box_tilt() * 180 / M_PI);
      }
    }
    any_success += succeeded;
  }
  if (csv != nullptr) std::fclose(csv);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  std::printf("landscape: %d thetas uniform in the tree's bounds (seed %llu) x %zu boxes, %.1f s CPU\n", thetas,
              static_cast<unsigned long long>(seed), boxes.size(), cpu);
  std::printf("physics: finger %.2f box %.2f table %.2f wall %.2f friction, control force <= %.1f N\n",
              physics.finger_friction, physics.box_friction, physics.table_friction, physics.wall_friction,
              physics.max_control_force);
  std::printf("%8s %8s %8s %8s %8s\n", "box (cm)", "success", "drop", "safety", "other");
  for (size_t b = 0; b < boxes.size(); ++b) {
    std::printf("%8.1f %8d %8d %8d %8d\n", boxes[b] * 100, counts[b].success, counts[b].drop, counts[b].safety,
                counts[b].other);
  }
  std::printf("thetas that succeed on at least one box: %d of %d\n", any_success, thetas);
  return 0;
}

int Main(int argc, char** argv) {
  int episodes = 20;
  double box = tasks::pivoting::kBoxLengths[8];
  std::vector<double> theta = kHandTheta;
  bool trace = false;
  int landscape = 0;
  std::string boxes_name = "pi_i", csv, tree_file;
  uint64_t seed = 1;
  PivotingPhysics physics;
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
    } else if (a == "--landscape" && i + 1 < argc) {
      landscape = std::atoi(argv[++i]);
    } else if (a == "--boxes" && i + 1 < argc) {
      boxes_name = argv[++i];
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--tree" && i + 1 < argc) {
      tree_file = argv[++i];
    } else if (a == "--csv" && i + 1 < argc) {
      csv = argv[++i];
    } else if (a == "--physics" && i + 1 < argc) {
      if (Status s = SetPhysics(argv[++i], &physics); !s.ok()) {
        std::fprintf(stderr, "%s\n", s.message().c_str());
        return 2;
      }
    } else {
      std::fprintf(stderr,
                   "usage: pivoting_bench [--episodes N] [--box L] [--theta x2,z2,x3,z3,z4] [--trace]\n"
                   "       pivoting_bench --landscape N [--boxes pi_i|pi_es|pi_el|all|L,L,..] [--seed S] "
                   "[--physics name=value,..] [--tree FILE] [--csv FILE]\n");
      return 2;
    }
  }
  if (landscape > 0) {
    auto boxes = BoxesNamed(boxes_name);
    if (!boxes.ok()) {
      std::fprintf(stderr, "--boxes: %s\n", boxes.status().message().c_str());
      return 2;
    }
    return Landscape(landscape, *boxes, seed, physics, tree_file, csv);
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
