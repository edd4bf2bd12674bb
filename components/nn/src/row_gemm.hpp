#pragma once
// C += A * B over rows given by pointers: for j in [0, m), c_rows[j][0, n) += sum over
// kk in [0, k) of a_rows[j][kk] * b[kk * ldb + (0, n)]. The rows come straight from the rulebook
// (input rows read in place, output rows updated in place), so a convolution offset needs no
// gather or scatter copies. Each output element is summed over kk in order, with FMA, in a
// register, then added to C once: the result depends on the shapes only.
//
// AVX2/FMA and AVX-512F versions (compiled with target attributes, dispatched at run time by
// row_gemm / row_gemm_at on active_kernel_set()); they give identical bits. Callers check
// vector_kernels_active() and otherwise use their portable Eigen path. n must be a multiple of 8.

#include <cstdint>

namespace evrace::nn::detail {

void row_gemm_avx2(int64_t m, int64_t k, int64_t n, const float* const* a_rows, const float* b, int64_t ldb,
                   float* const* c_rows);

// The weight-gradient form: C[i][0, n) += sum over j in [0, pairs) of a_rows[j][i] * b_rows[j][0, n)
// for i in [0, m) (C row-major, row stride ldc): A^T B with both operands' rows through
// pointers. Summed over j in order, in registers, added to C once. n must be a multiple of 8.
void row_gemm_at_avx2(int64_t pairs, int64_t m, int64_t n, const float* const* a_rows, const float* const* b_rows,
                      float* c, int64_t ldc);

void row_gemm_avx512(int64_t m, int64_t k, int64_t n, const float* const* a_rows, const float* b, int64_t ldb,
                     float* const* c_rows);
void row_gemm_at_avx512(int64_t pairs, int64_t m, int64_t n, const float* const* a_rows, const float* const* b_rows,
                        float* c, int64_t ldc);

// The active kernel set's version (vector_kernels_active() must hold).
void row_gemm(int64_t m, int64_t k, int64_t n, const float* const* a_rows, const float* b, int64_t ldb,
              float* const* c_rows);
void row_gemm_at(int64_t pairs, int64_t m, int64_t n, const float* const* a_rows, const float* const* b_rows, float* c,
                 int64_t ldc);

}  // namespace evrace::nn::detail
