#include "common/methods/options/option_discovery.h"

#include <cmath>
#include <cstring>
#include <future>
#include <nlohmann/json.hpp>
#include <numeric>

#include "common/config/run_config.h"
#include "common/methods/a2c.h"
#include "common/models/option_measures.h"

namespace irvic::methods {
namespace {

namespace of = option_field;

}  // namespace

OptionLearner::OptionLearner(const proto::RunConfig& config)
    : config_(config.method().options()),
      a2c_(config.a2c()),
      layout_(observation_layout(config)),
      diayn_(config_.objective() == proto::OptionConfig::DIAYN),
      position_scale_(config_.scale_inference_positions()
                          ? 1.0f / static_cast<float>(env::make_generator(config::env_spec(config))->width())
                          : 1.0f),
      seeded_(seed_torch(config.seed())),
      agent_(layout_, config_.hidden(), config_.z_dim(), config_.max_options(), config_.policy_init_scale(),
             gru_init(config)),
      params_(*agent_),
      optimizer_(params_, a2c_.lr(), a2c_.rmsprop_alpha(), a2c_.rmsprop_eps()),
      inference_(diayn_ ? 1 : 2, 128, config_.max_options()),
      inference_params_(*inference_),
      inference_optimizer_(inference_params_, config_.inference_lr(), config_.inference_eps()),
      curriculum_(config_),
      beta_(config_),
      confusion_(config_.max_options()),
      merged_rule_(config_.max_options(), config_.merged_option_threshold(), config_.merged_option_reports(),
                   config_.merged_option_cooldown_reports(), config_.merged_option_diagonal_threshold()),
      decoded_right_(static_cast<size_t>(config_.max_options())) {
  // Built last, so that the other networks' initialization is the same with the bonus as without.
  if (config_.disagreement_bonus() > 0) {
    ensemble_ = std::make_unique<DecoderEnsemble>(config_.disagreement_members(), 128, config_.max_options(),
                                                  config_.inference_lr(), config_.inference_eps());
  }
}

std::string OptionLearner::model_signature() const { return "options:" + params_.signature(); }

std::vector<NamedArray> OptionLearner::actor_state() const {
  return {{kStateNumOptions, {1}, {static_cast<float>(curriculum_.num_options())}},
          {kStateNoise, {1}, {beta_.noise_on() ? 1.0f : 0.0f}}};
}

void OptionLearner::record_decoding(const torch::Tensor& options, const torch::Tensor& decoded) {
  const auto o = options.contiguous();
  const auto d = decoded.contiguous();
  const auto* op = o.data_ptr<int64_t>();
  const auto* dp = d.data_ptr<int64_t>();
  for (int64_t i = 0; i < o.numel(); ++i) {
    auto& window = decoded_right_[static_cast<size_t>(op[i])];
    window.push_back(op[i] == dp[i]);
    while (static_cast<int>(window.size()) > config_.accuracy_window_episodes()) window.pop_front();
  }
}

int OptionLearner::options_reached() const {
  int n = 0;
  for (int k = 0; k < curriculum_.num_options(); ++k) {
    const auto& w = decoded_right_[static_cast<size_t>(k)];
    if (w.empty()) continue;
    const double acc = std::accumulate(w.begin(), w.end(), 0.0) / w.size();
    n += acc > config_.reliable_accuracy();
  }
  return n;
}

DecoderGradients OptionLearner::train_decoders(const torch::Tensor& start, const torch::Tensor& after,
                                               const torch::Tensor& options, int k_sampled,
                                               std::promise<DecoderOutputs>& outputs) {
  const int64_t T = after.size(0);
  const int64_t B = after.size(1);
  const int max_k = config_.max_options();
  bool published = false;
  try {
    // Option inference on positions: q(omega | s0, sf), or DIAYN's q(omega | s_t+1).
    torch::Tensor log_q_all, log_q_taken;
    DecoderOutputs out;
    if (diayn_) {
      log_q_all = models::masked_log_softmax(inference_->logits({after.reshape({T * B, 2})}), k_sampled)
                      .view({T, B, max_k});
      log_q_taken = log_q_all.gather(-1, options.view({1, B, 1}).expand({T, B, 1})).squeeze(-1);  // [T, B]
      out.q_final = log_q_all[T - 1].detach().exp();
      out.decoded = log_q_all[T - 1].argmax(-1);
    } else {
      log_q_all = models::masked_log_softmax(inference_->logits({start, after[T - 1]}), k_sampled);  // [B, K]
      log_q_taken = log_q_all.gather(-1, options.unsqueeze(-1)).squeeze(-1);                             // [B]
      out.q_final = log_q_all.detach().exp();
      out.decoded = log_q_all.argmax(-1);
    }
    out.log_q_taken = log_q_taken.detach();
    // DISDAIN: the ensemble's disagreement at s_f, judged before it trains on these episodes.
    torch::Tensor ensemble_loss = torch::zeros({});
    if (ensemble_) {
      const auto ensemble_log_q = ensemble_->log_q(start, after[T - 1], k_sampled);  // [M, B, K]
      ensemble_loss = ensemble_->loss(ensemble_log_q, options);
      out.bonus = ensemble_disagreement(ensemble_log_q.detach());  // [B]
      out.disagreement = out.bonus.mean().item<double>();
    }
    outputs.set_value(std::move(out));
    published = true;

    const auto inference_loss = -log_q_taken.mean();
    inference_params_.zero_grad();
    if (ensemble_) ensemble_->zero_grad();
    (inference_loss + ensemble_loss).backward();
    DecoderGradients g;
    g.loss = (inference_loss + ensemble_loss).detach();
    g.inference_norm = inference_params_.clip_grad_norm(a2c_.max_grad_norm());
    if (ensemble_) g.ensemble_norm = ensemble_->clip_grad_norm(a2c_.max_grad_norm());
    g.inference_loss = inference_loss.item<double>();
    g.ensemble_loss = ensemble_loss.item<double>();
    return g;
  } catch (...) {
    if (!published) outputs.set_exception(std::current_exception());
    throw;
  }
}

// One batch of option episodes as tensors: T steps of B envs.
struct OptionBatch {
  int64_t T = 0, B = 0;
  torch::Tensor obs_steps;       // [T * B, obs]
  torch::Tensor options;         // the drawn option per env [B]
  torch::Tensor eps;             // the encoder's noise [T, B, z]
  torch::Tensor actions, dones;  // [T, B]
  torch::Tensor behaviour_logp;  // [T, B]
  torch::Tensor start, after;    // s0 [B, 2]; the position after each step [T, B, 2] (scaled)
  int k_sampled = 0;             // the K the episodes were drawn from
  torch::Tensor log_prior;       // log p(omega) = -log K of each episode [B]
};

// The encoder over each option episode (from a zero state) and the policy on its z.
struct PolicyPass {
  torch::Tensor kl;       // KL(p(z_t | omega, x_1..t) || N(0, I)) [T, B]
  torch::Tensor logp;     // log pi of the taken actions [T, B]
  torch::Tensor entropy;  // mean policy entropy
  torch::Tensor values;   // [T, B]
};

// The method's objective on one batch: rewards, advantages and the losses.
struct OptionObjective {
  double empowerment = 0;     // nats: the batch's VIC reward (DIAYN: of its most informative step)
  torch::Tensor log_q_final;  // log q of the drawn options at s_f, for the curriculum
  torch::Tensor policy_loss, value_loss, loss;
};

namespace {

OptionBatch read_option_batch(const Batch& batch, const env::ObservationLayout& layout, int z_dim,
                              float position_scale) {
  const rollout::Rollout& d = batch.data;
  OptionBatch in;
  in.T = d.num_steps();
  in.B = d.num_envs();
  const int64_t T = in.T, B = in.B;
  const auto obs = torch::from_blob(const_cast<float*>(batch.observations.data()), {T + 1, B, layout.size});
  in.obs_steps = obs.narrow(0, 0, T).reshape({T * B, layout.size});
  in.options = field_tensor(d, of::kOption, torch::kInt32, {B}).to(torch::kLong);
  const auto ks = field_tensor(d, of::kNumOptions, torch::kInt32, {B}).to(torch::kFloat32);
  in.eps = field_tensor(d, of::kNoise, torch::kFloat32, {T, B, z_dim});
  in.actions = field_tensor(d, rollout::field::kActions, torch::kUInt8, {T, B}).to(torch::kLong);
  in.dones = field_tensor(d, rollout::field::kDones, torch::kUInt8, {T, B}).to(torch::kFloat32);
  in.behaviour_logp = field_tensor(d, rollout::field::kBehaviourLogp, torch::kFloat32, {T, B});
  // s0: where each episode started; after each step: where the agent ended up
  // (the final entry is s_f; the observation after it already shows the next episode).
  in.start =
      field_tensor(d, rollout::field::kPositions, torch::kInt16, {T + 1, B, 2})[0].to(torch::kFloat32) * position_scale;
  in.after =
      field_tensor(d, rollout::field::kEndPositions, torch::kInt16, {T, B, 2}).to(torch::kFloat32) * position_scale;
  // The prior every episode sampled from: p(omega) = 1 / K of that episode.
  in.k_sampled = static_cast<int>(ks.max().item<float>());
  in.log_prior = -ks.log();
  return in;
}

PolicyPass policy_pass(models::OptionAgent& agent, const OptionBatch& in, int max_options, int hidden) {
  const int64_t T = in.T, B = in.B;
  auto& encoder = agent->encoder;
  const auto one_hot = torch::one_hot(in.options, max_options).to(torch::kFloat32);  // [B, K_max]
  const auto enc_in = encoder->inputs(in.obs_steps, one_hot.repeat({T, 1})).view({T, B, -1});
  const auto states = encoder->gru()->sequence(enc_in, torch::zeros({B, hidden}), torch::ones({T, B, 1}));
  const models::Gaussian g = encoder->head(states);  // [T, B, z]
  const auto z = g.mu + g.sigma * in.eps;            // eps is 0 where z stayed at its mean
  PolicyPass out;
  out.kl = models::kl_to_standard_normal(g);

  auto& policy = agent->policy;
  const auto features = policy->features(in.obs_steps).view({T, B, -1});
  const auto log_probs = torch::log_softmax(policy->logits(features, z), -1);
  out.logp = log_probs.gather(-1, in.actions.unsqueeze(-1)).squeeze(-1);
  out.entropy = -(log_probs.exp() * log_probs).sum(-1).mean();
  out.values = policy->value(features, z);
  return out;
}

}  // namespace

Metrics OptionLearner::update(const Batch& batch) {
  const int max_k = config_.max_options();
  const double beta = beta_.beta(updates_, episodes_);
  const OptionBatch in = read_option_batch(batch, layout_, config_.z_dim(), position_scale_);
  // The decoders read only positions and the drawn options: their forward and
  // backward run on a second thread beside the policy's (in a lag-0 run the
  // embedded actors' core is idle during the update). Each network's
  // arithmetic is what it was on one thread, so runs are bit-identical.
  std::promise<DecoderOutputs> decoder_promise;
  std::future<DecoderOutputs> decoder_outputs = decoder_promise.get_future();
  std::future<DecoderGradients> decoder_step = std::async(std::launch::async, [&] {
    return train_decoders(in.start, in.after, in.options, in.k_sampled, decoder_promise);
  });
  const PolicyPass pass = policy_pass(agent_, in, max_k, config_.hidden());
  // The decoders' outputs: q of the drawn options for the VIC reward, the ensemble's disagreement for the bonus.
  const DecoderOutputs q = decoder_outputs.get();
  const OptionObjective objective = compute_objective(in, pass, q, beta);

  params_.zero_grad();
  objective.loss.backward();
  const std::vector<float> norms = params_.clip_grad_norm_per_network(a2c_.max_grad_norm());
  const DecoderGradients decoder_grads = decoder_step.get();
  std::vector<float> all_norms = norms;
  all_norms.push_back(decoder_grads.inference_norm);
  if (ensemble_) all_norms.push_back(decoder_grads.ensemble_norm);
  if (!finite_step(objective.loss + decoder_grads.loss, all_norms)) {
    // Nothing of this batch is applied: not the steps, not the curriculum or beta schedule.
    params_.zero_grad();
    inference_params_.zero_grad();
    if (ensemble_) ensemble_->zero_grad();
    return {{kUpdateSkipped, 1.0}};
  }
  optimizer_.step();
  inference_optimizer_.step();
  if (ensemble_) ensemble_->step();
  return after_step(in, pass, q, objective, decoder_grads, norms, beta);
}

OptionObjective OptionLearner::compute_objective(const OptionBatch& in, const PolicyPass& pass,
                                                          const DecoderOutputs& q, double beta) const {
  const int64_t T = in.T, B = in.B;
  const torch::Tensor& log_q_taken = q.log_q_taken;
  OptionObjective out;
  out.log_q_final = diayn_ ? log_q_taken[T - 1] : log_q_taken;

  // Rewards: max-entropy and bottleneck per step; the VIC reward log q - log p
  // added undiscounted to every step's return (DIAYN: per step instead).
  torch::Tensor rewards = -a2c_.entropy_reward_alpha() * pass.logp.detach() - beta * pass.kl.detach();
  torch::Tensor empowerment_per_episode;
  if (diayn_) {
    const auto r = log_q_taken.detach() - in.log_prior.unsqueeze(0);  // [T, B]
    rewards = rewards + r;
    out.empowerment = r.mean(1).max().item<double>();  // the step most informative of the option
  } else {
    empowerment_per_episode = log_q_taken.detach() - in.log_prior;  // [B]
    out.empowerment = empowerment_per_episode.mean().item<double>();
  }
  auto advantages = gae(rewards, torch::cat({pass.values.detach(), torch::zeros({1, B})}, 0), in.dones, a2c_.gamma(),
                        a2c_.gae_lambda());
  if (!diayn_) advantages = advantages + empowerment_per_episode.unsqueeze(0);
  if (ensemble_) advantages = advantages + config_.disagreement_bonus() * q.bonus.unsqueeze(0);
  const auto returns = advantages + pass.values.detach();
  const auto policy_advantages = a2c_.normalize_advantages() ? normalize_per_step(advantages) : advantages;
  const auto weights = truncated_importance_weights(pass.logp, in.behaviour_logp, a2c_.importance_clip());

  out.policy_loss = -(weights * policy_advantages * pass.logp).mean();
  out.value_loss = (returns - pass.values).pow(2).mean();
  const auto kl_loss = beta * pass.kl.mean();
  proto::A2CConfig a2c = a2c_;
  if (beta_.noise_on()) a2c.set_entropy_loss_coef(a2c_.entropy_loss_coef() + config_.entropy_loss_after_gate());
  out.loss = actor_critic_objective(out.policy_loss, out.value_loss, pass.entropy, a2c) + kl_loss;
  return out;
}

Metrics OptionLearner::after_step(const OptionBatch& in, const PolicyPass& pass, const DecoderOutputs& q,
                                  const OptionObjective& objective, const DecoderGradients& decoder_grads,
                                  const std::vector<float>& norms, double beta) {
  const int max_k = config_.max_options();
  ++updates_;
  episodes_ += static_cast<uint64_t>(in.B);
  record_decoding(in.options, q.decoded);
  {
    const auto q_final = q.q_final.contiguous();  // [B, K_max]
    const auto o = in.options.contiguous();
    for (int64_t b = 0; b < in.B; ++b) {
      confusion_.add(static_cast<int>(o.data_ptr<int64_t>()[b]), q_final.data_ptr<float>() + b * max_k, in.k_sampled);
    }
  }
  const double mean_log_q = objective.log_q_final.mean().item<double>();
  // Options a growth adds have no decoding outcomes yet: the count holds after it too.
  const int reached = options_reached();
  grew_ = curriculum_.after_update(updates_, mean_log_q, reached);
  if (grew_) checkpoint_requested_ = true;
  beta_.after_update(updates_, objective.empowerment);
  recent_empowerment_.push_back(objective.empowerment);
  while (recent_empowerment_.size() > 100) recent_empowerment_.pop_front();

  Metrics m{{"empowerment", objective.empowerment},
            {"log_K", std::log(static_cast<double>(in.k_sampled))},
            {"K", static_cast<double>(curriculum_.num_options())},
            {"options_reached", static_cast<double>(reached)},
            {"mean_log_q", mean_log_q},
            {"kl_mean", pass.kl.mean().item<double>()},
            {"beta", beta},
            {"z_noise", beta_.noise_on() ? 1.0 : 0.0},
            {"entropy", pass.entropy.item<double>()},
            {"policy_loss", objective.policy_loss.item<double>()},
            {"value_loss", objective.value_loss.item<double>()},
            {"inference_loss", decoder_grads.inference_loss},
            {"grad_norm_encoder", norms.at(0)},
            {"grad_norm_policy", norms.at(1)},
            {"grad_norm_inference", decoder_grads.inference_norm},
            {"logp_gap", (pass.logp.detach() - in.behaviour_logp).abs().mean().item<double>()},
            {"curriculum_decision", static_cast<double>(curriculum_.last_decision())},
            {"curriculum_mean_log_q", curriculum_.window_mean_log_q()},
            {kUpdateSkipped, 0.0}};
  if (ensemble_) {
    m.push_back({"disagreement", q.disagreement});
    m.push_back({"ensemble_loss", decoder_grads.ensemble_loss});
  }
  for (int k = 0; k < max_k; ++k) {
    const auto& w = decoded_right_[static_cast<size_t>(k)];
    const double acc = (k < curriculum_.num_options() && !w.empty())
                           ? std::accumulate(w.begin(), w.end(), 0.0) / w.size()
                           : NAN;
    m.push_back({"decode_accuracy_" + std::to_string(k), acc});
  }
  report_confusion(in.k_sampled, m);
  return m;
}

void OptionLearner::report_confusion(int k_sampled, Metrics& m) {
  // The CSV's columns are the first row's: the summary is in every row (NaN
  // between reports); the whole matrix only in the reports' metrics.jsonl rows.
  const bool due = updates_ % static_cast<uint64_t>(config_.curriculum_interval()) == 0;
  const ConfusionReport r = due ? confusion_.take(k_sampled) : ConfusionReport{};
  int moved = -1;
  moved_ = false;
  // Before the curriculum's first step every pair decodes as each other.
  const bool at_ceiling = curriculum_.num_options() >= curriculum_.ceiling();
  const bool may_move = !at_ceiling || config_.merged_option_moves_at_ceiling() < 0 ||
                        moves_at_ceiling_ < static_cast<uint64_t>(config_.merged_option_moves_at_ceiling());
  if (due && k_sampled > config_.initial_options() && may_move) {
    const int option = merged_rule_.after_report(r);
    const int slot = config_.max_options() - 1 - static_cast<int>(options_moved_);
    if (option >= 0 && slot >= curriculum_.ceiling()) {
      move_option(option, slot);
      merged_rule_.forget(option);
      moved = option;
      moved_ = true;
      moves_at_ceiling_ += at_ceiling;
    }
  }
  m.push_back({"confusion_diagonal_min", due ? r.diagonal_min() : NAN});
  m.push_back({"confusion_pair", due ? r.pair_confusion : NAN});
  m.push_back({"confusion_pair_i", due && r.pair_i >= 0 ? r.pair_i : NAN});
  m.push_back({"confusion_pair_j", due && r.pair_j >= 0 ? r.pair_j : NAN});
  m.push_back({"option_moved", moved >= 0 ? moved : NAN});
  m.push_back({"options_moved", static_cast<double>(options_moved_)});
  if (!due) return;
  for (int i = 0; i < r.num_options; ++i) {
    for (int j = 0; j < r.num_options; ++j) {
      m.push_back({"confusion_" + std::to_string(i) + "_" + std::to_string(j), r.at(i, j)});
    }
  }
}

void OptionLearner::move_option(int option, int slot) {
  torch::NoGradGuard no_grad;
  // The encoder's GRU reads [trunk(x), direction, one-hot omega]: the option's column.
  const int64_t first = config_.hidden() + env::kNumDirections;
  torch::Tensor w_ih = agent_->encoder->gru()->named_parameters()["weight_ih"];
  for (const auto& t : {w_ih, params_.entries_of(optimizer_.square_avg(), w_ih)}) {
    models::swap_option_slices(t, 1, first + option, first + slot);
  }
  swap_decoder_rows(inference_, inference_params_, inference_optimizer_, option, slot);
  if (ensemble_) ensemble_->swap_option_rows(option, slot);
  decoded_right_[static_cast<size_t>(option)].clear();
  curriculum_.restart_window();  // judge the options as they are now
  ++options_moved_;
}

bool OptionLearner::checkpoint_requested() {
  const bool r = checkpoint_requested_;
  checkpoint_requested_ = false;
  return r;
}

bool OptionLearner::artifact_improved(std::string* description) {
  // After a growth the options reached and the empowerment are the old K's,
  // but the checkpoint would hold the new K's untrained options; after a
  // move, one option with an untrained encoder column and decoder row
  // (tuning seed 10: 1.49 nats in training, 0.64 in the heatmap tool).
  if (updates_ % static_cast<uint64_t>(config_.curriculum_interval()) != 0 || recent_empowerment_.empty() || grew_ ||
      moved_) {
    return false;
  }
  const double reached = options_reached();
  const double emp = std::accumulate(recent_empowerment_.begin(), recent_empowerment_.end(), 0.0) /
                     recent_empowerment_.size();
  if (reached < best_reached_ || (reached == best_reached_ && emp <= best_empowerment_)) return false;
  best_reached_ = reached;
  best_empowerment_ = emp;
  *description = nlohmann::json{{"update", updates_},
                                 {"K", curriculum_.num_options()},
                                 {"options_reached", reached},
                                 {"empowerment", emp},
                                 {"beta", beta_.beta(updates_, episodes_)},
                                 {"objective", diayn_ ? "diayn" : "irvic"}}
                     .dump();
  return true;
}

namespace {
// Option k's latest decoding outcomes (1 right, 0 wrong), behind options_reached().
std::string decoding_entry(size_t k) { return "decoding.option_" + std::to_string(k); }
}  // namespace

MethodState OptionLearner::checkpoint_state() const {
  auto& self = const_cast<OptionLearner&>(*this);
  auto add = [&](MethodState& s, const std::string& name, const torch::Tensor& t) {
    s.add_array(name, t.data_ptr<float>(), t.numel());
  };
  MethodState s;
  save_rmsprop(optimizer_, s);
  add(s, "inference.parameters", self.inference_params_.values());
  add(s, "inference.adam.exp_avg", self.inference_optimizer_.exp_avg());
  add(s, "inference.adam.exp_avg_sq", self.inference_optimizer_.exp_avg_sq());
  s.add_count("inference.adam.steps", static_cast<uint64_t>(self.inference_optimizer_.steps()));
  if (ensemble_) ensemble_->save(s);
  curriculum_.save(s);
  beta_.save(s);
  confusion_.save(s);
  merged_rule_.save(s);
  s.add_count("options.moved", options_moved_);
  s.add_count("options.moved_at_ceiling", moves_at_ceiling_);
  s.add_count("options.updates", updates_);
  s.add_count("options.episodes", episodes_);
  s.add_values("best_artifact", std::vector<double>{best_reached_, best_empowerment_});
  for (size_t k = 0; k < decoded_right_.size(); ++k) s.add_values(decoding_entry(k), decoded_right_[k]);
  return s;
}

void OptionLearner::restore(const std::vector<float>& parameters, const MethodState& state) {
  params_.load(parameters.data(), static_cast<int64_t>(parameters.size()));
  auto copy_into = [&](const std::string& name, torch::Tensor& t) {
    const NamedArray& a = state.array(name);
    if (static_cast<int64_t>(a.values.size()) != t.numel()) {
      throw std::invalid_argument("checkpoint entry " + name + " does not match the model");
    }
    std::memcpy(t.data_ptr<float>(), a.values.data(), sizeof(float) * a.values.size());
  };
  restore_rmsprop(optimizer_, state, params_.size());
  copy_into("inference.parameters", inference_params_.values());
  copy_into("inference.adam.exp_avg", inference_optimizer_.exp_avg());
  copy_into("inference.adam.exp_avg_sq", inference_optimizer_.exp_avg_sq());
  if (ensemble_) ensemble_->restore(state);
  curriculum_.restore(state);
  beta_.restore(state);
  confusion_.restore(state);
  merged_rule_.restore(state);
  options_moved_ = state.find_count("options.moved") ? state.count("options.moved") : 0;
  moves_at_ceiling_ = state.find_count("options.moved_at_ceiling") ? state.count("options.moved_at_ceiling") : 0;
  if (state.find_count("options.updates")) {
    inference_optimizer_.steps() = static_cast<int64_t>(state.count("inference.adam.steps"));
    updates_ = state.count("options.updates");
    episodes_ = state.count("options.episodes");
    const auto& best = state.values_of("best_artifact");
    if (best.size() != 2) throw std::invalid_argument("checkpoint: bad best_artifact entry");
    best_reached_ = best[0];
    best_empowerment_ = best[1];
    for (size_t k = 0; k < decoded_right_.size(); ++k) {
      const auto& w = state.values_of(decoding_entry(k));
      decoded_right_[k].assign(w.begin(), w.end());
    }
    return;
  }
  // Before typed state: the counts and the best artifact's figures as floats,
  // and no decoding windows (they refill over the next episodes).
  inference_optimizer_.steps() = static_cast<int64_t>(state.array("inference.adam.steps").values.at(0));
  const auto& counters = state.array("counters").values;
  updates_ = static_cast<uint64_t>(counters.at(0));
  episodes_ = static_cast<uint64_t>(counters.at(1));
  const auto& best = state.array("best_artifact").values;
  best_reached_ = best.at(0);
  best_empowerment_ = best.at(1);
}

}  // namespace irvic::methods
