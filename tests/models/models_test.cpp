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

// The sequence's states and gradients against torch's GRUCell unrolled by
// autograd, for inputs x [T, B, In] and a hidden size H.
void expect_sequence_matches_torch_gru_cell(const torch::Tensor& x_values, int64_t H) {
  const int64_t T = x_values.size(0), B = x_values.size(1), In = x_values.size(2);
  Gru gru(In, H);
  torch::nn::GRUCell ref(In, H);
  {
    torch::NoGradGuard g;
    const auto p = gru->named_parameters();
    for (const char* name : {"weight_ih", "weight_hh", "bias_ih", "bias_hh"}) ref->named_parameters()[name].copy_(p[name]);
  }
  const auto x = x_values.clone().requires_grad_();
  const auto h0 = torch::randn({B, H}, torch::requires_grad());
  const auto keep = (torch::rand({T, B, 1}) > 0.3).to(torch::kFloat32);
  const auto weights = torch::randn({T, B, H});

  const auto seq = gru->sequence(x, h0, keep);
  std::vector<torch::Tensor> ref_states;
  torch::Tensor h = h0;
  for (int64_t t = 0; t < T; ++t) {
    h = ref(x[t], h * keep[t]);
    ref_states.push_back(h);
  }
  const auto ref_seq = torch::stack(ref_states);
  EXPECT_TRUE(torch::allclose(seq, ref_seq, 1e-5, 1e-6));

  std::vector<torch::Tensor> ours{x, h0}, theirs{x, h0};
  for (const char* name : {"weight_ih", "weight_hh", "bias_ih", "bias_hh"}) {
    ours.push_back(gru->named_parameters()[name]);
    theirs.push_back(ref->named_parameters()[name]);
  }
  const auto our_grads = torch::autograd::grad({(seq * weights).sum()}, ours);
  const auto their_grads = torch::autograd::grad({(ref_seq * weights).sum()}, theirs);
  const char* names[] = {"x", "h0", "weight_ih", "weight_hh", "bias_ih", "bias_hh"};
  for (size_t i = 0; i < our_grads.size(); ++i) {
    EXPECT_GT(their_grads[i].abs().max().item<float>(), 0.0f) << names[i];
    EXPECT_TRUE(torch::allclose(our_grads[i], their_grads[i], 1e-4, 1e-5))
        << names[i] << ": max difference " << (our_grads[i] - their_grads[i]).abs().max().item<float>();
  }
}

}  // namespace

TEST(GruTest, SequenceGradientsMatchAutogradThroughTorchGruCell) {
  torch::manual_seed(2);
  expect_sequence_matches_torch_gru_cell(torch::randn({5, 7, 6}), 13);  // H not a multiple of the SIMD width
}

TEST(GruTest, SequenceOverMostlyZeroInputsMatchesAutogradThroughTorchGruCell) {
  torch::manual_seed(5);
  // One-hot groups as in an encoded view (3 of 20 per cell), one input scaled: the
  // sparse path sums weight rows times the values, whatever they are.
  auto x = torch::zeros({4, 6, 40});
  for (int64_t t = 0; t < 4; ++t) {
    for (int64_t b = 0; b < 6; ++b) {
      for (int64_t group : {0, 11, 17, 20, 31, 37}) x[t][b][group + (t + b) % 3] = 1.0f;
    }
  }
  x[2][3][5] = -2.5f;
  expect_sequence_matches_torch_gru_cell(x, 24);  // 3H = 72: one block of 64 columns and a tail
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

namespace {

// The trunk's map written with torch's convolutions, on its own parameters.
torch::Tensor trunk_with_convs(ConvTrunk& trunk, const torch::Tensor& image) {
  auto p = trunk->named_parameters();
  namespace F = torch::nn::functional;
  auto x = torch::relu(F::conv2d(image, p["conv1.weight"], F::Conv2dFuncOptions().bias(p["conv1.bias"]).padding(1)));
  x = torch::relu(F::conv2d(x, p["conv2.weight"], F::Conv2dFuncOptions().bias(p["conv2.bias"])));
  x = torch::relu(F::conv2d(x, p["conv3.weight"], F::Conv2dFuncOptions().bias(p["conv3.bias"])));
  return F::linear(x.flatten(1), p["fc.weight"], p["fc.bias"]);
}

}  // namespace

TEST(ConvTrunkTest, InferenceOnA3x3ViewMatchesTheConvolutionsAndFollowsNewWeights) {
  torch::manual_seed(3);
  ConvTrunk trunk(irvic::env::kCellChannels, 3, 64);
  const auto image = torch::rand({5, irvic::env::kCellChannels, 3, 3});
  for (int round = 0; round < 2; ++round) {
    const auto with_convs = trunk_with_convs(trunk, image).detach();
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

TEST(ConvTrunkTest, ALargeBatchOfRepeatedImagesHasTheConvolutionsOutputsAndGradients) {
  // 600 images (over the size from which the trunk runs once per distinct
  // image), 7 distinct ones in a shuffled order, on the 3x3 view's dense
  // path and the 5x5 view's convolutions.
  for (const int view : {3, 5}) {
    torch::manual_seed(6);
    ConvTrunk trunk(irvic::env::kCellChannels, view, 64);
    const auto distinct = torch::rand({7, irvic::env::kCellChannels, view, view});
    const auto image = distinct.index_select(0, torch::randint(7, {600}, torch::kLong));
    const auto weights = torch::randn({600, 64});
    const auto with_convs = trunk_with_convs(trunk, image);
    const auto out = trunk->forward(image);
    EXPECT_TRUE(torch::allclose(out, with_convs, 1e-5, 1e-6)) << "view " << view;
    const auto params = trunk->parameters();
    const auto grads = torch::autograd::grad({(out * weights).sum()}, params);
    const auto ref_grads = torch::autograd::grad({(with_convs * weights).sum()}, params);
    for (size_t i = 0; i < grads.size(); ++i) {
      EXPECT_GT(ref_grads[i].abs().max().item<float>(), 0.0f) << "parameter " << i;
      EXPECT_TRUE(torch::allclose(grads[i], ref_grads[i], 1e-4, 1e-4)) << "view " << view << " parameter " << i;
    }
    torch::InferenceMode inference;
    EXPECT_TRUE(torch::allclose(trunk->forward(image), with_convs.detach(), 1e-5, 1e-6)) << "without autograd";
  }
}

TEST(ConvTrunkTest, TrainingOnA3x3ViewHasTheConvolutionsGradients) {
  torch::manual_seed(4);
  ConvTrunk trunk(irvic::env::kCellChannels, 3, 64);
  const auto image = torch::rand({9, irvic::env::kCellChannels, 3, 3});
  const auto weights = torch::randn({9, 64});
  const auto with_convs = trunk_with_convs(trunk, image);
  const auto out = trunk->forward(image);
  EXPECT_TRUE(torch::allclose(out, with_convs, 1e-5, 1e-6));
  const auto params = trunk->parameters();
  const auto grads = torch::autograd::grad({(out * weights).sum()}, params);
  const auto ref_grads = torch::autograd::grad({(with_convs * weights).sum()}, params);
  for (size_t i = 0; i < grads.size(); ++i) {
    EXPECT_GT(ref_grads[i].abs().max().item<float>(), 0.0f) << "parameter " << i;
    EXPECT_TRUE(torch::allclose(grads[i], ref_grads[i], 1e-4, 1e-5)) << "parameter " << i;
  }
}
