/* stepper_reduce.h - the Ritz basis of the reduced stepper option
 * (docs/stepper.md section 8). Internal: not part of the public API.
 *
 * The basis Psi (n x m, column-major, M-orthonormal: Psi^T M Psi = I) is
 *   - the p lowest undamped modes of (K, M), p chosen by the criterion of
 *     mhf_stepper_options (cutoff frequency / effective mass / count; by
 *     default the Nyquist frequency of the record, see stepper.c), and
 *   - the static responses K^{-1} [M r, L_1^T, ..., L_nd^T] to the ground
 *     load and the damper load vectors, with their part in the retained
 *     modes removed (they lie in the span of the truncated modes), made
 *     M-orthonormal and re-diagonalised (Ritz vectors: Psi^T K Psi is
 *     diagonal). Dependent load vectors (parallel damper rows) are dropped.
 * The reduced model in the coordinates q (y = Psi q) is
 *   M_r = I, K_r = diag(omega^2), C_r = Psi^T C Psi, r_r = Psi^T M r,
 *   damper rows L_i Psi (everything else of the dampers unchanged),
 * so the stepper runs on it unchanged: the friction relay, the peak
 * location and the laws see delta = L Psi q.
 */
#ifndef MHF_STEPPER_REDUCE_H
#define MHF_STEPPER_REDUCE_H

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/model.h"
#include "mhf/stepper.h"

typedef struct mhf__ritz {
  mhf_model *red;       /* reduced model, m DOFs (owned) */
  double *Psi;          /* n x m (owned) */
  size_t n, m;          /* full and reduced sizes */
  size_t modes;         /* retained modes (the first columns of Psi) */
  size_t statics;       /* static Ritz vectors (the last m - modes columns) */
  double omega_mode;    /* highest retained mode, rad per time unit */
  double omega_ritz;    /* highest static Ritz frequency (0 if none) */
  double mass_fraction; /* effective mass along r of the retained modes / r^T M r */
} mhf__ritz;

/* The undamped modes of the full model, computed once per stepper. */
typedef struct mhf__modal {
  size_t n;
  double *w2;   /* n eigenvalues omega^2, ascending */
  double *Phi;  /* n x n, M-orthonormal */
  double *Mr;   /* M r */
  double *gam;  /* participations phi_k^T M r (effective mass gam^2) */
  double total; /* r^T M r */
} mhf__modal;

/* The undamped modes (mhf__eig_sym, LAPACK). MHF_OK, or MHF_ENOMEM / MHF_ENUMERIC with err filled (md
 * then empty). O(n^3). */
int mhf__modal_compute(const mhf_model *m, mhf__modal *md, mhf_error *err);
void mhf__modal_free(mhf__modal *md);

/* Number of modes p for the criterion: the largest of `modes`, the count
 * of modes with frequency <= cutoff (cycles per time unit; 0 = none) and
 * the count that reaches mass_fraction of r^T M r (0 = none); 1 <= p <= n. */
size_t mhf__ritz_modes_for(const mhf__modal *md, double cutoff, double mass_fraction, size_t modes);

/* Build the basis (the first p modes plus, unless modes_only, the static
 * vectors) and the reduced model of m (validated by the caller). MHF_OK, or
 * MHF_ENOMEM / MHF_ENUMERIC with err filled; on error *out is empty.
 * O(n^2 (p + nd) + n m^2). */
int mhf__ritz_build(const mhf_model *m, const mhf__modal *md, size_t p, int modes_only,
                    mhf__ritz *out, mhf_error *err);

/* Classical damping in a basis of modes: when every off-diagonal entry of
 * the reduced C is rounding beside the diagonal (|C_ab| <= TOL (sqrt(C_aa
 * C_bb) + FLOOR max_c C_cc)), set them to zero and return 1; otherwise
 * leave C as it is and return 0. Dropping entries of that size changes C
 * by a relative 1e-12 at most (docs/stepper.md, the modal form). */
#define MHF__CLASSICAL_TOL 1e-12
#define MHF__CLASSICAL_FLOOR 1e-3
int mhf__ritz_diagonal_damping(mhf__ritz *rz);

/* Free what mhf__ritz_build allocated; an empty (zeroed) record is harmless. */
void mhf__ritz_free(mhf__ritz *r);

#endif
