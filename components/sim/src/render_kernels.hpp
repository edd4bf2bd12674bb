#pragma once
// The renderer's per-pixel loops at 4 (SSE2) or 8 (AVX2) lanes, chosen by `lanes` (simd.hpp).
// Each performs the scalar loop's operations in the same order (and evrace_sim is built with
// -ffp-contract=off: no FMA), so frames are bit-identical at every width; each returns the first
// pixel (or sub-sample) it left for the caller's scalar tail (the kernels finish their tails as
// one more, partly used vector), and lanes = 1 does nothing (returns the start).

#include <cstddef>
#include <cstdint>

#include "evrace/sim/renderer.hpp"

namespace evrace::sim::kernels {

using QuadForms = Renderer::QuadForms;

// Box-filtered checker shade of pixels xa..xb of one row that all see quad f (wy, uy, vy: the
// row's constant terms of the linear forms).
int shade_run(int lanes, const QuadForms& f, float inv_cell, float dark, float bright, float wy,
              float uy, float vy, int xa, int xb, float* out);

// Hit test, inverse-depth test and id write of pixels xa..xb of row py against quad q; adds the
// pixel centres inside the quad to `drawn`.
int visibility_run(int lanes, const QuadForms& f, float py, float max_id, int xa, int xb,
                   int16_t q, float* depth, int16_t* ids, int32_t& drawn);

// Edge flags (a 4-neighbour sees another quad) of an interior row from x = 1; `ids` is the row.
int edge_row(int lanes, const int16_t* ids, int width, uint8_t* edge);

// Sub-samples 0..samples-1 of pixel (x, y) at offsets (off_x, off_y), each array padded to 64
// values: the nearest candidate quad of each counts in cover[k]; hits counts sub-samples that see
// any.
int cover_samples(int lanes, const QuadForms* forms, const int* cand, int ncand, int x, int y,
                  const float* off_x, const float* off_y, int samples, float max_id, int* cover,
                  int& hits);

// Largest of p[0..n) (values not NaN; the order of comparisons does not change the result).
float max_value(int lanes, const float* p, size_t n);

// From x, skips whole vectors of ids equal to ids[x - 1] (the run being scanned): returns x or a
// later index from which the caller's scalar scan finishes the run.
int run_end(int lanes, const int16_t* ids, int x, int width);

// The scalar checker shade at one pixel position for `count` (1..4) quads at once.
void shade_plain4(const QuadForms* const* f, const float* inv_cell, const float* dark,
                  const float* bright, int count, float x, float y, float* out);

}  // namespace evrace::sim::kernels
