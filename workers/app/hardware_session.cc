#include "workers/app/hardware_session.h"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "core/tasks/pivoting_rules.h"
#include "workers/sim/pivoting_world.h"
#include "workers/sim/task.h"

namespace btrl::worker {
namespace {

namespace piv = tasks::pivoting;

void Say(const std::string& line) {
  std::printf("[hw] %s\n", line.c_str());
  std::fflush(stdout);
}

std::string Fmt(const char* fmt, double a = 0, double b = 0, double c = 0, double d = 0, double e = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c, d, e);
  return buf;
}

double Quantile(std::vector<int64_t> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return static_cast<double>(v[std::min(v.size() - 1, static_cast<size_t>(q * v.size()))]);
}

}  // namespace

std::string HardwareSignalDir(const std::string& configured) {
  if (!configured.empty()) return configured;
  if (const char* e = std::getenv("BTRL_HW_DIR"); e != nullptr && *e != '\0') return e;
  return "/tmp/btrl-hw";
}

StatusOr<std::unique_ptr<HardwareSession>> HardwareSession::Open(const HardwareOptions& options,
                                                                 const dds::DdsOptions& dds,
                                                                 const std::string& worker_id,
                                                                 const std::atomic<bool>* stop) {
  std::unique_ptr<HardwareSession> h(new HardwareSession(options, stop));
  robot::DdsBridgeOptions b;
  b.dds = dds;
  b.robot_id = options.robot_id;
  b.worker_id = worker_id;
  b.bridge.max_state_age_micros = options.max_state_age_micros;
  BTRL_ASSIGN_OR_RETURN(h->bridge_, robot::DdsBridge::Open(b, h->clock_));
  h->signal_dir_ = HardwareSignalDir(options.signal_dir);
  std::error_code ec;
  std::filesystem::create_directories(h->signal_dir_, ec);
  if (ec) return UnavailableError("cannot create the operator signal directory " + h->signal_dir_ + ": " + ec.message());
  // Signals left from an earlier session must not confirm or abort this one.
  std::filesystem::remove(h->signal_dir_ + "/" + options.robot_id + ".abort", ec);
  h->stdin_open_ = options.confirm_on_stdin;
  h->monitor_ = std::thread([p = h.get()] { p->Monitor(); });
  Say("hardware worker on robot '" + options.robot_id + "': confirm a placed box with Enter or `btrl hw ready --robot " +
      options.robot_id + "`; abort an episode with `btrl hw abort --robot " + options.robot_id + "` or Ctrl-C (signals in " +
      h->signal_dir_ + ")");
  return h;
}

HardwareSession::~HardwareSession() {
  quit_.store(true);
  if (monitor_.joinable()) monitor_.join();
  if (bridge_) bridge_->robot().StopBecause("the hardware worker is exiting");
}

std::vector<std::string> HardwareSession::tasks() const { return sim::HardwareTaskNames(); }

StatusOr<std::unique_ptr<rollout::Task>> HardwareSession::MakeTask(const rollout::TaskOptions& options) {
  if (!sim::IsHardwareTask(options.name)) {
    return InvalidArgumentError("a hardware worker runs only hardware tasks (pivoting-hw), not " + options.name);
  }
  return sim::MakePivotingTask(options, [this] {
    sim::PivotingHardware hw;
    hw.robot = &bridge_->robot();
    hw.clock = &clock_;
    hw.prepare = [this](double length) { return Prepare(length); };
    hw.box_tilt = [this]() -> std::optional<double> {
      auto s = bridge_->robot().status();
      if (!s.has_value() || !s->box_tilt_known) return std::nullopt;
      return s->box_tilt;
    };
    hw.operator_drop = [this] { return ConsumeSignal(".dropped"); };
    hw.operator_judge = [this] { return Judge(); };
    hw.sleep_until = [this](int64_t deadline) {
      const int64_t wait = deadline - clock_.NowMicros();
      if (wait > 0) std::this_thread::sleep_for(std::chrono::microseconds(wait));
    };
    sim::PivotingOptions po;
    // The bridge judges silence; SafeRobot's stale-state limit must not trip before it (a trip is
    // a safety stop, recorded; silence is an abort, not recorded).
    po.limits.max_state_age_micros = options_.max_state_age_micros + 1;
    return std::unique_ptr<rollout::EpisodeWorld>(new sim::PivotingWorld(po, std::move(hw)));
  });
}

bool HardwareSession::ConsumeSignal(const char* suffix) {
  std::error_code ec;
  return std::filesystem::remove(signal_dir_ + "/" + options_.robot_id + suffix, ec);
}

// A complete line on stdin (Enter). EOF closes it for good (a worker started without a terminal).
bool HardwareSession::StdinLine() { return StdinText().has_value(); }

std::optional<std::string> HardwareSession::StdinText() {
  if (!stdin_open_) return std::nullopt;
  pollfd p{0, POLLIN, 0};
  if (poll(&p, 1, 0) <= 0) return std::nullopt;
  char buf[256];
  const ssize_t n = read(0, buf, sizeof(buf));
  if (n <= 0) {
    stdin_open_ = false;
    return std::nullopt;
  }
  const char* nl = std::find(buf, buf + n, '\n');
  if (nl == buf + n) return std::nullopt;
  return std::string(buf, static_cast<size_t>(nl - buf));
}

std::optional<bool> HardwareSession::Judge() {
  bridge_->robot().StopBecause("the tree ended; waiting for the operator's judgement");
  Say(what_ + ": the robot cannot see the box. Does it stand on its end against the wall? Type y or n and Enter, "
              "or run `btrl hw judge yes|no --robot " + options_.robot_id + "`");
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (abort_reason_.has_value()) return std::nullopt;  // the episode is aborted (recorded as nothing)
    }
    if (Stopping()) return std::nullopt;
    if (ConsumeSignal(".judge-yes")) return true;
    if (ConsumeSignal(".judge-no")) return false;
    if (std::optional<std::string> line = StdinText()) {
      if (!line->empty() && (line->front() == 'y' || line->front() == 'Y')) return true;
      if (!line->empty() && (line->front() == 'n' || line->front() == 'N')) return false;
      Say("answer y (the box stands on its end) or n");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void HardwareSession::BeginEpisode(std::atomic<bool>* cancel, std::string what) {
  std::lock_guard<std::mutex> lock(mu_);
  cancel_ = cancel;
  what_ = std::move(what);
  abort_reason_.reset();
  in_episode_ = true;
  running_ = false;
  (void)bridge_->robot().TakeLatencies();
}

std::optional<std::string> HardwareSession::EndEpisode(const std::string& outcome, const std::string& why) {
  std::optional<std::string> reason;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!abort_reason_.has_value() && running_) {
      auto s = bridge_->robot().State();
      if (!s.ok()) {
        abort_reason_ = s.status().message();
      } else if (why.find("robot bridge is silent") != std::string::npos ||
                 why.find("robot state is stale") != std::string::npos) {
        abort_reason_ = why;
      }
    }
    in_episode_ = running_ = false;
    cancel_ = nullptr;
    reason = abort_reason_;
  }
  std::vector<int64_t> lat = bridge_->robot().TakeLatencies();
  const double secs = (clock_.NowMicros() - episode_start_) / 1e6;
  // The motion ends with the episode: without a stop the last goal stays in force and the keep-alive
  // would send it again after the next box placement (the finger flew back to it at 2.4 m/s and
  // tripped the speed limit).
  bridge_->robot().StopBecause(reason.has_value() ? "episode aborted" : "episode over");
  if (reason.has_value()) {
    Say(what_ + ": ABORTED (" + *reason + "); nothing of it is recorded");
  } else {
    Say(what_ + ": " + outcome + (why.empty() ? std::string() : " (" + why + ")") + Fmt(" after %.1f s; bridge round trip (command -> echoed state) p50 %.2f ms, p99 %.2f ms over %.0f commands",
                                     secs, Quantile(lat, 0.5) / 1e3, Quantile(lat, 0.99) / 1e3, static_cast<double>(lat.size())));
  }
  return reason;
}

void HardwareSession::Abort(const std::string& reason) {
  // mu_ held by the caller.
  if (!abort_reason_.has_value()) abort_reason_ = reason;
  bridge_->robot().StopBecause(reason);
  if (cancel_ != nullptr) cancel_->store(true);
}

Status HardwareSession::Prepare(double length) {
  robot::BridgeRobot& r = bridge_->robot();
  auto aborted = [&](const std::string& why) {
    std::lock_guard<std::mutex> lock(mu_);
    Abort(why);
    return CancelledError(why);
  };
  // 1. A live bridge whose robot is not faulted.
  bool said = false;
  for (;;) {
    if (Stopping()) return aborted("aborted: the worker is stopping");
    if (ConsumeSignal(".abort")) return aborted("aborted by the operator before the episode started");
    auto st = r.status();
    if (r.alive() && st.has_value() && st->safety != robot::BridgeSafety::kFault) break;
    if (!said) {
      auto s = r.State();
      Say("waiting for robot '" + options_.robot_id + "': " +
          (!s.ok() ? s.status().message()
                   : !st.has_value() ? std::string("no status heartbeat") : "the robot reports a fault: " + st->safety_reason));
      said = true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (said) Say("robot '" + options_.robot_id + "' is back");
  // 2. The operator places the box and confirms.
  Say(what_ + Fmt(": place the %.1f cm box (%.0f g) flat against the wall, the finger clear of it; then press Enter or run "
                  "`btrl hw ready --robot ",
                  length * 100, piv::BoxMass(length) * 1000) +
      options_.robot_id + "`");
  for (;;) {
    if (Stopping()) return aborted("aborted: the worker is stopping");
    if (ConsumeSignal(".abort")) return aborted("aborted by the operator before the episode started");
    if (ConsumeSignal(".ready") || StdinLine()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  // Judgements left over from an earlier episode do not count for this one.
  (void)ConsumeSignal(".dropped");
  (void)ConsumeSignal(".judge-yes");
  (void)ConsumeSignal(".judge-no");
  // 3. The robot sets up (a simulated robot rebuilds its scene) and acknowledges; nothing of an
  // earlier motion stays in force.
  r.StopBecause("placing a box");
  BTRL_ASSIGN_OR_RETURN(const uint64_t seq, r.PlaceBox(length, piv::BoxMass(length), {piv::kStartX, piv::kStartZ}));
  const int64_t deadline = clock_.NowMicros() + static_cast<int64_t>(options_.placement_timeout_s * 1e6);
  for (;;) {
    auto st = r.status();
    if (st.has_value() && st->placement_sequence == seq && r.alive()) break;
    if (Stopping()) return aborted("aborted: the worker is stopping");
    if (clock_.NowMicros() > deadline) {
      return aborted(Fmt("aborted: robot did not acknowledge the box placement within %.1f s", options_.placement_timeout_s));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // A state taken after the placement (the finger at its start), before the tree reads one. The
  // robot moves the finger to the start before it echoes the placement (docs/robot-bridge.md);
  // an episode from anywhere else would not be the task.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (auto s = r.State(); s.ok()) {
    const robot::Vec2 start{piv::kStartX, piv::kStartZ};
    const double off = robot::Norm(s->position - start);
    if (off > kStartTolerance) {
      return aborted(Fmt("aborted: the robot acknowledged the box placement with the finger at (%.3f, %.3f) m, %.1f mm "
                         "from the start (%.3f, %.3f); it must move there before it acknowledges",
                         s->position.x, s->position.z, off * 1e3, start.x, start.z));
    }
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    running_ = true;
    episode_start_ = clock_.NowMicros();
  }
  Say(what_ + Fmt(": running on the %.1f cm box", length * 100));
  return Status::Ok();
}

void HardwareSession::Monitor() {
  int64_t next_progress = 0;
  while (!quit_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::lock_guard<std::mutex> lock(mu_);
    if (!in_episode_ || !running_ || abort_reason_.has_value()) continue;
    robot::BridgeRobot& r = bridge_->robot();
    if (StopRequested()) {
      Abort("aborted: the worker was asked to stop (signal)");
      continue;
    }
    if (ConsumeSignal(".abort")) {
      Abort("aborted by the operator (btrl hw abort)");
      continue;
    }
    auto s = r.State();
    if (!s.ok()) {
      Abort(s.status().message());
      continue;
    }
    if (auto st = r.status(); st.has_value() && st->safety == robot::BridgeSafety::kFault) {
      Abort("the robot reports a fault: " + st->safety_reason);
      continue;
    }
    const int64_t now = clock_.NowMicros();
    if (now >= next_progress) {
      auto st = r.status();
      Say(what_ + Fmt(": t %.1f s, finger (%.3f, %.3f) m, |F| %.1f N", (now - episode_start_) / 1e6, s->position.x,
                      s->position.z, robot::Norm(s->force)) +
          (st.has_value() && st->box_tilt_known ? Fmt(", box tilt %.1f deg", st->box_tilt * 180 / M_PI) : std::string()));
      next_progress = now + 1000000;
    }
  }
}

}  // namespace btrl::worker
