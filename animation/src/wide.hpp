#pragma once
// Whether this build compiles the jobs' wider paths, the attribute that makes a function one,
// and the dispatch between them (private to the library). GCC on x86-64 only: a function
// marked SINEW_AVX2 (SINEW_AVX512) is compiled for x86-64-v3 (v4) and must only run where
// isa.cpp says the CPU has that level; the code it inlines (simd4.hpp's vector helpers, plain
// vector arithmetic) is then compiled for the level too: its splats of a loaded float become
// memory broadcasts and a * b + c one fused multiply-add (GCC contracts in C++ by default).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(SINEW_NO_AVX2)
#define SINEW_HAVE_AVX2 1
#define SINEW_AVX2 __attribute__((target("arch=x86-64-v3")))
// AVX2 alone, without FMA: for code whose results must match the baseline's to the bit (GCC
// contracts a * b + c only where FMA is enabled).
#define SINEW_AVX2_NO_FMA __attribute__((target("avx2")))
#else
#define SINEW_HAVE_AVX2 0
#endif
#if SINEW_HAVE_AVX2 && !defined(SINEW_NO_AVX512)
#define SINEW_HAVE_AVX512 1
#define SINEW_AVX512 __attribute__((target("arch=x86-64-v4")))
#else
#define SINEW_HAVE_AVX512 0
#endif

#include <sinew/animation/isa.hpp>

// Evaluates `wide` where this build has the AVX2 paths and active_isa() allows them, else
// `narrow`: the one dispatch of the jobs with a baseline and an AVX2 path (skinning, with
// three levels, switches on active_isa() itself). Without the paths `wide` is not compiled.
#if SINEW_HAVE_AVX2
#define SINEW_AVX2_OR(wide, narrow) (::sinew::animation::active_isa() >= ::sinew::animation::Isa::avx2 ? (wide) : (narrow))
#else
#define SINEW_AVX2_OR(wide, narrow) (narrow)
#endif
