#pragma once
// Private to body/: SSE2 intrinsics and the AVX2 + FMA kernel attribute shared by the skinning and
// morph kernels. AVX2 kernels are compiled with a target attribute (no -march needed) and picked
// at run time (body/skinning.h, SimdLevel).

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
#define ANIMA_HAVE_AVX2 1
#define ANIMA_AVX2 __attribute__((target("avx2,fma")))
#endif
