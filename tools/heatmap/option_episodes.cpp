#include "tools/heatmap/option_episodes.h"

#include <algorithm>
#include <cmath>

#include "common/env/encoding.h"
#include "common/env/env.h"
#include "common/env/gridworld.h"
#include "common/inference/action_sampling.h"
#include "common/models/option_measures.h"

namespace irvic::heatmap {
namespace {

constexpr int kBatchEpisodes = 256;  // episodes stepped together: one forward per step for all

// q's input: the cells as [N, 2] (x, y), scaled as the run trained it.
torch::Tensor positions(const std::vector<env::Vec2>& cells, float scale) {
  std::vector<float> xy;
  xy.reserve(2 * cells.size());
  for (const env::Vec2 c : cells) {
    xy.push_back(static_cast<float>(c.x) * scale);
    xy.push_back(static_cast<float>(c.y) * scale);
  }
  return torch::from_blob(xy.data(), {static_cast<int64_t>(cells.size()), 2}).clone();
}

std::vector<env::Vec2> agent_cells(const std::vector<env::Env>& envs, int n) {
  std::vector<env::Vec2> cells;
  for (int b = 0; b < n; ++b) cells.push_back(envs[b].world().agent_pos());
  return cells;
}

}  // namespace

double run_option_episodes(const OptionModel& model, const MapGeometry& geometry, const env::EnvSpec& episode_spec,
                           uint64_t env_seed, int count, env::Rng& rng, OptionVisits* record) {
  models::OptionAgent agent = model.agent;
  models::OptionInference inference = model.inference;
  const auto& oc = model.options();
  const int K = model.num_options;
  const bool diayn = model.diayn;
  const int steps = geometry.spec.max_steps;
  const float scale = geometry.position_scale;
  const env::ObservationLayout layout(geometry.spec.view_size);
  env::ObservationEncoder encoder(geometry.spec.view_size);
  torch::InferenceMode inference_mode;

  std::vector<env::Env> envs;
  for (int b = 0; b < kBatchEpisodes; ++b) envs.emplace_back(episode_spec, env::mix_seed(env_seed, b));
  // DIAYN's information is a mixture over options, so each of its episodes
  // runs all K options' encoders over the same observations; IR-VIC's KL
  // needs only the sampled option's row.
  const int rows_per_episode = diayn ? K : 1;
  std::vector<float> obs;
  double empowerment_sum = 0.0;
  std::vector<double> diayn_step(steps, 0.0);
  static_assert(kEpisodesPerBlock % kBatchEpisodes == 0, "a block is whole batches");
  for (int first = 0; first < count; first += kBatchEpisodes) {
    const int B = std::min(kBatchEpisodes, count - first);
    if (record && first % kEpisodesPerBlock == 0) record->blocks.start_block();
    const int rows = B * rows_per_episode;
    std::vector<int> omega(B);
    std::vector<env::Vec2> s0(B);
    auto options_hot = torch::zeros({rows, oc.max_options()});
    for (int b = 0; b < B; ++b) {
      do {
        envs[b].reset(geometry.layout);
      } while (!geometry.is_reachable(envs[b].world().agent_pos()));
      omega[b] = static_cast<int>(rng.below(static_cast<uint32_t>(K)));
      s0[b] = envs[b].world().agent_pos();
      if (diayn) {
        options_hot.narrow(0, b * K, K).narrow(1, 0, K).copy_(torch::eye(K));
      } else {
        options_hot[b][omega[b]] = 1.0f;
      }
    }
    const auto own_option = torch::tensor(std::vector<int64_t>(omega.begin(), omega.end()));
    obs.assign(static_cast<size_t>(B) * layout.size, 0.0f);
    auto state = torch::zeros({rows, oc.hidden()});
    for (int t = 0; t < steps; ++t) {
      for (int b = 0; b < B; ++b) encoder.encode(envs[b].world(), obs.data() + static_cast<size_t>(b) * layout.size);
      auto x = torch::from_blob(obs.data(), {B, layout.size});
      if (diayn) x = x.repeat_interleave(K, 0);
      state = agent->encoder->gru()->step(agent->encoder->inputs(x, options_hot), state);
      const models::Gaussian g = agent->encoder->head(state);
      const auto eps = model.z_noise ? torch::randn_like(g.mu) : torch::zeros_like(g.mu);
      const auto z = g.mu + g.sigma * eps;
      const auto log_pi = torch::log_softmax(agent->policy->logits(agent->policy->features(x), z), -1);  // [rows, A]
      // Per episode: the sampled option's row and its information.
      torch::Tensor own_log_pi, info;
      if (diayn) {
        const auto per_option = log_pi.view({B, K, env::kNumActions});
        own_log_pi = per_option.index({torch::arange(B), own_option});
        info = models::kl_to_option_mixture(per_option).index({torch::arange(B), own_option});
      } else {
        own_log_pi = log_pi;
        info = models::kl_to_standard_normal(g);
      }
      own_log_pi = own_log_pi.contiguous();
      info = info.to(torch::kFloat64).contiguous();
      const float* lp = own_log_pi.data_ptr<float>();
      const double* inf = info.data_ptr<double>();
      for (int b = 0; b < B; ++b) {
        if (record) {
          const env::Vec2 cell = envs[b].world().agent_pos();
          record->information[omega[b]].at(cell) += inf[b];
          record->visits[omega[b]].at(cell) += 1.0;
          record->blocks.add(omega[b], cell, inf[b]);
        }
        const int a = inference::sample_categorical(lp + b * env::kNumActions, env::kNumActions, rng.uniform01());
        envs[b].step(static_cast<env::Action>(a));
      }
      if (diayn) {
        const auto lq =
            models::masked_log_softmax(inference->logits({positions(agent_cells(envs, B), scale)}), K).contiguous();
        const float* q = lq.data_ptr<float>();
        for (int b = 0; b < B; ++b) diayn_step[t] += q[b * lq.size(1) + omega[b]] + std::log(K);
      }
    }
    if (record) {
      for (int b = 0; b < B; ++b) record->final_states[omega[b]].at(envs[b].world().agent_pos()) += 1.0;
    }
    if (!diayn) {
      const auto lq = models::masked_log_softmax(
                          inference->logits({positions(s0, scale), positions(agent_cells(envs, B), scale)}), K)
                          .contiguous();
      const float* q = lq.data_ptr<float>();
      for (int b = 0; b < B; ++b) empowerment_sum += q[b * lq.size(1) + omega[b]] + std::log(K);
    }
  }
  if (!diayn) return empowerment_sum / count;
  double best = -INFINITY;
  for (double v : diayn_step) best = std::max(best, v / count);
  return best;
}

CellMap exact_information_map(const OptionModel& model, const MapGeometry& geometry) {
  models::OptionAgent agent = model.agent;
  const auto& oc = model.options();
  const int K = model.num_options;
  const env::ObservationLayout layout(geometry.spec.view_size);
  env::ObservationEncoder encoder(geometry.spec.view_size);
  torch::InferenceMode inference_mode;

  CellMap exact(geometry.width, geometry.height, NAN);
  env::GridWorld world;
  env::Layout open = geometry.layout;  // the episode variants: doors open, no goal
  if (geometry.spec.doors_open) open.grid.open_all_doors();
  if (!geometry.spec.goal && open.has_goal()) {
    open.grid.set(open.goal_pos, env::kEmptyCell);
    open.goal_pos = env::kNoPosition;
  }
  std::vector<float> cell_obs(static_cast<size_t>(layout.size));
  auto every_option = torch::zeros({K, oc.max_options()});
  every_option.narrow(1, 0, K).copy_(torch::eye(K));
  for (int y = 0; y < geometry.height; ++y) {
    for (int x = 0; x < geometry.width; ++x) {
      if (!env::can_overlap(open.grid.at({x, y})) || !geometry.is_reachable({x, y})) continue;
      double total = 0.0;
      for (int dir = 0; dir < 4; ++dir) {
        env::Layout l = open;
        l.agent_pos = {x, y};
        l.agent_dir = dir;
        world.load(l, geometry.spec.max_steps);
        encoder.encode(world, cell_obs.data());
        const auto xo = torch::from_blob(cell_obs.data(), {1, layout.size}).expand({K, layout.size});
        const auto h =
            agent->encoder->gru()->step(agent->encoder->inputs(xo, every_option), torch::zeros({K, oc.hidden()}));
        const models::Gaussian g = agent->encoder->head(h);
        if (model.diayn) {
          const auto log_pi = torch::log_softmax(agent->policy->logits(agent->policy->features(xo), g.mu), -1);
          total += models::kl_to_option_mixture(log_pi).mean().item<double>();
        } else {
          total += models::kl_to_standard_normal(g).mean().item<double>();
        }
      }
      exact.at({x, y}) = total / 4.0;
    }
  }
  return exact;
}

}  // namespace irvic::heatmap
