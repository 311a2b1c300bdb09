/* linear_impl.h - what the tests of the linear plan reach inside it
 * (src/linear/linear.c). */
#ifndef MHF_LINEAR_IMPL_H
#define MHF_LINEAR_IMPL_H

#include <complex.h>
#include <stddef.h>

#include "mhf/linear.h"

/* The direct solver's factorisation, forced: tests only (the banded path
 * must agree with the dense one). -1: by structure (banded when
 * L->bandwidth is below n / 4 and n above 8); 0: always the dense
 * symmetric one; 1: banded whenever n is above 8 and the band is not the
 * whole matrix. Not thread-safe; the library never sets it. */
extern int mhf__linear_banded;

/* 1 when the direct solves of plan L go by the banded factorisation. */
int mhf__linear_is_banded(const mhf_linear *L);

/* The proven lower bound of the reciprocal condition (1-norm) of A(W)
 * with which mhf_linear_solve skips the condition estimate (0 when it has
 * none). Exposed for the tests: it must never exceed the true value. */
double mhf__linear_rcond_bound(const mhf_linear *L, double w);

/* Ground responses at k frequencies w[0..k) into Y[q] (n each), each in
 * its own workspace wk[q] (made for L): k calls of mhf_linear_ground, the
 * same results bit for bit. When every one of them is a chain's one-pass
 * solve (banded, bandwidth <= 1, the condition bound vouching), the k
 * solves are interleaved (mhf__zband_tri_solve_k): a chain's elimination
 * is a chain of dependent divisions, which k independent ones overlap.
 * The first error of the frequencies in order, as mhf_linear_ground's. */
int mhf__linear_ground_k(const mhf_linear *L, mhf_linear_work *const *wk, const double *w, size_t k,
                         double complex *const *Y, mhf_error *err);

#endif
