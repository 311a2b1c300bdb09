/* mhf/linear.h - the equivalent linear system (MODEL.md 3, E8-E10, E13).
 *
 *   S = (4/pi) sum_i mu_i g_i count_i L_i^T L_i   (MHF, E9)
 *     + (2/pi) sum_i mu_i e_i count_i L_i^T L_i   (Reid: its first harmonic)
 *   [ -W^2 M + j W C + K + j sgn(W) S ] Y(W) = F(W)                    (E10)
 *
 * C here is the inherent damping plus viscous dampers; with the viscous
 * (modal strain energy) linearization S is replaced by extra classical
 * damping with zeta_r = phi_r^T S phi_r / (2 omega_r^2) (phi_r M-normal).
 * Coulomb dampers are amplitude dependent: a model with one is refused
 * (MHF_EUNSUPPORTED). Braces and actuator lag are not linearized: the ideal
 * device is used and a warning says so.
 *
 * mhf_linear is a plan: create it once (allocates, builds matrices, modes),
 * then solve at as many frequencies as needed without allocating.
 * Matrices are n x n column-major.
 */
#ifndef MHF_LINEAR_H
#define MHF_LINEAR_H

#include <complex.h>
#include <stddef.h>

#include "mhf/case.h"
#include "mhf/error.h"
#include "mhf/model.h"
#include "mhf/modal.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MHF_WARN_MAX 16
#define MHF_WARN_LEN 256

typedef struct mhf_warnings {
  size_t n;
  char text[MHF_WARN_MAX][MHF_WARN_LEN];
} mhf_warnings;

/* Append a warning (dropped silently past MHF_WARN_MAX). */
void mhf_warnings_add(mhf_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Equivalent hysteretic stiffness s_i of one damper (count included):
 * 4 mu g / pi (mhf), 2 mu e / pi (reid), 0 otherwise. */
double mhf_damper_s(const mhf_damper *d);

/* S of E9 into out (n x n). */
void mhf_linear_S(const mhf_model *m, double *out);

typedef struct mhf_linear {
  const mhf_model *model; /* borrowed */
  size_t n, nd;
  mhf_linearization kind;
  double *K;         /* stiffness used in E10: the structure's K plus sum k_i L_i^T L_i */
  double *S;         /* hysteretic matrix used in E10 (zero for the viscous linearization) */
  double *S_full;    /* E9 whatever the linearization */
  double *C;         /* viscous matrix used in E10 */
  double *s_damper;  /* nd: s_i used for the hysteretic force j sgn(W) s_i Delta_i */
  double *k_damper;  /* nd: in-phase equivalent stiffness k_i (0 for the ideal device) */
  double *c_damper;  /* nd: viscous coefficient (count included) of viscous dampers */
  mhf_modes *modes;  /* undamped modes of (K, M) */
  double *zeta_inherent;   /* n: phi_r^T C phi_r / (2 omega_r) */
  double *zeta_equivalent; /* n: phi_r^T S phi_r / (2 omega_r^2) */
  double *alpha_modal;     /* n: E14 with D = (pi/4) S */
  mhf_warnings warnings;
  void *impl; /* workspace */
} mhf_linear;

/* Plan the equivalent linear system of m (borrowed; must outlive the plan). */
mhf_linear *mhf_linear_create(const mhf_model *m, mhf_linearization kind, mhf_error *err);

void mhf_linear_destroy(mhf_linear *L);

/* Rebuild K, S and (for the viscous linearization) C from the per-damper
 * equivalents k_damper, s_damper and c_damper, after a caller changed them
 * (an amplitude-dependent describing function, say):
 *   K = K_model + sum k_i L_i^T L_i,  S = sum s_i L_i^T L_i,
 *   C = C_model + sum c_i L_i^T L_i (+ the modal strain energy equivalent of S
 *   for the viscous linearization, S then being zero).
 * zeta_equivalent and alpha_modal are updated. Cost O(nd n^2). */
int mhf_linear_assemble(mhf_linear *L, mhf_error *err);

/* Solve A(W) X = B for nrhs right-hand sides (B n x nrhs column-major,
 * overwritten with X). A singular or ill-conditioned A (reciprocal
 * condition below 1e-13) is MHF_ESINGULAR naming the frequency. */
int mhf_linear_solve(mhf_linear *L, double w, double complex *B, size_t nrhs, mhf_error *err);

/* Relative displacement per unit ground acceleration at W: solves with
 * F = -M r. Y has n entries. */
int mhf_linear_ground(mhf_linear *L, double w, double complex *Y, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
