#pragma once
// The instruction set the runtime jobs use where they have more than one path. By default the
// best the CPU has, decided once at start-up (today: AVX2 + FMA for linear skinning, 8
// vertices at a time); forcing the baseline (SSE2 on x86-64) makes every job take the path
// that runs on every machine, so tests cover it on machines that would never pick it.
// Sampling, local-to-model and the palette run 4 joints at a time on the baseline alone: AVX2
// did not pay there (measured, see docs/DESIGN.md).
#include <cstdint>

namespace sinew::animation {

enum class Isa : std::uint8_t {
    automatic,  // the best the CPU supports
    baseline,   // SSE2 on x86-64 (the build's baseline elsewhere)
};

// Process-wide; meant for tests and benchmarks, not to be flipped while jobs run.
void force_isa(Isa isa);
Isa forced_isa();
// Whether the CPU has AVX2 and FMA and this build has a path for them.
bool avx2_fma_available();
// Whether the jobs take the AVX2 + FMA paths now (available and not forced to the baseline).
bool avx2_fma_active();

}  // namespace sinew::animation
