// `btrl sweep launch|status|stop|resume`: a client of the scheduler. launch/stop/resume talk to it
// over DDS (a request resent until its reply arrives); status reads the live status file the
// scheduler writes next to the database, so it needs neither DDS discovery nor LibTorch and answers
// in milliseconds, and falls back to the database itself when no scheduler runs.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <google/protobuf/util/json_util.h>

#include "idl/dds/btrlPubSubTypes.h"
#include "idl/service_status.pb.h"
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "services/common/topics.h"
#include "storage/result_reader.h"

namespace btrl::cli {
namespace {

namespace msg = btrl::msg;
namespace topics = btrl::dds::topics;

class SweepClient {
 public:
  static StatusOr<std::unique_ptr<SweepClient>> Open(const dds::DdsOptions& o, bool follow_status) {
    std::unique_ptr<SweepClient> c(new SweepClient());
    dds::DdsOptions d = o;
    d.name = "btrl sweep client";
    BTRL_ASSIGN_OR_RETURN(c->dds_, dds::Participant::Create(d));
    BTRL_RETURN_IF_ERROR(c->dds_->MakeReader<msg::SweepReplyPubSubType>(
        topics::kSweepReply, "control", [p = c.get()](const msg::SweepReply& r, const auto&) { p->OnReply(r); }));
    if (follow_status) {
      BTRL_RETURN_IF_ERROR(c->dds_->MakeReader<msg::SweepStatusPubSubType>(
          topics::kSweepStatus, "status", [p = c.get()](const msg::SweepStatus& s, const auto&) { p->OnStatus(s); }));
    }
    BTRL_ASSIGN_OR_RETURN(c->request_w_, c->dds_->MakeWriter<msg::SweepRequestPubSubType>(topics::kSweepRequest, "control"));
    c->client_id_ = service::HostName() + "/" + std::to_string(getpid());
    return c;
  }

  StatusOr<msg::SweepReply> Call(msg::SweepRequest req, double timeout_s, int domain) {
    req.protocol(msg::kProtocolVersion);
    req.client_id(client_id_);
    req.request_id(service::NewIncarnation());
    const double deadline = service::MonotonicSeconds() + timeout_s;
    double last_send = 0;
    std::unique_lock<std::mutex> lock(mu_);
    while (service::MonotonicSeconds() < deadline) {
      const double now = service::MonotonicSeconds();
      if (request_w_.matched() > 0 && now - last_send > 1.0) {
        lock.unlock();
        request_w_.Write(req);
        lock.lock();
        last_send = now;
      }
      if (reply_.has_value() && reply_->request_id() == req.request_id()) return *reply_;
      cv_.wait_for(lock, std::chrono::milliseconds(50));
    }
    return UnavailableError("no scheduler answered on DDS domain " + std::to_string(domain) + " within " +
                            std::to_string(static_cast<int>(timeout_s)) + " s (is `btrl up` running? same --domain?)");
  }

  std::optional<msg::SweepStatus> WaitStatus(int64_t sweep, double timeout_s) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return fresh_; });
    fresh_ = false;
    if (!status_.has_value() || status_->sweep_id() != sweep) return std::nullopt;
    return status_;
  }

 private:
  void OnReply(const msg::SweepReply& r) {
    std::lock_guard<std::mutex> lock(mu_);
    if (r.client_id().to_string() != client_id_) return;
    reply_ = r;
    cv_.notify_all();
  }
  void OnStatus(const msg::SweepStatus& s) {
    std::lock_guard<std::mutex> lock(mu_);
    if (watch_ != 0 && s.sweep_id() != watch_) return;
    status_ = s;
    fresh_ = true;
    cv_.notify_all();
  }

 public:
  int64_t watch_ = 0;

 private:
  std::unique_ptr<dds::Participant> dds_;
  dds::Writer<msg::SweepRequest> request_w_;
  std::string client_id_;
  std::mutex mu_;
  std::condition_variable cv_;
  std::optional<msg::SweepReply> reply_;
  std::optional<msg::SweepStatus> status_;
  bool fresh_ = false;
};

std::string Duration(double s) {
  if (s < 0) return "?";
  char buf[32];
  const int t = static_cast<int>(std::lround(s));
  if (t >= 3600) std::snprintf(buf, sizeof(buf), "%dh%02dm", t / 3600, (t / 60) % 60);
  else if (t >= 60) std::snprintf(buf, sizeof(buf), "%dm%02ds", t / 60, t % 60);
  else std::snprintf(buf, sizeof(buf), "%ds", t);
  return buf;
}

std::string Bar(double frac) {
  const int width = 30, filled = std::clamp(static_cast<int>(frac * width), 0, width);
  std::string bar(width + 2, '.');
  bar.front() = '[';
  bar.back() = ']';
  std::fill_n(bar.begin() + 1, filled, '#');
  return bar;
}

void PrintProgress(const msg::SweepStatus& s, bool tty) {
  const double frac = s.episodes_total() > 0 ? static_cast<double>(s.episodes_done()) / s.episodes_total() : 0;
  char line[512];
  std::snprintf(line, sizeof(line),
                "sweep %lld: runs %d done, %d running, %d pending, %d failed of %d | episodes %lld/%lld %.1f/s | "
                "eta %s | %s",
                static_cast<long long>(s.sweep_id()), s.runs_done(), s.runs_running(), s.runs_pending(),
                s.runs_failed(), s.runs_total(), static_cast<long long>(s.episodes_done()),
                static_cast<long long>(s.episodes_total()), s.episodes_per_s(), Duration(s.eta_s()).c_str(),
                Duration(s.wall_s()).c_str());
  if (tty) {
    std::fprintf(stderr, "\r%s %3.0f%% %s\x1b[K", Bar(frac).c_str(), 100 * frac, line);
  } else {
    std::fprintf(stderr, "%s\n", line);
  }
  std::fflush(stderr);
}

int Launch(const std::vector<std::string>& args) {
  dds::DdsOptions d;
  bool wait = false;
  double timeout = 30;
  Flags f("sweep launch", "sweep launch CONFIG [flags]");
  f.Bool("wait", &wait, "follow the sweep's progress until it ends (exit 1 if a run failed)");
  f.Double("timeout", &timeout, "seconds to wait for the scheduler's answer");
  AddDdsFlags(f, &d);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) return Fail("sweep launch", "expected one sweep config file", 2);
  const std::string path = f.positional()[0];
  std::ifstream in(path, std::ios::binary);
  if (!in) return Fail("sweep launch", path + ": cannot read the sweep config", 2);
  std::ostringstream text;
  text << in.rdbuf();
  auto client = SweepClient::Open(d, wait);
  if (!client.ok()) return FailWith("sweep launch", client.status());
  msg::SweepRequest req;
  req.command(msg::SWEEP_LAUNCH);
  req.config_text(text.str());
  req.config_source(path);
  auto reply = (*client)->Call(req, timeout, d.domain_id);
  if (!reply.ok()) return Fail("sweep launch", reply.status().message(), 1);
  if (reply->code() != msg::REPLY_OK) return Fail("sweep launch", reply->message().to_string(), 2);
  const int64_t id = reply->sweep_id();
  std::printf("sweep %lld launched\n", static_cast<long long>(id));
  std::fflush(stdout);
  if (!wait) return 0;
  (*client)->watch_ = id;
  const bool tty = isatty(STDERR_FILENO);
  double last_print = 0, last_seen = service::MonotonicSeconds();
  for (;;) {
    auto s = (*client)->WaitStatus(id, 2.0);
    const double now = service::MonotonicSeconds();
    if (!s.has_value()) {
      if (now - last_seen > 60) return Fail("sweep launch", "the scheduler stopped reporting for 60 s", 1);
      continue;
    }
    last_seen = now;
    const bool over = s->runs_done() + s->runs_failed() == s->runs_total();
    if (tty || now - last_print > 5 || over) {
      PrintProgress(*s, tty);
      last_print = now;
    }
    if (over) {
      if (tty) std::fprintf(stderr, "\n");
      std::printf("sweep %lld finished: %d runs done, %d failed, %.1f s\n", static_cast<long long>(id), s->runs_done(),
                  s->runs_failed(), s->wall_s());
      return s->runs_failed() > 0 ? 1 : 0;
    }
  }
}

int StopOrResume(const std::vector<std::string>& args, bool stop) {
  const std::string name = stop ? "sweep stop" : "sweep resume";
  dds::DdsOptions d;
  double timeout = 30;
  Flags f(name, name + " ID [flags]");
  f.Double("timeout", &timeout, "seconds to wait for the scheduler's answer");
  AddDdsFlags(f, &d);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) return Fail(name, "expected one sweep id", 2);
  char* end = nullptr;
  const long long id = std::strtoll(f.positional()[0].c_str(), &end, 10);
  if (*end != '\0' || id <= 0) return Fail(name, "'" + f.positional()[0] + "' is not a sweep id", 2);
  auto client = SweepClient::Open(d, false);
  if (!client.ok()) return FailWith(name, client.status());
  msg::SweepRequest req;
  req.command(stop ? msg::SWEEP_STOP : msg::SWEEP_RESUME);
  req.sweep_id(id);
  auto reply = (*client)->Call(req, timeout, d.domain_id);
  if (!reply.ok()) return Fail(name, reply.status().message(), 1);
  if (reply->code() != msg::REPLY_OK) return Fail(name, reply->message().to_string(), 2);
  std::printf("%s\n", reply->message().c_str());
  return 0;
}

// The status file for people: one block per sweep, then the learners' and workers' load.
void PrintServiceStatus(const status::ServiceStatus& st, int64_t want, bool tty) {
  const double age = static_cast<double>(service::WallNanos()) * 1e-9 - st.unix_time();
  for (const status::SweepProgress& s : st.sweeps()) {
    if (want != 0 && s.id() != want) continue;
    const double frac = s.episodes_total() > 0 ? static_cast<double>(s.episodes_done()) / s.episodes_total() : 0;
    std::printf("sweep %d %s: runs %d done, %d running, %d pending, %d failed of %d%s\n", s.id(), s.name().c_str(),
                s.done(), s.running(), s.pending(), s.failed(), s.runs(),
                s.stopped() ? (" | STOPPED (btrl sweep resume " + std::to_string(s.id()) + ")").c_str() : "");
    std::printf("  %s%s%.0f%% | episodes %d/%d | %.1f episodes/s | eta %s | running %s\n",
                tty ? Bar(frac).c_str() : "", tty ? " " : "", 100 * frac, s.episodes_done(), s.episodes_total(),
                s.episodes_per_s(), s.stopped() ? "-" : Duration(s.eta_s()).c_str(), Duration(s.wall_s()).c_str());
  }
  for (const status::LearnerLoad& l : st.learners()) {
    std::printf("learner %s: %d slots, %d runs, %.0f gradient steps/s, busy %3.0f%%\n", l.id().c_str(), l.slots(),
                l.runs(), l.gradient_steps_per_s(), 100 * l.busy());
  }
  int alive = 0;
  for (const status::WorkerLoad& w : st.workers()) {
    alive += w.alive();
    std::printf("worker %s: %s, busy %3.0f%%, %d episodes\n", w.id().c_str(), w.alive() ? "alive" : "lost",
                100 * w.busy(), w.episodes());
  }
  std::printf("%d of %d workers alive; rejected %u summaries, %u workers; written %s ago by scheduler pid %d%s\n",
              alive, st.workers_size(), st.rejected_summaries(), st.rejected_workers(), Duration(age).c_str(),
              st.scheduler_pid(), age > 15 ? " (STALE: is the scheduler running?)" : "");
}

// From the database when no scheduler writes a status file.
int PrintDatabaseStatus(const std::string& db, const std::string& status_file, int64_t want) {
  auto reader = storage::ResultReader::Open(db);
  if (!reader.ok()) return FailWith("sweep status", reader.status());
  auto sweeps = (*reader)->Sweeps();
  if (!sweeps.ok()) return FailWith("sweep status", sweeps.status());
  bool any = false;
  for (const storage::SweepInfo& s : *sweeps) {
    if (want != 0 && s.id != want) continue;
    any = true;
    std::printf("sweep %lld %s: %d/%d runs finished%s%s (no scheduler is writing %s)\n", static_cast<long long>(s.id),
                s.name.c_str(), s.runs_finished, s.runs, s.finished_at.empty() ? "" : ", done",
                s.stopped_at.empty() ? "" : (", stopped since " + s.stopped_at).c_str(), status_file.c_str());
  }
  if (!any) return Fail("sweep status", want ? "no sweep " + std::to_string(want) + " in " + db : "no sweeps in " + db, 2);
  return 0;
}

int Status(const std::vector<std::string>& args) {
  std::string db = "btrl.db", status_file, format = "text";
  bool watch = false;
  Flags f("sweep status", "sweep status [ID] [flags]");
  f.String("db", &db, "the results database the scheduler writes");
  f.String("status-file", &status_file, "the scheduler's live status (default <db>.status.json)");
  f.String("format", &format, "text (for people; a progress bar on a terminal) | json (the status file)");
  f.Bool("watch", &watch, "redraw every second until the sweep (or every sweep) ends");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (format != "text" && format != "json") return Fail("sweep status", "--format must be text or json, got '" + format + "'", 2);
  int64_t want = 0;
  if (!f.positional().empty()) {
    char* end = nullptr;
    want = std::strtoll(f.positional()[0].c_str(), &end, 10);
    if (*end != '\0' || want <= 0) return Fail("sweep status", "'" + f.positional()[0] + "' is not a sweep id", 2);
  }
  if (status_file.empty()) status_file = db + ".status.json";
  const bool tty = isatty(STDOUT_FILENO);
  for (;;) {
    std::ifstream in(status_file);
    if (!in) return PrintDatabaseStatus(db, status_file, want);
    std::ostringstream os;
    os << in.rdbuf();
    const std::string js = os.str();
    if (format == "json") {
      std::fputs(js.c_str(), stdout);
      return 0;
    }
    status::ServiceStatus st;
    google::protobuf::util::JsonParseOptions po;
    po.ignore_unknown_fields = true;  // a newer scheduler's extra fields
    if (auto s = google::protobuf::util::JsonStringToMessage(js, &st, po); !s.ok()) {
      return Fail("sweep status", status_file + ": not a status file: " + std::string(s.message()), 1);
    }
    bool found = want == 0, over = true;
    for (const status::SweepProgress& s : st.sweeps()) {
      if (want != 0 && s.id() != want) continue;
      found = true;
      over = over && s.done() + s.failed() == s.runs();
    }
    if (!found) return PrintDatabaseStatus(db, status_file, want);  // finished before this scheduler
    if (watch && tty) std::printf("\x1b[H\x1b[J");
    PrintServiceStatus(st, want, tty);
    std::fflush(stdout);
    if (!watch || over) return 0;
    std::this_thread::sleep_for(std::chrono::seconds(1));
  }
}

}  // namespace

int SweepCommand(const std::vector<std::string>& args) {
  static const char* kUsage =
      "usage: btrl sweep launch CONFIG [--wait] | status [ID] [--db FILE] [--watch] [--format text|json] | stop ID |\n"
      "       resume ID\n";
  if (args.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "launch") return Launch(rest);
  if (args[0] == "status") return Status(rest);
  if (args[0] == "stop") return StopOrResume(rest, true);
  if (args[0] == "resume") return StopOrResume(rest, false);
  if (args[0] == "--help" || args[0] == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::fprintf(stderr, "btrl sweep: unknown subcommand '%s'\n%s", args[0].c_str(), kUsage);
  return 2;
}

}  // namespace btrl::cli
