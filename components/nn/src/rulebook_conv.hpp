#pragma once
// Gather-GEMM-scatter kernels for a 3x3 convolution driven by a rulebook, shared by the
// submanifold and the strided convolution. Weight layout [9*Cin x Cout]: block k (rows
// k*Cin .. k*Cin+Cin-1) is W[k], the Cin x Cout matrix of offset k.
//
// Few channels (see use_im2col) gather all 9 offsets into one [sites x 9*C] matrix and run one GEMM.
//
// Determinism: forward and input-gradient work is split into chunks of a fixed number of sites
// (not a fixed number of chunks), each output row is summed in offset order 0..8, and the
// weight gradient is one task per offset. So results do not depend on the thread count.
// Small planes (fewer than kFewSiteTasks site chunks: blocks 4-5, the reduce conv and the GRU of
// the paper network) are also split into fixed blocks of kChannelBlock output channels so a
// second thread has work; the split depends on the shapes only, never on the thread count.

#include "evrace/nn/rulebook.hpp"
#include "evrace/nn/tensor.hpp"
#include "evrace/nn/thread_pool.hpp"

namespace evrace::nn::detail {

inline constexpr int64_t kSitesPerTask = 256;
inline constexpr int kFewSiteTasks = 4;
inline constexpr Eigen::Index kChannelBlock = 64;
// At most this many channels read per site (Cin forward, Cout for the input gradient): fused
// im2col GEMM (block 1's Cin = 2: nine K = 2 GEMMs and scatters cost more than the zero rows).
inline constexpr Eigen::Index kIm2colMaxChannels = 4;
bool use_im2col(Eigen::Index read_channels);

// The channel block width for a kernel with `site_tasks` site chunks and `channels` outputs.
Eigen::Index channel_block(int site_tasks, Eigen::Index channels);

// out = bias (or 0) + sum_k gather(in, in_idx[k]) * W[k], scattered to out_idx[k].
void rulebook_conv_forward(const Rulebook& rules, const Matrix& in, const Matrix& weight,
                           const Matrix* bias, Matrix& out, ThreadPool* pool);
// grad_in = sum_k gather(grad_out, out_idx[k]) * W[k]^T, scattered to in_idx[k] (overwrites).
void rulebook_conv_backward_input(const Rulebook& rules, const Matrix& grad_out,
                                  const Matrix& weight, Matrix& grad_in, ThreadPool* pool);
// grad_weight[k] += gather(in, in_idx[k])^T * gather(grad_out, out_idx[k]).
void rulebook_conv_backward_weight(const Rulebook& rules, const Matrix& in,
                                   const Matrix& grad_out, Matrix& grad_weight, ThreadPool* pool);

}  // namespace evrace::nn::detail
