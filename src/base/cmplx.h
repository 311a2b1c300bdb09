/* cmplx.h - CMPLX (C11) for the compilers whose <complex.h> lacks it:
 * glibc defines it for GCC >= 4.7 only, not for clang (the fuzz build),
 * while both have __builtin_complex. Internal. */
#ifndef MHF_CMPLX_H
#define MHF_CMPLX_H

#include <complex.h>

#ifndef CMPLX
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif

#endif
