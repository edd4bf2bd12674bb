#pragma once
// The tiny interface every layer implements. forward() may save what backward() needs on a
// per-layer stack; backward() consumes the most recent saved forward (last in, first out), so a
// layer applied over several recurrent steps back-propagates through them in reverse order.
// Parameter gradients accumulate (+=) until zero_grad().

#include <string>
#include <vector>

#include "evrace/nn/layer_profile.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/nn/tensor.hpp"
#include "evrace/nn/thread_pool.hpp"

namespace evrace::nn {

struct RunOptions {
  bool training = false;  // batch statistics in batch norm (and running-stat updates)
  bool record = false;    // save what backward() needs
  ThreadPool* pool = nullptr;  // null: run on the calling thread
  LayerProfile* profile = nullptr;  // non-null: per-layer wall times are added to it
};

struct Parameter {
  std::string name;
  Matrix* value = nullptr;
  Matrix* grad = nullptr;
};

// State that is not trained by gradients but belongs to the model (batch-norm running stats).
struct Buffer {
  std::string name;
  Matrix* value = nullptr;
};

class Layer {
 public:
  virtual ~Layer() = default;

  virtual std::string name() const = 0;
  // Throws std::invalid_argument naming the layer and the bad shape.
  virtual Tensor forward(const Tensor& input, const RunOptions& run) = 0;
  // Gradient with respect to the input of the most recent recorded forward; throws
  // std::logic_error if there is none.
  virtual Tensor backward(const Tensor& grad_output, const RunOptions& run) = 0;
  virtual std::vector<Parameter> parameters() { return {}; }
  virtual std::vector<Buffer> buffers() { return {}; }
  // Draws the parameters as SPEC.md section 2 prescribes (layers without parameters: nothing).
  virtual void initialize(Random& /*rng*/) {}
  // Drops saved forwards that will not be back-propagated.
  virtual void clear_saved() = 0;
  virtual size_t saved_count() const = 0;

  void zero_grad();
};

}  // namespace evrace::nn
