// The three networks: construction (layer names and sizes), forward/backward wiring, truncated
// BPTT of the recurrent detector, stage-3 weight carry-over.

#include "evrace/nn/models.hpp"

#include <map>
#include <stdexcept>
#include <string>

#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/dense_batch_norm_relu.hpp"
#include "evrace/nn/dense_conv3x3.hpp"
#include "evrace/nn/dense_max_pool3x3s2.hpp"
#include "evrace/nn/linear.hpp"
#include "evrace/nn/relu.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/sparse_to_dense.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"

namespace evrace::nn {

namespace {

int32_t down(int32_t n, const char* what) {
  if (n < 3) {
    throw std::invalid_argument(std::string("model config: the ") + what +
                                " plane shrinks below 3 before the last 3x3/2 step (got " +
                                std::to_string(n) + ")");
  }
  return (n - 3) / 2 + 1;
}

// Four pools and the reduce conv.
int32_t grid_size(int32_t n, const char* what) {
  for (int i = 0; i < 5; ++i) n = down(n, what);
  return n;
}

std::string block_name(int b, const char* layer) {
  return "block" + std::to_string(b + 1) + "." + layer;
}

void build_sparse_backbone(const ModelConfig& c, Sequential& s) {
  int32_t cin = c.input_channels;
  for (int b = 0; b < 5; ++b) {
    const int32_t ch = c.channels[static_cast<size_t>(b)];
    s.add(std::make_unique<SubmanifoldConv3x3>(cin, ch, false, block_name(b, "conv1")));
    s.add(std::make_unique<BatchNormReLU>(ch, block_name(b, "bn1")));
    s.add(std::make_unique<SubmanifoldConv3x3>(ch, ch, false, block_name(b, "conv2")));
    s.add(std::make_unique<BatchNormReLU>(ch, block_name(b, "bn2")));
    if (b < 4) s.add(std::make_unique<SparseMaxPool3x3s2>(block_name(b, "pool")));
    cin = ch;
  }
  s.add(std::make_unique<StridedConv3x3>(cin, c.reduce_channels, false, "reduce.conv"));
  s.add(std::make_unique<BatchNormReLU>(c.reduce_channels, "reduce.bn"));
}

void build_head(const ModelConfig& c, int32_t features, bool sparse_input, Sequential& s) {
  if (sparse_input) s.add(std::make_unique<SparseToDense>("head.to_dense"));
  s.add(std::make_unique<Linear>(features, c.hidden_features, true, "head.fc1"));
  s.add(std::make_unique<ReLU>());
  s.add(std::make_unique<Linear>(c.hidden_features, c.outputs(), true, "head.fc2"));
}

int32_t flat_features(const ModelConfig& c, int32_t channels) {
  return channels * c.grid_rows() * c.grid_cols();
}

// a += b where b lives on a subset of a's active set (a lane reset only removes sites).
void add_on_superset(Tensor& a, const Tensor& b) {
  if (a.sites == b.sites || a.sites->sites() == b.sites->sites()) {
    a.values += b.values;
    return;
  }
  for (int32_t i = 0; i < b.sites->size(); ++i) {
    const Site& s = b.sites->sites()[i];
    const int32_t j = a.sites->find(s.batch, s.row, s.col);
    if (j < 0) throw std::logic_error("recurrent detector: state gradient outside the produced state");
    a.values.row(j) += b.values.row(i);
  }
}

}  // namespace

int32_t ModelConfig::grid_rows() const { return grid_size(rows, "row"); }
int32_t ModelConfig::grid_cols() const { return grid_size(cols, "column"); }

Tensor make_input(int32_t rows, int32_t cols, int32_t batch, std::span<const Site> sites,
                  std::span<const float> features) {
  if (sites.empty()) {
    if (!features.empty()) {
      throw std::invalid_argument("model input: " + std::to_string(features.size()) +
                                  " feature values for 0 sites");
    }
    return make_sparse(ActiveSet::create(rows, cols, batch, {}), Matrix(0, 2));
  }
  if (features.size() % sites.size() != 0) {
    throw std::invalid_argument("model input: " + std::to_string(features.size()) +
                                " feature values is not a multiple of the " +
                                std::to_string(sites.size()) + " sites");
  }
  const auto channels = static_cast<Eigen::Index>(features.size() / sites.size());
  ActiveSetPtr set = ActiveSet::create(rows, cols, batch, std::vector<Site>(sites.begin(), sites.end()));
  Matrix values = Eigen::Map<const Matrix>(features.data(), static_cast<Eigen::Index>(sites.size()), channels);
  return make_sparse(std::move(set), std::move(values));
}

Tensor Sequential::forward(Tensor x, const RunOptions& run) {
  for (auto& layer : layers_) {
    const ProfileScope scope(run.profile, run.profile != nullptr ? layer->name() : std::string());
    x = layer->forward(x, run);
  }
  return x;
}

Tensor Sequential::backward(Tensor grad, const RunOptions& run) {
  for (auto it = layers_.rbegin(); it != layers_.rend(); ++it) {
    const ProfileScope scope(run.profile, run.profile != nullptr ? (*it)->name() + " (backward)" : std::string());
    grad = (*it)->backward(grad, run);
  }
  return grad;
}

std::vector<Parameter> Sequential::parameters() {
  std::vector<Parameter> all;
  for (auto& layer : layers_)
    for (Parameter& p : layer->parameters()) all.push_back(p);
  return all;
}

std::vector<Buffer> Sequential::buffers() {
  std::vector<Buffer> all;
  for (auto& layer : layers_)
    for (Buffer& b : layer->buffers()) all.push_back(b);
  return all;
}

void Sequential::initialize(Random& rng) {
  for (auto& layer : layers_) layer->initialize(rng);
}

void Sequential::clear_saved() {
  for (auto& layer : layers_) layer->clear_saved();
}

int use_half_weights(Sequential& layers) {
  int switched = 0;
  for (const auto& layer : layers.layers()) {
    if (auto* linear = dynamic_cast<Linear*>(layer.get())) switched += linear->use_half_weights() ? 1 : 0;
  }
  return switched;
}

void Model::zero_grad() {
  for (Parameter& p : parameters()) p.grad->setZero();
}

int64_t Model::parameter_count() {
  int64_t n = 0;
  for (const Parameter& p : parameters()) n += p.value->size();
  return n;
}

// ---- SparseVgg ----

SparseVgg::SparseVgg(ModelConfig config) : config_(config) {
  build_sparse_backbone(config_, backbone_);
  build_head(config_, flat_features(config_, config_.reduce_channels), true, head_);
}

Tensor SparseVgg::forward(const Tensor& input, const RunOptions& run) {
  require_sparse(input, config_.input_channels, "sparse_vgg (input)");
  if (input.rows != config_.rows || input.cols != config_.cols) {
    throw std::invalid_argument("sparse_vgg: input plane " + std::to_string(input.rows) + " x " +
                                std::to_string(input.cols) + ", model plane " +
                                std::to_string(config_.rows) + " x " + std::to_string(config_.cols));
  }
  return head_.forward(backbone_.forward(input, run), run);
}

Tensor SparseVgg::backward(const Tensor& grad_output, const RunOptions& run) {
  return backbone_.backward(head_.backward(grad_output, run), run);
}

Tensor SparseVgg::forward(const Tensor& input, RecurrentState& /*state*/, const RunOptions& run) {
  return forward(input, run);
}

std::vector<Tensor> SparseVgg::backward(const std::vector<Tensor>& grad_outputs, const RunOptions& run) {
  if (grad_outputs.size() != 1) {
    throw std::invalid_argument("sparse_vgg backward: one recorded step at a time, got " +
                                std::to_string(grad_outputs.size()) + " output gradients");
  }
  return {backward(grad_outputs[0], run)};
}

Tensor SparseVgg::head_input(const Tensor& input, const RecurrentState& /*state*/, const RunOptions& run) {
  if (run.record) throw std::logic_error("sparse_vgg head_input: eval mode only (run.record is set)");
  return backbone_.forward(input, run);
}

std::vector<Parameter> SparseVgg::parameters() {
  std::vector<Parameter> p = backbone_.parameters();
  for (Parameter& q : head_.parameters()) p.push_back(q);
  return p;
}

std::vector<Buffer> SparseVgg::buffers() { return backbone_.buffers(); }

void SparseVgg::initialize(uint64_t seed) {
  Random rng(seed);
  backbone_.initialize(rng);
  head_.initialize(rng);
}

void SparseVgg::clear_saved() {
  backbone_.clear_saved();
  head_.clear_saved();
}

// ---- RecurrentDetector ----

void RecurrentState::reset_lane(int32_t lane) {
  if (empty()) return;
  if (lane < 0 || lane >= h.sites->batch_size()) {
    throw std::out_of_range("recurrent state: lane " + std::to_string(lane) + " outside the batch of " +
                            std::to_string(h.sites->batch_size()));
  }
  std::vector<Site> kept;
  std::vector<Eigen::Index> rows;
  for (int32_t i = 0; i < h.sites->size(); ++i) {
    if (h.sites->sites()[i].batch != lane) {
      kept.push_back(h.sites->sites()[i]);
      rows.push_back(i);
    }
  }
  Matrix values(static_cast<Eigen::Index>(rows.size()), h.channels);
  for (size_t i = 0; i < rows.size(); ++i) values.row(static_cast<Eigen::Index>(i)) = h.values.row(rows[i]);
  const int32_t channels = h.channels;
  h = make_sparse(ActiveSet::create(h.rows, h.cols, h.sites->batch_size(), std::move(kept)), std::move(values));
  h.channels = channels;
}

RecurrentDetector::RecurrentDetector(ModelConfig config)
    : config_(config), gru_(config.reduce_channels, config.reduce_channels, "gru") {
  build_sparse_backbone(config_, backbone_);
  build_head(config_, flat_features(config_, config_.reduce_channels), true, head_);
}

Tensor RecurrentDetector::forward(const Tensor& input, RecurrentState& state, const RunOptions& run) {
  require_sparse(input, config_.input_channels, "recurrent_detector (input)");
  if (input.rows != config_.rows || input.cols != config_.cols) {
    throw std::invalid_argument("recurrent_detector: input plane " + std::to_string(input.rows) + " x " +
                                std::to_string(input.cols) + ", model plane " +
                                std::to_string(config_.rows) + " x " + std::to_string(config_.cols));
  }
  return gru_and_head(backbone_.forward(input, run), state, run, true);
}

Tensor RecurrentDetector::forward_features(const Tensor& features, RecurrentState& state, const RunOptions& run) {
  require_sparse(features, config_.reduce_channels, "recurrent_detector (backbone features)");
  if (features.rows != config_.grid_rows() || features.cols != config_.grid_cols()) {
    throw std::invalid_argument("recurrent_detector: backbone features on " + std::to_string(features.rows) + " x " +
                                std::to_string(features.cols) + ", model grid " + std::to_string(config_.grid_rows()) +
                                " x " + std::to_string(config_.grid_cols()));
  }
  return gru_and_head(features, state, run, false);
}

Tensor RecurrentDetector::head_input(const Tensor& input, const RecurrentState& state, const RunOptions& run) {
  if (run.record) throw std::logic_error("recurrent_detector head_input: eval mode only (run.record is set)");
  // The new hidden state is the head's input; `state` itself is not touched.
  const Tensor x = backbone_.forward(input, run);
  const Tensor h = state.empty() ? gru_.zero_state(x) : state.h;
  return gru_.step(x, h, run);
}

Tensor RecurrentDetector::gru_and_head(const Tensor& x, RecurrentState& state, const RunOptions& run,
                                       bool through_backbone) {
  const int32_t lanes = x.sites->batch_size();
  if (!state.empty() && (state.h.sites->batch_size() != lanes || state.h.rows != x.rows || state.h.cols != x.cols)) {
    throw std::invalid_argument("recurrent_detector: state has " + std::to_string(state.h.sites->batch_size()) +
                                " lanes on " + std::to_string(state.h.rows) + " x " +
                                std::to_string(state.h.cols) + ", input has " + std::to_string(lanes) + " lanes");
  }
  const Tensor h = state.empty() ? gru_.zero_state(x) : state.h;
  Tensor h_new;
  {
    const ProfileScope scope(run.profile, "gru");
    h_new = gru_.step(x, h, run);
  }
  if (run.record) {
    if (!steps_.empty() && steps_.back().through_backbone != through_backbone) {
      throw std::logic_error("recurrent_detector: forward() and forward_features() steps mixed in one recording");
    }
    steps_.push_back({h.sites, h_new.sites, through_backbone});
  }
  Tensor out = head_.forward(h_new, run);
  state.h = std::move(h_new);
  return out;
}

std::vector<Tensor> RecurrentDetector::backward(const std::vector<Tensor>& grad_outputs, const RunOptions& run) {
  if (grad_outputs.size() != steps_.size()) {
    throw std::invalid_argument("recurrent_detector: " + std::to_string(grad_outputs.size()) +
                                " output gradients for " + std::to_string(steps_.size()) + " recorded steps");
  }
  std::vector<Tensor> grad_inputs(steps_.size());
  Tensor carried;  // gradient w.r.t. the state read by the later step
  for (size_t t = steps_.size(); t-- > 0;) {
    Tensor grad_h = head_.backward(grad_outputs[t], run);
    if (carried.sites) add_on_superset(grad_h, carried);
    ConvGRU::Gradients g;
    {
      const ProfileScope scope(run.profile, "gru (backward)");
      g = gru_.backward(grad_h, run);
    }
    grad_inputs[t] = steps_[t].through_backbone ? backbone_.backward(g.x, run) : std::move(g.x);
    carried = std::move(g.h);
  }
  steps_.clear();
  return grad_inputs;
}

std::vector<Parameter> RecurrentDetector::parameters() {
  std::vector<Parameter> p = backbone_.parameters();
  for (Parameter& q : gru_.parameters()) p.push_back(q);
  for (Parameter& q : head_.parameters()) p.push_back(q);
  return p;
}

std::vector<Buffer> RecurrentDetector::buffers() { return backbone_.buffers(); }

void RecurrentDetector::initialize(uint64_t seed) {
  Random rng(seed);
  backbone_.initialize(rng);
  gru_.initialize(rng);
  head_.initialize(rng);
}

void RecurrentDetector::clear_saved() {
  backbone_.clear_saved();
  gru_.clear_saved();
  head_.clear_saved();
  steps_.clear();
}

// ---- DenseVgg ----

DenseVgg::DenseVgg(ModelConfig config) : config_(config) {
  int32_t cin = config_.input_channels;
  for (int b = 0; b < 5; ++b) {
    const int32_t ch = config_.channels[static_cast<size_t>(b)];
    layers_.add(std::make_unique<DenseConv3x3>(cin, ch, false, DenseConvGeometry::kSame, block_name(b, "conv1")));
    layers_.add(std::make_unique<DenseBatchNormReLU>(ch, block_name(b, "bn1")));
    layers_.add(std::make_unique<DenseConv3x3>(ch, ch, false, DenseConvGeometry::kSame, block_name(b, "conv2")));
    layers_.add(std::make_unique<DenseBatchNormReLU>(ch, block_name(b, "bn2")));
    if (b < 4) layers_.add(std::make_unique<DenseMaxPool3x3s2>(block_name(b, "pool")));
    cin = ch;
  }
  layers_.add(std::make_unique<DenseConv3x3>(cin, config_.reduce_channels, false, DenseConvGeometry::kStride2,
                                             "reduce.conv"));
  layers_.add(std::make_unique<DenseBatchNormReLU>(config_.reduce_channels, "reduce.bn"));
  // The dense map is already channel-major [batch x C*rows*cols]: the flatten is the identity.
  build_head(config_, flat_features(config_, config_.reduce_channels), false, layers_);
}

Tensor DenseVgg::forward(const Tensor& input, const RunOptions& run) {
  if (input.is_sparse() || input.channels != config_.input_channels || input.rows != config_.rows ||
      input.cols != config_.cols) {
    throw std::invalid_argument("dense_vgg: needs a dense " + std::to_string(config_.input_channels) + " x " +
                                std::to_string(config_.rows) + " x " + std::to_string(config_.cols) +
                                " input, got " + (input.is_sparse() ? "sparse " : "dense ") +
                                std::to_string(input.channels) + " x " + std::to_string(input.rows) + " x " +
                                std::to_string(input.cols));
  }
  return layers_.forward(input, run);
}

Tensor DenseVgg::backward(const Tensor& grad_output, const RunOptions& run) {
  return layers_.backward(grad_output, run);
}

std::vector<Parameter> DenseVgg::parameters() { return layers_.parameters(); }
std::vector<Buffer> DenseVgg::buffers() { return layers_.buffers(); }

void DenseVgg::initialize(uint64_t seed) {
  Random rng(seed);
  layers_.initialize(rng);
}

void DenseVgg::clear_saved() { layers_.clear_saved(); }

// ---- stage 3 ----

Tensor WindowNetwork::forward_features(const Tensor& /*features*/, RecurrentState& /*state*/,
                                       const RunOptions& /*run*/) {
  throw std::logic_error(architecture() + ": no separate step from backbone features (has_feature_step() is false)");
}

void carry_over_weights(Model& from, Model& to) {
  std::map<std::string, Matrix*> target;
  for (Parameter& p : to.parameters()) target[p.name] = p.value;
  for (Buffer& b : to.buffers()) target[b.name] = b.value;
  const auto copy = [&](const std::string& name, const Matrix& value) {
    auto it = target.find(name);
    if (it == target.end()) throw std::invalid_argument("carry-over: " + to.architecture() + " has no tensor " + name);
    if (it->second->rows() != value.rows() || it->second->cols() != value.cols()) {
      throw std::invalid_argument("carry-over: tensor " + name + " is " + std::to_string(value.rows()) + " x " +
                                  std::to_string(value.cols()) + " in the " + from.architecture() + " but " +
                                  std::to_string(it->second->rows()) + " x " +
                                  std::to_string(it->second->cols()) + " in the " + to.architecture());
    }
    *it->second = value;
  };
  for (Parameter& p : from.parameters()) copy(p.name, *p.value);
  for (Buffer& b : from.buffers()) copy(b.name, *b.value);
}

}  // namespace evrace::nn
