#pragma once
// Process-wide glibc malloc tuning for programs that run the network (the detector and training
// mains, benchmarks): keeps freed large blocks in the heap instead of returning them to the OS,
// so the per-window tensors and rulebooks stop page-faulting on every window (on the dev VM the
// 10k-site rulebooks got 5-6x faster, a forward+backward about 2x). Not called by the library
// itself: it changes the whole process's allocator behaviour, so the main decides.

namespace evrace::nn {

// mmap threshold 32 MiB (glibc maximum), trim threshold 1 GiB, top pad 64 MiB. Returns false where it is not
// supported (not glibc) or refused.
bool tune_allocator_for_inference();

}  // namespace evrace::nn
