#include "workers/sim/robot_sim.h"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <optional>
#include <vector>

#include "core/tasks/pivoting_rules.h"
#include "idl/dds/robot_bridgePubSubTypes.h"
#include "services/common/process.h"
#include "workers/robot/dds_bridge.h"

namespace btrl::sim {
namespace {

namespace bmsg = btrl::bridge;
namespace piv = tasks::pivoting;

int64_t MonoMicros() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

void SleepUntilMicros(int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000), static_cast<long>((t % 1000000) * 1000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

}  // namespace

Percentiles ComputePercentiles(std::vector<int64_t> v) {
  Percentiles p;
  p.count = static_cast<int64_t>(v.size());
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return static_cast<double>(v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))]); };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.max = static_cast<double>(v.back());
  return p;
}

std::string FormatReport(const RobotSimReport& r) {
  char buf[640];
  std::snprintf(buf, sizeof(buf),
                "%lld steps in %.2f s: real-time factor %.4f; step lateness p50 %.0f us, p99 %.0f us, max "
                "%.0f us (%lld overruns > 10 ms); step cost p50 %.0f us, p99 %.0f us; %lld commands, "
                "latency (stamp -> applied) p50 %.0f us, p99 %.0f us, max %.0f us; %lld stops, %lld "
                "placements, %lld command timeouts, %lld rejected",
                static_cast<long long>(r.steps), r.wall_s, r.real_time_factor, r.lateness_us.p50, r.lateness_us.p99,
                r.lateness_us.max, static_cast<long long>(r.overruns), r.step_cpu_us.p50, r.step_cpu_us.p99,
                static_cast<long long>(r.commands), r.command_latency_us.p50, r.command_latency_us.p99,
                r.command_latency_us.max, static_cast<long long>(r.stops), static_cast<long long>(r.placements),
                static_cast<long long>(r.timeouts), static_cast<long long>(r.rejected));
  return buf;
}

class RobotSim::Impl {
 public:
  explicit Impl(const RobotSimOptions& o) : options_(o), scene_(o.physics) {}
  ~Impl() { dds_.reset(); }

  Status Init();
  Status Run(const std::atomic<bool>* stop);
  RobotSimReport report() const {
    std::lock_guard<std::mutex> lock(report_mu_);
    return report_;
  }

 private:
  // The newest of each inbound kind, stored by the DDS threads, taken by the loop.
  struct Inbox {
    std::optional<bmsg::RobotCommand> command;
    std::optional<bmsg::RobotStop> stop;
    std::optional<bmsg::BoxPlacement> box;
    int64_t rejected = 0;
  };
  void Place(double length, double mass, robot::Vec2 finger);
  void PublishState();
  void PublishStatus(double rate_hz, double rtf);
  void Summarise(int64_t now, bool final_line);

  RobotSimOptions options_;
  PivotingScene scene_;
  std::unique_ptr<dds::Participant> dds_;
  dds::Writer<bmsg::RobotState> state_w_;
  dds::Writer<bmsg::RobotStatus> status_w_;
  std::mutex mu_;
  Inbox inbox_;
  uint64_t incarnation_ = service::NewIncarnation();

  // Loop state (Run's thread only).
  uint64_t state_seq_ = 0, status_seq_ = 0;
  uint64_t applied_seq_ = 0;            // last command or stop applied
  std::string commander_;               // the worker whose sequence applied_seq_ counts
  uint64_t applied_command_seq_ = 0;
  int64_t applied_command_stamp_ = 0;
  int64_t last_command_at_ = 0;
  bool stopped_ = true;                 // holding: no motion to time out
  std::string stop_reason_ = "idle";
  uint64_t placement_seq_ = 0;
  double box_length_ = 0;
  std::vector<int64_t> lateness_, cost_, latency_;
  mutable std::mutex report_mu_;
  RobotSimReport report_;
};

Status RobotSim::Impl::Init() {
  BTRL_RETURN_IF_ERROR(robot::ValidateRobotId(options_.robot_id));
  BTRL_RETURN_IF_ERROR(piv::BoxIndex(options_.box_length).status());
  if (!(options_.command_timeout_s > 0)) return InvalidArgumentError("the command timeout must be > 0 s");
  dds::DdsOptions d = options_.dds;
  d.name = "btrl robot-sim " + options_.robot_id;
  d.participant_profile = dds::WithoutSharedMemory(d.participant_profile);  // see dds.h
  BTRL_ASSIGN_OR_RETURN(dds_, dds::Participant::Create(d));
  const std::string& id = options_.robot_id;
  BTRL_ASSIGN_OR_RETURN(state_w_, dds_->MakeWriter<bmsg::RobotStatePubSubType>(robot::BridgeTopic(id, "state"), "robot_state"));
  BTRL_ASSIGN_OR_RETURN(status_w_, dds_->MakeWriter<bmsg::RobotStatusPubSubType>(robot::BridgeTopic(id, "status"), "robot_status"));
  auto ours = [this, id](uint32_t protocol, const std::string& robot) {
    if (protocol == bmsg::kRobotBridgeVersion && robot == id) return true;
    std::lock_guard<std::mutex> lock(mu_);
    ++inbox_.rejected;
    return false;
  };
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<bmsg::RobotCommandPubSubType>(
      robot::BridgeTopic(id, "command"), "robot_command", [this, ours](const bmsg::RobotCommand& m, const auto&) {
        if (!ours(m.protocol(), m.robot_id().to_string())) return;
        std::lock_guard<std::mutex> lock(mu_);
        if (!inbox_.command.has_value() || m.sequence_number() > inbox_.command->sequence_number() ||
            m.worker_id() != inbox_.command->worker_id()) {
          inbox_.command = m;
        }
      }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<bmsg::RobotStopPubSubType>(
      robot::BridgeTopic(id, "stop"), "robot_command", [this, ours](const bmsg::RobotStop& m, const auto&) {
        if (!ours(m.protocol(), m.robot_id().to_string())) return;
        std::lock_guard<std::mutex> lock(mu_);
        inbox_.stop = m;
      }));
  BTRL_RETURN_IF_ERROR(dds_->MakeReader<bmsg::BoxPlacementPubSubType>(
      robot::BridgeTopic(id, "box"), "robot_command", [this, ours](const bmsg::BoxPlacement& m, const auto&) {
        if (!ours(m.protocol(), m.robot_id().to_string())) return;
        std::lock_guard<std::mutex> lock(mu_);
        inbox_.box = m;
      }));
  Place(options_.box_length, piv::BoxMass(options_.box_length), {piv::kStartX, piv::kStartZ});
  return Status::Ok();
}

void RobotSim::Impl::Place(double length, double mass, robot::Vec2 finger) {
  scene_.Reset(length, mass, finger);
  box_length_ = length;
  stopped_ = true;
  stop_reason_ = "a box was placed";
}

void RobotSim::Impl::PublishState() {
  const robot::RobotState s = scene_.Measure();
  bmsg::RobotState m;
  m.protocol(bmsg::kRobotBridgeVersion);
  m.robot_id(options_.robot_id);
  m.sequence_number(++state_seq_);
  m.stamp_micros(MonoMicros());
  m.position().x(s.position.x);
  m.position().z(s.position.z);
  m.velocity().x(s.velocity.x);
  m.velocity().z(s.velocity.z);
  m.force().x(s.force.x);
  m.force().z(s.force.z);
  m.command_sequence(applied_command_seq_);
  m.command_stamp_micros(applied_command_stamp_);
  m.stopped(stopped_);
  state_w_.Write(m);
}

void RobotSim::Impl::PublishStatus(double rate_hz, double rtf) {
  bmsg::RobotStatus m;
  m.protocol(bmsg::kRobotBridgeVersion);
  m.robot_id(options_.robot_id);
  m.incarnation(incarnation_);
  m.sequence_number(++status_seq_);
  m.stamp_micros(MonoMicros());
  m.safety(stopped_ ? bmsg::SAFETY_STOPPED : bmsg::SAFETY_OK);
  m.safety_reason(stopped_ ? stop_reason_.substr(0, 255) : std::string());
  m.box_length(box_length_);
  m.box_tilt_known(!options_.hide_box_tilt);
  m.box_tilt(options_.hide_box_tilt ? 0.0 : scene_.box_tilt());
  m.state_rate_hz(rate_hz);
  m.real_time_factor(rtf);
  m.placement_sequence(placement_seq_);
  status_w_.Write(m);
}

void RobotSim::Impl::Summarise(int64_t, bool) {
  std::lock_guard<std::mutex> lock(report_mu_);
  report_.lateness_us = ComputePercentiles(lateness_);
  report_.step_cpu_us = ComputePercentiles(cost_);
  report_.command_latency_us = ComputePercentiles(latency_);
}

Status RobotSim::Impl::Run(const std::atomic<bool>* stop) {
  const int64_t period = static_cast<int64_t>(std::llround(options_.physics.dt * 1e6));
  const int64_t start = MonoMicros();
  int64_t deadline = start;
  int64_t sim_micros = 0;            // simulated time stepped
  int64_t window_start = start, window_steps = 0, window_sim = 0;
  double rate_hz = 0, rtf = 0;
  int64_t next_report = start + static_cast<int64_t>(options_.report_every_s * 1e6);
  const int64_t timeout = static_cast<int64_t>(options_.command_timeout_s * 1e6);
  std::printf("robot-sim %s: box %.1f cm, 1 kHz, topics %s, domain %d\n", options_.robot_id.c_str(),
              options_.box_length * 100, robot::BridgeTopic(options_.robot_id, "*").c_str(), options_.dds.domain_id);
  std::fflush(stdout);
  while (!(stop != nullptr && stop->load())) {
    SleepUntilMicros(deadline);
    const int64_t t0 = MonoMicros();
    const int64_t late = t0 - deadline;
    // Percentiles over the last ~30 min at most (bounded memory for a robot-sim left running).
    if (lateness_.size() >= 2000000) {
      lateness_.erase(lateness_.begin(), lateness_.begin() + 1000000);
      cost_.erase(cost_.begin(), cost_.begin() + std::min<size_t>(cost_.size(), 1000000));
    }
    if (latency_.size() >= 2000000) latency_.erase(latency_.begin(), latency_.begin() + 1000000);
    lateness_.push_back(late);
    if (options_.duration_s > 0 && t0 - start >= options_.duration_s * 1e6) break;

    Inbox in;
    {
      std::lock_guard<std::mutex> lock(mu_);
      in = std::move(inbox_);
      inbox_ = Inbox{};
    }
    {
      std::lock_guard<std::mutex> lock(report_mu_);
      report_.rejected += in.rejected;
    }
    if (in.box.has_value() && in.box->sequence_number() != placement_seq_) {
      piv::BoxIndex(in.box->box_length()).ok()
          ? Place(in.box->box_length(), in.box->box_mass(), {in.box->finger().x(), in.box->finger().z()})
          : void(std::fprintf(stderr, "robot-sim: ignoring a placement of a %.4f m box (not a dataset box)\n",
                              in.box->box_length()));
      placement_seq_ = in.box->sequence_number();
      std::printf("robot-sim %s: box placed: %.1f cm (from %s)\n", options_.robot_id.c_str(), in.box->box_length() * 100,
                  in.box->worker_id().to_string().c_str());
      std::fflush(stdout);
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.placements;
    }
    // A worker process counts its own sequences; a new worker (another id) starts its count again.
    auto fresh = [&](uint64_t seq, const std::string& worker) { return worker != commander_ || seq > applied_seq_; };
    // Apply the stop and the command in sequence order; a command older than the stop is dropped.
    const bool have_stop = in.stop.has_value() && fresh(in.stop->sequence_number(), in.stop->worker_id().to_string());
    const bool have_cmd = in.command.has_value() && fresh(in.command->sequence_number(), in.command->worker_id().to_string());
    auto apply_stop = [&] {
      scene_.Stop();
      stopped_ = true;
      stop_reason_ = in.stop->reason().to_string();
      applied_seq_ = in.stop->sequence_number();
      commander_ = in.stop->worker_id().to_string();
      const robot::RobotState m = scene_.Measure();
      std::printf("robot-sim %s: stop from %s (%s): holding at (%.4f, %.4f) m\n", options_.robot_id.c_str(),
                  commander_.c_str(), stop_reason_.c_str(), m.position.x, m.position.z);
      std::fflush(stdout);
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.stops;
    };
    auto apply_cmd = [&] {
      robot::CartesianCommand c;
      c.goal = {in.command->goal().x(), in.command->goal().z()};
      c.stiffness = {in.command->stiffness().x(), in.command->stiffness().z()};
      scene_.Command(c);
      stopped_ = false;
      applied_seq_ = applied_command_seq_ = in.command->sequence_number();
      applied_command_stamp_ = in.command->stamp_micros();
      commander_ = in.command->worker_id().to_string();
      last_command_at_ = t0;
      latency_.push_back(t0 - in.command->stamp_micros());
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.commands;
    };
    if (have_stop && have_cmd) {
      if (in.stop->sequence_number() < in.command->sequence_number()) {
        apply_stop();
        apply_cmd();
      } else {
        apply_stop();
      }
    } else if (have_stop) {
      apply_stop();
    } else if (have_cmd) {
      apply_cmd();
    }
    if (!stopped_ && t0 - last_command_at_ > timeout) {
      scene_.Stop();
      stopped_ = true;
      stop_reason_ = "command timeout";
      std::printf("robot-sim %s: no command for %.0f ms while moving: holding\n", options_.robot_id.c_str(),
                  options_.command_timeout_s * 1e3);
      std::fflush(stdout);
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.timeouts;
    }

    scene_.Step();
    sim_micros += period;
    PublishState();
    ++window_steps;
    window_sim += period;
    const int64_t t1 = MonoMicros();
    cost_.push_back(t1 - t0);
    if (t1 - window_start >= 100000) {  // status at 10 Hz, rates over the window
      rate_hz = window_steps * 1e6 / (t1 - window_start);
      rtf = static_cast<double>(window_sim) / (t1 - window_start);
      window_start = t1;
      window_steps = window_sim = 0;
      PublishStatus(rate_hz, rtf);
    }
    {
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.steps;
      report_.wall_s = (t1 - start) / 1e6;
      report_.real_time_factor = sim_micros / static_cast<double>(t1 - start);
    }
    if (options_.report_every_s > 0 && t1 >= next_report) {
      Summarise(t1, false);
      const RobotSimReport r = report();
      std::printf("robot-sim %s: %s; box %.1f cm tilt %.1f deg%s\n", options_.robot_id.c_str(), FormatReport(r).c_str(),
                  box_length_ * 100, scene_.box_tilt() * 180 / M_PI, stopped_ ? (", holding: " + stop_reason_).c_str() : "");
      std::fflush(stdout);
      next_report = t1 + static_cast<int64_t>(options_.report_every_s * 1e6);
    }
    deadline += period;
    if (MonoMicros() - deadline > 10000) {  // more than 10 ms behind: do not try to catch up in a burst
      deadline = MonoMicros();
      std::lock_guard<std::mutex> lock(report_mu_);
      ++report_.overruns;
    }
  }
  Summarise(MonoMicros(), true);
  return Status::Ok();
}

RobotSim::RobotSim(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotSim::~RobotSim() = default;
Status RobotSim::Run(const std::atomic<bool>* stop) { return impl_->Run(stop); }
RobotSimReport RobotSim::report() const { return impl_->report(); }

StatusOr<std::unique_ptr<RobotSim>> RobotSim::Create(const RobotSimOptions& options) {
  auto impl = std::make_unique<Impl>(options);
  BTRL_RETURN_IF_ERROR(impl->Init());
  return std::unique_ptr<RobotSim>(new RobotSim(std::move(impl)));
}

}  // namespace btrl::sim
