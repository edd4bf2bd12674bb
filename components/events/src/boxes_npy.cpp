// _bbox.npy reading and writing (NumPy format 1.0-3.0, NEP 1): magic "\x93NUMPY", version, a
// little-endian header length, an ASCII Python-literal dict {descr, fortran_order, shape}, data.
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/core.h>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"

namespace evrace::events {

bool operator==(const Box& a, const Box& b) {
  return a.t_us == b.t_us && a.x == b.x && a.y == b.y && a.w == b.w && a.h == b.h &&
         a.class_id == b.class_id && a.confidence == b.confidence && a.track_id == b.track_id;
}

namespace {

constexpr char kMagic[] = "\x93NUMPY";
constexpr size_t kMagicBytes = 6;
constexpr size_t kArrayAlign = 64;
constexpr size_t kGrowthAxisMaxDigits = 21;  // numpy leaves room to grow the shape in place

// The subset of Python literals that .npy headers use.
struct PyValue {
  enum class Kind { Str, Int, Bool, None, List, Tuple, Dict } kind = Kind::None;
  std::string str;
  int64_t integer = 0;
  bool boolean = false;
  std::vector<PyValue> items;                        // List, Tuple
  std::vector<std::pair<std::string, PyValue>> dict;  // Dict
};

class LiteralParser {
 public:
  LiteralParser(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  PyValue parse_document() {
    PyValue v = parse_value();
    skip_space();
    if (pos_ != text_.size()) fail("unexpected text after the dict");
    return v;
  }

 private:
  [[noreturn]] void fail(std::string_view why) const {
    throw FormatError(fmt::format("{}: .npy header: {} at column {}: '{}'", file_, why, pos_,
                                  std::string(text_.substr(0, 200))));
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\t')) ++pos_;
  }
  bool take(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  bool take_word(std::string_view word) {
    skip_space();
    if (text_.substr(pos_, word.size()) == word) {
      pos_ += word.size();
      return true;
    }
    return false;
  }

  PyValue parse_value() {
    skip_space();
    if (pos_ >= text_.size()) fail("unexpected end");
    const char c = text_[pos_];
    PyValue v;
    if (c == '\'' || c == '"') {
      v.kind = PyValue::Kind::Str;
      v.str = parse_string();
    } else if (c == '{') {
      v.kind = PyValue::Kind::Dict;
      ++pos_;
      while (!take('}')) {
        skip_space();
        if (pos_ >= text_.size() || (text_[pos_] != '\'' && text_[pos_] != '"')) fail("expected a string key");
        std::string key = parse_string();
        if (!take(':')) fail("expected ':'");
        v.dict.emplace_back(std::move(key), parse_value());
        if (!take(',')) {
          if (!take('}')) fail("expected ',' or '}'");
          break;
        }
      }
    } else if (c == '[' || c == '(') {
      const char close = c == '[' ? ']' : ')';
      v.kind = c == '[' ? PyValue::Kind::List : PyValue::Kind::Tuple;
      ++pos_;
      while (!take(close)) {
        v.items.push_back(parse_value());
        if (!take(',')) {
          if (!take(close)) fail(fmt::format("expected ',' or '{}'", close));
          break;
        }
      }
    } else if (take_word("True")) {
      v.kind = PyValue::Kind::Bool;
      v.boolean = true;
    } else if (take_word("False")) {
      v.kind = PyValue::Kind::Bool;
    } else if (take_word("None")) {
      v.kind = PyValue::Kind::None;
    } else if ((c >= '0' && c <= '9') || c == '-') {
      v.kind = PyValue::Kind::Int;
      const size_t start = pos_;
      if (c == '-') ++pos_;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_;
      if (pos_ < text_.size() && text_[pos_] == 'L') ++pos_;  // Python 2 long
      const std::string digits(text_.substr(start, pos_ - start));
      try {
        v.integer = std::stoll(digits);
      } catch (const std::exception&) {
        fail("bad integer");
      }
    } else {
      fail(fmt::format("unexpected character '{}'", c));
    }
    return v;
  }

  std::string parse_string() {
    const char quote = text_[pos_++];
    std::string out;
    while (pos_ < text_.size() && text_[pos_] != quote) {
      if (text_[pos_] == '\\') ++pos_;
      if (pos_ < text_.size()) out += text_[pos_++];
    }
    if (pos_ >= text_.size()) fail("unterminated string");
    ++pos_;
    return out;
  }

  std::string_view text_;
  const std::string& file_;
  size_t pos_ = 0;
};

enum class FieldKind { Unsigned, Signed, Float, Padding };

struct Field {
  std::string name;
  FieldKind kind = FieldKind::Padding;
  size_t bytes = 0;
  size_t offset = 0;
};

Field parse_field_type(const std::string& file, const std::string& name, const std::string& type) {
  // e.g. "<u8", "|u1", "<f4", "|V3": byte order, kind letter, size in bytes.
  Field f;
  f.name = name;
  std::string_view t = type;
  char order = '|';
  if (!t.empty() && (t[0] == '<' || t[0] == '>' || t[0] == '|' || t[0] == '=')) {
    order = t[0];
    t.remove_prefix(1);
  }
  size_t bytes = 0;
  if (t.size() >= 2) {
    try {
      size_t used = 0;
      bytes = std::stoul(std::string(t.substr(1)), &used);
      if (used != t.size() - 1) bytes = 0;
    } catch (const std::exception&) {
      bytes = 0;
    }
  }
  const char letter = t.empty() ? '?' : t[0];
  const bool integer_size = bytes == 1 || bytes == 2 || bytes == 4 || bytes == 8;
  if (letter == 'V' && bytes > 0) f.kind = FieldKind::Padding;
  else if (letter == 'u' && integer_size) f.kind = FieldKind::Unsigned;
  else if (letter == 'i' && integer_size) f.kind = FieldKind::Signed;
  else if (letter == 'f' && (bytes == 4 || bytes == 8)) f.kind = FieldKind::Float;
  else throw FormatError(fmt::format("{}: .npy field '{}' has unsupported type '{}'", file, name, type));
  if (order == '>' && bytes > 1) {
    throw FormatError(fmt::format("{}: .npy field '{}' is big-endian ('{}'); only little-endian is supported",
                                  file, name, type));
  }
  f.bytes = bytes;
  return f;
}

uint64_t load_le(const uint8_t* p, size_t bytes) {
  uint64_t v = 0;
  for (size_t i = 0; i < bytes; ++i) v |= uint64_t{p[i]} << (8 * i);
  return v;
}

double field_as_double(const Field& f, const uint8_t* record) {
  const uint64_t raw = load_le(record + f.offset, f.bytes);
  switch (f.kind) {
    case FieldKind::Unsigned: return static_cast<double>(raw);
    case FieldKind::Signed: {
      const unsigned shift = static_cast<unsigned>(64 - 8 * f.bytes);
      return static_cast<double>(static_cast<int64_t>(raw << shift) >> shift);
    }
    case FieldKind::Float:
      if (f.bytes == 4) {
        float v;
        const auto bits = static_cast<uint32_t>(raw);
        std::memcpy(&v, &bits, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, &raw, 8);
        return v;
      }
    case FieldKind::Padding: break;
  }
  return 0;
}

// Integer fields exactly (doubles lose precision above 2^53); negative values give nullopt.
std::optional<uint64_t> field_as_unsigned(const Field& f, const uint8_t* record) {
  const uint64_t raw = load_le(record + f.offset, f.bytes);
  if (f.kind == FieldKind::Unsigned) return raw;
  if (f.kind == FieldKind::Signed) {
    const unsigned shift = static_cast<unsigned>(64 - 8 * f.bytes);
    const int64_t v = static_cast<int64_t>(raw << shift) >> shift;
    if (v < 0) return std::nullopt;
    return static_cast<uint64_t>(v);
  }
  const double d = field_as_double(f, record);
  if (!(d >= 0) || d >= 18446744073709551616.0) return std::nullopt;
  return static_cast<uint64_t>(d);
}

const PyValue* dict_get(const PyValue& dict, std::string_view key) {
  for (const auto& [k, v] : dict.dict) {
    if (k == key) return &v;
  }
  return nullptr;
}

}  // namespace

std::vector<Box> read_boxes(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FormatError(fmt::format("{}: cannot open", file));
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  if (bytes.size() < kMagicBytes + 4 || std::memcmp(bytes.data(), kMagic, kMagicBytes) != 0) {
    throw FormatError(fmt::format("{}: not a .npy file (no \\x93NUMPY magic at offset 0)", file));
  }
  const uint8_t major = bytes[6];
  size_t header_start = 0;
  size_t header_bytes = 0;
  if (major == 1) {
    header_start = 10;
    header_bytes = load_le(&bytes[8], 2);
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw FormatError(fmt::format("{}: .npy file ends inside the header length", file));
    header_start = 12;
    header_bytes = load_le(&bytes[8], 4);
  } else {
    throw FormatError(fmt::format("{}: .npy format version {}.{} is not supported (1.0-3.0)", file, major, bytes[7]));
  }
  if (header_start + header_bytes > bytes.size()) {
    throw FormatError(fmt::format("{}: .npy header length {} runs past the end of the file ({} bytes)",
                                  file, header_bytes, bytes.size()));
  }
  const std::string_view header(reinterpret_cast<const char*>(&bytes[header_start]), header_bytes);
  const PyValue dict = LiteralParser(header, file).parse_document();
  if (dict.kind != PyValue::Kind::Dict) throw FormatError(fmt::format("{}: .npy header is not a dict", file));

  const PyValue* descr = dict_get(dict, "descr");
  const PyValue* fortran = dict_get(dict, "fortran_order");
  const PyValue* shape = dict_get(dict, "shape");
  if (!descr || !fortran || !shape) {
    throw FormatError(fmt::format("{}: .npy header lacks one of 'descr', 'fortran_order', 'shape'", file));
  }
  if (fortran->kind != PyValue::Kind::Bool || fortran->boolean) {
    throw FormatError(fmt::format("{}: .npy header: fortran_order must be False", file));
  }
  if (shape->kind != PyValue::Kind::Tuple || shape->items.size() != 1 ||
      shape->items[0].kind != PyValue::Kind::Int || shape->items[0].integer < 0) {
    throw FormatError(fmt::format("{}: .npy shape must be a 1-D tuple (N,) for a box array", file));
  }
  if (descr->kind != PyValue::Kind::List) {
    throw FormatError(fmt::format("{}: .npy descr '{}' is not a structured box record", file,
                                  descr->kind == PyValue::Kind::Str ? descr->str : std::string("?")));
  }

  std::vector<Field> fields;
  size_t record_bytes = 0;
  for (const PyValue& item : descr->items) {
    if (item.kind != PyValue::Kind::Tuple || item.items.size() != 2 ||
        item.items[0].kind != PyValue::Kind::Str || item.items[1].kind != PyValue::Kind::Str) {
      throw FormatError(fmt::format("{}: .npy descr entries must be (name, type) pairs of strings", file));
    }
    Field f = parse_field_type(file, item.items[0].str, item.items[1].str);
    f.offset = record_bytes;
    record_bytes += f.bytes;
    if (f.kind != FieldKind::Padding) fields.push_back(f);
  }
  auto find = [&](std::initializer_list<std::string_view> names) -> const Field* {
    for (const auto name : names) {
      for (const Field& f : fields) {
        if (f.name == name) return &f;
      }
    }
    return nullptr;
  };
  const Field* t = find({"ts", "t"});
  const Field* x = find({"x"});
  const Field* y = find({"y"});
  const Field* w = find({"w"});
  const Field* h = find({"h"});
  const Field* cls = find({"class_id"});
  const Field* conf = find({"confidence", "class_confidence"});
  const Field* track = find({"track_id"});
  if (!t || !x || !y || !w || !h || !cls) {
    std::string names;
    for (const Field& f : fields) names += (names.empty() ? "" : ", ") + f.name;
    throw FormatError(fmt::format("{}: .npy record lacks box fields (need ts/t, x, y, w, h, class_id; has {})",
                                  file, names));
  }

  const auto count = static_cast<uint64_t>(shape->items[0].integer);
  const size_t data_offset = header_start + header_bytes;
  const uint64_t expected = count * record_bytes;
  if (bytes.size() - data_offset != expected) {
    throw FormatError(fmt::format("{}: .npy data at offset {} should hold {} records of {} bytes ({} bytes), "
                                  "the file has {} bytes there ({})",
                                  file, data_offset, count, record_bytes, expected, bytes.size() - data_offset,
                                  bytes.size() - data_offset < expected ? "truncated" : "trailing bytes"));
  }

  std::vector<Box> boxes(count);
  for (uint64_t i = 0; i < count; ++i) {
    const uint8_t* r = &bytes[data_offset + i * record_bytes];
    Box& b = boxes[i];
    const auto ts = field_as_unsigned(*t, r);
    const auto class_id = field_as_unsigned(*cls, r);
    if (!ts) throw FormatError(fmt::format("{}: box #{}: negative time '{}'", file, i, field_as_double(*t, r)));
    if (!class_id || *class_id > UINT32_MAX) {
      throw FormatError(fmt::format("{}: box #{}: bad class_id '{}'", file, i, field_as_double(*cls, r)));
    }
    b.t_us = *ts;
    b.x = static_cast<float>(field_as_double(*x, r));
    b.y = static_cast<float>(field_as_double(*y, r));
    b.w = static_cast<float>(field_as_double(*w, r));
    b.h = static_cast<float>(field_as_double(*h, r));
    b.class_id = static_cast<uint32_t>(*class_id);
    b.confidence = conf ? static_cast<float>(field_as_double(*conf, r)) : 1.0f;
    if (track) {
      const auto id = field_as_unsigned(*track, r);
      if (!id || *id > UINT32_MAX) {
        throw FormatError(fmt::format("{}: box #{}: bad track_id '{}'", file, i, field_as_double(*track, r)));
      }
      b.track_id = static_cast<uint32_t>(*id);
    }
  }
  return boxes;
}

namespace {

void put_le(std::string& out, uint64_t v, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}

void put_f32(std::string& out, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  put_le(out, bits, 4);
}

}  // namespace

void write_boxes(const std::filesystem::path& path, std::span<const Box> boxes) {
  const std::string file = path.string();
  // What numpy.save writes for the N-AU-DR dtype: keys sorted, repr() values, ", }" ending,
  // growth room for the shape, spaces and '\n' so the data starts at a multiple of 64 bytes.
  std::string dict = fmt::format(
      "{{'descr': [('ts', '<u8'), ('x', '<f4'), ('y', '<f4'), ('w', '<f4'), ('h', '<f4'), "
      "('class_id', '|u1'), ('confidence', '<f4'), ('track_id', '<u4')], 'fortran_order': False, "
      "'shape': ({},), }}",
      boxes.size());
  const size_t count_digits = fmt::format("{}", boxes.size()).size();
  dict.append(kGrowthAxisMaxDigits - std::min(kGrowthAxisMaxDigits, count_digits), ' ');
  const size_t hlen = dict.size() + 1;
  const size_t padlen = kArrayAlign - ((kMagicBytes + 2 + 2 + hlen) % kArrayAlign);
  dict.append(padlen, ' ');
  dict += '\n';

  std::string out(kMagic, kMagicBytes);
  out += '\x01';
  out += '\x00';
  put_le(out, dict.size(), 2);
  out += dict;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const Box& b = boxes[i];
    if (b.class_id > 255) {
      throw FormatError(fmt::format("{}: box #{}: class_id {} does not fit the N-AU-DR u1 field", file, i, b.class_id));
    }
    put_le(out, b.t_us, 8);
    put_f32(out, b.x);
    put_f32(out, b.y);
    put_f32(out, b.w);
    put_f32(out, b.h);
    put_le(out, b.class_id, 1);
    put_f32(out, b.confidence);
    put_le(out, b.track_id, 4);
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw FormatError(fmt::format("{}: cannot create", file));
  f.write(out.data(), static_cast<std::streamsize>(out.size()));
  f.close();
  if (!f) throw FormatError(fmt::format("{}: write failed", file));
}

}  // namespace evrace::events
