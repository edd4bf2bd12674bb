#pragma once
// Model files (".evnn"): architecture, hyper-parameters, named tensors, checksum. Layout
// (little-endian; strings are u32 length + bytes):
//   magic "EVRNNMOD" (8 bytes) | u32 format version (2; 1 is read too) | string architecture
//   | u32 hyper-parameter count, each: string name, i64 value
//       (rows, cols, input_channels, channels1..channels5, reduce_channels, hidden_features,
//        boxes_per_cell, classes)
//   | version 2 only: u32 metadata count, each: string key, string value (sorted by key, unique;
//       what the model expects of its caller: window size, plane mapping, sensor, thresholds,
//       label policy, training recipe and data; detector/model_contract.hpp reads them)
//   | u32 tensor count, each: string name, u32 dtype (0 = fp32, 1 = fp16), i64 rows, i64 cols
//   | payload: the tensors in table order, row-major, 4 (fp32) or 2 (fp16) bytes per value
//   | u64 FNV-1a 64 checksum of every byte before it (header and payload).
// Tensors: the model's parameters then its buffers (batch-norm running statistics), in the
// model's order and with its names. fp16 storage (round to nearest even) applies to parameters;
// buffers always stay fp32.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "evrace/nn/models.hpp"

namespace evrace::nn {

enum class StorageType : uint32_t { kFloat32 = 0, kFloat16 = 1 };

struct ModelFileTensor {
  std::string name;
  StorageType dtype = StorageType::kFloat32;
  int64_t rows = 0;
  int64_t cols = 0;
};

using ModelMetadata = std::map<std::string, std::string>;

struct ModelFileHeader {
  uint32_t format_version = 0;
  std::string architecture;
  ModelConfig config;
  ModelMetadata metadata;  // empty for a version-1 file
  std::vector<ModelFileTensor> tensors;
};

inline constexpr uint32_t kModelFormatVersion = 2;

// Throws std::runtime_error naming the file if it cannot be written.
void save_model(const std::filesystem::path& path, Model& model,
                StorageType parameters = StorageType::kFloat32, const ModelMetadata& metadata = {});
// Reads only the header (to choose and build the architecture before loading).
ModelFileHeader read_model_header(const std::filesystem::path& path);
// Loads the weights into `model`. Throws std::runtime_error naming the file and the mismatch:
// bad magic, unknown version, other architecture, a hyper-parameter, tensor count, a tensor's
// name or shape or dtype, truncation (with the offset), checksum, trailing bytes. On error the
// model is unchanged.
void load_model(const std::filesystem::path& path, Model& model);

}  // namespace evrace::nn
