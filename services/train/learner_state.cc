#include "services/train/learner_state.h"

#include <cstring>
#include <vector>

namespace btrl::train {

void SaveRng(const Rng& r, checkpoint::RngState* out) {
  out->set_seed(r.seed());
  out->clear_words();
  for (uint64_t w : r.Save()) out->add_words(w);
}

Status LoadRng(const checkpoint::RngState& s, Rng* r, const std::string& what) {
  if (s.words_size() != 4) return DataLossError("checkpoint " + what + " stream is malformed");
  Rng::State st;
  for (int i = 0; i < 4; ++i) st[i] = s.words(i);
  r->Restore(s.seed(), st);
  return Status::Ok();
}

void CaptureReplayTable(const rl::ReplayTable& table, checkpoint::LearnerState* c) {
  const rl::ReplayBuffer& rb = table.buffer();
  c->mutable_replay()->set_obs_dim(rb.obs_dim());
  c->mutable_replay()->set_action_dim(rb.action_dim());
  c->mutable_replay()->set_capacity(rb.capacity());
  c->mutable_replay()->set_total_added(rb.total_added());
  c->set_limiter_inserts(table.limiter().inserts());
  c->set_limiter_samples(table.limiter().samples());
  c->set_last_key_episode(table.last_key().episode);
  c->set_last_key_index(table.last_key().index);
}

std::string SerializeReplayRows(const rl::ReplayBuffer& rb, int64_t from, int64_t to) {
  const int64_t floats = rb.floats_per_row();
  std::string out;
  out.resize(static_cast<size_t>((to - from) * rb.bytes_per_transition()));
  std::vector<float> row(floats);
  char* p = out.data();
  for (int64_t k = from; k < to; ++k) {
    bool terminal = false;
    rb.ReadRow(k, row.data(), &terminal);
    std::memcpy(p, row.data(), floats * sizeof(float));
    p[floats * sizeof(float)] = terminal ? 1 : 0;
    p += rb.bytes_per_transition();
  }
  return out;
}

Status RestoreReplayTable(const checkpoint::LearnerState& c, std::string_view replay_rows,
                          rl::ReplayTable* table) {
  rl::ReplayBuffer& rb = table->buffer();
  const checkpoint::ReplayState& r = c.replay();
  if (r.obs_dim() != rb.obs_dim() || r.action_dim() != rb.action_dim() || r.capacity() != rb.capacity()) {
    return DataLossError("checkpoint replay buffer shape does not match the run");
  }
  const int64_t total = r.total_added();
  const int64_t first = std::max<int64_t>(0, total - rb.capacity());
  const int64_t row_bytes = rb.bytes_per_transition();
  if (static_cast<int64_t>(replay_rows.size()) != (total - first) * row_bytes) {
    return DataLossError("replay log holds " + std::to_string(replay_rows.size() / row_bytes) +
                         " rows, the checkpoint needs " + std::to_string(total - first));
  }
  rb.Clear();
  std::vector<float> row(rb.floats_per_row());
  for (int64_t k = first; k < total; ++k) {
    const char* p = replay_rows.data() + (k - first) * row_bytes;
    std::memcpy(row.data(), p, row.size() * sizeof(float));
    rb.WriteRow(k, row.data(), p[row.size() * sizeof(float)] != 0);
  }
  rb.SetTotalAdded(total);
  table->limiter().Restore(c.limiter_inserts(), c.limiter_samples());
  table->set_last_key({c.last_key_episode(), c.last_key_index()});
  return Status::Ok();
}

}  // namespace btrl::train
