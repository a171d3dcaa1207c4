// `btrl bench`: the performance figures, measured side by side in one run (this machine is noisy:
// compare ratios, and read the load printed first).
//   gemm     single-thread 256x256x256 SGEMM rate (LibTorch -> OpenBLAS)
//   sac      gradient steps/s at batch 256, [256, 256] networks, one thread: the explicit-gradient
//            learner, the same update written with autograd as SB3 does, and autograd with the
//            critics frozen for the actor loss; FLOPs per update and the FLOP-limited ceiling
//   rollout  obstacle2d BT episodes with a fixed theta: way-points/s on one core, BT ticks and
//            Bullet distance queries included
//   replay   bytes per obstacle2d transition with a 1e6-transition buffer filled
#include <ATen/ATen.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <thread>

#include "core/rl/replay_buffer.h"
#include "core/rl/sac_autograd.h"
#include "core/rl/sac_learner.h"
#include "core/tasks/obstacle2d_rules.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/task.h"

namespace btrl::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string LoadAverage() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

int64_t RssBytes() {
  std::ifstream f("/proc/self/statm");
  int64_t size = 0, resident = 0;
  f >> size >> resident;
  return resident * 4096;
}

double GemmGflops(double seconds) {
  at::Tensor a = at::randn({256, 256}), b = at::randn({256, 256}), c = at::empty({256, 256});
  for (int i = 0; i < 50; ++i) at::mm_out(c, a, b);
  int64_t n = 0;
  const auto t0 = Clock::now();
  while (Seconds(t0) < seconds) {
    for (int i = 0; i < 100; ++i) at::mm_out(c, a, b);
    n += 100;
  }
  return 2.0 * 256 * 256 * 256 * n / Seconds(t0) / 1e9;
}

rl::ReplayBuffer FilledBuffer(int obs, int act, int n) {
  rl::ReplayBuffer rb(obs, act, 100000);
  Rng r(1);
  std::vector<float> o(obs), no(obs), a(act);
  for (int i = 0; i < n; ++i) {
    for (auto& v : o) v = static_cast<float>(r.Uniform(0, 1));
    for (auto& v : no) v = static_cast<float>(r.Uniform(0, 1));
    for (auto& v : a) v = static_cast<float>(r.Uniform(-1, 1));
    (void)rb.Add(o, a, static_cast<float>(r.Uniform(0, 30)), no, i % 3 == 0);
  }
  return rb;
}

// Steps/s of `update` (called with a fresh batch each time) over `steps` steps after a warm-up.
double UpdatesPerSecond(rl::ReplayBuffer& rb, int steps, const std::function<void(rl::SacBatch&)>& update) {
  rl::SacBatch batch;
  Rng s(1);
  for (int i = 0; i < 20; ++i) {
    rb.Sample(256, s, &batch);
    update(batch);
  }
  const auto t0 = Clock::now();
  for (int i = 0; i < steps; ++i) {
    rb.Sample(256, s, &batch);
    update(batch);
  }
  return steps / Seconds(t0);
}

void BenchSac(int steps, double gemm) {
  rl::SacOptions o;
  o.obs_dim = 6;
  o.action_dim = 2;
  o.reward_scale = 0.01;
  rl::ReplayBuffer rb = FilledBuffer(6, 2, 5000);
  rl::SacLearner explicit_learner(o, 1);
  Rng n1(2), n2(2), n3(2);
  rl::SacLearner init(o, 1);
  rl::AutogradSac plain(init, {.freeze_critics_for_actor = false});
  rl::AutogradSac frozen(init, {.freeze_critics_for_actor = true});
  // Interleave rounds so load changes hit all three alike.
  double e = 0, p = 0, f = 0;
  const int rounds = 3;
  for (int r = 0; r < rounds; ++r) {
    e += UpdatesPerSecond(rb, steps, [&](rl::SacBatch& b) { (void)explicit_learner.Update(b, n1); });
    p += UpdatesPerSecond(rb, steps / 2, [&](rl::SacBatch& b) { plain.Update(b, n2); });
    f += UpdatesPerSecond(rb, steps / 2, [&](rl::SacBatch& b) { frozen.Update(b, n3); });
  }
  e /= rounds;
  p /= rounds;
  f /= rounds;
  const double flops = static_cast<double>(explicit_learner.UpdateFlops(256));
  const double ceiling = gemm * 1e9 / flops;
  std::printf("sac.flops_per_update          %.1f MFLOP (matrix products only)\n", flops / 1e6);
  std::printf("sac.flop_limit                %.1f steps/s (GEMM rate / FLOPs per update)\n", ceiling);
  std::printf("sac.autograd_sb3_style        %.1f steps/s\n", p);
  std::printf("sac.autograd_frozen_critics   %.1f steps/s  (%.2fx autograd)\n", f, f / p);
  std::printf("sac.explicit_gradients        %.1f steps/s  (%.2fx autograd, %.0f%% of the FLOP limit)\n",
              e, e / p, 100.0 * e / ceiling);
  std::printf("sac.vs_sb3_reference          %.2fx  (SB3 2.4.1 measured 91-96 steps/s on this machine kind)\n",
              e / 96.0);

  // Two learners on two threads of this process, as a learner's slots run: each thread's steps/s
  // against one thread alone (two processes at once are measured by running two benches).
  const int threads = 2;
  std::vector<rl::ReplayBuffer> buffers;
  std::vector<std::unique_ptr<rl::SacLearner>> learners;
  for (int t = 0; t < threads; ++t) {
    buffers.push_back(FilledBuffer(6, 2, 5000));
    learners.push_back(std::make_unique<rl::SacLearner>(o, 1 + t));
  }
  std::vector<double> rates(threads);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      Rng noise(3 + t);
      rates[t] = UpdatesPerSecond(buffers[t], steps * 2, [&](rl::SacBatch& b) { (void)learners[t]->Update(b, noise); });
    });
  }
  for (std::thread& th : pool) th.join();
  std::printf("sac.explicit_two_threads      %.1f and %.1f steps/s per thread  (%.0f%% of one thread alone)\n",
              rates[0], rates[1], 100.0 * (rates[0] + rates[1]) / 2 / e);
}

void BenchRollout(double seconds) {
  auto task = sim::MakeTask({.name = "obstacle2d"});
  BTRL_CHECK(task.ok()) << task.status();
  auto world = (*task)->NewWorld();
  const bt::ParameterSpace& space = (*task)->tree().parameter_space();
  // Over the obstacle and down to G: succeeds on most contexts (120-160 way-points).
  rollout::FixedThetaSource source(space, {0.2, 0.5, 0.3, 0.0, 0.2, -0.45});
  Rng rng(5);
  const std::vector<tasks::Context> contexts = tasks::obstacle2d::Space().LatinHypercube(64, rng);
  int64_t waypoints = 0, episodes = 0, ticks = 0;
  std::set<std::string> outcomes;
  const auto t0 = Clock::now();
  while (Seconds(t0) < seconds) {
    for (int i = 0; i < 64; ++i) {
      BTRL_CHECK(world->Reset(contexts[(episodes + i) % contexts.size()]).ok());
      auto inst = (*task)->tree().Instantiate({.host = world.get(), .params = &source, .clock = &world->clock()});
      auto s = rollout::RunEpisode(**inst, *world);
      BTRL_CHECK(s.ok()) << s.status();
      waypoints += s->steps;
      ticks += s->ticks;
      outcomes.insert(std::string(tasks::OutcomeName(s->outcome)));
    }
    episodes += 64;
  }
  const double secs = Seconds(t0);
  std::string oc;
  for (const auto& o : outcomes) oc += (oc.empty() ? "" : ",") + o;
  std::printf("rollout.waypoints_per_s       %.0f  (one core; BT ticks + Bullet queries + rewards)\n",
              waypoints / secs);
  std::printf("rollout.episodes_per_s        %.0f  (%.1f way-points, %.1f ticks per episode; outcomes %s)\n",
              episodes / secs, static_cast<double>(waypoints) / episodes,
              static_cast<double>(ticks) / episodes, oc.c_str());
}

void BenchReplay() {
  const int64_t n = 1000000;
  const int64_t rss0 = RssBytes();
  rl::ReplayBuffer rb(6, 2, n);
  std::vector<float> o(6, 0.5f), a(2, 0.1f);
  for (int64_t i = 0; i < n; ++i) (void)rb.Add(o, a, 1.0f, o, false);
  const int64_t rss1 = RssBytes();
  std::printf("replay.bytes_per_transition   %.1f  (obstacle2d BT-SAC: obs 6, action 2; capacity 1e6 full)\n",
              static_cast<double>(rb.allocated_bytes()) / n);
  std::printf("replay.rss_growth_per_transition %.1f bytes (process RSS before/after filling)\n",
              static_cast<double>(rss1 - rss0) / n);
}

}  // namespace

int BenchCommand(const std::vector<std::string>& args) {
  std::string sections = "gemm,sac,rollout,replay";
  int sac_steps = 300;
  double seconds = 3.0;
  Flags f("bench");
  f.String("sections", &sections, "comma-separated: gemm, sac, rollout, replay");
  f.Int("sac-steps", &sac_steps, "explicit-learner updates per round (3 rounds; autograd gets half)");
  f.Double("seconds", &seconds, "duration of the gemm and rollout measurements");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  std::set<std::string> want;
  std::stringstream ss(sections);
  for (std::string s; std::getline(ss, s, ',');) {
    if (s != "gemm" && s != "sac" && s != "rollout" && s != "replay") {
      return Fail("bench", "unknown section '" + s + "' (gemm, sac, rollout, replay)", 2);
    }
    want.insert(s);
  }
  std::printf("machine.load_average          %s  (1, 5, 15 min)\n", LoadAverage().c_str());
  std::printf("machine.hardware_threads      %u  (measured on one thread)\n", std::thread::hardware_concurrency());
  double gemm = 0;
  if (want.count("gemm") || want.count("sac")) {
    gemm = GemmGflops(std::min(seconds, 2.0));
    std::printf("gemm.gflops_single_thread     %.1f  (256x256x256 SGEMM)\n", gemm);
  }
  std::fflush(stdout);
  if (want.count("sac")) BenchSac(sac_steps, gemm);
  std::fflush(stdout);
  if (want.count("rollout")) BenchRollout(seconds);
  std::fflush(stdout);
  if (want.count("replay")) BenchReplay();
  std::printf("machine.load_average_after    %s\n", LoadAverage().c_str());
  return 0;
}

}  // namespace btrl::cli
