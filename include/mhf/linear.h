/* mhf/linear.h - the equivalent linear system (MODEL.md 3, E8-E10, E13;
 * docs/linear.md, docs/linearization.md).
 *
 * Each damper i is replaced by its steady-state describing function
 * k_i = k'_i + j s_i (mhf/describe.h; count included):
 *
 *   K_eq = K + sum_i k'_i L_i^T L_i,   S = sum_i s_i L_i^T L_i   (E9)
 *   [ -W^2 M + j W C + K_eq + j sgn(W) S ] Y(W) = F(W)          (E10)
 *
 *  - ideal MHF: k' = 0, s = 4 mu g / pi (E8); Reid: s = 2 mu e / pi;
 *  - MHF behind a brace (E7): the elastic-perfectly-plastic closed form
 *    (k' > 0, s < 4 mu g / pi; pure stiffness k_b when k_b <= mu g);
 *  - the actuator lag tau does not change the steady state: it is exact
 *    there and invisible to the linearization (transients only);
 *  - viscous dampers add count c L^T L to C;
 *  - amplitude-dependent dampers (coulomb; n_min > 0) need an amplitude:
 *    mhf_linear_create refuses coulomb (MHF_EUNSUPPORTED) and uses the
 *    n_min-free equivalent with a warning for n_min, unless its options
 *    ask for amplitude_dependent (then mhf_linear_iterate finds the
 *    amplitude: src/linear/linear_iter.c) or coulomb_off (the structure
 *    without its passive friction dampers).
 *
 * Linearizations (mhf_linearization):
 *  - hysteretic: E10 as written (not causal: a precursor before the
 *    excitation, see mhf_linear_precursor);
 *  - viscous: S replaced by extra classical damping with zeta_r =
 *    phi_r^T S phi_r / (2 omega_r^2) (phi_r M-normal modes of (K_eq, M));
 *  - causal: j sgn(W) S replaced by kappa(W) S with Biot's causal
 *    hysteretic model (a 1/r spectrum of Maxwell relaxations above eps,
 *    of which Makris's causal hysteretic element is the eps -> 0 limit),
 *    normalised at a reference frequency W_r:
 *      kappa(W) = [ln(1 + jW/eps) - ln|1 + jW_r/eps|] / atan(W_r/eps),
 *    kappa(W_r) = j exactly; its real part (2/pi-like logarithm of W/W_r)
 *    is what the Kramers-Kronig relations demand of a nearly constant
 *    loss; at W = 0 it is -beta = -ln|1 + jW_r/eps| / atan(W_r/eps), and
 *    eps is raised when needed so that K_eq - beta S keeps half of the
 *    static stiffness (stability).
 *
 * mhf_linear is a plan: create it once (allocates, builds matrices, modes),
 * then solve at as many frequencies as needed. Matrices are n x n
 * column-major.
 *
 * Threads: a plan is read-only once created, so several threads may use
 * one plan at once (mhf_linear_solve, mhf_linear_ground, the frequency
 * responses of mhf/freq_modal.h and the time responses of mhf/response.h)
 * provided each passes its own workspace (mhf_linear_work) or NULL. The
 * functions that change a plan (mhf_linear_set_amplitudes,
 * mhf_linear_assemble, mhf_linear_iterate) must not run while another
 * thread uses it. The model must not change while a plan of it exists.
 */
#ifndef MHF_LINEAR_H
#define MHF_LINEAR_H

#include "mhf/export.h"

#include <complex.h>
#include <stddef.h>

#include "mhf/error.h"
#include "mhf/model.h"
#include "mhf/modal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_linearization {
  MHF_LINEARIZATION_HYSTERETIC = 0, /* E10                              */
  MHF_LINEARIZATION_VISCOUS,        /* modal strain energy, MODEL.md 3 */
  MHF_LINEARIZATION_CAUSAL          /* Biot's causal hysteretic model (above) */
} mhf_linearization;

/* Name of a linearization as written in case files ("hysteretic",
 * "viscous", "causal"). */
MHF_API const char *mhf_linearization_name(mhf_linearization kind);

#define MHF_WARN_MAX 16
#define MHF_WARN_LEN 256

typedef struct mhf_warnings {
  size_t n;
  char text[MHF_WARN_MAX][MHF_WARN_LEN];
} mhf_warnings;

/* Append a warning (dropped silently past MHF_WARN_MAX). */
MHF_API void mhf_warnings_add(mhf_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Equivalent hysteretic stiffness s_i of the ideal (rigid, n_min-free)
 * device (count included): 4 mu g / pi (mhf), 2 mu e / pi (reid), 0
 * otherwise. The plan's s_damper includes braces (mhf/describe.h). */
MHF_API double mhf_damper_s(const mhf_damper *d);

/* S of E9 for the ideal devices into out (n x n). */
MHF_API void mhf_linear_S(const mhf_model *m, double *out);

typedef struct mhf_linear {
  const mhf_model *model; /* borrowed (or the plan's own copy, with coulomb_off) */
  size_t n, nd;
  mhf_linearization kind;
  double *K;               /* stiffness used in E10: the structure's K plus sum k_i L_i^T L_i */
  double *S;               /* hysteretic matrix used in E10 (zero for the viscous linearization) */
  double *S_full;          /* E9 whatever the linearization */
  double *C;               /* viscous matrix used in E10 */
  double *s_damper;        /* nd: s_i used for the hysteretic force j sgn(W) s_i Delta_i */
  double *k_damper;        /* nd: in-phase equivalent stiffness k_i (0 for the ideal device) */
  double *c_damper;        /* nd: viscous coefficient (count included) of viscous dampers */
  mhf_modes *modes;        /* undamped modes of (K, M) */
  double *zeta_inherent;   /* n: phi_r^T C phi_r / (2 omega_r) */
  double *zeta_equivalent; /* n: phi_r^T S phi_r / (2 omega_r^2) */
  double *alpha_modal;     /* n: E14 with D = (pi/4) S */
  mhf_warnings warnings;   /* of the plan's creation and of the calls that change it */
  void *impl;              /* private, read-only once created */
  /* amplitude-dependent dampers (options.amplitude_dependent, mhf_linear_iterate) */
  int *amplitude_dependent; /* nd: 1 for coulomb and n_min > 0 (when planned as such) */
  size_t n_amplitude;       /* how many */
  double *amplitude;        /* nd: effective amplitude behind k_damper, s_damper (0 = none yet) */
  int *locked;              /* nd: 1 when that equivalent was capped (the device locks) */
  /* causal linearization (kind MHF_LINEARIZATION_CAUSAL) */
  double causal_wr;   /* reference frequency W_r, rad/s */
  double causal_eps;  /* low cut-off eps, rad/s */
  double causal_beta; /* -kappa(0) */
  /* the half-bandwidth of M, C, K and S together (the largest |i - j| of a
   * nonzero entry of any of them), found by mhf_linear_assemble: 1 for a
   * chain with lumped masses. The direct solves use a banded factorisation
   * when it is below n / 4 (O(n b^2) a frequency instead of O(n^3)). */
  size_t bandwidth;
} mhf_linear;

/* Options of mhf_linear_create; zero-initialised = defaults. */
typedef struct mhf_linear_options {
  mhf_linearization kind;
  int amplitude_dependent;    /* 1: plan coulomb and n_min dampers (equivalents zero until
                                 mhf_linear_set_amplitudes or mhf_linear_iterate) */
  double causal_reference_hz; /* causal: W_r / (2 pi); 0 = fundamental of (K_eq, M) */
  double causal_cutoff_ratio; /* causal: eps / W_r; 0 = 0.1 */
  int coulomb_off;            /* 1: coulomb dampers are left out (as law off): the plan of
                                 the structure without its passive friction, whose modes and
                                 decay set a case's default duration */
} mhf_linear_options;

/* Plan the equivalent linear system of m (borrowed; must outlive the plan)
 * with options opt (NULL: zero options, the hysteretic linearization).
 * Coulomb dampers are refused (MHF_EUNSUPPORTED) unless opt asks for
 * amplitude_dependent or coulomb_off. Errors of the model's modes and
 * describing functions; MHF_ENOMEM. Cost O(n^3) (the modes). */
MHF_API mhf_linear *mhf_linear_create(const mhf_model *m, const mhf_linear_options *opt,
                                      mhf_error *err);

/* Set the effective amplitude of each amplitude-dependent damper
 * (amplitude[j] for j with L->amplitude_dependent[j]; others ignored),
 * recompute its k_damper, s_damper from the steady-state describing
 * function at that amplitude (closed form, else numerical at the
 * fundamental frequency), and reassemble. An amplitude <= 0 (a damper
 * that does not move) gives the equivalent at a tiny amplitude, capped:
 * s_i and k_i at most 1e6 times the stiffness L_i K L_i^T / |L_i|^4 the
 * structure offers along L_i (the device is then effectively locked).
 * MHF_OK or an error of the describing function or the assembly. */
MHF_API int mhf_linear_set_amplitudes(mhf_linear *L, const double *amplitude, mhf_error *err);

/* The complex stiffness of damper j at W in the model, beyond the
 * j sgn(W) s_j and j W c_j terms: k_damper[j] (hysteretic and viscous
 * linearizations), k_damper[j] + s_j (kappa(W) - j sgn W) (causal). The
 * damper force is then F_j = (extra + j sgn(W) s_j + j W c_j) Delta_j. */
MHF_API double complex mhf_linear_force_extra(const mhf_linear *L, size_t j, double w);

MHF_API void mhf_linear_destroy(mhf_linear *L);

/* Rebuild K, S and (for the viscous linearization) C from the per-damper
 * equivalents k_damper, s_damper and c_damper, after a caller changed them
 * (an amplitude-dependent describing function, say):
 *   K = K_model + sum k_i L_i^T L_i,  S = sum s_i L_i^T L_i,
 *   C = C_model + sum c_i L_i^T L_i (+ the modal strain energy equivalent of S
 *   for the viscous linearization, S then being zero).
 * zeta_equivalent and alpha_modal are updated. Cost O(nd n^2) plus O(n^3)
 * at BLAS-3 speed (the modal ratios, two or three n x n x n DGEMMs; and
 * the modes of the stiffened structure when braces add stiffness). */
MHF_API int mhf_linear_assemble(mhf_linear *L, mhf_error *err);

/* A caller-owned workspace for the solves of plan L (its factorisation of
 * A(W)): one per thread. NULL on failure (MHF_ENOMEM). */
typedef struct mhf_linear_work mhf_linear_work;
MHF_API mhf_linear_work *mhf_linear_work_create(const mhf_linear *L, mhf_error *err);
/* NULL is harmless. */
MHF_API void mhf_linear_work_destroy(mhf_linear_work *w);

/* Solve A(W) X = B for nrhs right-hand sides (B n x nrhs column-major,
 * overwritten with X), A(W) = -W^2 M + j W C + K + j sgn(W) S (kappa(W) S
 * for the causal linearization), in workspace w (made for L; NULL: one is
 * allocated for the call). A singular or ill-conditioned A (reciprocal
 * condition below 1e-13) is MHF_ESINGULAR naming the frequency; at W = 0
 * err->detail is then MHF_DETAIL_FREE_FLOATING (K singular: a structure
 * not fixed to the ground). Cost O(n^3) (a symmetric factorisation), or
 * for a banded plan (L->bandwidth = b below n / 4, n above 8) O(n b^2):
 * the assembly of the band only and a band LU (O(n) for a chain with
 * lumped masses). A workspace made before the plan's bandwidth grew
 * (mhf_linear_assemble) is enlarged once here (MHF_ENOMEM if it cannot). */
MHF_API int mhf_linear_solve(const mhf_linear *L, mhf_linear_work *w, double W, double complex *B,
                             size_t nrhs, mhf_error *err);

/* Relative displacement per unit ground acceleration at W: solves with
 * F = -M r (mhf_linear_solve). Y has n entries. */
MHF_API int mhf_linear_ground(const mhf_linear *L, mhf_linear_work *w, double W, double complex *Y,
                              mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
