/* relay.h - the relay (friction) problem of a time step: a box-constrained
 * convex quadratic programme. A leaf of the stepper: it depends on nothing
 * of the stepper (and forms and updates its own Cholesky factor). Private to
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
/* Rows appended to or deleted from a kept factor before it is formed
 * afresh. The rotations are orthogonal and a drift is not seen (4.4e4
 * updates of a 40-unknown factor stay within 1.1e-15 of a fresh factor,
 * tests/unit/test_relay.c without this limit); the limit bounds it on
 * blocks less well conditioned, for one fresh factor (of 200 unknowns the
 * cost of 30-70 updates) per 1000 updates. */
#define MHF__RELAY_REFRESH 1000

/* The Cholesky factor of the latest free block, kept by its caller (one
 * stepper) for the next solve: the free set changes by a few units from
 * one active-set iteration to the next and from one step to the next, and
 * the factor is then updated (a row appended: a triangular solve; a row
 * deleted: a rank-one update of the rows after it) in O(k^2) instead of
 * being formed again in O(k^3). Its rows are named by the key (the units)
 * so that a solve with another list of units keeps the rows of the units
 * they share. m = 0: nothing kept (the caller sets it when the entries of
 * H change, e.g. with the step size). Storage: key m entries and pos k
 * entries (at most the largest m), L k (k + 1) / 2 doubles. */
typedef struct mhf__relay_cache {
  size_t m;    /* the latest solve's unknowns (0: nothing kept) */
  size_t *key; /* m entries naming the rows of H (the units) */
  size_t k;    /* the factor's rows */
  size_t *pos; /* k entries: the row of H (index into key) of each factor row */
  double *L;   /* the lower factor by rows, packed: row a at L + a (a + 1) / 2,
                 * its diagonal entry as 1 / L_aa (the solves multiply) */
  size_t nupd; /* rows appended or deleted since the factor was formed afresh */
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
 * factor of the latest free block from one solve to the next, its rows
 * named by key (m entries): H's entry (i, j) must depend only on key[i]
 * and key[j] while the cache is kept (the stepper's H is the block of its
 * units of one matrix), and a solve starting from the free set of the
 * cached factor factors nothing. Without a cache the factor lives in work
 * and iw and is updated across the active-set iterations of the call.
 * The factor is formed afresh (in the order of the unknowns) when an
 * update would cost more, when MHF__RELAY_REFRESH updates have
 * accumulated, or when an appended row's pivot is not above
 * MHF__RELAY_PIVOT_TOL relative; only a fresh factor that is singular
 * sends the solve to projected Gauss-Seidel. Cost of an active-set
 * iteration with k free unknowns: O(k^2) for the solves and each row
 * appended or deleted, and m^2 multiply-adds for the residuals when an
 * unknown is at a bound (none when every unknown is free). The results
 * depend on the cache's history to rounding (the factor's order and
 * updates): a caller that needs the same bits from a run resets it
 * (m = 0) at the start of the run. */
int mhf__relay_solve(size_t m, const double *H, const double *u, const double *b, double *x,
                     double *r, signed char *st, double *work, size_t *iw, size_t *worst,
                     size_t maxit_cap, size_t sweep_cap, mhf__relay_cache *cache,
                     const size_t *key);

#endif
