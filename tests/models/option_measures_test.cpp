#include "common/models/option_measures.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

using namespace irvic::models;

TEST(OptionMeasuresTest, GaussianKlMatchesHandComputedValues) {
  // dims: (mu 1, sigma 1) -> 0.5 * (1 + 1 - 1 - 0) = 0.5;
  //       (mu 0, sigma 2) -> 0.5 * (0 + 4 - 1 - log 4) = 0.806853
  const Gaussian g{torch::tensor({{1.0f, 0.0f}}), torch::tensor({{1.0f, 2.0f}})};
  EXPECT_NEAR(kl_to_standard_normal(g).item<float>(), 0.5f + 0.5f * (3.0f - std::log(4.0f)), 1e-5);
  const Gaussian standard{torch::zeros({3, 5}), torch::ones({3, 5})};
  EXPECT_NEAR(kl_to_standard_normal(standard).abs().max().item<float>(), 0.0f, 1e-7);
}

TEST(OptionMeasuresTest, KlToTheOptionMixtureMatchesHandComputedValues) {
  // One state, two options: pi_1 = (0.5, 0.5), pi_2 = (0.9, 0.1); mixture (0.7, 0.3).
  const auto log_pi = torch::tensor({0.5f, 0.5f, 0.9f, 0.1f}).log().view({1, 2, 2});
  const double kl1 = 0.5 * std::log(0.5 / 0.7) + 0.5 * std::log(0.5 / 0.3);
  const double kl2 = 0.9 * std::log(0.9 / 0.7) + 0.1 * std::log(0.1 / 0.3);
  const auto kl = kl_to_option_mixture(log_pi);
  ASSERT_EQ(kl.sizes(), (std::vector<int64_t>{1, 2}));
  EXPECT_NEAR(kl[0][0].item<double>(), kl1, 1e-6);
  EXPECT_NEAR(kl[0][1].item<double>(), kl2, 1e-6);
  const auto same = torch::tensor({0.2f, 0.8f, 0.2f, 0.8f}).log().view({2, 2});
  EXPECT_NEAR(kl_to_option_mixture(same).abs().max().item<double>(), 0.0, 1e-7)
      << "options that act alike carry no information";
}
