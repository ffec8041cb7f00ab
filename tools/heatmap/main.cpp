// irvic-heatmap --run-dir DIR [--episodes N] [--seed S] [--out FILE.json]: necessary
// option information per cell of an option-discovery run
// (shared/design/algorithm.md section 3), written as JSON for
// tools/plot_heatmap.py:
//   value   on-policy, uniformly random spawns and options: per cell the
//           total information over visits / visits, per option, averaged over
//           options, normalized to [0, 1]. IR-VIC: KL(p(z | omega, x_1..t) ||
//           N(0, I)); DIAYN: KL(pi(. | x, omega) || mean over omega of pi)
//   exact   the same from every free cell, direction and option, the encoder
//           on the single observation from a zero state (no sampling)
//   final   per option, how often each cell is the final state
// It prints the empowerment (with the spawns the run trained with) and, for
// FourRooms, the ratio of the mean value over the doorway cells to the mean
// over all visited cells, and a rank-based statistic that does not rest on
// the map's minimum cell: the doorway percentile, the mean over doorway cells
// of the fraction of valued cells below them (ties count half): 0.5 where
// doorways are typical cells, 1 where they are the map's brightest.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/config/run_config.h"
#include "common/env/encoding.h"
#include "common/env/env.h"
#include "common/methods/a2c.h"
#include "common/methods/option_schedules.h"
#include "common/models/flat_parameters.h"
#include "common/models/option_nets.h"
#include "common/models/threads.h"
#include "learner/checkpoints.h"

using namespace irvic;
namespace fs = std::filesystem;

namespace {

struct Grid2 {
  int w, h;
  std::vector<double> v;
  Grid2(int width, int height) : w(width), h(height), v(static_cast<size_t>(width) * height, 0.0) {}
  double& at(env::Vec2 p) { return v[static_cast<size_t>(p.y) * w + p.x]; }
  nlohmann::json rows() const {
    nlohmann::json j = nlohmann::json::array();
    for (int y = 0; y < h; ++y) {
      nlohmann::json row = nlohmann::json::array();
      for (int x = 0; x < w; ++x) {
        const double x_v = v[static_cast<size_t>(y) * w + x];
        row.push_back(std::isfinite(x_v) ? nlohmann::json(x_v) : nlohmann::json());
      }
      j.push_back(row);
    }
    return j;
  }
};

// Mean over options of (sum / visits) per cell; NaN where never visited.
Grid2 per_option_mean(const std::vector<Grid2>& sums, const std::vector<Grid2>& visits) {
  Grid2 out(sums[0].w, sums[0].h);
  for (size_t c = 0; c < out.v.size(); ++c) {
    double total = 0.0;
    int options = 0;
    for (size_t k = 0; k < sums.size(); ++k) {
      if (visits[k].v[c] > 0) {
        total += sums[k].v[c] / visits[k].v[c];
        ++options;
      }
    }
    out.v[c] = options > 0 ? total / options : NAN;
  }
  return out;
}

std::string fmt_g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

void normalize(Grid2& g) {
  double lo = INFINITY, hi = -INFINITY;
  for (double x : g.v) {
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  for (double& x : g.v) {
    if (std::isfinite(x)) x = hi > lo ? (x - lo) / (hi - lo) : 0.0;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Heatmaps of necessary option information of an irvic option-discovery run"};
  std::string run_dir, out_path, checkpoint_dir;
  // The doorway ratio divides by (mean - min) of the normalized map, so a noisy
  // minimum cell pulls it down: 2048 episodes gave 1.41-2.25 for one artifact,
  // 262144 gave 1.94-2.03 (results/README.md).
  int episodes = 262144;
  int empowerment_episodes = 16384;
  uint64_t seed = 12345;
  app.add_option("--run-dir", run_dir, "the pretraining run")->required();
  app.add_option("--checkpoint-dir", checkpoint_dir, "where to load parameters (default: <run-dir>/artifact)");
  app.add_option("--episodes", episodes, "on-policy option episodes for the map")->check(CLI::PositiveNumber);
  app.add_option("--empowerment-episodes", empowerment_episodes, "on-policy option episodes for the empowerment")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "spawns, options and actions");
  app.add_option("--out", out_path, "output JSON (default: <run-dir>/heatmap.json)");
  CLI11_PARSE(app, argc, argv);
  models::use_single_thread();
  torch::manual_seed(seed);  // the z noise: a map is a function of --seed
  if (checkpoint_dir.empty()) checkpoint_dir = run_dir + "/artifact";
  if (out_path.empty()) out_path = run_dir + "/heatmap.json";

  try {
    const auto cfg = config::load_run_config(run_dir + "/config.pbtxt");
    if (!cfg.method().has_options()) throw std::runtime_error(run_dir + " is not an option-discovery run");
    const auto& oc = cfg.method().options();
    std::string loaded;
    auto ckpt = learner::load_latest_checkpoint(checkpoint_dir, &loaded);
    if (!ckpt) throw std::runtime_error("no checkpoint in " + checkpoint_dir);
    const bool diayn = oc.objective() == proto::OptionConfig::DIAYN;

    env::EnvSpec spec = config::env_spec(cfg);
    spec.spawn = env::Spawn::Anywhere;  // uniformly random spawns
    const env::ObservationLayout layout(spec.view_size);
    env::ObservationEncoder encoder(spec.view_size);
    models::OptionAgent agent(layout, oc.hidden(), oc.z_dim(), oc.max_options());
    models::FlatParameters params(*agent);
    params.load(ckpt->parameters.data(), static_cast<int64_t>(ckpt->parameters.size()));
    models::OptionInference inference(diayn ? 1 : 2, 128, oc.max_options());
    models::FlatParameters inference_params(*inference);
    const auto& q = rollout::find_array(ckpt->method_state, "inference.parameters").values;
    inference_params.load(q.data(), static_cast<int64_t>(q.size()));
    methods::OptionCurriculum curriculum(oc);
    curriculum.restore(rollout::find_array(ckpt->method_state, "curriculum").values);
    methods::BetaSchedule beta(oc);
    beta.restore(rollout::find_array(ckpt->method_state, "beta_schedule").values);
    const int K = curriculum.num_options();
    const bool noise = beta.noise_on();

    env::LayoutPool pool(config::env_spec(cfg), config::layout_choice(cfg), 4);
    env::Rng rng(seed);
    const env::Layout& base = pool.layout(pool.next_seed(rng));
    const int W = base.grid.width(), H = base.grid.height();
    const float scale = oc.scale_inference_positions() ? 1.0f / static_cast<float>(W) : 1.0f;
    const int steps = spec.max_steps;

    // Cells the agent can reach from the layout's start (doors count as
    // passable): MultiRoom's grid has free cells outside its rooms that no
    // episode can visit, so spawns and the exact map keep to these.
    std::vector<uint8_t> reachable(static_cast<size_t>(W) * H, 0);
    {
      std::vector<env::Vec2> frontier{base.agent_pos};
      reachable[static_cast<size_t>(base.agent_pos.y) * W + base.agent_pos.x] = 1;
      while (!frontier.empty()) {
        const env::Vec2 p = frontier.back();
        frontier.pop_back();
        for (const env::Vec2 d : {env::Vec2{1, 0}, env::Vec2{-1, 0}, env::Vec2{0, 1}, env::Vec2{0, -1}}) {
          const env::Vec2 q{p.x + d.x, p.y + d.y};
          if (!base.grid.contains(q) || reachable[static_cast<size_t>(q.y) * W + q.x]) continue;
          const env::Cell c = base.grid.at(q);
          if (!env::can_overlap(c) && c.type != env::ObjectType::Door) continue;
          reachable[static_cast<size_t>(q.y) * W + q.x] = 1;
          frontier.push_back(q);
        }
      }
    }
    auto is_reachable = [&](env::Vec2 p) { return reachable[static_cast<size_t>(p.y) * W + p.x] != 0; };

    std::vector<Grid2> sums(K, Grid2(W, H)), visits(K, Grid2(W, H)), finals(K, Grid2(W, H));
    torch::InferenceMode inference_mode;
    std::vector<float> obs;
    // DIAYN's information is a mixture over options, so each of its episodes
    // runs all K options' encoders over the same observations; IR-VIC's KL
    // needs only the sampled option's row.
    const int rows_per_episode = diayn ? K : 1;
    const int kBatchEpisodes = 256;  // episodes stepped together: one forward per step for all
    // q's input: the cells as [N, 2] (x, y), scaled as the run trained it.
    auto positions = [&](const std::vector<env::Vec2>& cells) {
      std::vector<float> xy;
      xy.reserve(2 * cells.size());
      for (const env::Vec2 c : cells) {
        xy.push_back(static_cast<float>(c.x) * scale);
        xy.push_back(static_cast<float>(c.y) * scale);
      }
      return torch::from_blob(xy.data(), {static_cast<int64_t>(cells.size()), 2}).clone();
    };
    auto agent_cells = [](const std::vector<env::Env>& envs, int n) {
      std::vector<env::Vec2> cells;
      for (int b = 0; b < n; ++b) cells.push_back(envs[b].world().agent_pos());
      return cells;
    };

    // One pass of on-policy option episodes, kBatchEpisodes at a time, each
    // episode with its own env; returns the empowerment (nats). With `record`,
    // the information per cell and the final states are summed.
    auto run_episodes = [&](const env::EnvSpec& episode_spec, uint64_t env_seed, int count, bool record) {
      std::vector<env::Env> envs;
      for (int b = 0; b < kBatchEpisodes; ++b) envs.emplace_back(episode_spec, env::mix_seed(env_seed, b));
      double empowerment_sum = 0.0;
      std::vector<double> diayn_step(steps, 0.0);
      for (int first = 0; first < count; first += kBatchEpisodes) {
        const int B = std::min(kBatchEpisodes, count - first);
        const int rows = B * rows_per_episode;
        std::vector<int> omega(B);
        std::vector<env::Vec2> s0(B);
        auto options_hot = torch::zeros({rows, oc.max_options()});
        for (int b = 0; b < B; ++b) {
          do {
            envs[b].reset(base);
          } while (!is_reachable(envs[b].world().agent_pos()));
          omega[b] = static_cast<int>(rng.below(static_cast<uint32_t>(K)));
          s0[b] = envs[b].world().agent_pos();
          if (diayn) {
            options_hot.narrow(0, b * K, K).narrow(1, 0, K).copy_(torch::eye(K));
          } else {
            options_hot[b][omega[b]] = 1.0f;
          }
        }
        obs.assign(static_cast<size_t>(B) * layout.size, 0.0f);
        auto state = torch::zeros({rows, oc.hidden()});
        for (int t = 0; t < steps; ++t) {
          for (int b = 0; b < B; ++b) encoder.encode(envs[b].world(), obs.data() + static_cast<size_t>(b) * layout.size);
          auto x = torch::from_blob(obs.data(), {B, layout.size});
          if (diayn) x = x.repeat_interleave(K, 0);
          state = agent->encoder->gru()->step(agent->encoder->inputs(x, options_hot), state);
          const models::Gaussian g = agent->encoder->head(state);
          const auto eps = noise ? torch::randn_like(g.mu) : torch::zeros_like(g.mu);
          const auto z = g.mu + g.sigma * eps;
          const auto log_pi = torch::log_softmax(agent->policy->logits(agent->policy->features(x), z), -1);  // [rows, A]
          // Per episode: the sampled option's row and its information.
          torch::Tensor own_log_pi, info;
          if (diayn) {
            const auto per_option = log_pi.view({B, K, env::kNumActions});
            const auto mixture = per_option.exp().mean(1).log();  // [B, A]
            const auto index = torch::tensor(std::vector<int64_t>(omega.begin(), omega.end()));
            own_log_pi = per_option.index({torch::arange(B), index});
            info = (own_log_pi.exp() * (own_log_pi - mixture)).sum(-1);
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
              sums[omega[b]].at(cell) += inf[b];
              visits[omega[b]].at(cell) += 1.0;
            }
            const int a = methods::sample_categorical(lp + b * env::kNumActions, env::kNumActions, rng.uniform01());
            envs[b].step(static_cast<env::Action>(a));
          }
          if (diayn) {
            const auto lq = models::masked_log_softmax(inference->logits({positions(agent_cells(envs, B))}), K).contiguous();
            const float* q = lq.data_ptr<float>();
            for (int b = 0; b < B; ++b) diayn_step[t] += q[b * lq.size(1) + omega[b]] + std::log(K);
          }
        }
        if (record) {
          for (int b = 0; b < B; ++b) finals[omega[b]].at(envs[b].world().agent_pos()) += 1.0;
        }
        if (!diayn) {
          const auto lq =
              models::masked_log_softmax(inference->logits({positions(s0), positions(agent_cells(envs, B))}), K)
                  .contiguous();
          const float* q = lq.data_ptr<float>();
          for (int b = 0; b < B; ++b) empowerment_sum += q[b * lq.size(1) + omega[b]] + std::log(K);
        }
      }
      if (!diayn) return empowerment_sum / count;
      double best = -INFINITY;
      for (double v : diayn_step) best = std::max(best, v / count);
      return best;
    };

    run_episodes(spec, seed + 1, episodes, true);
    // The empowerment is measured where the options were trained to start.
    const double empowerment = run_episodes(config::env_spec(cfg), seed + 2, empowerment_episodes, false);

    Grid2 value = per_option_mean(sums, visits);
    normalize(value);

    // Every free cell, direction and option, from a zero state.
    Grid2 exact(W, H);
    for (double& x : exact.v) x = NAN;
    env::GridWorld world;
    env::Layout open = base;  // the episode variants: doors open, no goal
    if (spec.doors_open) open.grid.open_all_doors();
    if (!spec.goal && open.has_goal()) {
      open.grid.set(open.goal_pos, env::kEmptyCell);
      open.goal_pos = env::kNoPosition;
    }
    std::vector<float> cell_obs(static_cast<size_t>(layout.size));
    auto every_option = torch::zeros({K, oc.max_options()});
    every_option.narrow(1, 0, K).copy_(torch::eye(K));
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        if (!env::can_overlap(open.grid.at({x, y})) || !is_reachable({x, y})) continue;
        double total = 0.0;
        for (int dir = 0; dir < 4; ++dir) {
          env::Layout l = open;
          l.agent_pos = {x, y};
          l.agent_dir = dir;
          world.load(l, steps);
          encoder.encode(world, cell_obs.data());
          const auto xo = torch::from_blob(cell_obs.data(), {1, layout.size}).expand({K, layout.size});
          const auto h =
              agent->encoder->gru()->step(agent->encoder->inputs(xo, every_option), torch::zeros({K, oc.hidden()}));
          const models::Gaussian g = agent->encoder->head(h);
          if (diayn) {
            const auto log_pi = torch::log_softmax(agent->policy->logits(agent->policy->features(xo), g.mu), -1);
            const auto mixture = log_pi.exp().mean(0, true).log();
            total += (log_pi.exp() * (log_pi - mixture)).sum(-1).mean().item<double>();
          } else {
            total += models::kl_to_standard_normal(g).mean().item<double>();
          }
        }
        exact.at({x, y}) = total / 4.0;
      }
    }
    normalize(exact);

    // Doorways of FourRooms: the gaps in the internal walls. Mean value over
    // the doorway cells / mean over all cells with a value.
    auto doorway_ratio = [&](const Grid2& g) {
      if (spec.family != env::Family::FourRooms) return static_cast<double>(NAN);
      const int m = W / 2;
      double door_sum = 0.0, all_sum = 0.0;
      int doors = 0, cells = 0;
      for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
          const double v = g.v[static_cast<size_t>(y) * W + x];
          if (!std::isfinite(v)) continue;
          all_sum += v;
          ++cells;
          if (x == m || y == m) {
            door_sum += v;
            ++doors;
          }
        }
      }
      return doors > 0 && all_sum > 0 ? (door_sum / doors) / (all_sum / cells) : static_cast<double>(NAN);
    };
    const double ratio = doorway_ratio(value);
    const double ratio_exact = doorway_ratio(exact);
    auto doorway_percentile = [&](const Grid2& g) {
      if (spec.family != env::Family::FourRooms) return static_cast<double>(NAN);
      const int m = W / 2;
      std::vector<double> values, doors;
      for (int y = 0; y < H; ++y) {
        for (int x = 0; x < W; ++x) {
          const double v = g.v[static_cast<size_t>(y) * W + x];
          if (!std::isfinite(v)) continue;
          values.push_back(v);
          if (x == m || y == m) doors.push_back(v);
        }
      }
      if (doors.empty()) return static_cast<double>(NAN);
      std::sort(values.begin(), values.end());
      double sum = 0.0;
      for (const double d : doors) {
        const auto below = std::lower_bound(values.begin(), values.end(), d) - values.begin();
        const auto not_above = std::upper_bound(values.begin(), values.end(), d) - values.begin();
        sum += (static_cast<double>(below) + 0.5 * static_cast<double>(not_above - below - 1)) /
               static_cast<double>(values.size() - 1 > 0 ? values.size() - 1 : 1);
      }
      return sum / static_cast<double>(doors.size());
    };
    const double percentile = doorway_percentile(value);
    const double percentile_exact = doorway_percentile(exact);

    nlohmann::json out;
    out["run"] = cfg.name();
    out["env"] = spec.name();
    out["objective"] = diayn ? "DIAYN" : (oc.beta() > 0 ? "IR-VIC" : "VIC");
    out["beta"] = oc.beta();
    out["checkpoint"] = loaded;
    out["K"] = K;
    out["episodes"] = episodes;
    out["empowerment_episodes"] = empowerment_episodes;
    out["empowerment"] = empowerment;
    out["doorway_ratio"] = std::isfinite(ratio) ? nlohmann::json(ratio) : nlohmann::json();
    out["doorway_ratio_exact"] = std::isfinite(ratio_exact) ? nlohmann::json(ratio_exact) : nlohmann::json();
    out["doorway_percentile"] = std::isfinite(percentile) ? nlohmann::json(percentile) : nlohmann::json();
    out["doorway_percentile_exact"] =
        std::isfinite(percentile_exact) ? nlohmann::json(percentile_exact) : nlohmann::json();
    std::vector<std::string> ascii;
    for (int y = 0; y < H; ++y) {
      std::string row;
      for (int x = 0; x < W; ++x) {
        const env::Cell c = base.grid.at({x, y});
        row += c.type == env::ObjectType::Wall ? '#' : c.type == env::ObjectType::Door ? 'D' : '.';
      }
      ascii.push_back(row);
    }
    out["layout"] = ascii;
    out["value"] = value.rows();
    out["exact"] = exact.rows();
    nlohmann::json fin = nlohmann::json::array();
    for (int k = 0; k < K; ++k) fin.push_back(finals[k].rows());
    out["final_states"] = fin;
    std::ofstream(out_path) << out.dump() << "\n";
    const std::string method = diayn ? "DIAYN" : out["objective"].get<std::string>() + " (beta " + fmt_g(oc.beta()) + ")";
    std::printf("%s: %s, K %d, empowerment %.3f nats over %d episodes, map over %d episodes", cfg.name().c_str(),
                method.c_str(), K, empowerment, empowerment_episodes, episodes);
    if (std::isfinite(ratio)) {
      std::printf(", doorway ratio %.2f (exact map %.2f), doorway percentile %.2f (exact map %.2f)", ratio,
                  ratio_exact, percentile, percentile_exact);
    }
    std::printf("\nwrote %s\n", out_path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "irvic-heatmap: %s\n", e.what());
    return 1;
  }
  return 0;
}
