/* mhf/modal.h - undamped modes of (K, M) and classical damping (MODEL.md 1).
 *
 *   K Phi = M Phi Omega^2,  Phi^T M Phi = I
 *   C = M Phi diag(2 zeta_r omega_r) Phi^T M
 *
 * Phi is n x n column-major, mode r in column r, modes by ascending
 * frequency, each signed so that its largest entry is positive.
 */
#ifndef MHF_MODAL_H
#define MHF_MODAL_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mhf_modes {
  size_t n;
  double *omega2; /* n eigenvalues omega_r^2 (ascending; may be ~0 for free-floating models) */
  double *omega;  /* n, rad/s (0 when omega2 <= 0) */
  double *Phi;    /* n x n */
} mhf_modes;

/* Modes of (K, M); M must be positive definite. NULL on failure. Cost O(n^3). */
MHF_API mhf_modes *mhf_modes_create(const double *K, const double *M, size_t n, mhf_error *err);

MHF_API void mhf_modes_destroy(mhf_modes *m);

/* out = M Phi diag(2 zeta_r omega_r) Phi^T M (n x n). zeta has n entries. */
MHF_API int mhf_modes_damping(const mhf_modes *modes, const double *M, const double *zeta,
                              double *out, mhf_error *err);

/* Modal damping ratios of a symmetric C, taking only the diagonal of
 * Phi^T C Phi: zeta_r = phi_r^T C phi_r / (2 omega_r). out has n entries.
 * MHF_ENOMEM as mhf_modes_quads. */
MHF_API int mhf_modes_ratios(const mhf_modes *modes, const double *C, double *out, mhf_error *err);

/* out_r = phi_r^T A phi_r for the n columns of Phi (n x n) and an n x n
 * column-major A: blocks of A Phi by DGEMM (O(n^3) at BLAS-3 speed).
 * MHF_ENOMEM when its workspace (up to 16 MB) cannot be had. */
MHF_API int mhf_modes_quads(const double *A, const double *Phi, size_t n, double *out,
                            mhf_error *err);

/* x^T A y for n-vectors and an n x n column-major matrix. */
MHF_API double mhf_quad(const double *A, const double *x, const double *y, size_t n);

#ifdef __cplusplus
}
#endif
#endif
