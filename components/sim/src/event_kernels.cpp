#include "event_kernels.hpp"

#include "lanes.hpp"

namespace evrace::sim::kernels {

#if defined(EVRACE_SIM_LANES)
namespace {

using namespace lanes;

template <int N>
EVRACE_LANES_INLINE size_t log_step_n(const LogStep& s, size_t n, float& max_change,
                                      uint32_t* busy, size_t& n_busy) {
  using F = typename V<N>::F;
  const float t = s.lin_log_dn;
  F vmax = splat<F>(0.0f);
  size_t i = 0;
  for (; i + N <= n; i += N) {
    const F in = load<F>(s.intensity + i);
    const auto bright = in >= t;
    const F ln = lanes::fast_ln(in);
    // The linear part (a division) only where a lane is below the lin-log level.
    const F target = any(~bright) ? (bright ? ln : s.ln_lin_log_dn + (in - t) / t) : ln;
    const F lp0 = load<F>(s.lp + i);
    F lp1 = target;
    if (s.filter) {
      const F a = s.a_max * std_min(std_max(in * s.inv_bright, splat<F>(s.min_ratio)), splat<F>(1.0f));
      lp1 = (lp0 + a * target) / (1.0f + a);
    }
    store(s.next + i, lp1);
    const F change = lanes::abs(lp1 - lp0);
    vmax = vmax > change ? vmax : change;
    const F ref = load<F>(s.ref + i);
    const F drift = load<F>(s.leak + i) * s.dt;
    const F d0 = lp0 - ref;
    const F d1 = lp1 - ref + drift;
    const F con = load<F>(s.c_on + i);
    const F coff = -load<F>(s.c_off + i);  // the sign bit: exactly the scalar negation
    const auto quiet = (d0 < con) & (d1 < con) & (d0 > coff) & (d1 > coff);
    store(s.ref + i, quiet ? ref - drift : ref);
    if (!any(~quiet)) continue;
    for (int k = 0; k < N; ++k) {
      if (!quiet[k]) busy[n_busy++] = static_cast<uint32_t>(i + static_cast<size_t>(k));
    }
  }
  const float m = max_lane(vmax);
  max_change = max_change < m ? m : max_change;
  return i;
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) size_t log_step_8(const LogStep& s, size_t n, float& max_change,
                                                  uint32_t* busy, size_t& n_busy) {
  return log_step_n<8>(s, n, max_change, busy, n_busy);
}
#endif

}  // namespace

size_t log_step(int lanes, const LogStep& s, size_t n, float& max_change, uint32_t* busy,
                size_t& n_busy) {
#if defined(__x86_64__)
  if (lanes == 8) return log_step_8(s, n, max_change, busy, n_busy);
#endif
  if (lanes == 4) return log_step_n<4>(s, n, max_change, busy, n_busy);
  return 0;
}

#else  // no vector extensions: lanes is always 1

size_t log_step(int, const LogStep&, size_t, float&, uint32_t*, size_t&) { return 0; }

#endif

}  // namespace evrace::sim::kernels
