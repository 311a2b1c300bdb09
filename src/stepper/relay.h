/* relay.h - the relay (friction) problem of a time step: a box-constrained
 * convex quadratic programme. A leaf of the stepper: it depends on nothing
 * of the stepper (only on base/la.h for the Cholesky factor). Private to
 * the library; tests/unit/test_relay.c checks it against an enumeration of
 * every stuck/sliding pattern.
 *
 * Thread safety: the functions keep no state; a cache belongs to its
 * caller (one stepper). */
#ifndef MHF_RELAY_H
#define MHF_RELAY_H

#include <stddef.h>

/* A demand above its capacity by at most this relative amount stays stuck
 * (at the bound): the active-set test and the closed form of one unknown
 * agree, so a capacity that equals the load to rounding does not flicker
 * between stuck and sliding from step to step. */
#define MHF__RELAY_BOUND_TOL 1e-12
/* A bound unknown is released when its residual points inward by more
 * than this relative to |u_i| + H_ii b_i (rounding of the residual). */
#define MHF__RELAY_DUAL_TOL 1e-13
/* Projected Gauss-Seidel has converged when no unknown moves by more than
 * this relative to the sum of |u_i| + H_ii b_i (a few ulps of the forces). */
#define MHF__RELAY_PGS_TOL 1e-15
/* A Cholesky pivot at or below this times the largest diagonal entry
 * marks the free block singular (dependent damper rows): the solve goes to
 * projected Gauss-Seidel, which needs no factor. */
#define MHF__RELAY_PIVOT_TOL 1e-11
/* Default iteration limits: active-set changes (4 m + 10: each unknown
 * enters and leaves its bound a few times at most in practice) and sweeps
 * of projected Gauss-Seidel. */
#define MHF__RELAY_SWEEPS 200000

/* The Cholesky factor of a relay matrix with every unknown free, kept for
 * the next solve with the same key (the step keeps it for the next step
 * with the same units in the relay problem: the matrix depends on them and
 * on h only, and a stuck set lasts many steps). m = 0: none kept. */
typedef struct mhf__relay_cache {
  size_t m;
  size_t *key; /* m entries naming the rows of H (the units) */
  double *L;   /* m x m */
} mhf__relay_cache;

/* The relay problem of one unknown in closed form: x in [-b, b] with
 * u - H x = 0 when |x| < b (H > 0, b >= 0); *st as mhf__relay_solve's. */
static inline __attribute__((always_inline)) double mhf__relay_one(double u, double H, double b,
                                                                   signed char *st) {
  double xx = u / H;
  if (xx > b * (1 + MHF__RELAY_BOUND_TOL)) {
    *st = 1;
    return b;
  }
  if (xx < -b * (1 + MHF__RELAY_BOUND_TOL)) {
    *st = -1;
    return -b;
  }
  *st = 0;
  return xx > b ? b : xx < -b ? -b : xx;
}

/* Solve, for m unknowns with H (m x m, column-major, symmetric positive
 * semidefinite, positive diagonal) and bounds b > 0:
 *     r = u - H x,   |x_i| <= b_i,   r_i >= 0 if x_i = b_i,  r_i <= 0 if
 *     x_i = -b_i,  r_i = 0 if |x_i| < b_i.
 * st[i] in {-1, 0, +1} is the guess on entry (at -b, free, at +b) and the
 * solution's classification on exit. Active set with Cholesky solves; when
 * the free block is singular (dependent rows) projected Gauss-Seidel,
 * which still converges in H x. Returns 0, or 1 if not converged (*worst =
 * the unknown with the largest change). work: m*m + m doubles, iw: m.
 * maxit_cap, sweep_cap: 0, or lowered limits (at most maxit_cap - 1
 * active-set iterations, sweep_cap sweeps). cache (or NULL) keeps the
 * factor of the whole of H when every unknown is free, under key (m
 * entries; the same key must mean the same H): the next solve with that
 * key and every unknown free reuses it, the same bits as factoring again. */
int mhf__relay_solve(size_t m, const double *H, const double *u, const double *b, double *x,
                     double *r, signed char *st, double *work, size_t *iw, size_t *worst,
                     size_t maxit_cap, size_t sweep_cap, mhf__relay_cache *cache,
                     const size_t *key);

#endif
