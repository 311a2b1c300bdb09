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

typedef struct mhf_history {
  size_t n, nd, nt;
  double dt;
  double *y; /* relative displacement, nt x n            */
  double *a; /* absolute acceleration y'' + r a_g, nt x n */
  double *d; /* damper deformation L_i y, nt x nd         */
  double *f; /* damper force (all `count` devices), nt x nd */
  double *N; /* contact force per device, nt x nd (nonlinear only; zero otherwise) */
  double *P; /* prior local peak P[delta], nt x nd (nonlinear only; zero otherwise) */
} mhf_history;

/* Allocate with every array zeroed; NULL on failure. Cost O(nt (n + nd)). */
MHF_API mhf_history *mhf_history_create(size_t n, size_t nd, size_t nt, double dt, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_history_destroy(mhf_history *h);

/* Peak absolute values: disp[n], acc[n], def[nd], force[nd] (any may be NULL). */
MHF_API void mhf_history_peaks(const mhf_history *h, double *disp, double *acc, double *def,
                       double *force);

#ifdef __cplusplus
}
#endif
#endif
