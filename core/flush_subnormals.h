#pragma once
// Flushing subnormal numbers to zero in a thread (the FD kernels' and the particle cycle's).
#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define FOURD_HAVE_MXCSR 1
#endif

namespace fourd {

// Flushes subnormal floats and doubles to zero in this thread while alive (FTZ and DAZ bits of
// MXCSR), restoring the previous mode after. Waves damped exponentially (absorbing layers) and
// the numerical precursors that decay exponentially ahead of a wavefront (FD stencils, disk
// lattices) leave large parts of a model holding subnormal values, which x86 processes ~100x
// slower (measured: the acoustic cell rate fell from ~1500 to ~30 Mcell/s; a wave through a
// 66,720-disk lattice had not finished after 15 min, against 6.4 min with the flush). Values
// below 1e-308 (double) or 1e-38 (float) of anything physical in a run carry no information.
class FlushSubnormals {
 public:
#ifdef FOURD_HAVE_MXCSR
  FlushSubnormals() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
  ~FlushSubnormals() { _mm_setcsr(saved_); }
  FlushSubnormals(const FlushSubnormals&) = delete;
  FlushSubnormals& operator=(const FlushSubnormals&) = delete;

 private:
  unsigned saved_;
#endif
};

}  // namespace fourd
