#pragma once
// The instruction set the runtime jobs use where they have more than one path. By default the
// best the CPU has, decided once at start-up. Linear skinning runs 4 vertices at a time on the
// baseline, 8 with AVX2 + FMA, 16 with AVX-512; local-to-model and the palette (fused or
// PaletteJob) have an AVX2 + FMA path (memory broadcasts and fused multiply-adds: within a
// level every path agrees to the bit, across levels to float rounding). Forcing a level caps
// the jobs at it (the best the CPU has at or below it), so tests cover every path the CPU can
// run, the baseline included, on machines that would never pick them. Sampling a Clip runs on
// the baseline alone (AVX2 did not pay there, see docs/DESIGN.md); sampling a CompressedClip
// decodes its keys with AVX2 vector shifts where the level allows, to the same bits.
#include <cstdint>

namespace sinew::animation {

// Levels in increasing order; each includes the ones before it.
enum class Isa : std::uint8_t {
    automatic,  // no cap: the best the CPU supports
    baseline,   // SSE2 on x86-64 (the build's baseline elsewhere)
    avx2,       // at most AVX2 + FMA
    avx512,     // at most AVX-512 F, BW, DQ and VL (x86-64-v4)
};

// Process-wide; meant for tests and benchmarks, not to be flipped while jobs run.
void force_isa(Isa isa);
Isa forced_isa();
// Whether the CPU has the level and this build has a path for it (automatic and baseline:
// always).
bool isa_available(Isa isa);
// The level the jobs take now: the best available one at or below the forced one.
Isa active_isa();
// "automatic", "baseline", "avx2", "avx512".
const char* isa_name(Isa isa);

}  // namespace sinew::animation
