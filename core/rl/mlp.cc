#include "core/rl/mlp.h"

#include <cmath>

#include "core/common/logging.h"
#include "core/rl/kernels.h"

namespace btrl::rl {
namespace {

at::Tensor& EnsureBuffer(at::Tensor& t, int64_t rows, int64_t cols) {
  if (!t.defined() || t.size(0) != rows || t.size(1) != cols) t = at::empty({rows, cols}, at::kFloat);
  return t;
}


}  // namespace

void MlpTape::ViewHeadOf(const MlpTape& full, int64_t rows) {
  batch = rows;
  input = full.input.narrow(0, 0, rows);
  hidden.resize(full.hidden.size());
  for (size_t l = 0; l < full.hidden.size(); ++l) hidden[l] = full.hidden[l].narrow(0, 0, rows);
  output = full.output.narrow(0, 0, rows);
}

int64_t Mlp::NumParams(const std::vector<int64_t>& sizes) {
  int64_t total = 0;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) total += sizes[l] * sizes[l + 1] + sizes[l + 1];
  return total;
}

Mlp::Mlp(std::vector<int64_t> sizes) : sizes_(std::move(sizes)) {
  BTRL_CHECK_GE(sizes_.size(), 2u) << "an Mlp needs input and output sizes";
  params_ = at::zeros({NumParams(sizes_)}, at::kFloat);
  grads_ = at::zeros({NumParams(sizes_)}, at::kFloat);
  BindViews();
}

Mlp::Mlp(std::vector<int64_t> sizes, at::Tensor params_view, at::Tensor grads_view)
    : sizes_(std::move(sizes)), params_(std::move(params_view)), grads_(std::move(grads_view)) {
  BTRL_CHECK_GE(sizes_.size(), 2u) << "an Mlp needs input and output sizes";
  BTRL_CHECK_EQ(params_.numel(), NumParams(sizes_));
  BTRL_CHECK_EQ(grads_.numel(), NumParams(sizes_));
  BTRL_CHECK(params_.is_contiguous() && grads_.is_contiguous());
  BindViews();
}

void Mlp::BindViews() {
  int64_t off = 0;
  for (size_t l = 0; l + 1 < sizes_.size(); ++l) {
    const int64_t in = sizes_[l], out = sizes_[l + 1];
    w_.push_back(params_.narrow(0, off, in * out).view({in, out}));
    gw_.push_back(grads_.narrow(0, off, in * out).view({in, out}));
    off += in * out;
    b_.push_back(params_.narrow(0, off, out));
    gb_.push_back(grads_.narrow(0, off, out));
    off += out;
  }
}

void Mlp::InitLikeTorchLinear(Rng& rng) {
  for (int64_t l = 0; l < num_layers(); ++l) {
    const double bound = 1.0 / std::sqrt(static_cast<double>(sizes_[l]));
    for (at::Tensor* t : {&w_[l], &b_[l]}) {
      float* p = t->data_ptr<float>();
      for (int64_t i = 0; i < t->numel(); ++i) p[i] = static_cast<float>(rng.Uniform(-bound, bound));
    }
  }
}

void Mlp::Forward(const at::Tensor& x, MlpTape* tape) const {
  const int64_t batch = x.size(0);
  BTRL_CHECK_EQ(x.size(1), in_features()) << "Mlp input width";
  tape->batch = batch;
  tape->input = x;
  tape->hidden.resize(num_layers() - 1);
  tape->scratch.resize(num_layers() - 1);
  const at::Tensor* h = &x;
  for (int64_t l = 0; l < num_layers(); ++l) {
    at::Tensor& out = l + 1 < num_layers() ? tape->hidden[l] : tape->output;
    EnsureBuffer(out, batch, sizes_[l + 1]);
    at::mm_out(out, *h, w_[l]);
    kernels::AddBias(out.data_ptr<float>(), b_[l].data_ptr<float>(), batch, sizes_[l + 1],
                     /*relu=*/l + 1 < num_layers());
    h = &out;
  }
}

void Mlp::Backward(MlpTape* tape, const at::Tensor& d_out, WeightGrads weight_grads,
                   at::Tensor* d_input, int64_t input_begin, int64_t input_end) {
  const int64_t batch = tape->batch;
  BTRL_CHECK_EQ(d_out.size(0), batch);
  BTRL_CHECK_EQ(d_out.size(1), out_features());
  if (input_end < 0) input_end = in_features();
  tape->scratch.resize(num_layers() - 1);
  const at::Tensor* g = &d_out;
  for (int64_t l = num_layers() - 1; l >= 0; --l) {
    const at::Tensor& layer_in = l == 0 ? tape->input : tape->hidden[l - 1];
    if (weight_grads == WeightGrads::kWrite) {
      at::mm_out(gw_[l], layer_in.t(), *g);  // dW = X^T G
      kernels::ColumnSums(g->data_ptr<float>(), batch, sizes_[l + 1], gb_[l].data_ptr<float>());
    }
    if (l > 0) {
      at::Tensor& gi = EnsureBuffer(tape->scratch[l - 1], batch, sizes_[l]);
      at::mm_out(gi, *g, w_[l].t());  // G W^T
      kernels::ReluBackward(gi.data_ptr<float>(), tape->hidden[l - 1].data_ptr<float>(), gi.numel());
      g = &gi;
    } else if (d_input != nullptr) {
      const at::Tensor w_rows = w_[0].narrow(0, input_begin, input_end - input_begin);
      if (!d_input->defined() || d_input->size(0) != batch || d_input->size(1) != w_rows.size(0)) {
        *d_input = at::empty({batch, w_rows.size(0)}, at::kFloat);
      }
      at::mm_out(*d_input, *g, w_rows.t());
    }
  }
}

int64_t Mlp::ForwardFlops(int64_t n) const {
  int64_t f = 0;
  for (int64_t l = 0; l < num_layers(); ++l) f += 2 * n * sizes_[l] * sizes_[l + 1];
  return f;
}

int64_t Mlp::BackwardFlops(int64_t n, WeightGrads weight_grads, int64_t input_cols) const {
  int64_t f = 0;
  for (int64_t l = 0; l < num_layers(); ++l) {
    if (weight_grads == WeightGrads::kWrite) f += 2 * n * sizes_[l] * sizes_[l + 1];
    if (l > 0) f += 2 * n * sizes_[l] * sizes_[l + 1];
  }
  return f + 2 * n * input_cols * sizes_[1];
}

void Mlp::CopyParamsFrom(const Mlp& other) {
  BTRL_CHECK(sizes_ == other.sizes_) << "CopyParamsFrom between networks of different sizes";
  params_.copy_(other.params_);
}

}  // namespace btrl::rl
