#pragma once
// The architectures a model file can name, in one table (architectures.cpp): a new network is
// its own file plus one registration line there; the detector, the trainer and the tools find
// it by name and use it through the Model / WindowNetwork interfaces.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "evrace/nn/models.hpp"

namespace evrace::nn {

struct Architecture {
  std::string name;         // as in model files: "recurrent_detector"
  std::string description;  // one line for --help and errors
  std::function<std::unique_ptr<Model>(const ModelConfig&)> make;
  // Set only for a WindowNetwork (it can run in the detector and be trained window by window).
  std::function<std::unique_ptr<WindowNetwork>(const ModelConfig&)> make_window_network;
  bool window_network() const { return static_cast<bool>(make_window_network); }
};

// Every registered architecture, in registration order.
const std::vector<Architecture>& architectures();
// "recurrent_detector, sparse_vgg, dense_vgg" (all, or only the window networks).
std::string architecture_names(bool window_networks_only = false);

// The model an architecture name denotes, built with `config` (uninitialised). Throws
// std::invalid_argument listing the names otherwise.
std::unique_ptr<Model> make_model(const std::string& architecture, const ModelConfig& config);
// The same for a window network; throws std::invalid_argument naming the architecture and the
// window networks when it is not one (dense_vgg takes a dense plane).
std::unique_ptr<WindowNetwork> make_window_network(const std::string& architecture, const ModelConfig& config);

}  // namespace evrace::nn
