#pragma once
// Ground-truth boxes of the Gen1 / N-AU-DR datasets: <stem>_bbox.npy, a NumPy 1-D structured array.
// Read: the N-AU-DR packed layout (33 bytes: ts <u8, x y w h <f4, class_id u1, confidence <f4,
// track_id <u4) and the newer Prophesee toolbox layout (40 bytes: t <i8, x y w h <f4, class_id <u4,
// track_id <u4, class_confidence <f4); fields are found by name, so any order works.
// Write: the N-AU-DR layout, byte for byte as numpy.save writes it.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace evrace::events {

struct Box {
  uint64_t t_us = 0;
  float x = 0;  // top-left corner, sensor pixels
  float y = 0;
  float w = 0;
  float h = 0;
  uint32_t class_id = 0;  // 0 = gate
  float confidence = 1;
  uint32_t track_id = 0;
};

bool operator==(const Box& a, const Box& b);

// Throws FormatError naming the file and what is wrong (bad magic, header, dtype, size).
std::vector<Box> read_boxes(const std::filesystem::path& path);

// Throws FormatError when the file cannot be written or a class_id does not fit the u1 field.
void write_boxes(const std::filesystem::path& path, std::span<const Box> boxes);

}  // namespace evrace::events
