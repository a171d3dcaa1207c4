#include "services/train/trainer_checkpoint.h"

namespace btrl::train {

checkpoint::TrainerCheckpoint CaptureCheckpoint(const Trainer& t) {
  checkpoint::TrainerCheckpoint c;
  c.set_layout_version(kCheckpointLayoutVersion);
  c.set_options_fingerprint(OptionsFingerprint(t.options()));
  c.set_episodes_done(t.episodes_done());
  *c.mutable_learner() = t.learner().Capture();
  for (const CurvePoint& p : t.curve()) {
    checkpoint::CurvePoint* q = c.add_curve();
    q->set_episode(p.episode);
    q->set_mean_return(p.mean_return);
    q->set_collisions(p.collisions);
    q->set_successes(p.successes);
  }
  return c;
}

int64_t ReplayRowSize(const Trainer& t) { return t.learner().replay_row_bytes(); }

std::string ReplayRowBytes(const Trainer& t, int64_t from, int64_t to) {
  return t.learner().ReplayRows(from, to);
}

Status RestoreCheckpoint(const checkpoint::TrainerCheckpoint& c, std::string_view replay_rows,
                         Trainer* t) {
  BTRL_RETURN_IF_ERROR(CheckCheckpointMatches(c, t->options()));
  BTRL_RETURN_IF_ERROR(t->learner().Restore(c.learner(), replay_rows));
  std::vector<CurvePoint> curve;
  for (const checkpoint::CurvePoint& q : c.curve()) {
    curve.push_back({q.episode(), q.mean_return(), q.collisions(), q.successes()});
  }
  t->RestoreProgress(c.episodes_done(), std::move(curve));
  return Status::Ok();
}

}  // namespace btrl::train
