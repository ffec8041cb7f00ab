#include <gtest/gtest.h>
#include <torch/torch.h>

#include "common/env/encoding.h"
#include "common/models/conv_trunk.h"
#include "common/models/flat_parameters.h"
#include "common/models/gru.h"

using namespace irvic::models;

TEST(FlatParametersTest, ModuleParametersAndGradientsAreViewsOfTheFlatBuffers) {
  torch::manual_seed(0);
  torch::nn::Linear lin(3, 2);
  FlatParameters flat(*lin);
  EXPECT_EQ(flat.size(), 3 * 2 + 2);
  const auto x = torch::ones({1, 3});
  const float before = lin(x).sum().item<float>();
  {
    torch::NoGradGuard g;
    flat.values().add_(1.0f);
  }
  EXPECT_NEAR(lin(x).sum().item<float>(), before + 2 * (3 + 1), 1e-5);
  flat.zero_grad();
  lin(x).sum().backward();
  EXPECT_EQ(lin->weight.grad().data_ptr(), flat.grads().data_ptr());
  EXPECT_NEAR(flat.grads().sum().item<float>(), 2 * 3 + 2, 1e-6);
  EXPECT_NE(flat.signature().find("weight"), std::string::npos);
  std::vector<float> wrong(3, 0.0f);
  EXPECT_THROW(flat.load(wrong.data(), 3), std::invalid_argument);
}

TEST(FlatParametersTest, GradientClippingScalesToTheMaxNorm) {
  torch::nn::Linear lin(4, 4);
  FlatParameters flat(*lin);
  {
    torch::NoGradGuard g;
    flat.grads().fill_(1.0f);
  }
  const float norm = flat.clip_grad_norm(0.5f);
  EXPECT_NEAR(norm, std::sqrt(20.0f), 1e-5);
  EXPECT_NEAR(flat.grads().norm().item<float>(), 0.5f, 1e-4);
}

TEST(GruTest, MatchesTorchGruCellAndTheUnrolledSequenceMatchesSteps) {
  torch::manual_seed(1);
  Gru gru(5, 4);
  torch::nn::GRUCell ref(5, 4);
  {
    torch::NoGradGuard g;
    const auto p = gru->named_parameters();
    ref->weight_ih.copy_(p["weight_ih"]);
    ref->weight_hh.copy_(p["weight_hh"]);
    ref->bias_ih.copy_(p["bias_ih"]);
    ref->bias_hh.copy_(p["bias_hh"]);
  }
  const auto x = torch::randn({6, 3, 5});
  const auto h0 = torch::randn({3, 4});
  auto keep = torch::ones({6, 3, 1});
  keep[2][1][0] = 0.0f;  // env 1 starts a new episode at step 2
  const auto seq = gru->sequence(x, h0, keep);
  torch::Tensor h = h0;
  for (int t = 0; t < 6; ++t) {
    h = ref(x[t], h * keep[t]);
    EXPECT_TRUE(torch::allclose(seq[t], h, 1e-5, 1e-6)) << "step " << t;
    EXPECT_TRUE(torch::allclose(gru->step(x[t], (t ? seq[t - 1] : h0) * keep[t]), h, 1e-5, 1e-6));
  }
}

namespace {

void same_gradients(torch::nn::Linear& a, torch::nn::Linear& b, int step) {
  const auto x = torch::randn({8, 6}, torch::TensorOptions().dtype(torch::kFloat32)) + step;
  a(x).pow(2).mean().backward();
  b(x).pow(2).mean().backward();
}

}  // namespace

TEST(FlatOptimizerTest, RmsPropMatchesTorchRmsProp) {
  torch::manual_seed(2);
  torch::nn::Linear a(6, 3), b(6, 3);
  {
    torch::NoGradGuard g;
    b->weight.copy_(a->weight);
    b->bias.copy_(a->bias);
  }
  FlatParameters flat(*a);
  FlatRmsProp mine(flat, 7e-4, 0.99, 1e-5);
  torch::optim::RMSprop ref(b->parameters(), torch::optim::RMSpropOptions(7e-4).alpha(0.99).eps(1e-5));
  for (int step = 0; step < 5; ++step) {
    flat.zero_grad();
    ref.zero_grad();
    same_gradients(a, b, step);
    mine.step();
    ref.step();
  }
  EXPECT_TRUE(torch::allclose(a->weight, b->weight, 1e-6, 1e-7));
  EXPECT_TRUE(torch::allclose(a->bias, b->bias, 1e-6, 1e-7));
}

TEST(FlatOptimizerTest, AdamMatchesTorchAdam) {
  torch::manual_seed(3);
  torch::nn::Linear a(6, 3), b(6, 3);
  {
    torch::NoGradGuard g;
    b->weight.copy_(a->weight);
    b->bias.copy_(a->bias);
  }
  FlatParameters flat(*a);
  FlatAdam mine(flat, 7e-4, 1e-5);
  torch::optim::Adam ref(b->parameters(), torch::optim::AdamOptions(7e-4).eps(1e-5));
  for (int step = 0; step < 5; ++step) {
    flat.zero_grad();
    ref.zero_grad();
    same_gradients(a, b, step);
    mine.step();
    ref.step();
  }
  EXPECT_TRUE(torch::allclose(a->weight, b->weight, 1e-6, 1e-7));
}

TEST(GruTest, OrthogonalInitHasOrthonormalColumnsAndZeroBiases) {
  torch::manual_seed(3);
  Gru gru(20, 16, GruInit::Orthogonal);
  auto params = gru->named_parameters();
  for (const char* name : {"weight_ih", "weight_hh"}) {
    const auto w = params[name];  // [48, In], In <= 48: the columns are orthonormal
    const auto gram = torch::matmul(w.t(), w);
    EXPECT_TRUE(torch::allclose(gram, torch::eye(w.size(1)), 1e-5, 1e-5)) << name;
  }
  EXPECT_EQ(params["bias_ih"].abs().max().item<float>(), 0.0f);
  EXPECT_EQ(params["bias_hh"].abs().max().item<float>(), 0.0f);
  Gru uniform(20, 16);
  EXPECT_GT(uniform->named_parameters()["bias_hh"].abs().max().item<float>(), 0.0f) << "PyTorch's default stays";
}

TEST(ConvTrunkTest, InferenceOnA3x3ViewMatchesTheConvolutionsAndFollowsNewWeights) {
  torch::manual_seed(3);
  ConvTrunk trunk(irvic::env::kCellChannels, 3, 64);
  const auto image = torch::rand({5, irvic::env::kCellChannels, 3, 3});
  for (int round = 0; round < 2; ++round) {
    const auto with_convs = trunk->forward(image).detach();
    torch::Tensor dense;
    {
      torch::InferenceMode inference;
      dense = trunk->forward(image);
    }
    EXPECT_TRUE(torch::allclose(dense, with_convs, 1e-5, 1e-6)) << "round " << round;
    // New weights, written in place as a flat parameter load does.
    torch::NoGradGuard no_grad;
    for (auto& p : trunk->parameters()) p.add_(torch::randn_like(p) * 0.1);
  }
}
