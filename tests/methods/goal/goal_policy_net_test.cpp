// The transfer policy's network: the CNN trunk and the authors' flat input.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/methods/goal/goal_policy_net.h"

using namespace irvic::models;

TEST(GoalPolicyNetTest, ShapesFor3And7Views) {
  for (int v : {3, 7}) {
    irvic::env::ObservationLayout layout(v);
    GoalPolicyNet net(layout, 32);
    const auto obs = torch::zeros({4, layout.size});
    const auto f = net->features(obs);
    EXPECT_EQ(f.size(1), 32 + 4 + 2);
    const auto h = net->gru()->step(f, torch::zeros({4, 32}));
    EXPECT_EQ(net->logits(h).sizes(), (std::vector<int64_t>{4, 7}));
    EXPECT_EQ(net->value(h).sizes(), (std::vector<int64_t>{4}));
  }
}

TEST(GoalPolicyNetTest, FlatInputFeedsTheOneHotViewToTheGruWithoutATrunk) {
  irvic::env::ObservationLayout layout(3);
  GoalPolicyNet net(layout, 32, GoalPolicyInput::Flat);
  for (const auto& p : net->named_parameters()) {
    EXPECT_EQ(p.key().rfind("trunk", 0), std::string::npos) << p.key();
  }
  auto obs = torch::rand({4, layout.size});
  const auto f = net->features(obs);
  ASSERT_EQ(f.size(1), layout.image_size + 4 + 2);
  EXPECT_TRUE(torch::equal(f.narrow(1, 0, layout.image_size), obs.narrow(1, layout.image_offset, layout.image_size)));
  EXPECT_TRUE(torch::equal(f.narrow(1, layout.image_size + 4, 2), obs.narrow(1, layout.goal_offset, 2)))
      << "the goal vector, not the raw position";
  EXPECT_EQ(net->gru()->named_parameters()["weight_ih"].size(1), layout.image_size + 4 + 2);
}
