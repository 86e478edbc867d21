#include <sinew/animation/isa.hpp>

#include "wide.hpp"

#include <atomic>

namespace sinew::animation {

namespace {
std::atomic<Isa> forced{Isa::automatic};

// What the CPU has; libgcc reads CPUID (and whether the OS saves the AVX and AVX-512 state)
// once, at start-up. The paths themselves are GCC-only (wide.hpp).
#if SINEW_HAVE_AVX2
bool cpu_has_avx2_fma() {
    static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return has;
}
#else
bool cpu_has_avx2_fma() { return false; }
#endif
#if SINEW_HAVE_AVX512
bool cpu_has_avx512() {
    static const bool has = cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                            __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
    return has;
}
#else
bool cpu_has_avx512() { return false; }
#endif
}  // namespace

void force_isa(Isa isa) { forced.store(isa, std::memory_order_relaxed); }
Isa forced_isa() { return forced.load(std::memory_order_relaxed); }

bool isa_available(Isa isa) {
    switch (isa) {
        case Isa::automatic:
        case Isa::baseline: return true;
        case Isa::avx2: return cpu_has_avx2_fma();
        case Isa::avx512: return cpu_has_avx512();
    }
    return false;
}

Isa active_isa() {
    const Isa cap = forced_isa();
    for (Isa level : {Isa::avx512, Isa::avx2})
        if ((cap == Isa::automatic || cap >= level) && isa_available(level)) return level;
    return Isa::baseline;
}

const char* isa_name(Isa isa) {
    switch (isa) {
        case Isa::automatic: return "automatic";
        case Isa::baseline: return "baseline";
        case Isa::avx2: return "avx2";
        case Isa::avx512: return "avx512";
    }
    return "unknown";
}

}  // namespace sinew::animation
