#pragma once
// Which float kernels the rulebook convolutions (and the dense path) use, process-wide.
//  - vector kernels (default where the CPU has AVX2 and FMA, checked at run time): a
//    row-pointer GEMM that reads the input rows and adds into the output rows through the
//    rulebook's indices directly (no gather or scatter copies), in two widths: AVX-512F (used
//    where the CPU has it) and AVX2/FMA. Both sum every element in the same order with FMA, so
//    they give identical bits; they differ only in speed;
//  - portable kernels: Eigen GEMMs on gathered copies (whatever SIMD the build targets).
// All give results that depend on the shapes and the rulebook only (bit-identical for any
// thread count); the vector and the portable family differ by float rounding (FMA). Set it
// before running.

namespace evrace::nn {

// True when the CPU supports the vector kernels (AVX2 + FMA).
bool vector_kernels_supported();
// Enables/disables them (enabling picks the widest supported set); no effect where unsupported.
void set_vector_kernels(bool enabled);
bool vector_kernels_active();

// The kernel sets, narrowest first.
enum class KernelSet { kPortable = 0, kAvx2 = 1, kAvx512 = 2 };
// The widest set this CPU runs (kAvx512 needs AVX-512F plus AVX2 + FMA).
KernelSet widest_kernel_set();
bool kernel_set_supported(KernelSet set);
// Selects `set`, or the widest supported one below it.
void set_kernel_set(KernelSet set);
KernelSet active_kernel_set();
// "portable", "avx2", "avx512".
const char* kernel_set_name(KernelSet set);

}  // namespace evrace::nn
