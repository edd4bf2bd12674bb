#pragma once
// Which float kernels the rulebook convolutions (and the dense path) use, process-wide.
//  - vector kernels (default where the CPU has AVX2 and FMA, checked at run time): an AVX2/FMA
//    GEMM that reads the input rows and adds into the output rows through the rulebook's
//    indices directly (no gather or scatter copies);
//  - portable kernels: Eigen GEMMs on gathered copies (whatever SIMD the build targets).
// Both give results that depend on the shapes and the rulebook only (bit-identical for any
// thread count); the two differ from each other by float rounding (FMA). Set it before running.

namespace evrace::nn {

// True when the CPU supports the vector kernels.
bool vector_kernels_supported();
// Enables/disables them; enabling has no effect where they are not supported.
void set_vector_kernels(bool enabled);
bool vector_kernels_active();

}  // namespace evrace::nn
