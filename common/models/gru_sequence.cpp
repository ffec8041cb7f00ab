#include "common/models/gru_sequence.h"

#include <Eigen/Core>

#include <algorithm>
#include <cstring>
#include <vector>

namespace irvic::models {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;
using Row = Eigen::Map<Eigen::ArrayXf>;

// Row b of a [rows, width] float tensor's slice starting at column `col`.
Row row(torch::Tensor& t, int64_t b, int64_t col, int64_t length) {
  return Row(t.data_ptr<float>() + b * t.size(1) + col, length);
}

// The nonzeros of x's rows, when at most a quarter of x is nonzero (the FLAT
// goal policy's one-hot view: 30 of 186 inputs); none otherwise. Over them the
// input projection and its weight gradient are a sum of weight rows, a sixth
// of the GEMMs' arithmetic there.
struct SparseRows {
  torch::Tensor starts, columns, values;  // row i's nonzeros: [starts[i], starts[i + 1])
};

SparseRows sparse_rows(const torch::Tensor& x) {
  const int64_t rows = x.size(0), cols = x.size(1);
  const float* p = x.data_ptr<float>();
  const int64_t nonzero = std::count_if(p, p + rows * cols, [](float v) { return v != 0.0f; });
  if (nonzero * 4 > rows * cols) return {};
  SparseRows s{torch::empty({rows + 1}, torch::kInt64), torch::empty({nonzero}, torch::kInt64),
               torch::empty({nonzero})};
  int64_t* starts = s.starts.data_ptr<int64_t>();
  int64_t* columns = s.columns.data_ptr<int64_t>();
  float* values = s.values.data_ptr<float>();
  int64_t k = 0;
  for (int64_t i = 0; i < rows; ++i) {
    starts[i] = k;
    for (int64_t j = 0; j < cols; ++j) {
      if (p[i * cols + j] != 0.0f) {
        columns[k] = j;
        values[k++] = p[i * cols + j];
      }
    }
  }
  starts[rows] = k;
  return s;
}

// The sums below run over columns in blocks of 8 vectors of 8 floats, held
// in registers across a row's nonzeros. They are built twice, for AVX2 + FMA
// and for the baseline, and picked by the CPU at run time: the project's code
// is built for any x86-64, where they would be SSE2 only.
using Vec8 = float __attribute__((vector_size(32)));

// out[i, :] = bias + sum over row i's nonzeros of value * w_rows[column, :].
inline __attribute__((always_inline)) void sum_rows_body(int64_t rows, const int64_t* starts, const int64_t* columns,
                                                         const float* values, const float* w_rows, const float* bias,
                                                         int64_t width, float* out) {
  constexpr int64_t kVectors = 8, kBlock = 8 * kVectors;
  for (int64_t i = 0; i < rows; ++i) {
    float* o = out + i * width;
    int64_t c0 = 0;
    for (; c0 + kBlock <= width; c0 += kBlock) {
      Vec8 acc[kVectors];
#pragma GCC unroll 8
      for (int64_t v = 0; v < kVectors; ++v) {
        acc[v] = Vec8{};
        if (bias) std::memcpy(&acc[v], bias + c0 + 8 * v, sizeof(Vec8));
      }
      for (int64_t k = starts[i]; k < starts[i + 1]; ++k) {
        const float* w = w_rows + columns[k] * width + c0;
        const Vec8 value = Vec8{} + values[k];
#pragma GCC unroll 8
        for (int64_t v = 0; v < kVectors; ++v) {
          Vec8 weights;
          std::memcpy(&weights, w + 8 * v, sizeof weights);
          acc[v] += value * weights;
        }
      }
      std::memcpy(o + c0, acc, sizeof acc);
    }
    for (; c0 < width; ++c0) {
      float acc = bias ? bias[c0] : 0.0f;
      for (int64_t k = starts[i]; k < starts[i + 1]; ++k) acc += values[k] * w_rows[columns[k] * width + c0];
      o[c0] = acc;
    }
  }
}

__attribute__((target("avx2,fma"))) void sum_rows_avx2(int64_t rows, const int64_t* starts, const int64_t* columns,
                                                        const float* values, const float* w_rows, const float* bias,
                                                        int64_t width, float* out) {
  sum_rows_body(rows, starts, columns, values, w_rows, bias, width, out);
}

void sum_rows_baseline(int64_t rows, const int64_t* starts, const int64_t* columns, const float* values,
                       const float* w_rows, const float* bias, int64_t width, float* out) {
  sum_rows_body(rows, starts, columns, values, w_rows, bias, width, out);
}

void sum_rows(int64_t rows, const int64_t* starts, const int64_t* columns, const float* values, const float* w_rows,
              const float* bias, int64_t width, float* out) {
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  (avx2 ? sum_rows_avx2 : sum_rows_baseline)(rows, starts, columns, values, w_rows, bias, width, out);
}

// b + x W^T, [rows, 3H], from the nonzeros of x.
torch::Tensor sparse_projection(const SparseRows& x, const torch::Tensor& w, const torch::Tensor& b) {
  const int64_t rows = x.starts.size(0) - 1, width = w.size(0);
  auto out = torch::empty({rows, width});
  const auto w_t = w.t().contiguous();  // [In, 3H]: one row per input
  sum_rows(rows, x.starts.data_ptr<int64_t>(), x.columns.data_ptr<int64_t>(), x.values.data_ptr<float>(),
           w_t.data_ptr<float>(), b.contiguous().data_ptr<float>(), width, out.data_ptr<float>());
  return out;
}

// d^T x, [3H, In], from the nonzeros of x: x's nonzeros by column (a
// counting sort), so that each gradient row is one sum over rows of d.
torch::Tensor sparse_weight_gradient(const SparseRows& x, const torch::Tensor& d, int64_t inputs) {
  const int64_t rows = d.size(0), width = d.size(1), nonzero = x.columns.size(0);
  const int64_t* starts = x.starts.data_ptr<int64_t>();
  const int64_t* columns = x.columns.data_ptr<int64_t>();
  const float* values = x.values.data_ptr<float>();
  std::vector<int64_t> column_starts(inputs + 1, 0), by_column_rows(nonzero);
  std::vector<float> by_column_values(nonzero);
  for (int64_t k = 0; k < nonzero; ++k) ++column_starts[columns[k] + 1];
  for (int64_t j = 0; j < inputs; ++j) column_starts[j + 1] += column_starts[j];
  std::vector<int64_t> next(column_starts.begin(), column_starts.end() - 1);
  for (int64_t i = 0; i < rows; ++i) {
    for (int64_t k = starts[i]; k < starts[i + 1]; ++k) {
      const int64_t slot = next[columns[k]]++;
      by_column_rows[slot] = i;
      by_column_values[slot] = values[k];
    }
  }
  auto grad_t = torch::empty({inputs, width});
  sum_rows(inputs, column_starts.data(), by_column_rows.data(), by_column_values.data(),
           d.contiguous().data_ptr<float>(), nullptr, width, grad_t.data_ptr<float>());
  return grad_t.t();
}

class GruSequence : public torch::autograd::Function<GruSequence> {
 public:
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x_in, const torch::Tensor& h0_in,
                               const torch::Tensor& keep_in, const torch::Tensor& w_ih, const torch::Tensor& w_hh,
                               const torch::Tensor& b_ih, const torch::Tensor& b_hh) {
    const int64_t T = x_in.size(0), B = x_in.size(1), H = w_hh.size(1);
    const auto x = x_in.contiguous().view({T * B, -1});
    const auto keep = keep_in.to(torch::kFloat32).contiguous().view({T * B});
    const float* keeps = keep.data_ptr<float>();
    // gates: r, z, n per step; recurrent: W_hh h + b_hh (its n part is needed
    // by the backward pass); kept: the state each step starts from.
    const SparseRows sparse = sparse_rows(x);
    // [T*B, 3H], the input part until overwritten
    auto gates = sparse.starts.defined() ? sparse_projection(sparse, w_ih, b_ih) : torch::addmm(b_ih, x, w_ih.t());
    auto recurrent = torch::empty({T * B, 3 * H});
    auto kept = torch::empty({T * B, H});
    auto states = torch::empty({T, B, H});
    auto state_rows = states.view({T * B, H});
    torch::Tensor h = h0_in.contiguous();
    for (int64_t t = 0; t < T; ++t) {
      auto kept_t = kept.narrow(0, t * B, B);
      auto recurrent_t = recurrent.narrow(0, t * B, B);
      for (int64_t b = 0; b < B; ++b) {
        Row(kept_t.data_ptr<float>() + b * H, H) = Row(h.data_ptr<float>() + b * H, H) * keeps[t * B + b];
      }
      torch::addmm_out(recurrent_t, b_hh, kept_t, w_hh.t());
      for (int64_t i = t * B; i < (t + 1) * B; ++i) {
        auto r = row(gates, i, 0, H), z = row(gates, i, H, H), n = row(gates, i, 2 * H, H);
        r = (r + row(recurrent, i, 0, H)).logistic();
        z = (z + row(recurrent, i, H, H)).logistic();
        n = (n + r * row(recurrent, i, 2 * H, H)).tanh();
        row(state_rows, i, 0, H) = n + z * (row(kept, i, 0, H) - n);  // (1 - z) n + z h
      }
      h = state_rows.narrow(0, t * B, B);
    }
    ctx->save_for_backward({x, keep, w_ih, w_hh});
    ctx->saved_data["gates"] = gates;
    ctx->saved_data["recurrent"] = recurrent;
    ctx->saved_data["kept"] = kept;
    ctx->saved_data["x_shape"] = x_in.sizes();
    if (sparse.starts.defined()) {
      ctx->saved_data["x_starts"] = sparse.starts;
      ctx->saved_data["x_columns"] = sparse.columns;
      ctx->saved_data["x_values"] = sparse.values;
    }
    return states;
  }

  static variable_list backward(AutogradContext* ctx, variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor &x = saved[0], &keep = saved[1], &w_ih = saved[2], &w_hh = saved[3];
    auto gates = ctx->saved_data["gates"].toTensor();
    auto recurrent = ctx->saved_data["recurrent"].toTensor();
    auto kept = ctx->saved_data["kept"].toTensor();
    const auto grad_states = grad_outputs[0].contiguous();
    const int64_t T = grad_states.size(0), Bn = grad_states.size(1), H = w_hh.size(1), TB = T * Bn;
    auto grad_rows = grad_states.view({TB, H});
    const float* keeps = keep.data_ptr<float>();
    // d_input: the gradient of the input gates' pre-activations; d_recurrent:
    // of W_hh h + b_hh (the same but for n, which r scales).
    auto d_input = torch::empty({TB, 3 * H});
    auto d_recurrent = torch::empty({TB, 3 * H});
    auto d_h = torch::zeros({Bn, H});
    auto d_kept = torch::empty({Bn, H});
    for (int64_t t = T - 1; t >= 0; --t) {
      for (int64_t b = 0; b < Bn; ++b) {
        const int64_t i = t * Bn + b;
        auto dh = row(d_h, b, 0, H);
        dh += row(grad_rows, i, 0, H);
        const auto r = row(gates, i, 0, H), z = row(gates, i, H, H), n = row(gates, i, 2 * H, H);
        const auto hk = row(kept, i, 0, H);
        const Eigen::ArrayXf d_n_pre = dh * (1.0f - z) * (1.0f - n * n);
        const Eigen::ArrayXf d_r_pre = d_n_pre * row(recurrent, i, 2 * H, H) * r * (1.0f - r);
        const Eigen::ArrayXf d_z_pre = dh * (hk - n) * z * (1.0f - z);
        row(d_input, i, 0, H) = d_r_pre;
        row(d_input, i, H, H) = d_z_pre;
        row(d_input, i, 2 * H, H) = d_n_pre;
        row(d_recurrent, i, 0, H) = d_r_pre;
        row(d_recurrent, i, H, H) = d_z_pre;
        row(d_recurrent, i, 2 * H, H) = d_n_pre * r;
        row(d_kept, b, 0, H) = dh * z;
      }
      d_kept.addmm_(d_recurrent.narrow(0, t * Bn, Bn), w_hh);
      for (int64_t b = 0; b < Bn; ++b) row(d_h, b, 0, H) = row(d_kept, b, 0, H) * keeps[t * Bn + b];
    }
    variable_list grads(7);
    if (ctx->needs_input_grad(0)) {
      grads[0] = torch::mm(d_input, w_ih).view(ctx->saved_data["x_shape"].toIntVector());
    }
    if (ctx->needs_input_grad(1)) grads[1] = d_h;
    if (ctx->needs_input_grad(3)) {
      if (ctx->saved_data.count("x_starts")) {
        const SparseRows sparse{ctx->saved_data["x_starts"].toTensor(), ctx->saved_data["x_columns"].toTensor(),
                                ctx->saved_data["x_values"].toTensor()};
        grads[3] = sparse_weight_gradient(sparse, d_input, x.size(1));
      } else {
        grads[3] = torch::mm(d_input.t(), x);
      }
    }
    if (ctx->needs_input_grad(4)) grads[4] = torch::mm(d_recurrent.t(), kept);
    if (ctx->needs_input_grad(5)) grads[5] = d_input.sum(0);
    if (ctx->needs_input_grad(6)) grads[6] = d_recurrent.sum(0);
    return grads;
  }
};

}  // namespace

torch::Tensor gru_sequence(const torch::Tensor& x, const torch::Tensor& h0, const torch::Tensor& keep,
                           const torch::Tensor& w_ih, const torch::Tensor& w_hh, const torch::Tensor& b_ih,
                           const torch::Tensor& b_hh) {
  return GruSequence::apply(x, h0, keep, w_ih, w_hh, b_ih, b_hh);
}

}  // namespace irvic::models
