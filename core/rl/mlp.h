// Mlp: a fully connected ReLU network whose weights live in one flat float32 LibTorch tensor, with
// an explicit forward pass (activations kept in a caller-owned MlpTape) and an explicit backward
// pass. SAC's update needs only a handful of gradient paths (critic weights; the action input of a
// frozen critic; actor weights), and computing exactly those with BLAS calls on preallocated buffers
// removes autograd's graph building, the gradients nobody reads and most allocations.
//
// Layout of the flat parameter vector (persisted in checkpoints; see checkpoint.proto): for each
// layer l in order, W_l as [in_l, out_l] row-major, then b_l [out_l]. Forward is y = x W + b.
//
// Thread safety: Forward/Backward on distinct tapes may run concurrently only if nothing writes the
// parameters meanwhile; the learner owns its networks and uses one thread.
#pragma once

#include <ATen/ATen.h>

#include <cstdint>
#include <vector>

#include "core/common/random.h"

namespace btrl::rl {

// The activations of one forward pass, sized for a batch; reused across calls of the same size.
struct MlpTape {
  // Makes this tape view the first `rows` rows of `full` (part of a batched forward pass), keeping
  // this tape's own backward buffers so repeated calls do not allocate.
  void ViewHeadOf(const MlpTape& full, int64_t rows);

  int64_t batch = 0;
  at::Tensor input;                 // [B, in] (a reference to the caller's tensor, not a copy)
  std::vector<at::Tensor> hidden;   // post-ReLU activations of each hidden layer, [B, h_l]
  at::Tensor output;                // [B, out]
  std::vector<at::Tensor> scratch;  // backward buffers (gradients w.r.t. each hidden layer)
};

class Mlp {
 public:
  // sizes = {in, h_1, ..., h_k, out}; at least one layer.
  explicit Mlp(std::vector<int64_t> sizes);
  // Same, over caller-provided flat views of NumParams(sizes) floats (e.g. two critics in one
  // buffer so one optimiser step and one Polyak update cover both).
  Mlp(std::vector<int64_t> sizes, at::Tensor params_view, at::Tensor grads_view);
  static int64_t NumParams(const std::vector<int64_t>& sizes);

  const std::vector<int64_t>& sizes() const { return sizes_; }
  int64_t in_features() const { return sizes_.front(); }
  int64_t out_features() const { return sizes_.back(); }
  int64_t num_layers() const { return static_cast<int64_t>(sizes_.size()) - 1; }
  int64_t num_params() const { return params_.numel(); }

  // PyTorch's nn.Linear default: W and b ~ U(-1/sqrt(in), 1/sqrt(in)), drawn from rng in layout order.
  void InitLikeTorchLinear(Rng& rng);

  at::Tensor& params() { return params_; }
  const at::Tensor& params() const { return params_; }
  at::Tensor& grads() { return grads_; }
  // Views into params()/grads() for layer l.
  const at::Tensor& weight(int64_t l) const { return w_[l]; }
  const at::Tensor& bias(int64_t l) const { return b_[l]; }

  // Runs x [B, in] through the network; tape->output holds [B, out]. x must stay alive until the
  // matching Backward.
  void Forward(const at::Tensor& x, MlpTape* tape) const;

  // What Backward does with the weight gradients.
  enum class WeightGrads {
    kSkip,   // frozen weights: only the input gradient is wanted
    kWrite,  // grads() := dL/dW (no zeroing needed beforehand)
  };

  // Back-propagates d_out [B, out] through the pass recorded in tape.
  //  - d_input: if non-null, receives dL/dx restricted to input columns [input_begin, input_end)
  //    ([B, input_end - input_begin]); pass nullptr when nobody needs it (saves one GEMM).
  void Backward(MlpTape* tape, const at::Tensor& d_out, WeightGrads weight_grads,
                at::Tensor* d_input, int64_t input_begin = 0, int64_t input_end = -1);

  // Floating-point operations of the matrix products of Forward / Backward for a batch of n rows
  // (2 per multiply-add; element-wise work not counted).
  int64_t ForwardFlops(int64_t n) const;
  int64_t BackwardFlops(int64_t n, WeightGrads weight_grads, int64_t input_cols) const;

  // Copies another network's parameters (same sizes).
  void CopyParamsFrom(const Mlp& other);

 private:
  void BindViews();

  std::vector<int64_t> sizes_;
  at::Tensor params_, grads_;
  std::vector<at::Tensor> w_, b_, gw_, gb_;
};

}  // namespace btrl::rl
