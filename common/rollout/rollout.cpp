#include "common/rollout/rollout.h"

#include <stdexcept>

namespace irvic::rollout {

size_t element_size(ElementType t) {
  switch (t) {
    case ElementType::F32: return 4;
    case ElementType::U8: return 1;
    case ElementType::I16: return 2;
    case ElementType::I32: return 4;
  }
  return 0;
}

std::vector<FieldSpec> common_fields(int view_size) {
  const int64_t cells = static_cast<int64_t>(view_size) * view_size * 3;
  return {
      {field::kViews, ElementType::U8, Axis::StepsPlusOne, {cells}, ValueCheck::ViewCells},
      {field::kDirections, ElementType::U8, Axis::StepsPlusOne, {}, ValueCheck::Direction},
      {field::kPositions, ElementType::I16, Axis::StepsPlusOne, {2}},
      {field::kGoals, ElementType::I16, Axis::StepsPlusOne, {2}},
      {field::kEndPositions, ElementType::I16, Axis::Steps, {2}},
      {field::kActions, ElementType::U8, Axis::Steps, {}, ValueCheck::Action},
      // MiniGrid's reward: 1 - 0.9 * steps / max_steps on success, else 0.
      {field::kRewards, ElementType::F32, Axis::Steps, {}, ValueCheck::Finite, 0, 0.0f, 1.0f},
      {field::kDones, ElementType::U8, Axis::Steps, {}, ValueCheck::Flag},
      // A log-probability: at most 0 (up to rounding).
      {field::kBehaviourLogp, ElementType::F32, Axis::Steps, {}, ValueCheck::Finite, 0, -1e4f, 1e-3f},
  };
}

std::vector<int64_t> full_shape(const FieldSpec& spec, int num_steps, int num_envs) {
  std::vector<int64_t> shape;
  switch (spec.axis) {
    case Axis::Steps: shape = {num_steps, num_envs}; break;
    case Axis::StepsPlusOne: shape = {num_steps + 1, num_envs}; break;
    case Axis::Envs: shape = {num_envs}; break;
  }
  shape.insert(shape.end(), spec.trailing.begin(), spec.trailing.end());
  return shape;
}

Rollout::Rollout(std::vector<FieldSpec> specs, int num_steps, int num_envs)
    : num_steps_(num_steps), num_envs_(num_envs) {
  if (num_steps < 1 || num_envs < 1) throw std::invalid_argument("a rollout needs at least one step and one env");
  for (auto& spec : specs) {
    size_t n = element_size(spec.type);
    for (int64_t d : full_shape(spec, num_steps, num_envs)) n *= static_cast<size_t>(d);
    Field f;
    f.spec = std::move(spec);
    f.bytes.assign(n, 0);
    fields_.push_back(std::move(f));
  }
}

Field& Rollout::field(const std::string& name) {
  for (auto& f : fields_) {
    if (f.spec.name == name) return f;
  }
  throw std::out_of_range("rollout has no field '" + name + "'");
}

const Field& Rollout::field(const std::string& name) const {
  return const_cast<Rollout*>(this)->field(name);
}

}  // namespace irvic::rollout
