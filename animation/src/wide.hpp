#pragma once
// Whether this build compiles the jobs' wider paths, and the attribute that makes a function
// one (private to the library). GCC on x86-64 only: a function marked SINEW_AVX2 (SINEW_AVX512)
// is compiled for x86-64-v3 (v4) and must only run where isa.cpp says the CPU has that level;
// the code it inlines (simd4.hpp's vector helpers, plain vector arithmetic) is then compiled
// for the level too: its splats of a loaded float become memory broadcasts and a * b + c one
// fused multiply-add (GCC contracts in C++ by default).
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
