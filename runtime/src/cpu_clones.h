#pragma once
// PENMIME_CPU_CLONES before a function compiles it twice, for baseline x86-64
// and for x86-64-v3 (AVX2, FMA, three-operand SSE), and the dynamic loader
// picks the one the CPU runs (GNU ifunc): the default, portable build gets
// the newer instructions where they exist. Elsewhere, and in builds that
// target x86-64-v3 already (PENMIME_ARCH), it is nothing; GCC only (with
// clang 14 the callers of a cloned member function in other files link to
// a symbol it never defines) and not in ASan builds.

#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__AVX2__) && !defined(__SANITIZE_ADDRESS__)
#define PENMIME_CPU_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define PENMIME_CPU_CLONES
#endif
