// _bbox.npy boxes: both dataset layouts, the numpy-exact writer, and corrupt files.
#include <cstring>

#include <gtest/gtest.h>

#include "evrace/events/boxes.hpp"
#include "test_file_support.hpp"

namespace evrace::events::test {
namespace {

// An .npy v1/v2 file with the given header dict text, padded as numpy does, and raw data.
std::string npy(const std::string& dict, const std::string& data, int major = 1) {
  const size_t prefix = major == 1 ? 10 : 12;
  std::string header = dict;
  while ((prefix + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string s("\x93NUMPY", 6);
  s += static_cast<char>(major);
  s += '\0';
  if (major == 1) put_u16(s, static_cast<uint16_t>(header.size()));
  else put_u32(s, static_cast<uint32_t>(header.size()));
  return s + header + data;
}

void put_f32(std::string& s, float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  put_u32(s, bits);
}

void put_u64(std::string& s, uint64_t v) {
  put_u32(s, static_cast<uint32_t>(v));
  put_u32(s, static_cast<uint32_t>(v >> 32));
}

// The Prophesee toolbox BBOX_DTYPE has itemsize 40: 36 bytes of fields and 4 bytes of trailing
// padding, which numpy's dtype.descr writes as an unnamed void field.
const char* kToolboxDescr =
    "{'descr': [('t', '<i8'), ('x', '<f4'), ('y', '<f4'), ('w', '<f4'), ('h', '<f4'), "
    "('class_id', '<u4'), ('track_id', '<u4'), ('class_confidence', '<f4'), ('', '|V4')], "
    "'fortran_order': False, 'shape': (SHAPE,), }";

std::string toolbox_dict(const std::string& shape) {
  std::string d = kToolboxDescr;
  d.replace(d.find("SHAPE"), 5, shape);
  return d;
}

std::string toolbox_record(int64_t t, float x, float y, float w, float h, uint32_t cls, uint32_t track, float conf) {
  std::string s;
  put_u64(s, static_cast<uint64_t>(t));
  put_f32(s, x);
  put_f32(s, y);
  put_f32(s, w);
  put_f32(s, h);
  put_u32(s, cls);
  put_u32(s, track);
  put_f32(s, conf);
  s += std::string(4, '\0');
  return s;
}

TEST(BoxesNpy, GivenBoxes_WhenWrittenAndReadBack_ThenIdentical) {
  const auto path = scratch("rec_bbox.npy");
  std::vector<Box> boxes;
  for (uint32_t i = 0; i < 1000; ++i) {
    boxes.push_back({uint64_t{i} * 50000 + 7, 1.5f * static_cast<float>(i % 200), 2.25f, 30.0f, 40.5f,
                     i % 2, 0.75f, i / 10});
  }
  write_boxes(path, boxes);
  EXPECT_EQ(read_boxes(path), boxes);
  EXPECT_EQ((std::filesystem::file_size(path) - 33 * boxes.size()) % 64, 0u);
}

// Header expected from numpy's format rules (numpy.lib.format._write_array_header and
// _wrap_header, NEP 1): sorted keys, repr() values, ", }" ending, 21 - len(repr(N)) growth
// spaces, then spaces and '\n' so that magic + version + length + header is a multiple of 64.
// For N = 2 the dict text is 188 characters + 20 growth spaces; (10 + 209 + 1) -> 37 pad spaces,
// header length 246, data at offset 256.
TEST(BoxesNpy, GivenTwoBoxes_WhenWritten_ThenBytesAreWhatNumpySaveWrites) {
  const auto path = scratch("two_bbox.npy");
  const std::vector<Box> boxes = {{1000, 1, 2, 3, 4, 0, 0.5f, 7}, {2000, 5, 6, 7, 8, 1, 1.0f, 8}};
  write_boxes(path, boxes);
  const std::string bytes = read_bytes(path);
  const std::string dict =
      "{'descr': [('ts', '<u8'), ('x', '<f4'), ('y', '<f4'), ('w', '<f4'), ('h', '<f4'), "
      "('class_id', '|u1'), ('confidence', '<f4'), ('track_id', '<u4')], 'fortran_order': False, "
      "'shape': (2,), }";
  ASSERT_EQ(dict.size(), 188u);
  std::string expected("\x93NUMPY\x01\x00", 8);
  put_u16(expected, 246);
  expected += dict + std::string(20 + 37, ' ') + "\n";
  ASSERT_EQ(expected.size(), 256u);
  for (const auto& b : boxes) {
    put_u64(expected, b.t_us);
    put_f32(expected, b.x);
    put_f32(expected, b.y);
    put_f32(expected, b.w);
    put_f32(expected, b.h);
    expected += static_cast<char>(b.class_id);
    put_f32(expected, b.confidence);
    put_u32(expected, b.track_id);
  }
  EXPECT_EQ(bytes.size(), 256u + 2 * 33);
  EXPECT_EQ(bytes, expected);
}

TEST(BoxesNpy, GivenNoBoxes_WhenWritten_ThenEmptyArrayReadsBack) {
  const auto path = scratch("empty_bbox.npy");
  write_boxes(path, {});
  EXPECT_TRUE(read_boxes(path).empty());
  EXPECT_EQ(std::filesystem::file_size(path) % 64, 0u);
}

TEST(BoxesNpy, GivenToolboxLayout_WhenRead_ThenFieldsMappedByName) {
  const auto path = scratch("toolbox_bbox.npy");
  write_bytes(path, npy(toolbox_dict("2"), toolbox_record(100, 1, 2, 3, 4, 5, 6, 0.25f) +
                                               toolbox_record(200, 7, 8, 9, 10, 0, 11, 0.5f)));
  const auto boxes = read_boxes(path);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_EQ(boxes[0], (Box{100, 1, 2, 3, 4, 5, 0.25f, 6}));
  EXPECT_EQ(boxes[1], (Box{200, 7, 8, 9, 10, 0, 0.5f, 11}));
}

TEST(BoxesNpy, GivenVersion2Header_WhenRead_ThenParsed) {
  const auto path = scratch("v2_bbox.npy");
  write_bytes(path, npy(toolbox_dict("1"), toolbox_record(5, 1, 1, 1, 1, 0, 0, 1), 2));
  EXPECT_EQ(read_boxes(path).size(), 1u);
}

TEST(BoxesNpy, GivenTruncatedData_WhenRead_ThenFormatErrorNamesSizes) {
  const auto path = scratch("cut_bbox.npy");
  std::string data = toolbox_record(100, 1, 2, 3, 4, 5, 6, 0.25f);
  data += data.substr(0, 20);
  write_bytes(path, npy(toolbox_dict("2"), data));
  expect_format_error([&] { read_boxes(path); },
                      {path.string(), "offset 256", "2 records of 40 bytes", "60 bytes", "truncated"});
}

TEST(BoxesNpy, GivenBadMagic_WhenRead_ThenFormatError) {
  const auto path = scratch("magic_bbox.npy");
  write_bytes(path, "PK\x03\x04 this is a zip");
  expect_format_error([&] { read_boxes(path); }, {path.string(), "not a .npy file"});
}

TEST(BoxesNpy, GivenHeaderLengthPastEnd_WhenRead_ThenFormatError) {
  const auto path = scratch("hlen_bbox.npy");
  std::string s("\x93NUMPY\x01\x00", 8);
  put_u16(s, 5000);
  s += "{'descr'";
  write_bytes(path, s);
  expect_format_error([&] { read_boxes(path); }, {path.string(), "header length 5000"});
}

TEST(BoxesNpy, GivenGarbledHeader_WhenRead_ThenFormatErrorShowsHeader) {
  const auto path = scratch("garbled_bbox.npy");
  write_bytes(path, npy("{'descr': [('t', '<i8'), 'fortran_order': Fals", ""));
  expect_format_error([&] { read_boxes(path); }, {path.string(), ".npy header", "'fortran_order'"});
}

TEST(BoxesNpy, GivenUnsupportedArrays_WhenRead_ThenFormatErrorSaysWhy) {
  const auto two_d = scratch("2d_bbox.npy");
  write_bytes(two_d, npy(toolbox_dict("1, 1"), toolbox_record(5, 1, 1, 1, 1, 0, 0, 1)));
  expect_format_error([&] { read_boxes(two_d); }, {two_d.string(), "1-D"});

  const auto plain = scratch("plain_bbox.npy");
  write_bytes(plain, npy("{'descr': '<f8', 'fortran_order': False, 'shape': (1,), }", std::string(8, '\0')));
  expect_format_error([&] { read_boxes(plain); }, {plain.string(), "'<f8'", "not a structured box record"});

  const auto big = scratch("big_bbox.npy");
  write_bytes(big, npy("{'descr': [('t', '>i8')], 'fortran_order': False, 'shape': (0,), }", ""));
  expect_format_error([&] { read_boxes(big); }, {big.string(), "big-endian", "'>i8'"});

  const auto fields = scratch("fields_bbox.npy");
  write_bytes(fields, npy("{'descr': [('t', '<i8'), ('x', '<f4')], 'fortran_order': False, 'shape': (0,), }", ""));
  expect_format_error([&] { read_boxes(fields); }, {fields.string(), "lacks box fields", "has t, x"});

  const auto fortran = scratch("fortran_bbox.npy");
  std::string d = toolbox_dict("0");
  d.replace(d.find("False"), 5, "True");
  write_bytes(fortran, npy(d, ""));
  expect_format_error([&] { read_boxes(fortran); }, {fortran.string(), "fortran_order"});
}

TEST(BoxesNpy, GivenNegativeTime_WhenRead_ThenFormatErrorNamesBox) {
  const auto path = scratch("neg_bbox.npy");
  write_bytes(path, npy(toolbox_dict("1"), toolbox_record(-3, 1, 1, 1, 1, 0, 0, 1)));
  expect_format_error([&] { read_boxes(path); }, {path.string(), "box #0", "negative time '-3'"});
}

TEST(BoxesNpy, GivenClassIdAbove255_WhenWritten_ThenFormatError) {
  const auto path = scratch("cls_bbox.npy");
  const std::vector<Box> boxes = {{1, 1, 1, 1, 1, 300, 1, 0}};
  expect_format_error([&] { write_boxes(path, boxes); }, {path.string(), "box #0", "class_id 300"});
}

}  // namespace
}  // namespace evrace::events::test
