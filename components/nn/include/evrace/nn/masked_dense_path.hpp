#pragma once
// The SAME RecurrentDetector (same layers, same weights, same batch-norm running statistics)
// evaluated on full dense planes: every 3x3 convolution is computed at every pixel of its plane
// (zero padding), then the result is masked to the active set that the sparse path would have,
// so submanifold semantics are reproduced exactly. It is the fair dense baseline for the sparse
// engine (`evrace bench detector`) and an independent check of it (same outputs within float
// rounding; tested). Inference only (batch norm uses the running statistics).
//
// Masks follow SPEC.md section 2: a submanifold conv keeps its input's mask; a 3x3 stride-2 step
// (pool, reduce conv) is active iff any input in its window is; max pooling of a zero-filled
// post-ReLU map equals the max over the active inputs; the GRU runs on the union of the masks of
// x and h.

#include <cstdint>

#include "evrace/nn/models.hpp"

namespace evrace::nn {

struct DensePathStats {
  double multiply_adds = 0;  // actually computed by the dense convolutions and the head
};

// Runs one window per lane (the input is sparse, like RecurrentDetector::forward's) and
// advances `state` exactly as the sparse forward would (h' on the union of the active sets).
// Returns [batch x outputs]. Throws std::invalid_argument for run.training or run.record (not
// supported), or for an input that does not fit the model (same checks as the sparse forward).
Tensor masked_dense_forward(RecurrentDetector& model, const Tensor& input, RecurrentState& state,
                            const RunOptions& run, DensePathStats* stats = nullptr);

}  // namespace evrace::nn
