// Dense double-precision loops; see dense_reference.hpp.

#include "dense_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace evrace::nn::reference {

Plane::Plane(int batch_, int channels_, int rows_, int cols_)
    : batch(batch_), channels(channels_), rows(rows_), cols(cols_),
      values(static_cast<size_t>(batch_) * channels_ * rows_ * cols_, 0.0),
      mask(static_cast<size_t>(batch_) * rows_ * cols_, 0) {}

Plane from_sparse(const Tensor& t) {
  Plane p(t.sites->batch_size(), t.channels, t.rows, t.cols);
  for (int32_t i = 0; i < t.sites->size(); ++i) {
    const Site& s = t.sites->sites()[i];
    p.set_active(s.batch, s.row, s.col, true);
    for (int c = 0; c < t.channels; ++c) {
      p.at(s.batch, c, s.row, s.col) = t.values(i, c);
    }
  }
  return p;
}

ConvWeight conv_weight(const Matrix& weight, const Matrix* bias, int in_channels) {
  ConvWeight w;
  w.in_channels = in_channels;
  w.out_channels = static_cast<int>(weight.cols());
  for (Eigen::Index r = 0; r < weight.rows(); ++r) {
    for (Eigen::Index c = 0; c < weight.cols(); ++c) {
      w.w.push_back(weight(r, c));
    }
  }
  if (bias != nullptr && bias->size() > 0) {
    for (Eigen::Index c = 0; c < bias->cols(); ++c) w.bias.push_back((*bias)(0, c));
  }
  return w;
}

Plane submanifold_conv3x3(const Plane& in, const ConvWeight& w) {
  Plane out(in.batch, w.out_channels, in.rows, in.cols);
  out.mask = in.mask;
  for (int b = 0; b < in.batch; ++b) {
    for (int r = 0; r < in.rows; ++r) {
      for (int c = 0; c < in.cols; ++c) {
        if (!in.active(b, r, c)) continue;
        for (int o = 0; o < w.out_channels; ++o) {
          double sum = w.bias.empty() ? 0.0 : w.bias[o];
          for (int dr = -1; dr <= 1; ++dr) {
            for (int dc = -1; dc <= 1; ++dc) {
              const int rr = r + dr, cc = c + dc;
              if (rr < 0 || rr >= in.rows || cc < 0 || cc >= in.cols || !in.active(b, rr, cc)) {
                continue;
              }
              const int k = 3 * (dr + 1) + (dc + 1);
              for (int i = 0; i < w.in_channels; ++i) sum += w.at(k, i, o) * in.at(b, i, rr, cc);
            }
          }
          out.at(b, o, r, c) = sum;
        }
      }
    }
  }
  return out;
}

namespace {

// Output mask of the 3x3 stride-2 rule: any active input in the window.
Plane downsampled_plane(const Plane& in, int channels) {
  Plane out(in.batch, channels, (in.rows - 3) / 2 + 1, (in.cols - 3) / 2 + 1);
  for (int b = 0; b < in.batch; ++b) {
    for (int r = 0; r < out.rows; ++r) {
      for (int c = 0; c < out.cols; ++c) {
        bool any = false;
        for (int dr = 0; dr < 3; ++dr) {
          for (int dc = 0; dc < 3; ++dc) any = any || in.active(b, 2 * r + dr, 2 * c + dc);
        }
        out.set_active(b, r, c, any);
      }
    }
  }
  return out;
}

}  // namespace

Plane strided_conv3x3(const Plane& in, const ConvWeight& w) {
  Plane out = downsampled_plane(in, w.out_channels);
  for (int b = 0; b < out.batch; ++b) {
    for (int r = 0; r < out.rows; ++r) {
      for (int c = 0; c < out.cols; ++c) {
        if (!out.active(b, r, c)) continue;
        for (int o = 0; o < w.out_channels; ++o) {
          double sum = w.bias.empty() ? 0.0 : w.bias[o];
          for (int dr = 0; dr < 3; ++dr) {
            for (int dc = 0; dc < 3; ++dc) {
              const int rr = 2 * r + dr, cc = 2 * c + dc;
              if (!in.active(b, rr, cc)) continue;
              for (int i = 0; i < w.in_channels; ++i) {
                sum += w.at(3 * dr + dc, i, o) * in.at(b, i, rr, cc);
              }
            }
          }
          out.at(b, o, r, c) = sum;
        }
      }
    }
  }
  return out;
}

Plane max_pool3x3s2(const Plane& in) {
  Plane out = downsampled_plane(in, in.channels);
  for (int b = 0; b < out.batch; ++b) {
    for (int r = 0; r < out.rows; ++r) {
      for (int c = 0; c < out.cols; ++c) {
        if (!out.active(b, r, c)) continue;
        for (int ch = 0; ch < in.channels; ++ch) {
          double best = -std::numeric_limits<double>::infinity();
          for (int dr = 0; dr < 3; ++dr) {
            for (int dc = 0; dc < 3; ++dc) {
              if (in.active(b, 2 * r + dr, 2 * c + dc)) {
                best = std::max(best, in.at(b, ch, 2 * r + dr, 2 * c + dc));
              }
            }
          }
          out.at(b, ch, r, c) = best;
        }
      }
    }
  }
  return out;
}

Plane batch_norm_relu(const Plane& in, const std::vector<double>& gamma,
                      const std::vector<double>& beta, std::vector<double>& running_mean,
                      std::vector<double>& running_var, bool training) {
  Plane out(in.batch, in.channels, in.rows, in.cols);
  out.mask = in.mask;
  size_t n = 0;
  for (uint8_t m : in.mask) n += m;
  for (int ch = 0; ch < in.channels; ++ch) {
    double mean = running_mean[ch];
    double var = running_var[ch];
    if (training && n > 0) {
      double sum = 0.0;
      for (int b = 0; b < in.batch; ++b)
        for (int r = 0; r < in.rows; ++r)
          for (int c = 0; c < in.cols; ++c)
            if (in.active(b, r, c)) sum += in.at(b, ch, r, c);
      mean = sum / static_cast<double>(n);
      double sq = 0.0;
      for (int b = 0; b < in.batch; ++b)
        for (int r = 0; r < in.rows; ++r)
          for (int c = 0; c < in.cols; ++c)
            if (in.active(b, r, c)) sq += (in.at(b, ch, r, c) - mean) * (in.at(b, ch, r, c) - mean);
      var = sq / static_cast<double>(n);
      const double unbiased = n > 1 ? sq / static_cast<double>(n - 1) : var;
      running_mean[ch] = 0.99 * running_mean[ch] + 0.01 * mean;
      running_var[ch] = 0.99 * running_var[ch] + 0.01 * unbiased;
    }
    for (int b = 0; b < in.batch; ++b)
      for (int r = 0; r < in.rows; ++r)
        for (int c = 0; c < in.cols; ++c)
          if (in.active(b, r, c)) {
            const double y = (in.at(b, ch, r, c) - mean) / std::sqrt(var + 1e-4) * gamma[ch] + beta[ch];
            out.at(b, ch, r, c) = y > 0.0 ? y : 0.0;
          }
  }
  return out;
}

std::vector<std::vector<double>> sparse_to_dense(const Plane& in) {
  std::vector<std::vector<double>> out(static_cast<size_t>(in.batch));
  for (int b = 0; b < in.batch; ++b) {
    for (int ch = 0; ch < in.channels; ++ch)
      for (int r = 0; r < in.rows; ++r)
        for (int c = 0; c < in.cols; ++c)
          out[b].push_back(in.active(b, r, c) ? in.at(b, ch, r, c) : 0.0);
  }
  return out;
}

std::vector<std::vector<double>> linear(const std::vector<std::vector<double>>& x,
                                        const std::vector<double>& weight,
                                        const std::vector<double>& bias, int out_features) {
  std::vector<std::vector<double>> y;
  for (const auto& row : x) {
    std::vector<double> out(static_cast<size_t>(out_features), 0.0);
    for (int o = 0; o < out_features; ++o) {
      double sum = bias.empty() ? 0.0 : bias[o];
      for (size_t i = 0; i < row.size(); ++i) sum += row[i] * weight[i * out_features + o];
      out[o] = sum;
    }
    y.push_back(out);
  }
  return y;
}

}  // namespace evrace::nn::reference

namespace evrace::nn::reference {

Plane from_dense(const Tensor& t) {
  Plane p(static_cast<int>(t.values.rows()), t.channels, t.rows, t.cols);
  std::fill(p.mask.begin(), p.mask.end(), uint8_t{1});
  for (int b = 0; b < p.batch; ++b)
    for (int c = 0; c < p.channels; ++c)
      for (int r = 0; r < p.rows; ++r)
        for (int col = 0; col < p.cols; ++col)
          p.at(b, c, r, col) = t.values(b, (static_cast<Eigen::Index>(c) * p.rows + r) * p.cols + col);
  return p;
}

Plane dense_conv3x3(const Plane& in, const ConvWeight& w, int stride, int pad) {
  const int out_rows = (in.rows + 2 * pad - 3) / stride + 1;
  const int out_cols = (in.cols + 2 * pad - 3) / stride + 1;
  Plane out(in.batch, w.out_channels, out_rows, out_cols);
  std::fill(out.mask.begin(), out.mask.end(), uint8_t{1});
  for (int b = 0; b < in.batch; ++b)
    for (int o = 0; o < w.out_channels; ++o)
      for (int r = 0; r < out_rows; ++r)
        for (int c = 0; c < out_cols; ++c) {
          double sum = w.bias.empty() ? 0.0 : w.bias[o];
          for (int kr = 0; kr < 3; ++kr)
            for (int kc = 0; kc < 3; ++kc) {
              const int rr = stride * r + kr - pad, cc = stride * c + kc - pad;
              if (rr < 0 || rr >= in.rows || cc < 0 || cc >= in.cols) continue;
              for (int i = 0; i < w.in_channels; ++i) sum += w.at(3 * kr + kc, i, o) * in.at(b, i, rr, cc);
            }
          out.at(b, o, r, c) = sum;
        }
  return out;
}

Plane dense_max_pool3x3s2(const Plane& in) {
  const int out_rows = (in.rows - 3) / 2 + 1, out_cols = (in.cols - 3) / 2 + 1;
  Plane out(in.batch, in.channels, out_rows, out_cols);
  std::fill(out.mask.begin(), out.mask.end(), uint8_t{1});
  for (int b = 0; b < in.batch; ++b)
    for (int ch = 0; ch < in.channels; ++ch)
      for (int r = 0; r < out_rows; ++r)
        for (int c = 0; c < out_cols; ++c) {
          double best = in.at(b, ch, 2 * r, 2 * c);
          for (int kr = 0; kr < 3; ++kr)
            for (int kc = 0; kc < 3; ++kc) best = std::max(best, in.at(b, ch, 2 * r + kr, 2 * c + kc));
          out.at(b, ch, r, c) = best;
        }
  return out;
}

Plane conv_gru(const Plane& x, const Plane& h, const GruWeights& w) {
  const int cx = x.channels, ch = h.channels;
  Plane xh(x.batch, cx + ch, x.rows, x.cols);
  for (size_t i = 0; i < xh.mask.size(); ++i) xh.mask[i] = x.mask[i] | h.mask[i];
  for (int b = 0; b < x.batch; ++b)
    for (int r = 0; r < x.rows; ++r)
      for (int c = 0; c < x.cols; ++c) {
        for (int k = 0; k < cx; ++k) xh.at(b, k, r, c) = x.active(b, r, c) ? x.at(b, k, r, c) : 0.0;
        for (int k = 0; k < ch; ++k) xh.at(b, cx + k, r, c) = h.active(b, r, c) ? h.at(b, k, r, c) : 0.0;
      }
  const Plane zp = submanifold_conv3x3(xh, w.z);
  const Plane rp = submanifold_conv3x3(xh, w.r);
  Plane xrh = xh;
  const auto sig = [](double v) { return 1.0 / (1.0 + std::exp(-v)); };
  for (int b = 0; b < x.batch; ++b)
    for (int r = 0; r < x.rows; ++r)
      for (int c = 0; c < x.cols; ++c)
        for (int k = 0; k < ch; ++k) xrh.at(b, cx + k, r, c) *= sig(rp.at(b, k, r, c));
  const Plane cp = submanifold_conv3x3(xrh, w.c);
  Plane out(x.batch, ch, x.rows, x.cols);
  out.mask = xh.mask;
  for (int b = 0; b < x.batch; ++b)
    for (int r = 0; r < x.rows; ++r)
      for (int c = 0; c < x.cols; ++c)
        if (out.active(b, r, c))
          for (int k = 0; k < ch; ++k) {
            const double z = sig(zp.at(b, k, r, c));
            out.at(b, k, r, c) = (1.0 - z) * xh.at(b, cx + k, r, c) + z * std::tanh(cp.at(b, k, r, c));
          }
  return out;
}

}  // namespace evrace::nn::reference
