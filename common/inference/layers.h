#pragma once
// Torch-free building blocks of the actors' forward passes, in Eigen: the
// same maths and the same parameter layout as the LibTorch modules
// (common/models/), so one flat parameter vector from the learner loads into
// either. Without autograd and dispatch, a step of the small networks the
// actors run is a handful of GEMMs and element-wise loops.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace irvic::inference {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::Matrix<float, 1, Eigen::Dynamic>;
using ConstMatrixMap = Eigen::Map<const Matrix>;

// FlatParameters' signature of a torch module ("name[d0, d1];" for every
// parameter in registration order), written without torch, so that an actor
// checks the learner's layout against the network it runs.
class SignatureBuilder {
 public:
  void parameter(const std::string& name, const std::vector<int64_t>& shape);
  // torch::nn::Linear: weight [out, in], bias [out].
  void linear(const std::string& name, int64_t in, int64_t out);
  // torch::nn::Conv2d: weight [out, in, kernel, kernel], bias [out].
  void conv(const std::string& name, int64_t in, int64_t out, int64_t kernel);
  // models::Gru: weight_ih [3H, in], weight_hh [3H, H], bias_ih, bias_hh [3H].
  void gru(const std::string& name, int64_t in, int64_t hidden);
  const std::string& str() const { return signature_; }

 private:
  std::string signature_;
};

// Reads consecutive tensors out of a flat parameter vector in the order a
// torch module registered them (FlatParameters' order).
class ParameterReader {
 public:
  ParameterReader(const float* data, int64_t size, std::string network) : data_(data), size_(size), network_(std::move(network)) {}
  Matrix matrix(int64_t rows, int64_t cols);  // a [rows, cols] weight, row-major as torch stores it
  RowVector vector(int64_t n);
  void skip(int64_t n) { take(n); }
  // Throws unless every float was read: a size mismatch is a different network.
  void finish() const;

 private:
  const float* take(int64_t n);
  const float* data_;
  int64_t size_;
  int64_t offset_ = 0;
  std::string network_;
};

// y = x W^T + b, torch::nn::Linear's layout (W [out, in]).
struct Linear {
  Matrix weight;
  RowVector bias;
  void read(ParameterReader& reader, int64_t in, int64_t out);
  void forward(const Eigen::Ref<const Matrix>& x, Matrix& y) const;
  int64_t in() const { return weight.cols(); }
  int64_t out() const { return weight.rows(); }
};

// A Conv2d (square kernel, stride 1) as one GEMM per batch. The input of an
// env is either channel-major [C, S, S] (the observation's image, as torch
// lays out [N, C, S, S]) or position-major [S*S, C] (the previous conv's
// output). The output is always N * P * C_out floats in [N, P, C_out] order
// (as [N, P * C_out] or [N * P, C_out]: read it through data()). Small inputs (the paper's 3x3 view) use the conv's dense
// matrix [P * C_out, C * S * S], built once per parameter load: no gather per
// step; larger ones, where that matrix would cost more than 4x the
// multiply-adds, use im2col.
class Conv2d {
 public:
  enum class InputOrder { ChannelMajor, PositionMajor };
  Conv2d() = default;
  Conv2d(int in_channels, int out_channels, int kernel, int padding, int in_side, InputOrder order);
  void read(ParameterReader& reader);
  // x: N inputs of in_channels * in_side^2 floats in the input order, env b
  // at x + b * stride -> y, [N, positions, out_channels] in memory
  void forward(const float* x, int64_t n, int64_t stride, Matrix& y);
  int out_side() const { return out_side_; }
  int out_channels() const { return out_channels_; }
  int in_channels() const { return in_channels_; }
  int kernel() const { return kernel_; }
  int positions() const { return out_side_ * out_side_; }

 private:
  int in_channels_ = 0, out_channels_ = 0, kernel_ = 0, in_side_ = 0, out_side_ = 0;
  bool dense_ = false;
  std::vector<int32_t> gather_;  // [positions * patch]: index into one env's input, -1 for padding
  Linear linear_;                // W [out, in * k * k]: torch's weight.view(out, -1)
  Linear dense_linear_;          // the dense matrix and its tiled bias, when dense_
  Matrix patches_;
};

// PyTorch's GRU cell (gates r, z, n; weight_ih, weight_hh, bias_ih, bias_hh).
class GruCell {
 public:
  void read(ParameterReader& reader, int64_t input_size, int64_t hidden_size);
  // x [N, in], h [N, H] updated in place.
  void step(const Matrix& x, Matrix& h);
  // step() in two halves: the input's gate pre-activations gi [N, 3H] (a
  // function of x alone, so a caller may keep them per input), then the step.
  void input_gates(const Matrix& x, Matrix& gi) const;
  void step_from_input_gates(const Matrix& gi, Matrix& h);
  int64_t hidden_size() const { return hidden_; }

 private:
  int64_t hidden_ = 0;
  Linear input_, recurrent_;
  Matrix gi_, gh_, z_, n_;  // gate pre-activations, update gate, candidate state
};

// out[i] = KL(N(mu_i, diag sigma_i^2) || N(0, I)) of row i, summed over the
// columns (out holds mu.rows() floats).
void kl_to_standard_normal(const Matrix& mu, const Matrix& sigma, float* out);

// Row-wise log-softmax in place.
void log_softmax_rows(Matrix& x);

// The encoders' standard deviation: torch's softplus (threshold 20) + 1e-6.
void softplus_std(Matrix& x);

}  // namespace irvic::inference
