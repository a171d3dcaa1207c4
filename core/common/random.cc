#include "core/common/random.h"

#include <cmath>

namespace btrl {
namespace {

inline uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

uint64_t RngLabel::Mix(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

RngLabel::RngLabel(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, then mixed so short names spread well
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  hash_ = Mix(h ^ 0x5bd1e9955bd1e995ULL);
}

Rng::Rng(uint64_t seed) : seed_(seed) {
  // SplitMix64 as its authors define it: the k-th word is the finaliser applied to
  // seed + k * golden_gamma (Mix adds one gamma before finalising).
  uint64_t state = seed;
  for (auto& w : s_) {
    w = RngLabel::Mix(state);
    state += 0x9e3779b97f4a7c15ULL;
  }
  // xoshiro's all-zero state is a fixed point; SplitMix64 cannot produce four zeros, but be explicit.
  if ((s_[0] | s_[1] | s_[2] | s_[3]) == 0) s_[0] = 1;
}

Rng Rng::Derive(std::initializer_list<RngLabel> labels) const {
  uint64_t h = RngLabel::Mix(seed_ ^ 0xd6e8feb86659fd93ULL);
  for (const RngLabel& l : labels) h = RngLabel::Mix(h ^ l.hash()) + 0x632be59bd9b4e019ULL;
  return Rng(h);
}

uint64_t Rng::NextU64() {
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double Rng::Uniform01() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

uint64_t Rng::UniformInt(uint64_t n) {
  // Lemire's multiply-shift with rejection of the biased low range.
  uint64_t x = NextU64();
  __uint128_t m = static_cast<__uint128_t>(x) * n;
  uint64_t low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      x = NextU64();
      m = static_cast<__uint128_t>(x) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

double Rng::Normal() {
  // 1 - U keeps the argument of log in (0, 1].
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

}  // namespace btrl
