/* mhf/history.h - response histories on a uniform time grid.
 *
 * Shared by the linear (FFT) and the nonlinear (time-stepping) analyses, so
 * outputs and comparisons treat them alike. Arrays are time-major: sample k
 * of DOF i is y[k * n + i], of damper j is d[k * nd + j]. Times are
 * t_k = k * dt, k = 0 .. nt-1.
 */
#ifndef MHF_HISTORY_H
#define MHF_HISTORY_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The maxima of |x(t)| of the continuous response over the response
 * duration, and when they occur: found by the solver that made the
 * history between its samples (the stepper from each step's polynomial,
 * the linear method from the frequency-domain solution), so they may
 * exceed every row. Arrays of n (y, a) and nd (d, f) entries. base_shear
 * is max |V(t)|, V = r^T M a_abs(t) (r the influence vector). */
typedef struct mhf_peaks {
  double *y, *a, *d, *f;
  double *t_y, *t_a, *t_d, *t_f;
  double base_shear, t_base_shear;
  int continuous; /* 1: found between samples by the solver; 0: the rows' maxima */
} mhf_peaks;

typedef struct mhf_history {
  size_t n, nd, nt;
  double dt;
  mhf_peaks peaks; /* allocated with the history; filled by the solver (see mhf_peaks) */
  double *y;       /* relative displacement, nt x n            */
  double *a;       /* absolute acceleration y'' + r a_g, nt x n */
  double *d;       /* damper deformation L_i y, nt x nd         */
  double *f;       /* damper force (all `count` devices), nt x nd */
  double *N;       /* contact force per device, nt x nd (nonlinear only; zero otherwise) */
  double *P;       /* prior local peak P[delta], nt x nd (nonlinear only; zero otherwise) */
} mhf_history;

/* Allocate with every array zeroed; NULL on failure. Cost O(nt (n + nd)). */
MHF_API mhf_history *mhf_history_create(size_t n, size_t nd, size_t nt, double dt, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_history_destroy(mhf_history *h);

/* Peak absolute values: disp[n], acc[n], def[nd], force[nd] (any may be
 * NULL): h->peaks (the continuous maxima, when the solver found them),
 * else the maxima over the rows. */
MHF_API void mhf_history_peaks(const mhf_history *h, double *disp, double *acc, double *def,
                               double *force);

/* Fill h->peaks from the rows (maxima over the samples and their times;
 * base_shear from V_k = sum_i mr[i] a[k n + i] with mr = M r, n entries,
 * or 0 when mr is NULL) and set h->peaks.continuous = 0. The starting point
 * of a solver's refinement between samples. */
MHF_API void mhf_history_sample_peaks(mhf_history *h, const double *mr);

#ifdef __cplusplus
}
#endif
#endif
