// Model files: fp32 and fp16 round trips, and clear errors for every kind of mismatch.

#include <gtest/gtest.h>

#include <filesystem>
#include <cstring>
#include <fstream>
#include <unistd.h>

#include "evrace/nn/half.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::nn {
namespace {

ModelConfig tiny() {
  ModelConfig c;
  c.rows = 63;
  c.cols = 95;
  c.channels = {2, 3, 3, 4, 4};
  c.reduce_channels = 4;
  c.hidden_features = 6;
  return c;
}

class ModelFile : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = std::filesystem::temp_directory_path() /
                               ("evrace_nn_model_file_" + std::to_string(::getpid()));
  void SetUp() override { std::filesystem::create_directories(dir_); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string error_of(const std::filesystem::path& p, Model& m) {
    try {
      load_model(p, m);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  }
  std::string bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void write(const std::filesystem::path& p, const std::string& b) {
    std::ofstream out(p, std::ios::binary);
    out << b;
  }
};

TEST_F(ModelFile, GivenSavedFp32Model_WhenLoaded_ThenEveryParameterAndBufferIsIdentical) {
  RecurrentDetector a(tiny()), b(tiny());
  a.initialize(1);
  b.initialize(2);
  a.buffers()[0].value->setConstant(0.25F);  // a running mean
  const auto path = dir_ / "m.evnn";
  save_model(path, a);
  const ModelFileHeader h = read_model_header(path);
  EXPECT_EQ(h.architecture, "recurrent_detector");
  EXPECT_EQ(h.config.reduce_channels, 4);
  EXPECT_EQ(h.tensors.size(), a.parameters().size() + a.buffers().size());
  load_model(path, b);
  for (size_t i = 0; i < a.parameters().size(); ++i)
    EXPECT_EQ(*a.parameters()[i].value, *b.parameters()[i].value) << a.parameters()[i].name;
  for (size_t i = 0; i < a.buffers().size(); ++i) EXPECT_EQ(*a.buffers()[i].value, *b.buffers()[i].value);
}

TEST_F(ModelFile, GivenFp16Storage_WhenLoaded_ThenParametersRoundedToNearestHalfAndFileSmaller) {
  SparseVgg a(tiny()), b(tiny());
  a.initialize(3);
  save_model(dir_ / "a32.evnn", a);
  save_model(dir_ / "a16.evnn", a, StorageType::kFloat16);
  EXPECT_LT(std::filesystem::file_size(dir_ / "a16.evnn"), std::filesystem::file_size(dir_ / "a32.evnn"));
  load_model(dir_ / "a16.evnn", b);
  for (size_t i = 0; i < a.parameters().size(); ++i) {
    const Matrix& x = *a.parameters()[i].value;
    const Matrix& y = *b.parameters()[i].value;
    for (Eigen::Index k = 0; k < x.size(); ++k) ASSERT_EQ(y.data()[k], half_to_float(float_to_half(x.data()[k])));
  }
}

TEST_F(ModelFile, GivenFileOfAnotherArchitecture_WhenLoaded_ThenErrorNamesFileAndBothNames) {
  SparseVgg vgg(tiny());
  vgg.initialize(4);
  const auto path = dir_ / "vgg.evnn";
  save_model(path, vgg);
  RecurrentDetector det(tiny());
  const std::string e = error_of(path, det);
  EXPECT_NE(e.find(path.string()), std::string::npos) << e;
  EXPECT_NE(e.find("architecture 'sparse_vgg', the model is 'recurrent_detector'"), std::string::npos) << e;
}

TEST_F(ModelFile, GivenOtherHyperParameters_WhenLoaded_ThenErrorNamesTheHyperParameter) {
  SparseVgg vgg(tiny());
  save_model(dir_ / "v.evnn", vgg);
  ModelConfig c = tiny();
  c.hidden_features = 7;
  SparseVgg other(c);
  const std::string e = error_of(dir_ / "v.evnn", other);
  EXPECT_NE(e.find("hyper-parameter 'hidden_features' is 6 in the file, the model has 7"), std::string::npos) << e;
}

TEST_F(ModelFile, GivenCorruptedOrTruncatedFiles_WhenLoaded_ThenChecksumTruncationAndMagicErrors) {
  SparseVgg vgg(tiny()), target(tiny());
  vgg.initialize(5);
  target.initialize(6);
  const Matrix before = *target.parameters()[0].value;
  const auto path = dir_ / "v.evnn";
  save_model(path, vgg);
  const std::string good = bytes(path);

  std::string flipped = good;
  flipped[good.size() - 20] = static_cast<char>(flipped[good.size() - 20] ^ 0x01);
  write(dir_ / "flip.evnn", flipped);
  EXPECT_NE(error_of(dir_ / "flip.evnn", target).find("checksum mismatch"), std::string::npos);

  write(dir_ / "short.evnn", good.substr(0, good.size() - 100));
  EXPECT_NE(error_of(dir_ / "short.evnn", target).find("truncated"), std::string::npos);
  write(dir_ / "header.evnn", good.substr(0, 30));
  EXPECT_NE(error_of(dir_ / "header.evnn", target).find("truncated at offset"), std::string::npos);

  write(dir_ / "long.evnn", good + "x");
  EXPECT_NE(error_of(dir_ / "long.evnn", target).find("unexpected bytes"), std::string::npos);

  std::string magic = good;
  magic[0] = 'X';
  write(dir_ / "magic.evnn", magic);
  EXPECT_NE(error_of(dir_ / "magic.evnn", target).find("bad magic"), std::string::npos);

  EXPECT_NE(error_of(dir_ / "missing.evnn", target).find("cannot open"), std::string::npos);
  EXPECT_EQ(*target.parameters()[0].value, before);  // unchanged after every failure
}

TEST_F(ModelFile, GivenTensorOfWrongShape_WhenLoaded_ThenErrorNamesTensorAndShapes) {
  // Same hyper-parameters and names, one tensor reshaped: write a file by hand from a good one by
  // editing the first tensor's rows/cols in the table (18 x 2 -> 2 x 18; the payload size stays).
  SparseVgg vgg(tiny());
  const auto path = dir_ / "v.evnn";
  save_model(path, vgg);
  std::string b = bytes(path);
  const std::string name = "block1.conv1.weight";
  const size_t at = b.find(name) + name.size() + 4;  // after the name and the dtype
  int64_t rows = 0, cols = 0;
  std::memcpy(&rows, b.data() + at, 8);
  std::memcpy(&cols, b.data() + at + 8, 8);
  ASSERT_EQ(rows, 18);
  ASSERT_EQ(cols, 2);
  std::swap(rows, cols);
  std::memcpy(b.data() + at, &rows, 8);
  std::memcpy(b.data() + at + 8, &cols, 8);
  write(dir_ / "shape.evnn", b);
  SparseVgg target(tiny());
  const std::string e = error_of(dir_ / "shape.evnn", target);
  EXPECT_NE(e.find("tensor 'block1.conv1.weight' is 2 x 18 in the file, the model needs 18 x 2"), std::string::npos)
      << e;
}

}  // namespace
}  // namespace evrace::nn
