#pragma once
// Width of the simulator's per-pixel loops (renderer and event model). Every width gives frames
// and events bit-identical to the scalar loops; wider is only faster.

namespace evrace::sim {

// Lanes the widest loop of this build runs on this CPU: 8 where it has AVX2 (x86-64), 4 on other
// x86-64 (SSE2) and ARM64 builds, 1 (scalar) elsewhere.
int widest_simd_lanes();

// The width a config's `simd_lanes` asks for: 0 = widest_simd_lanes(), or 1, 4 or 8. Throws
// std::invalid_argument naming `what` and the value when it is not one of those or this CPU or
// build cannot run it.
int resolve_simd_lanes(int requested, const char* what);

}  // namespace evrace::sim
