// The architecture table (architecture_registry.hpp): one line per network.

#include "evrace/nn/architecture_registry.hpp"

#include <stdexcept>
#include <type_traits>

namespace evrace::nn {

namespace {

template <class Network>
Architecture entry(std::string name, std::string description) {
  Architecture a{std::move(name), std::move(description),
                 [](const ModelConfig& c) -> std::unique_ptr<Model> { return std::make_unique<Network>(c); }, {}};
  if constexpr (std::is_base_of_v<WindowNetwork, Network>) {
    a.make_window_network = [](const ModelConfig& c) -> std::unique_ptr<WindowNetwork> {
      return std::make_unique<Network>(c);
    };
  }
  return a;
}

const Architecture* find(const std::string& name) {
  for (const Architecture& a : architectures()) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

}  // namespace

const std::vector<Architecture>& architectures() {
  static const std::vector<Architecture> table{
      entry<RecurrentDetector>("recurrent_detector", "sparse VGG + ConvGRU + YOLO head (the paper's model)"),
      entry<SparseVgg>("sparse_vgg", "sparse VGG + YOLO head, no state (the paper's non-recurrent baseline)"),
      entry<DenseVgg>("dense_vgg", "dense VGG + YOLO head on the dense plane (the paper's dense baseline)"),
  };
  return table;
}

std::string architecture_names(bool window_networks_only) {
  std::string names;
  for (const Architecture& a : architectures()) {
    if (window_networks_only && !a.window_network()) continue;
    names += (names.empty() ? "" : ", ") + a.name;
  }
  return names;
}

std::unique_ptr<Model> make_model(const std::string& architecture, const ModelConfig& config) {
  const Architecture* a = find(architecture);
  if (a == nullptr) {
    throw std::invalid_argument("unknown architecture '" + architecture + "' (" + architecture_names() + ")");
  }
  return a->make(config);
}

std::unique_ptr<WindowNetwork> make_window_network(const std::string& architecture, const ModelConfig& config) {
  const Architecture* a = find(architecture);
  if (a == nullptr) {
    throw std::invalid_argument("unknown architecture '" + architecture + "' (" + architecture_names() + ")");
  }
  if (!a->window_network()) {
    throw std::invalid_argument("architecture '" + architecture +
                                "' is not a window network: it cannot run window by window in the detector or the "
                                "trainer (those run " + architecture_names(true) + ")");
  }
  return a->make_window_network(config);
}

}  // namespace evrace::nn
