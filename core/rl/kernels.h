// Fused element-wise kernels of the SAC update (bias + ReLU, ReLU backward, column sums, Adam,
// Polyak). Each is one pass over memory; the equivalent chains of ATen ops each re-read their inputs
// and, in Debian's LibTorch build, were a third of the update's time.
//
// Built for several instruction sets (target_clones) with floating-point contraction off, so every
// clone rounds identically: results do not depend on which CPU runs them.
// Thread safety: pure functions over caller-owned buffers.
#pragma once

#include <cstdint>

namespace btrl::rl::kernels {

// out[r, c] += b[c] for a row-major [rows, cols] matrix, then max(., 0) when relu.
void AddBias(float* out, const float* b, int64_t rows, int64_t cols, bool relu);

// g[i] = h[i] > 0 ? g[i] : 0 (ReLU derivative through its output h).
void ReluBackward(float* g, const float* h, int64_t n);

// out[c] = sum_r g[r, c].
void ColumnSums(const float* g, int64_t rows, int64_t cols, float* out);

// PyTorch's Adam for n elements: m = b1 m + (1 - b1) g; v = b2 v + (1 - b2) g^2;
// p -= step_size * m / (sqrt(v) / bc2_sqrt + eps), with step_size = lr / (1 - b1^t),
// bc2_sqrt = sqrt(1 - b2^t).
void AdamStep(float* p, const float* g, float* m, float* v, int64_t n, float b1, float b2,
              float step_size, float bc2_sqrt, float eps);

// t = t * (1 - tau) + s * tau.
void Polyak(float* t, const float* s, int64_t n, float tau);

}  // namespace btrl::rl::kernels
