// btrl-placement-sim: runs the placement policy in a discrete-event simulation of a cluster
// (scheduler/sim/cluster_sim.h) and prints slot utilisation over time and overall, the policy's
// decisions/s, memory, the time to re-place work after a mass failure and the makespan against the
// ideal. Exit status 1 when a guarantee broke (a run finished twice, an episode lost, ...), 2 on a
// bad flag.
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include "scheduler/sim/cluster_sim.h"
#include "scheduler/sim/service_loop_cost.h"

namespace {

using btrl::scheduler::sim::SimOptions;
using btrl::scheduler::sim::SimReport;

int g_service_loops = 1;
int g_cpu_clock = 0;

void PrintServiceLoops(const SimOptions& o) {
  btrl::scheduler::sim::ServiceLoopSize size{o.learner_hosts, o.slots_per_host, o.worker_hosts * o.workers_per_host, o.runs};
  const auto c = btrl::scheduler::sim::MeasureServiceLoops(size);
  std::printf("scheduler_service.cc's own walks around the policy at this size (emulated, same containers, CPU time): "
              "CheckStalls %.1f us (x 10/s), CheckLiveness %.1f us (x 10/s), PublishStatus %.1f us (x 2/s);\n"
              "  = %.2f%% of a core\n",
              c.stalls_us, c.liveness_us, c.status_us, 100 * c.cpu_share());
}

struct Flag {
  std::string help;
  std::function<bool(const std::string&)> set;
};

template <typename T>
Flag Num(T* v, std::string help) {
  return {std::move(help), [v](const std::string& s) {
            char* end = nullptr;
            const double d = std::strtod(s.c_str(), &end);
            if (end == s.c_str() || *end != '\0') return false;
            *v = static_cast<T>(d);
            return static_cast<double>(*v) == d || !std::is_integral_v<T>;
          }};
}

Flag IntList(std::vector<int>* v, std::string help) {
  return {std::move(help), [v](const std::string& s) {
            std::vector<int> out;
            std::stringstream in(s);
            std::string item;
            while (std::getline(in, item, ',')) {
              char* end = nullptr;
              const long n = std::strtol(item.c_str(), &end, 10);
              if (item.empty() || *end != '\0') return false;
              out.push_back(static_cast<int>(n));
            }
            *v = out;
            return !out.empty();
          }};
}

std::map<std::string, Flag> Flags(SimOptions* o) {
  return {
      {"seed", Num(&o->seed, "seed of every random stream")},
      {"learner-hosts", Num(&o->learner_hosts, "learner hosts (one learner process each)")},
      {"slots", Num(&o->slots_per_host, "learner slots per learner host")},
      {"worker-hosts", Num(&o->worker_hosts, "worker hosts")},
      {"workers", Num(&o->workers_per_host, "workers per worker host")},
      {"runs", Num(&o->runs, "runs in the sweep")},
      {"episodes", Num(&o->episodes, "training episodes per run")},
      {"eval-every", Num(&o->eval_every, "a curve point every this many training episodes (0: none)")},
      {"contexts", IntList(&o->contexts, "training contexts per run, cycled over runs (e.g. 1,5,10,20,30)")},
      {"validation", Num(&o->validation, "validation contexts per run")},
      {"checkpoint-every", Num(&o->checkpoint_every, "training episodes between checkpoints")},
      {"train-s", Num(&o->train_s, "median training episode (s)")},
      {"eval-s", Num(&o->eval_s, "median evaluation episode (s)")},
      {"episode-sigma", Num(&o->episode_sigma, "lognormal sigma of episode durations")},
      {"run-sigma", Num(&o->run_sigma, "lognormal sigma of a per-run duration factor")},
      {"net-s", Num(&o->net_s, "one message between processes (s)")},
      {"load-s", Num(&o->load_s, "a learner loading a fresh run (s)")},
      {"resume-s", Num(&o->resume_s, "a learner loading a run from its checkpoint (s)")},
      {"checkpoint-s", Num(&o->checkpoint_s, "a checkpoint's upload (s)")},
      {"learner-timeout-s", Num(&o->learner_timeout_s, "silence before a learner counts as gone (s)")},
      {"worker-timeout-s", Num(&o->worker_timeout_s, "silence before a worker counts as gone (s)")},
      {"mtbf-h", Num(&o->mtbf_h, "mean time between failures of a host (h; 0: none)")},
      {"repair-s", Num(&o->repair_s, "mean repair time of a host (s)")},
      {"mass-at", Num(&o->mass_at, "mass failure when this fraction of runs finished (< 0: none)")},
      {"mass-fraction", Num(&o->mass_fraction, "fraction of learner and of worker hosts failing at once")},
      {"mass-repair-s", Num(&o->mass_repair_s, "down time of the mass-failed hosts (s)")},
      {"sample-s", Num(&o->sample_s, "utilisation sample period (s; 0: ~25 samples)")},
      {"time-limit", Num(&o->time_limit_factor, "give up after this many ideal makespans")},
      {"cpu-clock", Num(&g_cpu_clock, "1: time policy calls with the thread's CPU clock (immune to preemption)")},
      {"service-loops", Num(&g_service_loops, "1: also time the scheduler service's own walks at this size; 2: only that")},
  };
}

void Print(const SimOptions& o, const SimReport& r) {
  const int slots = o.learner_hosts * o.slots_per_host, workers = o.worker_hosts * o.workers_per_host;
  std::printf("btrl-placement-sim: %d learner hosts x %d slots = %d slots, %d worker hosts x %d = %d workers\n",
              o.learner_hosts, o.slots_per_host, slots, o.worker_hosts, o.workers_per_host, workers);
  std::printf("sweep: %d runs x %d training episodes (eval every %d, %d validation, checkpoint every %d), seed %llu\n",
              o.runs, o.episodes, o.eval_every, o.validation, o.checkpoint_every, static_cast<unsigned long long>(o.seed));
  std::printf("durations: train %.3f s, eval %.3f s (median; sigma %.2f, run sigma %.2f); MTBF %.1f h, repair %.0f s\n\n",
              o.train_s, o.eval_s, o.episode_sigma, o.run_sigma, o.mtbf_h, o.repair_s);
  std::printf("%10s %6s %9s %10s %8s %7s %8s %13s\n", "t (s)", "slots", "occupied", "productive", "pending", "placed",
              "finished", "workers busy");
  for (const auto& s : r.samples) {
    std::printf("%10.0f %6d %8.1f%% %9.1f%% %8zu %7zu %8zu %6zu/%-6zu\n", s.t, s.live_slots, 100 * s.occupied,
                100 * s.productive, s.pending, s.placed, s.finished, s.busy_workers, s.live_workers);
  }
  std::printf("\nslot utilisation (of slots up): overall occupied %.2f%%, productive %.2f%%; steady state (%.0f s) "
              "occupied %.2f%%, productive %.2f%%\n",
              100 * r.occupied_overall, 100 * r.productive_overall, r.steady_s, 100 * r.occupied_steady,
              100 * r.productive_steady);
  std::printf("makespan %.0f s; ideal %.0f s (x%.3f); ideal with the %.1f slots that were up on average %.0f s (x%.3f); "
              "longest run %.0f s\n",
              r.makespan_s, r.ideal_s, r.makespan_s / r.ideal_s, r.mean_live_slots, r.ideal_up_s,
              r.makespan_s / r.ideal_up_s, r.longest_run_s);
  std::printf("policy: %llu decisions (%llu placements, %llu assignments) in %llu calls over %llu events; %.3f s inside "
              "the policy: %.0f decisions/s, %.2f us per call (p50 %.2f, p99 %.2f, p99.9 %.1f), slowest %.0f us\n",
              static_cast<unsigned long long>(r.decisions), static_cast<unsigned long long>(r.placements),
              static_cast<unsigned long long>(r.assignments), static_cast<unsigned long long>(r.policy_calls),
              static_cast<unsigned long long>(r.events), r.policy_wall_s,
              r.policy_wall_s > 0 ? r.decisions / r.policy_wall_s : 0.0,
              r.policy_calls ? 1e6 * r.policy_wall_s / r.policy_calls : 0.0, r.call_p50_us, r.call_p99_us,
              r.call_p999_us, r.max_call_us);
  std::printf("memory: RSS %.1f MiB (peak %.1f MiB, the whole simulator); policy structures peak %.2f MiB (estimate); "
              "event queue peak %zu\n",
              r.rss_kb / 1024.0, r.peak_rss_kb / 1024.0, r.policy_bytes_peak / 1048576.0, r.event_queue_peak);
  std::printf("failures: %d host failures, %d returns\n", r.host_failures, r.host_returns);
  if (r.mass_t >= 0) {
    std::printf("mass failure at t=%.0f s: %d learner + %d worker hosts; %zu runs displaced, %zu episodes lost on "
                "workers;\n  every lost episode handed out again after %.1f s; first displaced run loaded again after "
                "%.1f s, all after %.1f s\n",
                r.mass_t, r.mass_learner_hosts, r.mass_worker_hosts, r.mass_runs, r.mass_leases, r.mass_leases_replaced_s,
                r.mass_first_run_replaced_s, r.mass_runs_replaced_s);
  }
  std::printf("outcome: %lld runs finished (%lld twice), %lld of %lld training episodes committed; %lld training and "
              "%lld evaluation results accepted (%lld training episodes redone after failures)\n",
              static_cast<long long>(r.runs_finished), static_cast<long long>(r.runs_finished_twice),
              static_cast<long long>(r.episodes_committed), static_cast<long long>(r.episodes_expected),
              static_cast<long long>(r.train_results_accepted), static_cast<long long>(r.eval_results_accepted),
              static_cast<long long>(r.train_results_accepted - r.episodes_expected));
  std::printf("simulation wall time %.1f s; policy calls timed with the %s clock\n", r.sim_wall_s,
              o.cpu_clock ? "thread CPU" : "wall");
  for (const std::string& v : r.violations) std::printf("VIOLATION: %s\n", v.c_str());
  if (r.violation_count > r.violations.size()) std::printf("... %llu violations in all\n", static_cast<unsigned long long>(r.violation_count));
}

}  // namespace

int main(int argc, char** argv) {
  SimOptions o;
  std::map<std::string, Flag> flags = Flags(&o);
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: btrl-placement-sim [--flag=value ...]\n");
      SimOptions defaults;
      for (const auto& [name, f] : flags) std::printf("  --%-18s %s\n", name.c_str(), f.help.c_str());
      return 0;
    }
    if (a.rfind("--", 0) != 0) {
      std::fprintf(stderr, "btrl-placement-sim: unexpected argument '%s' (flags are --name=value)\n", a.c_str());
      return 2;
    }
    std::string name = a.substr(2), value;
    if (auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    } else if (i + 1 < argc) {
      value = argv[++i];
    }
    auto it = flags.find(name);
    if (it == flags.end()) {
      std::fprintf(stderr, "btrl-placement-sim: unknown flag --%s (see --help)\n", name.c_str());
      return 2;
    }
    if (!it->second.set(value)) {
      std::fprintf(stderr, "btrl-placement-sim: --%s: '%s' is not a valid value (%s)\n", name.c_str(), value.c_str(),
                   it->second.help.c_str());
      return 2;
    }
  }
  o.cpu_clock = g_cpu_clock != 0;
  if (g_service_loops == 2) {
    PrintServiceLoops(o);
    return 0;
  }
  auto report = btrl::scheduler::sim::RunSimulation(o);
  if (!report.ok()) {
    std::fprintf(stderr, "btrl-placement-sim: %s\n", report.status().message().c_str());
    return 2;
  }
  Print(o, *report);
  if (g_service_loops != 0) PrintServiceLoops(o);
  return report->violation_count == 0 ? 0 : 1;
}
