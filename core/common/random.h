// Rng: a seeded, checkpointable random stream (xoshiro256**), and deterministic derivation of child
// streams from (seed, labels...). Every random draw in btrl comes from an Rng whose derivation path
// is recorded, so a run can be replayed exactly; distributions are implemented here (not with
// <random>'s distributions, whose outputs differ between standard libraries).
//
// Thread safety: an Rng is a value; use one per thread / per episode.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace btrl {

// One label of a derivation path: an integer (seed index, episode, worker) or a name ("sac").
class RngLabel {
 public:
  RngLabel(uint64_t v) : hash_(Mix(v ^ 0x9e3779b97f4a7c15ULL)) {}  // NOLINT: implicit by design
  RngLabel(int v) : RngLabel(static_cast<uint64_t>(static_cast<int64_t>(v))) {}  // NOLINT
  RngLabel(int64_t v) : RngLabel(static_cast<uint64_t>(v)) {}  // NOLINT
  RngLabel(std::string_view s);  // NOLINT
  RngLabel(const char* s) : RngLabel(std::string_view(s)) {}  // NOLINT
  uint64_t hash() const { return hash_; }
  // SplitMix64 next(): adds the golden gamma 0x9e3779b97f4a7c15 to z, then finalises.
  static uint64_t Mix(uint64_t z);

 private:
  uint64_t hash_;
};

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  // A stream from a 64-bit seed: the four state words are the first four outputs of SplitMix64
  // seeded with `seed` (the seeding xoshiro256**'s authors recommend).
  explicit Rng(uint64_t seed = 0);

  // A child stream: depends only on this stream's *seed identity* (not on how many numbers were
  // drawn from it) and on the labels, so Derive(...) is stable however the parent is used.
  Rng Derive(std::initializer_list<RngLabel> labels) const;

  // The 64-bit identity this stream was created from (the seed, or the derived seed of a child).
  uint64_t seed() const { return seed_; }

  uint64_t NextU64();
  // Uniform on [0, 1) with 53 random bits.
  double Uniform01();
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Uniform integer on [0, n), n > 0, without modulo bias.
  uint64_t UniformInt(uint64_t n);
  // Standard normal (Box–Muller; one normal per call, no cached spare so state stays 4 words).
  double Normal();

  // Checkpointing: the full generator state. Restore(Save()) continues the same sequence.
  State Save() const { return s_; }
  void Restore(uint64_t seed, const State& state) { seed_ = seed; s_ = state; }

 private:
  uint64_t seed_;
  State s_;
};

}  // namespace btrl
