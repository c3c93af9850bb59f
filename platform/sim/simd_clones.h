// ZVP_SIMD_CLONES marks a kernel that is also compiled for AVX2 and AVX-512 on x86-64 (GCC), the
// variant chosen when the program starts: the binary stays portable, the loops the compiler
// vectorises run on the widest registers of the machine. Results do not depend on the variant
// (integer arithmetic, or floating point without reassociation).
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ZVP_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define ZVP_SIMD_CLONES
#endif
