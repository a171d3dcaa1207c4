// storage_bench: what the results database costs a training run.
//   storage_bench [DIR]   (DIR: where to put the scratch database; default $TMPDIR or /tmp)
// Prints, on a fresh database in WAL mode with synchronous=FULL:
//   - the per-episode insert cost: checkpoints carrying 100 episode rows (and a tiny state), and
//     the same checkpoints without episode rows; the difference per row is the episode cost;
//   - a checkpoint with a full 1e6-transition replay chunk (61 bytes per row) and a 2.5 MB state:
//     commit time and database growth, then reading it back (the resume path);
//   - the typical BT-SAC checkpoint: 300 new replay rows, 100 episodes, 5 curve points, 2.5 MB
//     state (one every 100 episodes).
// Replay and state bytes are random (incompressible, like float data).
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "storage/result_store.h"

namespace btrl::storage {
namespace {

constexpr int kRowBytes = 61;           // obstacle2d BT-SAC replay row
constexpr size_t kStateBytes = 2500000;  // a typical serialized TrainerCheckpoint

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

int64_t FileBytes(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0 ? st.st_size : 0;
}
int64_t DbBytes(const std::string& db) { return FileBytes(db) + FileBytes(db + "-wal"); }

std::string RandomBytes(Rng& rng, size_t n) {
  std::string s(n, '\0');
  for (size_t i = 0; i + 8 <= n; i += 8) {
    const uint64_t v = rng.NextU64();
    std::copy_n(reinterpret_cast<const char*>(&v), 8, &s[i]);
  }
  return s;
}

void Check(const Status& s, const char* what) {
  if (!s.ok()) {
    std::fprintf(stderr, "storage_bench: %s: %s\n", what, s.ToString().c_str());
    std::exit(1);
  }
}

// Commits checkpoints continuing the run's newest one.
class Run {
 public:
  Run(ResultStore* store, int64_t id) : store_(store), id_(id) {}

  // Returns the commit time in seconds.
  double Commit(int episodes, int64_t new_rows, const std::string& state, const std::string& replay,
                int64_t capacity) {
    CheckpointWrite w;
    w.episode = episode_ + std::max(episodes, 1);
    w.state = state;
    for (int e = episode_; e < episode_ + episodes; ++e) {
      w.episodes.push_back({e, e % 20, 1234.5 + e, e % 9 == 0 ? "collision" : "success", 57, 3, "bench-0", 17.25});
    }
    for (int e = episode_ + 1; e <= w.episode; ++e) {
      if (e % 20 == 0) w.curve.push_back({e, 2000.0 + e, 1, 19});
    }
    w.replay_first_row = rows_;
    w.replay_num_rows = new_rows;
    w.replay_data = replay.substr(0, static_cast<size_t>(new_rows) * kRowBytes);
    w.replay_total_rows = rows_ + new_rows;
    w.replay_capacity = capacity;
    const auto t0 = std::chrono::steady_clock::now();
    Check(store_->CommitCheckpoint(id_, w), "CommitCheckpoint");
    const double dt = Seconds(t0);
    episode_ = w.episode;
    rows_ += new_rows;
    return dt;
  }
  int64_t rows() const { return rows_; }

 private:
  ResultStore* store_;
  int64_t id_;
  int episode_ = 0;
  int64_t rows_ = 0;
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int Main(int argc, char** argv) {
  const char* tmp = std::getenv("TMPDIR");
  const std::string dir = argc > 1 ? argv[1] : (tmp != nullptr ? tmp : "/tmp");
  const std::string db = dir + "/storage_bench.db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
  auto opened = ResultStore::Open(db);
  Check(opened.status(), "open");
  ResultStore& store = **opened;
  const int64_t sweep = *store.CreateSweep("bench", "");
  Rng rng(42);
  const std::string state = RandomBytes(rng, kStateBytes);
  const std::string tiny = RandomBytes(rng, 1024);
  const std::string full_replay = RandomBytes(rng, size_t{1000000} * kRowBytes);
  std::printf("storage_bench: %s (WAL, synchronous=FULL)\n", db.c_str());

  // 1. Episode rows: 30 checkpoints with 100 episodes each vs 30 without, 1 KB state, no replay.
  {
    Run with(&store, *store.FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, 0, 0, "{}"}));
    Run without(&store, *store.FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, 1, 1, "{}"}));
    std::vector<double> a, b;
    for (int i = 0; i < 30; ++i) {
      a.push_back(with.Commit(100, 0, tiny, "", 1000000));
      b.push_back(without.Commit(0, 0, tiny, "", 1000000));
    }
    const double per_row_us = (Median(a) - Median(b)) / 100 * 1e6;
    std::printf("episode rows:   checkpoint with 100 episodes + 5 curve points %.2f ms, without %.2f ms "
                "(median of 30): %.1f us per episode row, %.1f us per episode all-in\n",
                Median(a) * 1e3, Median(b) * 1e3, per_row_us, Median(a) / 100 * 1e6);
  }

  // 2. A full 1e6-transition replay chunk + 2.5 MB state, then the resume reads.
  Run big(&store, *store.FindOrCreateRun({sweep, "obstacle2d", "sac", 5, 3, 0, 0, "{}"}));
  {
    const int64_t before = FileBytes(db);
    const double dt = big.Commit(100, 1000000, state, full_replay, 1000000);
    std::printf("full replay:    1e6 rows x %d B (%.1f MB) + %.1f MB state in one checkpoint: %.2f s "
                "(%.0f MB/s, WAL write + fsync + copy into the db); db file grew %.1f MB, WAL now "
                "%.1f MB\n",
                kRowBytes, 61.0, kStateBytes / 1e6, dt, (61e6 + kStateBytes) / 1e6 / dt,
                (FileBytes(db) - before) / 1e6, FileBytes(db + "-wal") / 1e6);
    auto t0 = std::chrono::steady_clock::now();
    auto cp = store.LatestCheckpoint(3);
    Check(cp.status(), "LatestCheckpoint");
    const double t_latest = Seconds(t0);
    t0 = std::chrono::steady_clock::now();
    auto rows = store.ReadReplayRows(3, 0, 1000000);
    Check(rows.status(), "ReadReplayRows");
    std::printf("resume reads:   LatestCheckpoint (verify 2.5 MB state + replay coverage) %.1f ms; "
                "ReadReplayRows 1e6 rows (CRC-verified) %.0f ms\n",
                t_latest * 1e3, Seconds(t0) * 1e3);
  }

  // 3. The typical BT-SAC checkpoint: 300 new rows, 100 episodes, 2.5 MB state, on top of the
  //    full chunk above (so pruning and a large file are part of it).
  {
    std::vector<double> t;
    const int64_t before = FileBytes(db);
    for (int i = 0; i < 20; ++i) t.push_back(big.Commit(100, 300, state, full_replay, 1000000));
    std::printf("typical:        +300 replay rows, 100 episodes, 5 curve points, 2.5 MB state: %.1f ms "
                "median (min %.1f, max %.1f) over 20; the db file grew %.1f MB over the 20 (two states "
                "kept, freed pages reused), WAL %.1f MB\n",
                Median(t) * 1e3, *std::min_element(t.begin(), t.end()) * 1e3,
                *std::max_element(t.begin(), t.end()) * 1e3, (FileBytes(db) - before) / 1e6,
                FileBytes(db + "-wal") / 1e6);
    // The same without the 2.5 MB state, to show what the state costs.
    std::vector<double> small;
    for (int i = 0; i < 20; ++i) small.push_back(big.Commit(100, 300, tiny, full_replay, 1000000));
    std::printf("typical, 1 KB state instead: %.1f ms median\n", Median(small) * 1e3);
  }
  opened->reset();
  std::printf("final size:     %.1f MB\n", DbBytes(db) / 1e6);
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
  return 0;
}

}  // namespace btrl::storage

int main(int argc, char** argv) { return btrl::storage::Main(argc, argv); }
