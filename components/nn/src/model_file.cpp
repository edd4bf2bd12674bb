// Model file writing and strict reading (see model_file.hpp for the layout).

#include "evrace/nn/model_file.hpp"

#include <bit>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "evrace/nn/binary_io.hpp"
#include "evrace/nn/half.hpp"

static_assert(std::endian::native == std::endian::little, "model files assume a little-endian host");

namespace evrace::nn {

namespace {

constexpr char kMagic[8] = {'E', 'V', 'R', 'N', 'N', 'M', 'O', 'D'};

std::vector<std::pair<std::string, int64_t>> hyper_parameters(const ModelConfig& c) {
  std::vector<std::pair<std::string, int64_t>> h{
      {"rows", c.rows}, {"cols", c.cols}, {"input_channels", c.input_channels}};
  for (size_t i = 0; i < c.channels.size(); ++i) h.emplace_back("channels" + std::to_string(i + 1), c.channels[i]);
  h.emplace_back("reduce_channels", c.reduce_channels);
  h.emplace_back("hidden_features", c.hidden_features);
  h.emplace_back("boxes_per_cell", c.boxes_per_cell);
  h.emplace_back("classes", c.classes);
  return h;
}

struct Entry {
  std::string name;
  Matrix* value;
  bool parameter;
};

std::vector<Entry> entries_of(Model& model) {
  std::vector<Entry> e;
  for (Parameter& p : model.parameters()) e.push_back({p.name, p.value, true});
  for (Buffer& b : model.buffers()) e.push_back({b.name, b.value, false});
  return e;
}

std::vector<uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("model file " + path.string() + ": cannot open");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ModelFileHeader parse_header(binio::Reader& rd) {
  const std::string& src = rd.source();
  char magic[8];
  rd.bytes(magic, sizeof magic, "magic");
  if (!std::equal(magic, magic + 8, kMagic)) throw std::runtime_error(src + ": not an evrace model file (bad magic)");
  ModelFileHeader h;
  h.format_version = rd.get<uint32_t>("format version");
  if (h.format_version < 1 || h.format_version > kModelFormatVersion) {
    throw std::runtime_error(src + ": format version " + std::to_string(h.format_version) + ", this build reads 1 to " +
                             std::to_string(kModelFormatVersion));
  }
  h.architecture = rd.string("architecture");
  const auto n_hyper = rd.get<uint32_t>("hyper-parameter count");
  ModelConfig c;
  // Start from a config whose fields are all taken from the file (unknown names are an error).
  for (uint32_t i = 0; i < n_hyper; ++i) {
    const std::string name = rd.string("hyper-parameter name");
    const auto value = rd.get<int64_t>("hyper-parameter value");
    if (value < 0 || value > std::numeric_limits<int32_t>::max()) {
      throw std::runtime_error(src + ": hyper-parameter '" + name + "' has an impossible value " + std::to_string(value));
    }
    const auto v = static_cast<int32_t>(value);
    if (name == "rows") c.rows = v;
    else if (name == "cols") c.cols = v;
    else if (name == "input_channels") c.input_channels = v;
    else if (name.size() == 9 && name.starts_with("channels") && name[8] >= '1' && name[8] <= '5')
      c.channels[static_cast<size_t>(name[8] - '1')] = v;
    else if (name == "reduce_channels") c.reduce_channels = v;
    else if (name == "hidden_features") c.hidden_features = v;
    else if (name == "boxes_per_cell") c.boxes_per_cell = v;
    else if (name == "classes") c.classes = v;
    else throw std::runtime_error(src + ": unknown hyper-parameter '" + name + "'");
  }
  if (n_hyper != hyper_parameters(c).size()) {
    throw std::runtime_error(src + ": " + std::to_string(n_hyper) + " hyper-parameters, the format has " +
                             std::to_string(hyper_parameters(c).size()));
  }
  h.config = c;
  if (h.format_version >= 2) {
    const auto n_meta = rd.get<uint32_t>("metadata count");
    for (uint32_t i = 0; i < n_meta; ++i) {
      const size_t at = rd.offset();
      std::string key = rd.string("metadata key");
      std::string value = rd.string("metadata value");
      if (key.empty() || !h.metadata.emplace(std::move(key), std::move(value)).second) {
        throw std::runtime_error(src + ": metadata entry " + std::to_string(i) + " at offset " + std::to_string(at) +
                                 " has an empty or repeated key");
      }
    }
  }
  const auto n_tensors = rd.get<uint32_t>("tensor count");
  for (uint32_t i = 0; i < n_tensors; ++i) {
    ModelFileTensor t;
    t.name = rd.string("tensor name");
    const auto dtype = rd.get<uint32_t>("tensor dtype");
    if (dtype > 1) throw std::runtime_error(src + ": tensor '" + t.name + "' has unknown dtype " + std::to_string(dtype));
    t.dtype = static_cast<StorageType>(dtype);
    t.rows = rd.get<int64_t>("tensor rows");
    t.cols = rd.get<int64_t>("tensor cols");
    if (t.rows < 0 || t.cols < 0) throw std::runtime_error(src + ": tensor '" + t.name + "' has a negative shape");
    h.tensors.push_back(std::move(t));
  }
  return h;
}

}  // namespace

void save_model(const std::filesystem::path& path, Model& model, StorageType parameters,
                const ModelMetadata& metadata) {
  std::vector<uint8_t> buf;
  binio::put_bytes(buf, kMagic, sizeof kMagic);
  binio::put<uint32_t>(buf, kModelFormatVersion);
  binio::put_string(buf, model.architecture());
  const auto hyper = hyper_parameters(model.config());
  binio::put<uint32_t>(buf, static_cast<uint32_t>(hyper.size()));
  for (const auto& [name, value] : hyper) {
    binio::put_string(buf, name);
    binio::put<int64_t>(buf, value);
  }
  binio::put<uint32_t>(buf, static_cast<uint32_t>(metadata.size()));
  for (const auto& [key, value] : metadata) {  // std::map: sorted by key
    if (key.empty()) throw std::invalid_argument("model file " + path.string() + ": empty metadata key");
    binio::put_string(buf, key);
    binio::put_string(buf, value);
  }
  const std::vector<Entry> entries = entries_of(model);
  binio::put<uint32_t>(buf, static_cast<uint32_t>(entries.size()));
  for (const Entry& e : entries) {
    binio::put_string(buf, e.name);
    binio::put<uint32_t>(buf, static_cast<uint32_t>(e.parameter ? parameters : StorageType::kFloat32));
    binio::put<int64_t>(buf, e.value->rows());
    binio::put<int64_t>(buf, e.value->cols());
  }
  for (const Entry& e : entries) {
    const float* p = e.value->data();  // row-major storage
    if (e.parameter && parameters == StorageType::kFloat16) {
      for (Eigen::Index i = 0; i < e.value->size(); ++i) binio::put<uint16_t>(buf, float_to_half(p[i]));
    } else {
      binio::put_bytes(buf, p, static_cast<size_t>(e.value->size()) * sizeof(float));
    }
  }
  binio::put<uint64_t>(buf, binio::fnv1a64(buf.data(), buf.size()));
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  out.close();
  if (!out) throw std::runtime_error("model file " + path.string() + ": writing failed");
}

ModelFileHeader read_model_header(const std::filesystem::path& path) {
  const std::vector<uint8_t> data = read_file(path);
  binio::Reader rd(data.data(), data.size(), "model file " + path.string());
  return parse_header(rd);
}

void load_model(const std::filesystem::path& path, Model& model) {
  const std::vector<uint8_t> data = read_file(path);
  const std::string src = "model file " + path.string();
  binio::Reader rd(data.data(), data.size(), src);
  const ModelFileHeader h = parse_header(rd);
  if (h.architecture != model.architecture()) {
    throw std::runtime_error(src + ": architecture '" + h.architecture + "', the model is '" + model.architecture() + "'");
  }
  const auto want = hyper_parameters(model.config());
  const auto have = hyper_parameters(h.config);
  for (size_t i = 0; i < want.size(); ++i) {
    if (want[i].second != have[i].second) {
      throw std::runtime_error(src + ": hyper-parameter '" + want[i].first + "' is " + std::to_string(have[i].second) +
                               " in the file, the model has " + std::to_string(want[i].second));
    }
  }
  const std::vector<Entry> entries = entries_of(model);
  if (h.tensors.size() != entries.size()) {
    throw std::runtime_error(src + ": " + std::to_string(h.tensors.size()) + " tensors in the file, the model has " +
                             std::to_string(entries.size()));
  }
  size_t payload = 0;
  for (size_t i = 0; i < entries.size(); ++i) {
    const ModelFileTensor& t = h.tensors[i];
    const Entry& e = entries[i];
    if (t.name != e.name) {
      throw std::runtime_error(src + ": tensor " + std::to_string(i) + " is '" + t.name + "', the model expects '" +
                               e.name + "'");
    }
    if (t.rows != e.value->rows() || t.cols != e.value->cols()) {
      throw std::runtime_error(src + ": tensor '" + t.name + "' is " + std::to_string(t.rows) + " x " +
                               std::to_string(t.cols) + " in the file, the model needs " +
                               std::to_string(e.value->rows()) + " x " + std::to_string(e.value->cols()));
    }
    if (!e.parameter && t.dtype != StorageType::kFloat32) {
      throw std::runtime_error(src + ": buffer '" + t.name + "' must be stored as fp32");
    }
    payload += static_cast<size_t>(t.rows * t.cols) * (t.dtype == StorageType::kFloat16 ? 2 : 4);
  }
  const size_t needed = rd.offset() + payload + sizeof(uint64_t);
  if (data.size() < needed) {
    throw std::runtime_error(src + ": truncated: " + std::to_string(data.size()) + " bytes, the header announces " +
                             std::to_string(needed));
  }
  if (data.size() > needed) {
    throw std::runtime_error(src + ": " + std::to_string(data.size() - needed) + " unexpected bytes after the checksum");
  }
  uint64_t stored = 0;
  std::memcpy(&stored, data.data() + needed - sizeof stored, sizeof stored);
  const uint64_t actual = binio::fnv1a64(data.data(), needed - sizeof stored);
  if (stored != actual) {
    throw std::runtime_error(src + ": checksum mismatch (file says " + std::to_string(stored) + ", contents give " +
                             std::to_string(actual) + "): corrupt file");
  }
  // Everything checked: decode, then commit (the model stays unchanged on any error above).
  std::vector<Matrix> values;
  for (size_t i = 0; i < entries.size(); ++i) {
    const ModelFileTensor& t = h.tensors[i];
    Matrix m(t.rows, t.cols);
    if (t.dtype == StorageType::kFloat16) {
      for (Eigen::Index k = 0; k < m.size(); ++k) m.data()[k] = half_to_float(rd.get<uint16_t>("fp16 value"));
    } else {
      rd.bytes(m.data(), static_cast<size_t>(m.size()) * sizeof(float), "fp32 values");
    }
    values.push_back(std::move(m));
  }
  for (size_t i = 0; i < entries.size(); ++i) *entries[i].value = std::move(values[i]);
}

}  // namespace evrace::nn
