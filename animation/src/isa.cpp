#include <sinew/animation/isa.hpp>

#include <atomic>

namespace sinew::animation {

namespace {
std::atomic<Isa> forced{Isa::automatic};
}

void force_isa(Isa isa) { forced.store(isa, std::memory_order_relaxed); }
Isa forced_isa() { return forced.load(std::memory_order_relaxed); }

bool avx2_fma_available() {
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(SINEW_NO_AVX2)
    // libgcc reads CPUID (and whether the OS saves AVX state) once, at start-up.
    static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return available;
#else
    return false;
#endif
}

bool avx2_fma_active() { return forced_isa() == Isa::automatic && avx2_fma_available(); }

}  // namespace sinew::animation
