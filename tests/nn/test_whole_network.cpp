// The whole recurrent detector at tiny channel counts (same layer structure as the paper's) over
// three recurrent steps, with a lane reset before the third and the YOLO loss summed over the
// steps: forward against the chained double references, and truncated-BPTT gradients of the
// input and of parameters in every part (backbone conv, batch norm, GRU, head) against central
// differences of the reference chain.

#include <gtest/gtest.h>

#include <cmath>

#include "dense_reference.hpp"
#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/linear.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "evrace/nn/yolo.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using Rows = std::vector<std::vector<double>>;

// The detector's weights in double, as the reference chain consumes them.
struct ReferenceNet {
  enum class Kind { kSubmanifold, kStrided, kBatchNorm, kPool };
  struct Op {
    Kind kind;
    reference::ConvWeight w;
    std::vector<double> gamma, beta;
  };
  std::vector<Op> backbone;
  reference::GruWeights gru;
  std::vector<double> fc1_w, fc1_b, fc2_w, fc2_b;
  int fc1_out = 0, fc2_out = 0;
};

std::vector<double> flat(const Matrix& m) {
  std::vector<double> v;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  return v;
}

ReferenceNet reference_of(RecurrentDetector& model) {
  ReferenceNet net;
  for (const auto& layer : model.backbone().layers()) {
    if (auto* s = dynamic_cast<SubmanifoldConv3x3*>(layer.get())) {
      net.backbone.push_back({ReferenceNet::Kind::kSubmanifold, reference::conv_weight(s->weight(), nullptr, s->in_channels()), {}, {}});
    } else if (auto* t = dynamic_cast<StridedConv3x3*>(layer.get())) {
      net.backbone.push_back({ReferenceNet::Kind::kStrided, reference::conv_weight(t->weight(), nullptr, t->in_channels()), {}, {}});
    } else if (auto* b = dynamic_cast<BatchNormReLU*>(layer.get())) {
      net.backbone.push_back({ReferenceNet::Kind::kBatchNorm, {}, flat(b->gamma()), flat(b->beta())});
    } else if (dynamic_cast<SparseMaxPool3x3s2*>(layer.get()) != nullptr) {
      net.backbone.push_back({ReferenceNet::Kind::kPool, {}, {}, {}});
    } else {
      ADD_FAILURE() << "unexpected backbone layer " << layer->name();
    }
  }
  ConvGRU& g = model.gru();
  const int gin = g.update_gate().in_channels();
  net.gru = {reference::conv_weight(g.update_gate().weight(), &g.update_gate().bias(), gin),
             reference::conv_weight(g.reset_gate().weight(), &g.reset_gate().bias(), gin),
             reference::conv_weight(g.candidate().weight(), &g.candidate().bias(), gin)};
  auto* fc1 = dynamic_cast<Linear*>(model.head().layers()[1].get());
  auto* fc2 = dynamic_cast<Linear*>(model.head().layers()[3].get());
  net.fc1_w = flat(fc1->weight());
  net.fc1_b = flat(fc1->bias());
  net.fc2_w = flat(fc2->weight());
  net.fc2_b = flat(fc2->bias());
  net.fc1_out = static_cast<int>(fc1->weight().cols());
  net.fc2_out = static_cast<int>(fc2->weight().cols());
  return net;
}

// One recurrent step of the reference chain (batch norm in training mode).
Rows reference_step(const ReferenceNet& net, const reference::Plane& x, reference::Plane& h) {
  reference::Plane p = x;
  for (const ReferenceNet::Op& op : net.backbone) {
    switch (op.kind) {
      case ReferenceNet::Kind::kSubmanifold: p = reference::submanifold_conv3x3(p, op.w); break;
      case ReferenceNet::Kind::kStrided: p = reference::strided_conv3x3(p, op.w); break;
      case ReferenceNet::Kind::kPool: p = reference::max_pool3x3s2(p); break;
      case ReferenceNet::Kind::kBatchNorm: {
        std::vector<double> mean(op.gamma.size(), 0.0), var(op.gamma.size(), 1.0);
        p = reference::batch_norm_relu(p, op.gamma, op.beta, mean, var, true);
        break;
      }
    }
  }
  h = reference::conv_gru(p, h, net.gru);
  Rows hidden = reference::linear(reference::sparse_to_dense(h), net.fc1_w, net.fc1_b, net.fc1_out);
  for (auto& row : hidden)
    for (double& v : row) v = std::max(v, 0.0);
  return reference::linear(hidden, net.fc2_w, net.fc2_b, net.fc2_out);
}

Eigen::MatrixXd to_matrix(const Rows& rows) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < rows[r].size(); ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  return m;
}

TEST(WholeNetwork, GivenTinyDetectorOverThreeStepsWithLaneReset_WhenBpttWithYoloLoss_ThenGradientsMatchFiniteDifferences) {
  ModelConfig config;
  config.rows = 63;  // grid 1 x 2
  config.cols = 95;
  config.channels = {2, 3, 3, 4, 4};
  config.reduce_channels = 4;
  config.hidden_features = 6;
  RecurrentDetector model(config);
  model.initialize(17);
  Random rng(18);
  for (SubmanifoldConv3x3* gate : {&model.gru().update_gate(), &model.gru().reset_gate(), &model.gru().candidate()})
    gate->bias() = testing::random_matrix(rng, 1, 4, 0.3);
  YoloGeometry geometry;
  geometry.plane_rows = 63;
  geometry.plane_cols = 95;
  geometry.grid_rows = config.grid_rows();
  geometry.grid_cols = config.grid_cols();
  ASSERT_EQ(geometry.outputs(), config.outputs());

  std::vector<Tensor> xs;
  for (int t = 0; t < 3; ++t) xs.push_back(testing::random_sparse(rng, 2, 63, 95, 2, 0.08));
  const std::vector<std::vector<std::vector<Box>>> truth{
      {{{10, 20, 30, 40}}, {}}, {{{12, 22, 30, 40}}, {{30, 50, 20, 30}}}, {{}, {{5, 5, 50, 80}}}};

  ThreadPool pool(2);
  RunOptions run;
  run.training = run.record = true;
  run.pool = &pool;
  RecurrentState state;
  std::vector<Tensor> outputs, grads;
  for (int t = 0; t < 3; ++t) {
    if (t == 2) state.reset_lane(1);
    outputs.push_back(model.forward(xs[static_cast<size_t>(t)], state, run));
    const YoloLoss l = yolo_loss(outputs.back().values.cast<double>(), truth[static_cast<size_t>(t)], geometry);
    grads.push_back(make_dense(l.gradient.cast<float>(), config.outputs(), 1, 1));
  }
  EXPECT_EQ(model.recorded_steps(), 3U);
  model.zero_grad();
  const std::vector<Tensor> grad_x = model.backward(grads, run);
  EXPECT_EQ(model.recorded_steps(), 0U);

  ReferenceNet net = reference_of(model);
  std::vector<reference::Plane> planes;
  for (const Tensor& x : xs) planes.push_back(reference::from_sparse(x));
  const auto chain = [&](bool check_outputs) {
    reference::Plane h(2, 4, geometry.grid_rows, geometry.grid_cols);
    double loss = 0.0;
    for (size_t t = 0; t < 3; ++t) {
      if (t == 2) {
        for (int r = 0; r < h.rows; ++r)
          for (int c = 0; c < h.cols; ++c) h.set_active(1, r, c, false);
      }
      const Eigen::MatrixXd out = to_matrix(reference_step(net, planes[t], h));
      if (check_outputs) {
        for (Eigen::Index b = 0; b < out.rows(); ++b)
          for (Eigen::Index j = 0; j < out.cols(); ++j)
            EXPECT_NEAR(outputs[t].values(b, j), out(b, j), 1e-4 * (1.0 + std::abs(out(b, j)))) << "step " << t;
      }
      loss += yolo_loss(out, truth[t], geometry).total;
    }
    return loss;
  };
  chain(true);
  const auto loss = [&] { return chain(false); };
  constexpr double kTol = 5e-3;

  // The input of the first step: its gradient flows through all three steps of the GRU.
  int checked = 0;
  for (int32_t i = 0; i < xs[0].sites->size(); i += 37) {
    const Site& s = xs[0].sites->sites()[i];
    for (int c = 0; c < 2; ++c) {
      testing::expect_gradient(grad_x[0].values(i, c), testing::central_difference(planes[0].at(s.batch, c, s.row, s.col), loss),
                               kTol, "step-0 input site " + std::to_string(i));
      ++checked;
    }
  }
  EXPECT_GT(checked, 10);
  // Parameters: first conv, one batch norm, the GRU gates, both FCs.
  std::vector<Parameter> params = model.parameters();
  const auto param = [&](const std::string& name) -> Matrix& {
    for (Parameter& p : params)
      if (p.name == name) return *p.grad;
    ADD_FAILURE() << "no parameter " << name;
    return *params[0].grad;
  };
  for (size_t j = 0; j < net.backbone[0].w.w.size(); j += 3)
    testing::expect_gradient(param("block1.conv1.weight").data()[j], testing::central_difference(net.backbone[0].w.w[j], loss),
                             kTol, "block1.conv1.weight " + std::to_string(j));
  for (size_t c = 0; c < net.backbone[1].gamma.size(); ++c) {
    testing::expect_gradient(param("block1.bn1.gamma")(0, static_cast<Eigen::Index>(c)),
                             testing::central_difference(net.backbone[1].gamma[c], loss), kTol, "block1.bn1.gamma");
    testing::expect_gradient(param("block1.bn1.beta")(0, static_cast<Eigen::Index>(c)),
                             testing::central_difference(net.backbone[1].beta[c], loss), kTol, "block1.bn1.beta");
  }
  for (size_t j = 0; j < net.gru.z.w.size(); j += 23) {
    testing::expect_gradient(param("gru.update.weight").data()[j], testing::central_difference(net.gru.z.w[j], loss), kTol,
                             "gru z " + std::to_string(j));
    testing::expect_gradient(param("gru.reset.weight").data()[j], testing::central_difference(net.gru.r.w[j], loss), kTol,
                             "gru r " + std::to_string(j));
    testing::expect_gradient(param("gru.candidate.weight").data()[j], testing::central_difference(net.gru.c.w[j], loss),
                             kTol, "gru c " + std::to_string(j));
  }
  for (size_t j = 0; j < net.fc1_w.size(); j += 5)
    testing::expect_gradient(param("head.fc1.weight").data()[j], testing::central_difference(net.fc1_w[j], loss), kTol,
                             "fc1 " + std::to_string(j));
  for (size_t j = 0; j < net.fc2_b.size(); ++j)
    testing::expect_gradient(param("head.fc2.bias").data()[j], testing::central_difference(net.fc2_b[j], loss), kTol,
                             "fc2 bias " + std::to_string(j));
}

}  // namespace
}  // namespace evrace::nn
