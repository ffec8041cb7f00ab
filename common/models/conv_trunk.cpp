#include "common/models/conv_trunk.h"

#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/models/init.h"

namespace irvic::models {

DenseConv::DenseConv(const torch::nn::Conv2d& conv, int64_t in_side, int64_t padding) : conv_(conv) {
  torch::NoGradGuard no_grad;
  const torch::Tensor& w = conv->weight;
  const int64_t in_features = w.size(1) * in_side * in_side;
  // Each (output, input) pair is joined by at most one kernel tap: convolving
  // the input basis with weights that hold their own index + 1 writes out
  // which weight sits where in the dense matrix (exact in float: < 2^24).
  const auto tap_ids = torch::arange(1, w.numel() + 1, torch::kFloat32).view(w.sizes());
  const auto basis = torch::eye(in_features).view({in_features, w.size(1), in_side, in_side});
  const auto taps = torch::nn::functional::conv2d(basis, tap_ids,
                                                  torch::nn::functional::Conv2dFuncOptions().padding(padding));
  const int64_t out_area = taps.size(2) * taps.size(3);
  const auto where = taps.flatten(1).t().contiguous().view(-1);  // [out * in], row-major dense layout
  matrix_positions_ = where.nonzero().squeeze(1);
  weight_indices_ = where.index_select(0, matrix_positions_).to(torch::kLong) - 1;
  bias_indices_ = torch::arange(w.size(0), torch::kLong).repeat_interleave(out_area);
  matrix_sizes_ = {w.size(0) * out_area, in_features};
}

namespace {

// True when `t` holds exactly the bytes in `copy` (a plain memcmp: a few
// microseconds, against ~20 for torch::equal's dispatch on three convs).
bool same_bytes(const torch::Tensor& t, const std::vector<float>& copy) {
  const torch::Tensor c = t.contiguous();
  return static_cast<size_t>(c.numel()) == copy.size() &&
         std::memcmp(c.data_ptr<float>(), copy.data(), copy.size() * sizeof(float)) == 0;
}

// Copies `t` into `copy`, reusing its buffer (once per parameter version, on
// the actor's inference path).
void store_bytes(const torch::Tensor& t, std::vector<float>& copy) {
  const torch::Tensor c = t.contiguous();
  copy.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace

DenseConv::Matrix DenseConv::build() const {
  const torch::Tensor& w = conv_->weight;
  return {torch::zeros({matrix_sizes_[0] * matrix_sizes_[1]})
              .index_put({matrix_positions_}, w.reshape(-1).index_select(0, weight_indices_))
              .view(matrix_sizes_),
          conv_->bias.index_select(0, bias_indices_)};
}

torch::Tensor DenseConv::forward(const torch::Tensor& x) {
  if (torch::GradMode::is_enabled()) {
    // Built in the graph on every call, so the gradients reach the conv's weights.
    const Matrix m = build();
    return torch::nn::functional::linear(x, m.weight, m.bias);
  }
  const torch::Tensor& w = conv_->weight;
  const torch::Tensor& b = conv_->bias;
  if (!cached_.weight.defined() || !same_bytes(w, built_weight_) || !same_bytes(b, built_bias_)) {
    // A fresh matrix, not an update in place: it must be usable whatever the
    // grad/inference mode it was last built in.
    cached_ = build();
    store_bytes(w, built_weight_);
    store_bytes(b, built_bias_);
  }
  return torch::nn::functional::linear(x, cached_.weight, cached_.bias);
}

ConvTrunkImpl::ConvTrunkImpl(int in_channels, int view_size, int out_features) : out_features_(out_features) {
  namespace nn = torch::nn;
  conv1_ = register_module("conv1", nn::Conv2d(nn::Conv2dOptions(in_channels, 16, 3).padding(1)));
  conv2_ = register_module("conv2", nn::Conv2d(nn::Conv2dOptions(16, 32, 2)));
  conv3_ = register_module("conv3", nn::Conv2d(nn::Conv2dOptions(32, 64, 2)));
  const int side = view_size - 2;  // 3x3 (pad 1) keeps V; each 2x2 takes one off
  fc_ = register_module("fc", nn::Linear(64 * side * side, out_features));
  init_conv_orthogonal(conv1_);
  init_conv_orthogonal(conv2_);
  init_conv_orthogonal(conv3_);
  init_linear_normalized_rows(fc_);
  dense_ = view_size == 3;
  if (dense_) {
    dense_convs_ = {DenseConv(conv1_, view_size, 1), DenseConv(conv2_, view_size, 0), DenseConv(conv3_, view_size - 1, 0)};
  }
}

namespace {

// Batches at least this large go through the trunk once per distinct image.
constexpr int64_t kDeduplicateFrom = 256;

// The distinct rows of `rows` [N, D] (contiguous, float) in the order first
// seen, and for each row the index of its distinct row.
struct DistinctRows {
  torch::Tensor first_rows;  // [U] long: where each distinct row first occurs
  torch::Tensor inverse;     // [N] long
};

DistinctRows distinct_rows(const torch::Tensor& rows) {
  const int64_t n = rows.size(0);
  const size_t row_bytes = static_cast<size_t>(rows.size(1)) * sizeof(float);
  const char* data = reinterpret_cast<const char*>(rows.data_ptr<float>());
  std::unordered_map<std::string_view, int64_t> seen;
  seen.reserve(static_cast<size_t>(n));
  std::vector<int64_t> first, inverse(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const auto [at, added] = seen.try_emplace(std::string_view(data + i * row_bytes, row_bytes),
                                              static_cast<int64_t>(first.size()));
    if (added) first.push_back(i);
    inverse[static_cast<size_t>(i)] = at->second;
  }
  return {torch::tensor(first, torch::kLong), torch::tensor(inverse, torch::kLong)};
}

}  // namespace

torch::Tensor ConvTrunkImpl::forward(const torch::Tensor& image) {
  // A batch of a small world holds few distinct views (a FourRooms update's
  // 3,840 observations about a hundred 3x3 images): the trunk runs on those
  // and its output is gathered back, so the gradient of each distinct image
  // sums over its copies.
  if (image.size(0) >= kDeduplicateFrom) {
    const auto flat = image.flatten(1).contiguous();
    const DistinctRows d = distinct_rows(flat);
    if (d.first_rows.size(0) < image.size(0)) {
      return features(flat.index_select(0, d.first_rows).view_as(image.narrow(0, 0, d.first_rows.size(0))))
          .index_select(0, d.inverse);
    }
  }
  return features(image);
}

torch::Tensor ConvTrunkImpl::features(const torch::Tensor& image) {
  if (dense_) {
    auto x = dense_convs_[0].forward(image.flatten(1)).relu_();
    x = dense_convs_[1].forward(x).relu_();
    x = dense_convs_[2].forward(x).relu_();
    return fc_(x);
  }
  auto x = torch::relu(conv1_(image));
  x = torch::relu(conv2_(x));
  x = torch::relu(conv3_(x));
  return fc_(x.flatten(1));
}

}  // namespace irvic::models
