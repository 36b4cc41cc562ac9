#pragma once
// The FD kernels' build for AVX2 and baseline x86-64 (shared by seismic/acoustic_kernel.cpp
// and elastic_kernel.cpp), and flushing subnormals to zero in their threads (core).
#include "core/flush_subnormals.h"

// The row updates are compiled twice, for AVX2+FMA and for the baseline x86-64 (SSE2), and
// the loader picks one for the machine (GCC function multi-versioning): the build needs no
// -march flag and runs anywhere, and AVX2 machines get ~1.4x the baseline's cell rate.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define FOURD_KERNEL_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define FOURD_KERNEL_CLONES
#endif

namespace fourd::seismic {

using fourd::FlushSubnormals;  // core/flush_subnormals.h

}  // namespace fourd::seismic
