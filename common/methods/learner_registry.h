#pragma once
// The learner's side of the method registry (method_list.h has the list,
// registry.h the actor's side): the LearnerMethod each method trains with, and what its
// artifact's frozen model carries. Built with torch; actors never link it.
#include <memory>
#include <vector>

#include "common/methods/learner_group.h"
#include "common/methods/method.h"
#include "common/methods/method_list.h"
#include "irvic/config.pb.h"

namespace irvic::methods {

struct LearnerEntry {
  proto::MethodConfig::MethodCase method;
  std::unique_ptr<LearnerMethod> (*make_learner)(const proto::RunConfig& config, LearnerGroup* group);
  // For a method whose artifact serves a transfer bonus (nullptr otherwise):
  // what the frozen model carries beside the artifact checkpoint's
  // parameters (e.g. the option count K), from that checkpoint's method state.
  std::vector<NamedArray> (*frozen_state)(const proto::RunConfig& source, const MethodState& state);
};

#define IRVIC_DECLARE_LEARNER_ENTRY(method_case, name) const LearnerEntry& name##_learner_entry();
IRVIC_METHODS(IRVIC_DECLARE_LEARNER_ENTRY)
#undef IRVIC_DECLARE_LEARNER_ENTRY

// The entry of `method`; throws std::invalid_argument for METHOD_NOT_SET.
const LearnerEntry& learner_entry(proto::MethodConfig::MethodCase method);

// `group`: the run's other data-parallel learners (nullptr: one learner).
std::unique_ptr<LearnerMethod> make_learner_method(const proto::RunConfig& config, LearnerGroup* group = nullptr);

}  // namespace irvic::methods
