#include "scheduler/policy/run_progress.h"

#include <algorithm>

namespace btrl::scheduler {

RunProgress::RunProgress(const RunShape& shape, int64_t committed, std::vector<CurveResult> curve)
    : shape_(shape),
      committed_(committed),
      train_done_(committed),
      curve_(std::move(curve)),
      committed_curve_(curve_.size()) {}

void RunProgress::RewindToCommitted() {
  train_done_ = committed_;
  curve_.resize(committed_curve_);
  uncommitted_.clear();
  ahead_.clear();
  curve_partial_.clear();
  validation_.clear();
  out_.clear();
  checkpoints_.clear();
}

size_t RunProgress::ApproxBytes() const {
  // A red-black tree node: three pointers and a colour before the value, plus the allocator's
  // header; strings count their heap buffer only past the small-string capacity.
  constexpr size_t kNode = 48;
  auto str = [](const std::string& s) { return s.capacity() > 15 ? s.capacity() + 1 : 0; };
  size_t n = sizeof(*this) + curve_.capacity() * sizeof(CurveResult) + uncommitted_.capacity() * sizeof(TrainResult);
  for (const TrainResult& r : uncommitted_) n += str(r.outcome) + str(r.worker);
  for (const auto& [e, r] : ahead_) n += kNode + sizeof(e) + sizeof(r) + str(r.outcome) + str(r.worker);
  for (const auto& [v, m] : curve_partial_) n += kNode + sizeof(v) + sizeof(m) + m.size() * (kNode + sizeof(int) + sizeof(EvalResult));
  n += validation_.size() * (kNode + sizeof(int) + sizeof(EvalResult));
  n += out_.size() * (kNode + sizeof(WorkItem));
  for (const auto& [k, c] : checkpoints_) {
    n += kNode + sizeof(k) + sizeof(c) + str(c.learner_state) + str(c.replay_rows);
  }
  return n;
}

std::vector<WorkItem> RunProgress::Ready(size_t max) const {
  std::vector<WorkItem> out;
  auto add = [&](const WorkItem& w) {
    if (out.size() < max && !out_.contains(w)) out.push_back(w);
  };
  // Curve points whose policy exists (v <= train_done) and are not complete.
  const int64_t first = curve_.empty() ? 0 : curve_.back().episode + shape_.eval_every;
  if (shape_.eval_every > 0) {
    for (int64_t v = first; v <= train_done_ && v <= shape_.episodes && out.size() < max; v += shape_.eval_every) {
      auto it = curve_partial_.find(v);
      for (int c = 0; c < shape_.num_training && out.size() < max; ++c) {
        if (it != curve_partial_.end() && it->second.contains(c)) continue;
        add({WorkKind::kEvalCurve, v, c});
      }
    }
  }
  if (train_done_ == shape_.episodes) {
    for (int c = 0; c < shape_.num_validation && out.size() < max; ++c) {
      if (!validation_.contains(c)) add({WorkKind::kEvalValidation, shape_.episodes, c});
    }
  } else {
    const int64_t end = std::min<int64_t>(shape_.episodes, train_done_ + std::max(1, shape_.train_window));
    for (int64_t e = train_done_; e < end && out.size() < max; ++e) {
      if (!ahead_.contains(e)) add({WorkKind::kTrain, e, 0});
    }
  }
  return out;
}

std::optional<WorkItem> RunProgress::NextTrain() const {
  const int64_t end = std::min<int64_t>(shape_.episodes, train_done_ + std::max(1, shape_.train_window));
  for (int64_t e = train_done_; e < end; ++e) {
    const WorkItem w{WorkKind::kTrain, e, 0};
    if (!out_.contains(w) && !ahead_.contains(e)) return w;
  }
  return std::nullopt;
}

bool RunProgress::CompleteTrain(const TrainResult& r) {
  const WorkItem w{WorkKind::kTrain, r.episode, 0};
  if (!out_.contains(w) || r.episode < train_done_ || ahead_.contains(r.episode)) return false;
  out_.erase(w);
  ahead_[r.episode] = r;
  for (auto it = ahead_.begin(); it != ahead_.end() && it->first == train_done_; it = ahead_.erase(it)) {
    uncommitted_.push_back(it->second);
    ++train_done_;
  }
  return true;
}

bool RunProgress::CompleteEval(const WorkItem& w, const EvalResult& r) {
  if (!out_.contains(w)) return false;
  out_.erase(w);
  if (w.kind == WorkKind::kEvalValidation) {
    validation_[w.context_index] = r;
    return true;
  }
  auto& partial = curve_partial_[w.episode];
  partial[w.context_index] = r;
  // A complete point joins the curve once every earlier point has (points complete in order).
  for (;;) {
    const int64_t next = curve_.empty() ? 0 : curve_.back().episode + shape_.eval_every;
    auto it = curve_partial_.find(next);
    if (it == curve_partial_.end() || static_cast<int>(it->second.size()) < shape_.num_training) break;
    CurveResult c;
    c.episode = next;
    for (const auto& [idx, e] : it->second) {
      c.mean_return += e.episode_return;
      c.collisions += e.outcome == "collision";
      c.successes += e.outcome == "success";
    }
    c.mean_return /= static_cast<double>(it->second.size());
    curve_.push_back(c);
    curve_partial_.erase(it);
  }
  return true;
}

bool RunProgress::OfferCheckpoint(PendingCheckpoint c) {
  if (c.episodes_done <= committed_ && !(c.episodes_done == 0 && committed_ == 0)) return false;
  checkpoints_[c.episodes_done] = std::move(c);
  return true;
}

std::optional<Commit> RunProgress::TakeCommit() {
  if (checkpoints_.empty()) return std::nullopt;
  auto it = checkpoints_.begin();
  const int64_t k = it->first;
  if (train_done_ < k) return std::nullopt;
  // Every curve point <= k must be complete.
  if (shape_.eval_every > 0) {
    const int64_t last_needed = (k / shape_.eval_every) * shape_.eval_every;
    if (curve_.empty() || curve_.back().episode < last_needed) return std::nullopt;
  }
  Commit c;
  c.checkpoint = std::move(it->second);
  checkpoints_.erase(it);
  for (const TrainResult& r : uncommitted_) {
    if (r.episode < k) c.episodes.push_back(r);
  }
  uncommitted_.erase(std::remove_if(uncommitted_.begin(), uncommitted_.end(),
                                    [&](const TrainResult& r) { return r.episode < k; }),
                     uncommitted_.end());
  for (const CurveResult& p : curve_) {
    if (p.episode <= k) c.full_curve.push_back(p);
    if (p.episode <= k && (p.episode > committed_ || (committed_ == 0 && p.episode == 0))) c.curve.push_back(p);
  }
  committed_ = k;
  committed_curve_ = c.full_curve.size();
  return c;
}

std::optional<std::vector<EvalResult>> RunProgress::Validation() const {
  if (static_cast<int>(validation_.size()) < shape_.num_validation) return std::nullopt;
  std::vector<EvalResult> out;
  for (const auto& [idx, e] : validation_) out.push_back(e);
  return out;
}

}  // namespace btrl::scheduler
