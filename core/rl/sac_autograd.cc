#include "core/rl/sac_autograd.h"

#include <torch/torch.h>

#include "core/common/logging.h"

namespace btrl::rl {
namespace {

// A ReLU MLP as SB3's create_mlp builds it, holding its Linear layers for weight transfer.
struct TorchMlp {
  std::vector<torch::nn::Linear> layers;
  bool relu_last = false;  // the actor's trunk ends in a ReLU (heads follow)

  torch::Tensor Forward(torch::Tensor x) {
    for (size_t l = 0; l < layers.size(); ++l) {
      x = layers[l]->forward(x);
      if (l + 1 < layers.size() || relu_last) x = torch::relu(x);
    }
    return x;
  }
  std::vector<torch::Tensor> Parameters() const {
    std::vector<torch::Tensor> p;
    for (const auto& l : layers) {
      p.push_back(l->weight);
      p.push_back(l->bias);
    }
    return p;
  }
  void SetRequiresGrad(bool on) {
    for (auto& t : Parameters()) t.requires_grad_(on);
  }
};

TorchMlp MakeMlp(const std::vector<int64_t>& sizes, bool relu_last) {
  TorchMlp m;
  m.relu_last = relu_last;
  for (size_t l = 0; l + 1 < sizes.size(); ++l) m.layers.emplace_back(sizes[l], sizes[l + 1]);
  return m;
}

// Our layout stores W as [in, out]; nn.Linear stores [out, in].
void LoadLayer(torch::nn::Linear& lin, const at::Tensor& w_in_out, const at::Tensor& b) {
  torch::NoGradGuard g;
  lin->weight.copy_(w_in_out.t());
  lin->bias.copy_(b);
}

void LoadMlp(TorchMlp& dst, const Mlp& src, int64_t layers) {
  for (int64_t l = 0; l < layers; ++l) LoadLayer(dst.layers[l], src.weight(l), src.bias(l));
}

void AppendLayer(std::vector<at::Tensor>& out, const torch::nn::Linear& lin) {
  out.push_back(lin->weight.detach().t().contiguous().view({-1}));
  out.push_back(lin->bias.detach().view({-1}));
}

}  // namespace

struct AutogradSac::Impl {
  SacOptions opt;
  AutogradSacOptions aopt;
  float target_entropy;
  TorchMlp trunk;  // obs -> 256 -> 256 (ReLU)
  torch::nn::Linear mu{nullptr}, log_std{nullptr};
  TorchMlp q[2], qt[2];
  torch::Tensor log_alpha;
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt, alpha_opt;

  std::pair<torch::Tensor, torch::Tensor> ActionLogProb(const torch::Tensor& obs, const torch::Tensor& eps) {
    torch::Tensor latent = trunk.Forward(obs);
    torch::Tensor mean = mu->forward(latent);
    torch::Tensor ls = torch::clamp(log_std->forward(latent), opt.log_std_min, opt.log_std_max);
    torch::Tensor std = ls.exp();
    torch::Tensor u = mean + std * eps;  // rsample
    torch::Tensor a = torch::tanh(u);
    // Normal(mean, std).log_prob(u), summed, minus the tanh correction.
    torch::Tensor lp = (-((u - mean) * (u - mean)) / (2 * std * std) - ls - 0.5 * std::log(2 * M_PI)).sum(1);
    lp = lp - torch::log(1 - a * a + 1e-6).sum(1);
    return {a, lp.reshape({-1, 1})};
  }
  torch::Tensor Q(TorchMlp& net, const torch::Tensor& obs, const torch::Tensor& act) {
    return net.Forward(torch::cat({obs, act}, 1));
  }
};

AutogradSac::AutogradSac(SacLearner& init, AutogradSacOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.opt = init.options();
  m.aopt = options;
  m.target_entropy = std::isnan(m.opt.target_entropy) ? -static_cast<float>(m.opt.action_dim)
                                                      : static_cast<float>(m.opt.target_entropy);
  const int64_t O = m.opt.obs_dim, A = m.opt.action_dim;
  std::vector<int64_t> trunk_sizes{O};
  trunk_sizes.insert(trunk_sizes.end(), m.opt.hidden.begin(), m.opt.hidden.end());
  m.trunk = MakeMlp(trunk_sizes, /*relu_last=*/true);
  const int64_t h = m.opt.hidden.back();
  m.mu = torch::nn::Linear(h, A);
  m.log_std = torch::nn::Linear(h, A);
  const int64_t nl = static_cast<int64_t>(m.opt.hidden.size());
  LoadMlp(m.trunk, init.actor(), nl);
  {
    torch::NoGradGuard g;
    const at::Tensor& w = init.actor().weight(nl);  // [h, 2A]
    const at::Tensor& b = init.actor().bias(nl);
    m.mu->weight.copy_(w.narrow(1, 0, A).t());
    m.mu->bias.copy_(b.narrow(0, 0, A));
    m.log_std->weight.copy_(w.narrow(1, A, A).t());
    m.log_std->bias.copy_(b.narrow(0, A, A));
  }
  std::vector<int64_t> qsizes{O + A};
  qsizes.insert(qsizes.end(), m.opt.hidden.begin(), m.opt.hidden.end());
  qsizes.push_back(1);
  for (int k = 0; k < 2; ++k) {
    m.q[k] = MakeMlp(qsizes, false);
    m.qt[k] = MakeMlp(qsizes, false);
    LoadMlp(m.q[k], init.critic(k), nl + 1);
    LoadMlp(m.qt[k], init.critic_target(k), nl + 1);
    m.qt[k].SetRequiresGrad(false);
  }
  m.log_alpha = torch::full({1}, init.log_ent_coef()).requires_grad_(true);
  auto adam = torch::optim::AdamOptions(m.opt.learning_rate);
  std::vector<torch::Tensor> actor_params = m.trunk.Parameters();
  for (auto* lin : {&m.mu, &m.log_std}) {
    actor_params.push_back((*lin)->weight);
    actor_params.push_back((*lin)->bias);
  }
  std::vector<torch::Tensor> critic_params = m.q[0].Parameters();
  for (auto& t : m.q[1].Parameters()) critic_params.push_back(t);
  m.actor_opt = std::make_unique<torch::optim::Adam>(actor_params, adam);
  m.critic_opt = std::make_unique<torch::optim::Adam>(critic_params, adam);
  m.alpha_opt = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{m.log_alpha}, adam);
}

AutogradSac::~AutogradSac() = default;

SacUpdateStats AutogradSac::Update(const SacBatch& batch, Rng& rng) {
  Impl& m = *impl_;
  const int64_t B = batch.batch_size(), A = m.opt.action_dim;
  torch::Tensor obs = batch.obs_pair.narrow(0, 0, B);
  torch::Tensor next_obs = batch.obs_pair.narrow(0, B, B);
  torch::Tensor eps_all = torch::empty({2 * B, A});
  float* e = eps_all.data_ptr<float>();
  for (int64_t i = 0; i < 2 * B * A; ++i) e[i] = static_cast<float>(rng.Normal());
  SacUpdateStats stats;

  auto [actions_pi, log_prob] = m.ActionLogProb(obs, eps_all.narrow(0, 0, B));
  torch::Tensor ent_coef = torch::exp(m.log_alpha.detach());
  torch::Tensor ent_coef_loss = -(m.log_alpha * (log_prob + m.target_entropy).detach()).mean();
  m.alpha_opt->zero_grad();
  ent_coef_loss.backward();
  m.alpha_opt->step();
  stats.ent_coef = ent_coef.item<float>();
  stats.ent_coef_loss = ent_coef_loss.item<float>();

  torch::Tensor target;
  {
    torch::NoGradGuard g;
    auto [next_a, next_lp] = m.ActionLogProb(next_obs, eps_all.narrow(0, B, B));
    torch::Tensor nq = torch::min(m.Q(m.qt[0], next_obs, next_a), m.Q(m.qt[1], next_obs, next_a));
    nq = nq - ent_coef * next_lp;
    target = batch.reward.view({-1, 1}) * m.opt.reward_scale +
             (1 - batch.terminal.view({-1, 1})) * m.opt.gamma * nq;
  }
  torch::Tensor critic_loss = 0.5 * (torch::mse_loss(m.Q(m.q[0], obs, batch.action), target) +
                                     torch::mse_loss(m.Q(m.q[1], obs, batch.action), target));
  m.critic_opt->zero_grad();
  critic_loss.backward();
  m.critic_opt->step();
  stats.critic_loss = critic_loss.item<float>();

  if (m.aopt.freeze_critics_for_actor) {
    for (auto& n : m.q) n.SetRequiresGrad(false);
  }
  torch::Tensor qpi = torch::cat({m.Q(m.q[0], obs, actions_pi), m.Q(m.q[1], obs, actions_pi)}, 1);
  torch::Tensor min_q = std::get<0>(torch::min(qpi, 1, /*keepdim=*/true));
  torch::Tensor actor_loss = (ent_coef * log_prob - min_q).mean();
  m.actor_opt->zero_grad();
  actor_loss.backward();
  m.actor_opt->step();
  if (m.aopt.freeze_critics_for_actor) {
    for (auto& n : m.q) n.SetRequiresGrad(true);
  }
  stats.actor_loss = actor_loss.item<float>();
  stats.mean_q = min_q.mean().item<float>();

  {
    torch::NoGradGuard g;
    for (int k = 0; k < 2; ++k) {
      auto src = m.q[k].Parameters();
      auto dst = m.qt[k].Parameters();
      for (size_t i = 0; i < src.size(); ++i) {
        dst[i].mul_(1 - m.opt.tau).add_(src[i], m.opt.tau);
      }
    }
  }
  return stats;
}

at::Tensor AutogradSac::ActorParams() const {
  const Impl& m = *impl_;
  std::vector<at::Tensor> parts;
  for (const auto& l : m.trunk.layers) AppendLayer(parts, l);
  parts.push_back(torch::cat({m.mu->weight.detach().t(), m.log_std->weight.detach().t()}, 1).contiguous().view({-1}));
  parts.push_back(torch::cat({m.mu->bias.detach(), m.log_std->bias.detach()}, 0));
  return torch::cat(parts);
}

at::Tensor AutogradSac::CriticParams() const {
  std::vector<at::Tensor> parts;
  for (const auto& n : impl_->q)
    for (const auto& l : n.layers) AppendLayer(parts, l);
  return torch::cat(parts);
}

at::Tensor AutogradSac::TargetParams() const {
  std::vector<at::Tensor> parts;
  for (const auto& n : impl_->qt)
    for (const auto& l : n.layers) AppendLayer(parts, l);
  return torch::cat(parts);
}

float AutogradSac::log_ent_coef() const { return impl_->log_alpha.item<float>(); }

}  // namespace btrl::rl
