#pragma once
// DISDAIN's exploration bonus (Strouse et al., ICLR 2022, "Learning more
// skills through optimistic exploration"): an ensemble of option decoders
// q_m(omega | s0, sf), trained on the same episodes as the main decoder from
// different initializations; an episode's bonus is their disagreement at its
// final state, H(mean_m q_m) - mean_m H(q_m). Where the decoders have seen
// few episodes end they disagree, so an option that has merged into another's
// end region is paid to leave it for a region no option owns yet.
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "common/methods/options/option_nets.h"
#include "common/models/flat_parameters.h"
#include "common/rollout/method_state.h"

namespace irvic::methods {

// H(mean_m q_m) - mean_m H(q_m) per episode, from log q of shape [M, B, K]
// (masked slots at -inf count as probability 0); >= 0, at most log M.
torch::Tensor ensemble_disagreement(const torch::Tensor& log_q);

// A decoder's output row and bias of `option` (with their Adam moments in
// `adam` over `params`, the flat buffer holding the decoder) trade places
// with `slot`'s: what moving an option does to each decoder.
void swap_decoder_rows(models::OptionInference& decoder, models::FlatParameters& params, models::FlatAdam& adam,
                       int option, int slot);

class DecoderEnsemble {
 public:
  DecoderEnsemble(int members, int hidden, int max_options, double lr, double eps);

  // Masked log q of every member: [M, B, max_options] over the first k slots.
  torch::Tensor log_q(const torch::Tensor& start, const torch::Tensor& final_position, int k);
  // Each member's cross-entropy on the drawn options, averaged: call backward
  // on it, then step().
  torch::Tensor loss(const torch::Tensor& log_q, const torch::Tensor& options) const;
  void zero_grad() { params_->zero_grad(); }
  float clip_grad_norm(float max_norm) { return params_->clip_grad_norm(max_norm); }
  void step() { optimizer_->step(); }

  // Every member's output row and bias of `option` (Adam moments too) trade
  // places with `slot`'s, as the main decoder's do when an option moves.
  void swap_option_rows(int option, int slot);

  void save(rollout::MethodState& s) const;
  void restore(const rollout::MethodState& s);

 private:
  torch::nn::ModuleList members_;
  std::vector<models::OptionInference> decoders_;
  std::unique_ptr<models::FlatParameters> params_;
  std::unique_ptr<models::FlatAdam> optimizer_;
};

}  // namespace irvic::methods
