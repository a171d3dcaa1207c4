#include "scheduler/sim/cluster_sim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/common/random.h"
#include "scheduler/policy/placement_policy.h"
#include "scheduler/sim/event_queue.h"

namespace btrl::scheduler::sim {

Status ValidateSimOptions(const SimOptions& o) {
  auto positive = [](double v, const char* name) -> Status {
    if (!(v > 0) || !std::isfinite(v)) return InvalidArgumentError(std::string(name) + " must be > 0 (got " + std::to_string(v) + ")");
    return Status::Ok();
  };
  auto nonneg = [](double v, const char* name) -> Status {
    if (!(v >= 0) || !std::isfinite(v)) return InvalidArgumentError(std::string(name) + " must be >= 0 (got " + std::to_string(v) + ")");
    return Status::Ok();
  };
  for (auto [v, name] : {std::pair<double, const char*>{double(o.learner_hosts), "learner_hosts"},
                         {double(o.slots_per_host), "slots_per_host"}, {double(o.worker_hosts), "worker_hosts"},
                         {double(o.workers_per_host), "workers_per_host"}, {double(o.runs), "runs"},
                         {double(o.episodes), "episodes"}, {double(o.validation), "validation"},
                         {double(o.checkpoint_every), "checkpoint_every"}, {o.train_s, "train_s"}, {o.eval_s, "eval_s"},
                         {o.learner_timeout_s, "learner_timeout_s"}, {o.worker_timeout_s, "worker_timeout_s"},
                         {o.repair_s, "repair_s"}, {o.mass_repair_s, "mass_repair_s"},
                         {o.time_limit_factor, "time_limit_factor"}}) {
    BTRL_RETURN_IF_ERROR(positive(v, name));
  }
  for (auto [v, name] : {std::pair<double, const char*>{double(o.eval_every), "eval_every"},
                         {o.episode_sigma, "episode_sigma"}, {o.run_sigma, "run_sigma"}, {o.net_s, "net_s"},
                         {o.load_s, "load_s"}, {o.resume_s, "resume_s"}, {o.checkpoint_s, "checkpoint_s"},
                         {o.sample_s, "sample_s"}}) {
    BTRL_RETURN_IF_ERROR(nonneg(v, name));
  }
  if (o.contexts.empty()) return InvalidArgumentError("contexts must list at least one number of training contexts");
  for (int c : o.contexts) {
    if (c < 1) return InvalidArgumentError("contexts: " + std::to_string(c) + " is not >= 1");
  }
  if (!std::isfinite(o.mtbf_h)) return InvalidArgumentError("mtbf_h must be finite");
  if (o.mass_at > 1) return InvalidArgumentError("mass_at is a fraction of runs finished: expected <= 1 (or < 0 for none)");
  if (!(o.mass_fraction >= 0 && o.mass_fraction <= 1)) return InvalidArgumentError("mass_fraction must be in [0, 1]");
  return Status::Ok();
}

namespace {

using Clock = std::chrono::steady_clock;

long ReadStatusKb(const char* key) {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (f == nullptr) return -1;
  char line[256];
  long kb = -1;
  const size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::strncmp(line, key, n) == 0 && line[n] == ':') {
      kb = std::strtol(line + n + 1, nullptr, 10);
      break;
    }
  }
  std::fclose(f);
  return kb;
}

enum class Ev : uint8_t { kEpisodeDone, kRunLoaded, kCheckpoint, kHostDown, kHostDetected, kHostUp, kMassFailure, kSample };

// kEpisodeDone: a = lease. kRunLoaded: run, a = epoch, host/gen: its learner host. kCheckpoint:
// run, a = epoch, b = episodes done, host/gen. kHostDown: host, gen, d = down time, b = 1 if mass.
// kHostDetected / kHostUp: host, gen.
struct Event {
  Ev type = Ev::kSample;
  int host = -1;
  uint64_t gen = 0;
  int64_t run = 0;
  uint64_t a = 0;
  int64_t b = 0;
  double d = 0;
};

struct Host {
  bool learner = false;
  std::string name, learner_id;
  std::vector<std::string> workers;
  bool alive = true, detected = true, mass = false;
  uint64_t gen = 0;                  // bumps on every down and up: stale events are recognised
  std::unordered_set<int64_t> runs;  // learner host: runs placed on it while it is up
  std::unordered_set<uint64_t> flights;  // worker host: episodes running on it
};

struct RunSim {
  RunShape shape;
  uint64_t epoch = 0;
  int learner_host = -1;
  int running = 0;                  // live episodes
  std::vector<uint64_t> flights;    // every lease of it the simulation has out
  int64_t db_next = 0, db_curve_next = 0;  // the results database's view
  int finished = 0;
  bool holding = false;             // holds a slot of a live learner (placed, training not over)
};

struct Flight {
  int64_t run = 0;
  WorkItem item;
  uint64_t epoch = 0;
  int worker = 0, worker_host = 0, learner_host = -1;
  bool live = false;  // false: its worker or learner died; it never completes
};

class Sim {
 public:
  explicit Sim(const SimOptions& o) : o_(o), root_(o.seed), dur_root_(root_.Derive({"episode-durations"})),
                                      fail_rng_(root_.Derive({"host-failures"})) {}
  StatusOr<SimReport> Run();

 private:
  double NowUs() const {
    if (o_.cpu_clock) {
      timespec ts;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
    }
    return std::chrono::duration<double, std::micro>(Clock::now().time_since_epoch()).count();
  }
  template <typename F>
  auto Call(F&& f) {
    const double t0 = NowUs();
    auto r = f();
    const double us = NowUs() - t0;
    policy_us_ += us;
    rep_.max_call_us = std::max(rep_.max_call_us, us);
    ++rep_.policy_calls;
    // A uniform sample of call times (reservoir sampling; its own stream, so the simulation's draws
    // do not depend on it).
    if (call_sample_.size() < kCallSample) {
      call_sample_.push_back(static_cast<float>(us));
    } else if (const uint64_t k = sample_rng_.UniformInt(rep_.policy_calls); k < kCallSample) {
      call_sample_[k] = static_cast<float>(us);
    }
    return r;
  }
  double Duration(int64_t run, const WorkItem& w) const {
    const int kind = static_cast<int>(w.kind);
    Rng r = dur_root_.Derive({run, kind, w.episode, w.context_index});
    const double median = w.kind == WorkKind::kTrain ? o_.train_s : o_.eval_s;
    return median * run_factor_[run] * std::exp(o_.episode_sigma * r.Normal());
  }
  double Exp(double mean) { return -mean * std::log(1.0 - fail_rng_.Uniform01()); }
  void Violation(const std::string& what) {
    if (rep_.violations.size() < 20) rep_.violations.push_back(what);
    ++rep_.violation_count;
  }
  void ComputeIdeal();
  void Advance(double t);
  void Sample();
  void Handle(const Event& e);
  void HostDown(int h, double down_s, bool mass);
  void MassFailure();
  void ApplyDisplaced(const Displaced& d, bool mass, bool learner_host);
  void ApplyDecisions(const Decisions& d);
  void ApplySettlement(int64_t run, const Settlement& s);
  void Unhold(RunSim& r) {
    occupied_ -= r.holding;
    r.holding = false;
  }
  void EndFlight(uint64_t lease);
  void SetRunning(RunSim& r, int delta);

  static constexpr size_t kCallSample = 200000;
  SimOptions o_;
  Rng root_, dur_root_, fail_rng_, sample_rng_{root_.Derive({"call-time-sample"})};
  std::vector<float> call_sample_;
  SimReport rep_;
  PlacementPolicy policy_;
  EventQueue<Event> q_;
  std::vector<Host> hosts_;
  std::vector<RunSim> runs_;
  std::vector<double> run_factor_;
  std::unordered_map<std::string, int> learner_index_, worker_index_;
  std::vector<int> worker_host_;
  std::vector<uint64_t> worker_flight_;
  std::unordered_map<uint64_t, Flight> flights_;
  double now_ = 0, policy_us_ = 0, work_s_ = 0;
  int live_slots_ = 0, occupied_ = 0, productive_ = 0;
  size_t live_workers_ = 0, busy_workers_ = 0;
  bool ever_full_ = false, mass_done_ = false, done_ = false;
  // Areas (slot-seconds) over the whole sweep, steady state, and since the last sample.
  double live_area_ = 0, occ_area_ = 0, prod_area_ = 0, s_live_ = 0, s_occ_ = 0, s_prod_ = 0;
  double p_live_ = 0, p_occ_ = 0, p_prod_ = 0, sample_s_ = 0;
  // Mass failure tracking: displaced runs not loaded again, episodes not handed out again.
  std::set<int64_t> mass_runs_;
  std::map<int64_t, std::set<WorkItem>> mass_items_;
  size_t mass_items_left_ = 0;
};

void Sim::ComputeIdeal() {
  // The ideal sweep: no latency, no failures, every slot always training. A run's critical path is
  // its training episodes in order, then its slowest validation episode (they run in parallel).
  double slot_work = 0, all_work = 0;
  for (int64_t r = 0; r < o_.runs; ++r) {
    const RunShape& s = runs_[r].shape;
    double t = 0, v = 0, evals = 0;
    for (int64_t e = 0; e < s.episodes; ++e) t += Duration(r, {WorkKind::kTrain, e, 0});
    for (int c = 0; c < s.num_validation; ++c) {
      const double d = Duration(r, {WorkKind::kEvalValidation, s.episodes, c});
      v = std::max(v, d);
      evals += d;
    }
    if (s.eval_every > 0) {
      for (int64_t p = 0; p <= s.episodes; p += s.eval_every) {
        for (int c = 0; c < s.num_training; ++c) evals += Duration(r, {WorkKind::kEvalCurve, p, c});
      }
    }
    slot_work += t + v;
    all_work += t + evals;
    rep_.longest_run_s = std::max(rep_.longest_run_s, t + v);
  }
  work_s_ = slot_work;
  const double slots = double(o_.learner_hosts) * o_.slots_per_host;
  const double workers = double(o_.worker_hosts) * o_.workers_per_host;
  rep_.ideal_s = std::max({slot_work / slots, rep_.longest_run_s, all_work / workers});
}

void Sim::Advance(double t) {
  const double dt = t - now_;
  if (dt > 0) {
    live_area_ += live_slots_ * dt;
    occ_area_ += occupied_ * dt;
    prod_area_ += productive_ * dt;
    if (ever_full_ && policy_.pending_runs() > 0) {
      s_live_ += live_slots_ * dt;
      s_occ_ += occupied_ * dt;
      s_prod_ += productive_ * dt;
      rep_.steady_s += dt;
    }
  }
  now_ = t;
}

void Sim::Sample() {
  UtilSample s;
  s.t = now_;
  s.live_slots = live_slots_;
  const double live = live_area_ - p_live_;
  s.occupied = live > 0 ? (occ_area_ - p_occ_) / live : 0;
  s.productive = live > 0 ? (prod_area_ - p_prod_) / live : 0;
  p_live_ = live_area_;
  p_occ_ = occ_area_;
  p_prod_ = prod_area_;
  s.pending = policy_.pending_runs();
  s.placed = policy_.placed_runs();
  s.finished = policy_.finished_runs();
  s.live_workers = live_workers_;
  s.busy_workers = busy_workers_;
  rep_.samples.push_back(s);
  rep_.peak_rss_kb = std::max(rep_.peak_rss_kb, ReadStatusKb("VmHWM"));
  rep_.policy_bytes_peak = std::max(rep_.policy_bytes_peak, policy_.ApproxBytes());
}

void Sim::SetRunning(RunSim& r, int delta) {
  r.running += delta;
  if (delta > 0 && r.running == 1) ++productive_;
  if (delta < 0 && r.running == 0) --productive_;
}

// Forgets a flight the policy ended (or that completed): a live one stops (the worker is cancelled).
void Sim::EndFlight(uint64_t lease) {
  auto it = flights_.find(lease);
  if (it == flights_.end()) return;
  const Flight& f = it->second;
  RunSim& r = runs_[f.run];
  if (f.live) SetRunning(r, -1);
  std::erase(r.flights, lease);
  hosts_[f.worker_host].flights.erase(lease);
  if (worker_flight_[f.worker] == lease) {
    worker_flight_[f.worker] = 0;
    --busy_workers_;
  }
  flights_.erase(it);
}

void Sim::ApplyDecisions(const Decisions& d) {
  rep_.placements += d.placements.size();
  rep_.assignments += d.assignments.size();
  rep_.decisions += d.placements.size() + d.assignments.size();
  for (const PlaceDecision& p : d.placements) {
    RunSim& r = runs_[p.run];
    const int h = learner_index_.at(p.learner);
    r.epoch = p.epoch;
    r.learner_host = h;
    if (!hosts_[h].alive) continue;  // the scheduler does not know yet: it never loads
    hosts_[h].runs.insert(p.run);
    // A run placed for its evaluations only holds no slot (the policy relieves it at once).
    r.holding = p.resume_episode < r.shape.episodes;
    occupied_ += r.holding;
    Event e{Ev::kRunLoaded, h, hosts_[h].gen, p.run, p.epoch};
    q_.Push(now_ + o_.net_s + (p.resume_episode > 0 ? o_.resume_s : o_.load_s), e);
  }
  for (const Lease& l : d.assignments) {
    RunSim& r = runs_[l.run];
    const int w = worker_index_.at(l.worker);
    if (worker_flight_[w] != 0) Violation("worker " + l.worker + " was given a lease while it runs another");
    Flight f{l.run, l.item, l.run_epoch, w, worker_host_[w], r.learner_host};
    f.live = hosts_[f.worker_host].alive && f.learner_host >= 0 && hosts_[f.learner_host].alive;
    flights_[l.id] = f;
    r.flights.push_back(l.id);
    hosts_[f.worker_host].flights.insert(l.id);
    worker_flight_[w] = l.id;
    ++busy_workers_;
    if (f.live) {
      SetRunning(r, +1);
      q_.Push(now_ + 2 * o_.net_s + Duration(l.run, l.item), Event{Ev::kEpisodeDone, -1, 0, l.run, l.id});
    }
    if (mass_items_left_ > 0) {
      auto it = mass_items_.find(l.run);
      if (it != mass_items_.end() && it->second.erase(l.item) > 0 && --mass_items_left_ == 0) {
        rep_.mass_leases_replaced_s = now_ - rep_.mass_t;
      }
    }
  }
}

void Sim::ApplySettlement(int64_t run, const Settlement& s) {
  RunSim& r = runs_[run];
  for (const Lease& l : s.ended) EndFlight(l.id);
  if (r.holding && policy_.Progress(run) != nullptr && policy_.Progress(run)->train_done() >= r.shape.episodes) {
    Unhold(r);  // training over: the slot takes the next run while this one evaluates
  }
  for (const Commit& c : s.commits) {
    for (const TrainResult& t : c.episodes) {
      if (t.episode != r.db_next) {
        Violation("run " + std::to_string(run) + ": committed episode " + std::to_string(t.episode) + ", expected " +
                  std::to_string(r.db_next));
      }
      r.db_next = t.episode + 1;
      ++rep_.episodes_committed;
    }
    if (c.checkpoint.episodes_done != r.db_next) {
      Violation("run " + std::to_string(run) + ": checkpoint " + std::to_string(c.checkpoint.episodes_done) +
                " committed with episodes up to " + std::to_string(r.db_next));
    }
    for (const CurveResult& p : c.curve) {
      if (p.episode != r.db_curve_next) {
        Violation("run " + std::to_string(run) + ": curve point " + std::to_string(p.episode) + ", expected " +
                  std::to_string(r.db_curve_next));
      }
      r.db_curve_next = p.episode + r.shape.eval_every;
    }
  }
  if (!s.finished.has_value()) return;
  if (++r.finished > 1) ++rep_.runs_finished_twice;
  ++rep_.runs_finished;
  if (r.db_next != r.shape.episodes) Violation("run " + std::to_string(run) + " finished with " + std::to_string(r.db_next) + " episodes committed");
  if (static_cast<int>(s.finished->size()) != r.shape.num_validation) Violation("run " + std::to_string(run) + ": validation incomplete");
  if (r.shape.eval_every > 0 && r.db_curve_next != (r.shape.episodes / r.shape.eval_every + 1) * r.shape.eval_every) {
    Violation("run " + std::to_string(run) + " finished with an incomplete curve");
  }
  if (!r.flights.empty()) Violation("run " + std::to_string(run) + " finished with episodes still out");
  if (r.learner_host >= 0) hosts_[r.learner_host].runs.erase(run);
  Unhold(r);
  r.learner_host = -1;
  if (!mass_done_ && o_.mass_at >= 0 && rep_.runs_finished >= o_.mass_at * o_.runs) {
    mass_done_ = true;
    q_.Push(now_, Event{Ev::kMassFailure});
  }
}

void Sim::ApplyDisplaced(const Displaced& d, bool mass, bool learner_host) {
  for (const Lease& l : d.leases) EndFlight(l.id);
  for (int64_t run : d.runs) {
    RunSim& r = runs_[run];
    if (r.learner_host >= 0) hosts_[r.learner_host].runs.erase(run);
    Unhold(r);
    r.learner_host = -1;
    if (mass) mass_runs_.insert(run);
    auto it = mass_items_.find(run);  // its items go out again only after it is placed again
    if (it != mass_items_.end()) {
      mass_items_left_ -= it->second.size();
      mass_items_.erase(it);
    }
  }
  if (mass) {
    if (learner_host) rep_.mass_runs += d.runs.size();
    for (const Lease& l : d.leases) {
      if (!policy_.IsPlaced(l.run)) continue;  // moved with its learner: counted with the runs
      if (mass_items_[l.run].insert(l.item).second) ++mass_items_left_;
      ++rep_.mass_leases;
    }
    if (mass_items_left_ == 0 && rep_.mass_leases_replaced_s < 0) rep_.mass_leases_replaced_s = now_ - rep_.mass_t;
  }
}

void Sim::HostDown(int h, double down_s, bool mass) {
  Host& host = hosts_[h];
  if (!host.alive) return;
  host.alive = false;
  host.detected = false;
  host.mass = mass;
  ++host.gen;
  ++rep_.host_failures;
  if (host.learner) {
    live_slots_ -= o_.slots_per_host;
    for (int64_t run : host.runs) {
      Unhold(runs_[run]);
      for (uint64_t l : runs_[run].flights) {
        Flight& f = flights_.at(l);
        if (f.live) {
          f.live = false;
          SetRunning(runs_[run], -1);
        }
      }
    }
    host.runs.clear();
  } else {
    live_workers_ -= host.workers.size();
    for (uint64_t l : host.flights) {
      Flight& f = flights_.at(l);
      if (f.live) {
        f.live = false;
        SetRunning(runs_[f.run], -1);
      }
    }
  }
  q_.Push(now_ + (host.learner ? o_.learner_timeout_s : o_.worker_timeout_s), Event{Ev::kHostDetected, h, host.gen});
  q_.Push(now_ + down_s, Event{Ev::kHostUp, h, host.gen});
}

void Sim::MassFailure() {
  rep_.mass_t = now_;
  for (bool learner : {true, false}) {
    std::vector<int> alive;
    for (int h = 0; h < static_cast<int>(hosts_.size()); ++h) {
      if (hosts_[h].learner == learner && hosts_[h].alive) alive.push_back(h);
    }
    const int total = learner ? o_.learner_hosts : o_.worker_hosts;
    const int k = std::min<int>(alive.size(), static_cast<int>(std::lround(o_.mass_fraction * total)));
    for (int i = 0; i < k; ++i) {  // a partial Fisher-Yates shuffle picks k distinct hosts
      std::swap(alive[i], alive[i + fail_rng_.UniformInt(alive.size() - i)]);
      HostDown(alive[i], o_.mass_repair_s, true);
    }
    (learner ? rep_.mass_learner_hosts : rep_.mass_worker_hosts) = k;
  }
}

void Sim::Handle(const Event& e) {
  switch (e.type) {
    case Ev::kEpisodeDone: {
      auto it = flights_.find(e.a);
      if (it == flights_.end() || !it->second.live) return;  // cancelled, or its host died
      const Flight f = it->second;
      EndFlight(e.a);
      Settlement s;
      if (f.item.kind == WorkKind::kTrain) {
        s = Call([&] { return policy_.CompleteTrain(e.a, {.episode = f.item.episode, .outcome = "timeout"}); });
        if (s.accepted) {
          ++rep_.train_results_accepted;
          const int64_t k = f.item.episode + 1;
          if (k % o_.checkpoint_every == 0 || k == runs_[f.run].shape.episodes) {
            q_.Push(now_ + o_.checkpoint_s, Event{Ev::kCheckpoint, f.learner_host, hosts_[f.learner_host].gen, f.run, f.epoch, k});
          }
        }
      } else {
        s = Call([&] { return policy_.CompleteEval(e.a, {f.item.context_index, 1.0, "success", 10}); });
        if (s.accepted) ++rep_.eval_results_accepted;
      }
      if (!s.accepted) {
        ++rep_.results_refused;
        Violation("the result of live lease " + std::to_string(e.a) + " (run " + std::to_string(f.run) + ") was refused");
      }
      ApplySettlement(f.run, s);
      return;
    }
    case Ev::kRunLoaded: {
      if (!hosts_[e.host].alive || hosts_[e.host].gen != e.gen) return;
      if (!Call([&] { return policy_.RunLoaded(e.run, e.a); })) return;
      if (mass_runs_.erase(e.run) > 0) {
        if (rep_.mass_first_run_replaced_s < 0) rep_.mass_first_run_replaced_s = now_ - rep_.mass_t;
        if (mass_runs_.empty()) rep_.mass_runs_replaced_s = now_ - rep_.mass_t;
      }
      return;
    }
    case Ev::kCheckpoint: {
      if (!hosts_[e.host].alive || hosts_[e.host].gen != e.gen) return;  // lost with its learner
      const Settlement s = Call([&] { return policy_.OfferCheckpoint(e.run, e.a, {.episodes_done = e.b}); });
      if (!s.accepted) ++rep_.results_refused;
      ApplySettlement(e.run, s);
      return;
    }
    case Ev::kHostDown:
      if (hosts_[e.host].gen == e.gen) HostDown(e.host, e.d, false);
      return;
    case Ev::kHostDetected: {
      Host& host = hosts_[e.host];
      if (host.gen != e.gen || host.alive) return;
      const Displaced d = Call([&] { return policy_.LoseHost(host.name); });
      host.detected = true;
      ApplyDisplaced(d, host.mass, host.learner);
      return;
    }
    case Ev::kHostUp: {
      Host& host = hosts_[e.host];
      if (host.gen != e.gen || host.alive) return;
      if (!host.detected) {  // back before its silence was noticed: it restarted, what it held is gone
        const Displaced d = Call([&] { return policy_.LoseHost(host.name); });
        ApplyDisplaced(d, host.mass, host.learner);
      }
      host.alive = true;
      host.detected = true;
      host.mass = false;
      ++host.gen;
      ++rep_.host_returns;
      if (host.learner) {
        if (Status s = Call([&] { return policy_.AddLearner(host.learner_id, host.name, o_.slots_per_host); }); !s.ok()) {
          Violation("learner host " + host.name + " could not come back: " + s.message());
        }
        live_slots_ += o_.slots_per_host;
      } else {
        for (const std::string& w : host.workers) {
          if (Status s = Call([&] { return policy_.AddWorker(w, host.name); }); !s.ok()) {
            Violation("worker " + w + " could not come back: " + s.message());
          }
        }
        live_workers_ += host.workers.size();
      }
      if (o_.mtbf_h > 0) q_.Push(now_ + Exp(o_.mtbf_h * 3600), Event{Ev::kHostDown, e.host, host.gen, 0, 0, 0, Exp(o_.repair_s)});
      return;
    }
    case Ev::kMassFailure:
      MassFailure();
      return;
    case Ev::kSample:
      Sample();
      q_.Push(now_ + sample_s_, Event{Ev::kSample});
      return;
  }
}

StatusOr<SimReport> Sim::Run() {
  BTRL_RETURN_IF_ERROR(ValidateSimOptions(o_));
  const auto wall0 = Clock::now();
  runs_.resize(o_.runs);
  run_factor_.resize(o_.runs);
  const Rng run_root = root_.Derive({"run-factors"});
  for (int64_t r = 0; r < o_.runs; ++r) {
    runs_[r].shape = {o_.episodes, o_.eval_every, o_.contexts[r % o_.contexts.size()], o_.validation};
    run_factor_[r] = std::exp(o_.run_sigma * run_root.Derive({r}).Normal());
  }
  ComputeIdeal();
  rep_.episodes_expected = int64_t(o_.runs) * o_.episodes;
  sample_s_ = o_.sample_s > 0 ? o_.sample_s : std::max(1.0, rep_.ideal_s / 25);

  for (int h = 0; h < o_.learner_hosts; ++h) {
    Host host;
    host.learner = true;
    host.name = "lhost" + std::to_string(h);
    host.learner_id = "learner" + std::to_string(h);
    learner_index_[host.learner_id] = static_cast<int>(hosts_.size());
    hosts_.push_back(std::move(host));
  }
  for (int h = 0; h < o_.worker_hosts; ++h) {
    Host host;
    host.name = "whost" + std::to_string(h);
    for (int k = 0; k < o_.workers_per_host; ++k) {
      host.workers.push_back("w" + std::to_string(h) + "." + std::to_string(k));
      worker_index_[host.workers.back()] = static_cast<int>(worker_host_.size());
      worker_host_.push_back(static_cast<int>(hosts_.size()));
    }
    hosts_.push_back(std::move(host));
  }
  worker_flight_.assign(worker_host_.size(), 0);
  for (int h = 0; h < static_cast<int>(hosts_.size()); ++h) {
    Host& host = hosts_[h];
    if (host.learner) {
      BTRL_RETURN_IF_ERROR(Call([&] { return policy_.AddLearner(host.learner_id, host.name, o_.slots_per_host); }));
      live_slots_ += o_.slots_per_host;
    } else {
      for (const std::string& w : host.workers) BTRL_RETURN_IF_ERROR(Call([&] { return policy_.AddWorker(w, host.name); }));
      live_workers_ += host.workers.size();
    }
    if (o_.mtbf_h > 0) q_.Push(Exp(o_.mtbf_h * 3600), Event{Ev::kHostDown, h, host.gen, 0, 0, 0, Exp(o_.repair_s)});
  }
  for (int64_t r = 0; r < o_.runs; ++r) BTRL_RETURN_IF_ERROR(Call([&] { return policy_.AddRun(r, runs_[r].shape); }));
  q_.Push(sample_s_, Event{Ev::kSample});
  if (o_.mass_at == 0) q_.Push(0, Event{Ev::kMassFailure});
  mass_done_ = o_.mass_at == 0;  // at 0 it is already scheduled; < 0 never triggers

  const double limit = o_.time_limit_factor * rep_.ideal_s;
  ApplyDecisions(Call([&] { return policy_.Decide(); }));
  while (!q_.empty()) {
    rep_.event_queue_peak = std::max(rep_.event_queue_peak, q_.size());
    auto [t, e] = q_.Pop();
    if (t > limit) {
      Violation("the sweep did not finish within " + std::to_string(limit) + " s: " +
                std::to_string(o_.runs - rep_.runs_finished) + " runs unfinished");
      break;
    }
    Advance(t);
    ++rep_.events;
    Handle(e);
    if (static_cast<int64_t>(policy_.finished_runs()) == o_.runs) {
      done_ = true;
      break;
    }
    ApplyDecisions(Call([&] { return policy_.Decide(); }));
    if (!ever_full_ && occupied_ == live_slots_) ever_full_ = true;
  }
  Sample();
  rep_.makespan_s = now_;
  rep_.occupied_overall = live_area_ > 0 ? occ_area_ / live_area_ : 0;
  rep_.productive_overall = live_area_ > 0 ? prod_area_ / live_area_ : 0;
  rep_.occupied_steady = s_live_ > 0 ? s_occ_ / s_live_ : 0;
  rep_.productive_steady = s_live_ > 0 ? s_prod_ / s_live_ : 0;
  rep_.mean_live_slots = now_ > 0 ? live_area_ / now_ : 0;
  rep_.ideal_up_s = std::max(rep_.mean_live_slots > 0 ? work_s_ / rep_.mean_live_slots : 0, rep_.longest_run_s);
  rep_.policy_wall_s = policy_us_ * 1e-6;
  std::sort(call_sample_.begin(), call_sample_.end());
  auto quantile = [&](double q) {
    return call_sample_.empty() ? 0.0 : double(call_sample_[std::min(call_sample_.size() - 1, size_t(q * call_sample_.size()))]);
  };
  rep_.call_p50_us = quantile(0.5);
  rep_.call_p99_us = quantile(0.99);
  rep_.call_p999_us = quantile(0.999);
  rep_.rss_kb = ReadStatusKb("VmRSS");
  rep_.peak_rss_kb = std::max(rep_.peak_rss_kb, ReadStatusKb("VmHWM"));
  for (int64_t r = 0; r < o_.runs; ++r) {
    if (runs_[r].finished != 1) {
      Violation("run " + std::to_string(r) + " finished " + std::to_string(runs_[r].finished) + " times");
    }
  }
  if (rep_.episodes_committed != rep_.episodes_expected) {
    Violation(std::to_string(rep_.episodes_committed) + " training episodes committed, expected " +
              std::to_string(rep_.episodes_expected));
  }
  if (rep_.mass_t >= 0 && rep_.mass_runs > 0 && rep_.mass_runs_replaced_s < 0) {
    Violation(std::to_string(mass_runs_.size()) + " runs displaced by the mass failure were never loaded again");
  }
  if (rep_.mass_t >= 0 && rep_.mass_leases > 0 && rep_.mass_leases_replaced_s < 0) {
    Violation(std::to_string(mass_items_left_) + " episodes lost in the mass failure were never handed out again");
  }
  rep_.sim_wall_s = std::chrono::duration<double>(Clock::now() - wall0).count();
  return rep_;
}

}  // namespace

StatusOr<SimReport> RunSimulation(const SimOptions& o) {
  BTRL_RETURN_IF_ERROR(ValidateSimOptions(o));
  Sim sim(o);
  return sim.Run();
}

}  // namespace btrl::scheduler::sim
