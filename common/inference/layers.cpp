#include "common/inference/layers.h"

#include <cblas.h>

#include <cmath>
#include <stdexcept>

namespace irvic::inference {

void SignatureBuilder::parameter(const std::string& name, const std::vector<int64_t>& shape) {
  signature_ += name + "[";
  for (size_t i = 0; i < shape.size(); ++i) signature_ += (i ? ", " : "") + std::to_string(shape[i]);
  signature_ += "];";
}

void SignatureBuilder::linear(const std::string& name, int64_t in, int64_t out) {
  parameter(name + ".weight", {out, in});
  parameter(name + ".bias", {out});
}

void SignatureBuilder::conv(const std::string& name, int64_t in, int64_t out, int64_t kernel) {
  parameter(name + ".weight", {out, in, kernel, kernel});
  parameter(name + ".bias", {out});
}

void SignatureBuilder::gru(const std::string& name, int64_t in, int64_t hidden) {
  parameter(name + ".weight_ih", {3 * hidden, in});
  parameter(name + ".weight_hh", {3 * hidden, hidden});
  parameter(name + ".bias_ih", {3 * hidden});
  parameter(name + ".bias_hh", {3 * hidden});
}

const float* ParameterReader::take(int64_t n) {
  if (offset_ + n > size_) {
    throw std::invalid_argument(network_ + ": the parameter vector has " + std::to_string(size_) +
                                " floats, fewer than this network needs; was it made for another network or size?");
  }
  const float* p = data_ + offset_;
  offset_ += n;
  return p;
}

Matrix ParameterReader::matrix(int64_t rows, int64_t cols) { return ConstMatrixMap(take(rows * cols), rows, cols); }

RowVector ParameterReader::vector(int64_t n) { return Eigen::Map<const RowVector>(take(n), n); }

void ParameterReader::finish() const {
  if (offset_ != size_) {
    throw std::invalid_argument(network_ + ": the parameter vector has " + std::to_string(size_) +
                                " floats, this network " + std::to_string(offset_) +
                                "; was it made for another network or size?");
  }
}

void Linear::read(ParameterReader& reader, int64_t in, int64_t out) {
  weight = reader.matrix(out, in);
  bias = reader.vector(out);
}

void Linear::forward(const Eigen::Ref<const Matrix>& x, Matrix& y) const {
  // The system BLAS (OpenBLAS, as LibTorch's), not Eigen's own kernels: those
  // are compiled for the baseline x86-64 (SSE2) and ran the goal policy's
  // step 1.5x slower than LibTorch; OpenBLAS picks AVX2 / AVX-512 at run time.
  y.resize(x.rows(), weight.rows());
  y.rowwise() = bias;
  cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, static_cast<int>(x.rows()), static_cast<int>(weight.rows()),
              static_cast<int>(weight.cols()), 1.0f, x.data(), static_cast<int>(x.outerStride()), weight.data(),
              static_cast<int>(weight.cols()), 1.0f, y.data(), static_cast<int>(y.cols()));
}

Conv2d::Conv2d(int in_channels, int out_channels, int kernel, int padding, int in_side, InputOrder order)
    : in_channels_(in_channels),
      out_channels_(out_channels),
      kernel_(kernel),
      in_side_(in_side),
      out_side_(in_side + 2 * padding - kernel + 1) {
  if (out_side_ < 1) throw std::invalid_argument("Conv2d: a kernel of " + std::to_string(kernel) + " does not fit");
  const int patch = in_channels * kernel * kernel;
  const int64_t in_size = static_cast<int64_t>(in_channels) * in_side * in_side;
  dense_ = static_cast<int64_t>(positions()) * out_channels * in_size <=
           4 * static_cast<int64_t>(positions()) * patch * out_channels;
  gather_.assign(static_cast<size_t>(positions()) * patch, -1);
  for (int oy = 0; oy < out_side_; ++oy) {
    for (int ox = 0; ox < out_side_; ++ox) {
      int32_t* row = gather_.data() + static_cast<size_t>(oy * out_side_ + ox) * patch;
      for (int c = 0; c < in_channels; ++c) {
        for (int ky = 0; ky < kernel; ++ky) {
          for (int kx = 0; kx < kernel; ++kx) {
            const int iy = oy + ky - padding, ix = ox + kx - padding;
            if (iy < 0 || ix < 0 || iy >= in_side || ix >= in_side) continue;
            row[(c * kernel + ky) * kernel + kx] = order == InputOrder::ChannelMajor
                                                       ? (c * in_side + iy) * in_side + ix
                                                       : (iy * in_side + ix) * in_channels + c;
          }
        }
      }
    }
  }
}

void Conv2d::read(ParameterReader& reader) {
  const int64_t patch = static_cast<int64_t>(in_channels_) * kernel_ * kernel_;
  linear_.read(reader, patch, out_channels_);
  if (!dense_) return;
  const int P = positions();
  dense_linear_.weight = Matrix::Zero(static_cast<int64_t>(P) * out_channels_, in_channels_ * in_side_ * in_side_);
  dense_linear_.bias.resize(static_cast<int64_t>(P) * out_channels_);
  for (int p = 0; p < P; ++p) {
    const int32_t* idx = gather_.data() + static_cast<size_t>(p) * patch;
    for (int oc = 0; oc < out_channels_; ++oc) {
      const int64_t row = static_cast<int64_t>(p) * out_channels_ + oc;
      for (int64_t j = 0; j < patch; ++j) {
        if (idx[j] >= 0) dense_linear_.weight(row, idx[j]) = linear_.weight(oc, j);
      }
      dense_linear_.bias(row) = linear_.bias(oc);
    }
  }
}

void Conv2d::forward(const float* x, int64_t n, int64_t stride, Matrix& y) {
  if (dense_) {
    const int64_t in_size = dense_linear_.in();
    dense_linear_.forward(Eigen::Map<const Matrix, 0, Eigen::OuterStride<>>(x, n, in_size, Eigen::OuterStride<>(stride)),
                          y);
    return;
  }
  const int64_t patch = linear_.in();
  const int P = positions();
  patches_.resize(n * P, patch);
  for (int64_t b = 0; b < n; ++b) {
    const float* in = x + b * stride;
    for (int p = 0; p < P; ++p) {
      float* out = patches_.data() + (b * P + p) * patch;
      const int32_t* idx = gather_.data() + static_cast<size_t>(p) * patch;
      for (int64_t j = 0; j < patch; ++j) out[j] = idx[j] >= 0 ? in[idx[j]] : 0.0f;
    }
  }
  linear_.forward(patches_, y);
}

void GruCell::read(ParameterReader& reader, int64_t input_size, int64_t hidden_size) {
  hidden_ = hidden_size;
  // torch's order: weight_ih, weight_hh, bias_ih, bias_hh.
  input_.weight = reader.matrix(3 * hidden_size, input_size);
  recurrent_.weight = reader.matrix(3 * hidden_size, hidden_size);
  input_.bias = reader.vector(3 * hidden_size);
  recurrent_.bias = reader.vector(3 * hidden_size);
}

void GruCell::step(const Matrix& x, Matrix& h) {
  input_.forward(x, gi_);
  step_from_input_gates(gi_, h);
}

void GruCell::input_gates(const Matrix& x, Matrix& gi) const { input_.forward(x, gi); }

void GruCell::step_from_input_gates(const Matrix& gi, Matrix& h) {
  recurrent_.forward(h, gh_);
  const int64_t H = hidden_;
  const auto r = (gi.leftCols(H) + gh_.leftCols(H)).array().logistic();
  // Into members: same shape every step, so no allocation on the actor's step.
  z_ = (gi.middleCols(H, H) + gh_.middleCols(H, H)).array().logistic().matrix();
  n_ = (gi.rightCols(H).array() + r * gh_.rightCols(H).array()).tanh().matrix();
  h.array() = n_.array() + z_.array() * (h.array() - n_.array());
}

void softplus_std(Matrix& x) {
  x = x.unaryExpr([](float v) { return (v > 20.0f ? v : std::log1p(std::exp(v))) + 1e-6f; });
}

void kl_to_standard_normal(const Matrix& mu, const Matrix& sigma, float* out) {
  const auto var = sigma.array().square();
  Eigen::Map<Eigen::VectorXf>(out, mu.rows()) = (0.5f * (mu.array().square() + var - 1.0f - var.log())).rowwise().sum();
}

void log_softmax_rows(Matrix& x) {
  for (int64_t i = 0; i < x.rows(); ++i) {
    auto row = x.row(i);
    const float m = row.maxCoeff();
    const float log_sum = m + std::log((row.array() - m).exp().sum());
    row.array() -= log_sum;
  }
}

}  // namespace irvic::inference
