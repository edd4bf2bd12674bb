// mallopt settings (glibc only).

#include "evrace/nn/allocator_tuning.hpp"

#include <cstdlib>  // defines __GLIBC__ on glibc systems

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace evrace::nn {

bool tune_allocator_for_inference() {
#if defined(__GLIBC__)
  // 32 MiB is glibc's maximum mmap threshold on 64-bit (larger values are refused).
  bool ok = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  ok = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1 && ok;
  ok = mallopt(M_TOP_PAD, 64 << 20) == 1 && ok;
  return ok;
#else
  return false;
#endif
}

}  // namespace evrace::nn
