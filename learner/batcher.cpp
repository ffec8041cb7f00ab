#include "learner/batcher.h"

#include <cstring>

namespace irvic::learner {

Batcher::Batcher(std::vector<rollout::FieldSpec> specs, int num_steps, int view_size)
    : specs_(std::move(specs)), num_steps_(num_steps), encoder_(view_size) {}

methods::Batch& Batcher::assemble(const std::vector<const QueuedRollout*>& parts) {
  int total_envs = 0;
  for (const auto* p : parts) total_envs += p->num_envs;
  if (!batch_ || batch_->data.num_envs() != total_envs) {
    batch_ = std::make_unique<methods::Batch>(specs_, num_steps_, total_envs, encoder_.size());
  }
  rollout::Rollout& out = batch_->data;
  for (size_t f = 0; f < specs_.size(); ++f) {
    const rollout::FieldSpec& spec = specs_[f];
    size_t row_bytes = rollout::element_size(spec.type);  // one env's slice of one step
    for (int64_t d : spec.trailing) row_bytes *= static_cast<size_t>(d);
    const int rows = spec.axis == rollout::Axis::Envs ? 1
                     : spec.axis == rollout::Axis::Steps ? num_steps_
                                                          : num_steps_ + 1;
    uint8_t* dst = out.fields()[f].bytes.data();
    for (int r = 0; r < rows; ++r) {
      for (const auto* p : parts) {
        const size_t n = row_bytes * static_cast<size_t>(p->num_envs);
        std::memcpy(dst, static_cast<const uint8_t*>(p->view.fields[f]) + n * static_cast<size_t>(r), n);
        dst += n;
      }
    }
  }

  const int rows = (num_steps_ + 1) * total_envs;
  const auto* views = reinterpret_cast<const env::Cell*>(out.field(rollout::field::kViews).bytes.data());
  const auto* dirs = out.field(rollout::field::kDirections).as<uint8_t>();
  const auto* pos = out.field(rollout::field::kPositions).as<int16_t>();
  const auto* goals = out.field(rollout::field::kGoals).as<int16_t>();
  const int v = encoder_.layout().view_size;
  float* obs = batch_->observations.data();
  for (int r = 0; r < rows; ++r) {
    const env::Vec2 goal = goals[2 * r] < 0 ? env::kNoPosition : env::Vec2{goals[2 * r], goals[2 * r + 1]};
    encoder_.encode(views + static_cast<size_t>(r) * v * v, dirs[r], {pos[2 * r], pos[2 * r + 1]}, goal,
                    obs + static_cast<size_t>(r) * encoder_.size());
  }
  return *batch_;
}

}  // namespace irvic::learner
