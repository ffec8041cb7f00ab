// Drawing actions from log-probabilities on the actor.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/inference/action_sampling.h"

using namespace irvic;

TEST(ActionSamplingTest, CategoricalSamplingInvertsTheCdf) {
  const float lp[3] = {std::log(0.2f), std::log(0.5f), std::log(0.3f)};
  EXPECT_EQ(inference::sample_categorical(lp, 3, 0.1), 0);
  EXPECT_EQ(inference::sample_categorical(lp, 3, 0.25), 1);
  EXPECT_EQ(inference::sample_categorical(lp, 3, 0.69), 1);
  EXPECT_EQ(inference::sample_categorical(lp, 3, 0.71), 2);
  EXPECT_EQ(inference::sample_categorical(lp, 3, 0.9999999), 2);
}

TEST(ActionSamplingTest, EachRowDrawsItsOwnActionAndRecordsItsLogProbability) {
  const float certain = 0.0f, never = -std::numeric_limits<float>::infinity();
  // Row 0 always picks action 2, row 1 action 0.
  const std::vector<float> lp = {never, never, certain, certain, never, never};
  env::Rng rng(5);
  int32_t actions[2] = {-1, -1};
  float logp[2] = {1.0f, 1.0f};
  inference::sample_actions(lp.data(), 2, 3, rng, actions, logp);
  EXPECT_EQ(actions[0], 2);
  EXPECT_EQ(actions[1], 0);
  EXPECT_EQ(logp[0], 0.0f);
  EXPECT_EQ(logp[1], 0.0f);
}
