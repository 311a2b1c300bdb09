/* mhf/freq_modal.h - the equivalent linear system (E10) at many frequencies
 * through one eigendecomposition (MODEL.md 3).
 *
 * For W > 0 the matrix of E10 is A(W) = -W^2 M + jW C + K + jS; for W < 0
 * it is its complex conjugate, so with a real load Y(-W) = conj(Y(W)); at
 * W = 0 it is K (no hysteretic term: sgn(0) = 0), which is solved directly.
 *
 * Classical form (C = 0, or C diagonal in the complex modes to 1e-10):
 * the complex symmetric pencil (K + jS, M) gives n modes psi_r with the
 * unconjugated normalisation psi_r^T M psi_s = delta_rs, and
 *     A(W)^{-1} = sum_r psi_r psi_r^T / (lambda_r - W^2 + jW c_r),
 *     c_r = psi_r^T C psi_r.
 * State-space form (any other C): the symmetric first-order pencil of
 * x = [y; jW y], (K + jS) y + s C y + s^2 M y with s = jW, gives 2n poles
 * s_r and vectors normalised by x_r^T [C M; M 0] x_r = 1; with psi_r the
 * displacement half,
 *     A(W)^{-1} = sum_r psi_r psi_r^T / (jW - s_r).
 * The eigenvectors of a complex symmetric matrix are orthogonal in the
 * unconjugated product only when they are well determined. Exactly
 * repeated eigenvalues (symmetric plans) are handled: each cluster's
 * vectors are re-orthonormalised in that product. So are near-repeated
 * ones (vectors mixed by rounding, eps / gap), each such mode's estimated
 * error (near_error) kept below 1e-10. Defective or nearly defective
 * eigenvalues make the basis ill-conditioned, which the plan measures (the
 * defect of Psi^T B Psi = I, the eigenvalue condition numbers and
 * near_error) and refuses. A plan never gives a silently wrong answer: callers
 * also verify it at sample frequencies against the direct solve
 * (mhf_freq_modal_verify; mhf_freq_solver_setup does both).
 *
 * Cost: O(n^3) once (zgeev of n, or of 2n for the state-space form; dsygvd
 * when S = 0; O(n^2) for a chain, whose mass-normalised K + jS is
 * tridiagonal: QL and inverse iteration, see mhf__zgeev), then O(modes) per frequency for the modal factors
 * (vectorised over frequencies) and one GEMM of (outputs x modes) x
 * (modes x frequencies) back to physical outputs (a ZGEMM, by the 3M
 * method for large models, or for small models a DGEMM of the factors'
 * real and imaginary parts), instead of an
 * O(n^3) factorisation per frequency.
 * Matrices are column-major.
 *
 * Threads: a modal plan is read-only once created; any number of threads
 * may use one plan (and the linear plan it was made of) at once. Every
 * function here that solves directly makes its own workspace
 * (mhf_linear_work) for the call.
 */
#ifndef MHF_FREQ_MODAL_H
#define MHF_FREQ_MODAL_H

#include "mhf/export.h"

#include <complex.h>
#include <stddef.h>

#include "mhf/error.h"
#include "mhf/linear.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The frequency-domain solver of a response: chosen by size (auto), the
 * direct solve of E10 at every frequency, or the modal one. */
typedef enum mhf_solver { MHF_SOLVER_AUTO = 0, MHF_SOLVER_DIRECT, MHF_SOLVER_MODAL } mhf_solver;

typedef enum mhf_modal_form {
  MHF_MODAL_NONE = 0,   /* not modal (the direct solver was used) */
  MHF_MODAL_CLASSICAL,  /* n modes of (K + jS, M), C diagonal in them */
  MHF_MODAL_STATE_SPACE /* 2n poles of the first-order form */
} mhf_modal_form;

/* Limits of the plan and of the verification (their reasons in freq_modal.c). */
#define MHF_MODAL_DEFECT_MAX 1e-10    /* largest |(Psi^T B Psi - I)_rs| accepted */
#define MHF_MODAL_CONDITION_MAX 1e6   /* largest eigenvalue condition number accepted */
#define MHF_MODAL_CLASSICAL_TOL 1e-10 /* |c_rs| / sqrt|c_r c_s| below which C is classical */
#define MHF_MODAL_VERIFY_TOL 1e-8     /* modal vs direct, relative, at the sampled frequencies */

typedef struct mhf_freq_modal {
  size_t n;  /* degrees of freedom */
  size_t nm; /* modes: n (classical) or 2n (state space) */
  mhf_modal_form form;
  double complex *pole; /* nm: lambda_r (classical) or s_r (state space) */
  double complex *c;    /* nm: psi_r^T C psi_r (classical; zero otherwise) */
  double complex *Psi;  /* n x nm: modal vectors in physical coordinates */
  double complex *beta; /* nm: psi_r^T (-M r), the modal ground load */
  double basis_defect;  /* max |(X^T B X - I)_rs| in mass-normalised coordinates */
  double condition;     /* max_r of the eigenvalue condition number ||x|| ||B x|| / |x^T B x| */
  double coupling;      /* classical test: max_{r != s} |c_rs| / sqrt|c_r c_s| (0 when C = 0) */
  double near_error;    /* estimated relative error of near-repeated modes re-orthogonalised
                            (0 when none was; limit MHF_MODAL_DEFECT_MAX) */
  void *impl;
} mhf_freq_modal;

/* Plan the modal solver of L's current K, C, S and M (borrowed; L must
 * outlive the plan; the plan does not follow later changes of L).
 * An ill-conditioned basis (defect above MHF_MODAL_DEFECT_MAX or condition
 * above MHF_MODAL_CONDITION_MAX) is MHF_ESINGULAR with a message saying
 * which; the measured values are still reported in *defect and *condition
 * when those are not NULL. Cost O(n^3); allocates. */
MHF_API mhf_freq_modal *mhf_freq_modal_create(const mhf_linear *L, double *defect,
                                              double *condition, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_freq_modal_destroy(mhf_freq_modal *p);

/* h_r = 1 / d_r(w) for one frequency w > 0 (h has nm entries), with
 * d_r = lambda_r - w^2 + jw c_r (classical) or jw - s_r (state space).
 * MHF_ESINGULAR (err filled, naming the frequency) when some |d_r| is below
 * 1e-13 of its scale: an undamped natural frequency on w. O(nm), no
 * allocation. */
MHF_API int mhf_freq_modal_inverse(const mhf_freq_modal *p, double w, double complex *h,
                                   mhf_error *err);

/* beta_r = psi_r^T b for a real load b (n): nm entries. O(n nm). */
MHF_API void mhf_freq_modal_load(const mhf_freq_modal *p, const double *b, double complex *beta);

/* Projections of the modes on output rows R (nr x n, column-major real; an
 * output is R y): P = (R Psi)^T, nm x nr column-major (P[r + i nm]). Zero
 * entries of R are skipped (output rows are usually sparse). */
MHF_API void mhf_freq_modal_project(const mhf_freq_modal *p, const double *R, size_t nr,
                                    double complex *P);

/* Ground responses of the outputs R (NULL: every DOF, nr = n) at nw
 * frequencies w (any sign; 0 solved directly with K through L): Y is
 * nr x nw column-major, Y[i + k nr] = (R A(w_k)^{-1} (-M r))_i. Allocates
 * its workspace once (frequencies in blocks). */
MHF_API int mhf_freq_modal_ground(const mhf_freq_modal *p, const mhf_linear *L, const double *R,
                                  size_t nr, const double *w, size_t nw, double complex *Y,
                                  mhf_error *err);

/* Largest relative difference max_k ||Y_modal - Y_direct||_inf /
 * ||Y_direct||_inf over nw frequencies w > 0 for the load b0 + jW b1 (b1
 * may be NULL; b0 NULL = the ground load -M r), the direct responses from
 * mhf_linear_solve. *rel receives it and *worst (may be NULL) the
 * frequency where it occurs. Cost nw direct solves. */
MHF_API int mhf_freq_modal_verify(const mhf_freq_modal *p, const mhf_linear *L, const double *b0,
                                  const double *b1, const double *w, size_t nw, double *rel,
                                  double *worst, mhf_error *err);

/* Up to max frequencies of a set to verify at: those nearest the two
 * lowest and the highest modal frequencies, plus spread ones; when the
 * plan re-orthogonalised near-repeated modes (near_error > 0), first the
 * one nearest the mode of near_error, and up to max + 1 (out must hold
 * them). The set is
 * w[0..nw) or, when w is NULL, the grid k dw, k = 1..nw-1. Writes the
 * chosen frequencies to out and returns how many. */
MHF_API size_t mhf_freq_modal_sample(const mhf_freq_modal *p, const double *w, double dw, size_t nw,
                                     double *out, size_t max);

/* ---- choosing the solver ---- */

typedef struct mhf_solver_report {
  mhf_solver requested; /* as asked */
  mhf_solver used;      /* MHF_SOLVER_DIRECT or MHF_SOLVER_MODAL */
  mhf_modal_form form;  /* of the modal plan (NONE when direct) */
  int fell_back;        /* auto tried the modal solver and rejected it (a warning says why) */
  double basis_defect, condition, coupling; /* of the plan, when one was made (else 0) */
  double near_error;   /* of the plan (mhf_freq_modal.near_error), when one was made */
  double verify_rel;   /* modal vs direct at the sampled frequencies (0 when not checked) */
  size_t verify_count; /* how many frequencies were checked */
} mhf_solver_report;

/* The dense estimate of auto's choice: 1 when the modal solver is
 * expected to be cheaper for nsolve frequency solves of a dense n-DOF
 * model taken to every DOF (an eigendecomposition, costed as the
 * state-space form, against nsolve dense factorisations).
 * mhf_freq_solver_setup's auto refines it with the plan's structure. */
MHF_API int mhf_freq_modal_preferred(size_t n, size_t nsolve);

/* Choose and prepare the solver for nsolve solves at the nw frequencies
 * of the set (w, dw, nw), taken to nout output rows (0: every DOF).
 * AUTO chooses before any plan is made, by a cost estimate from the
 * plan's structure (freq_modal.c, auto_prefers_modal): the direct
 * solver's factorisation (banded, O(n b^2), when L->bandwidth is small;
 * else dense, O(n^3)) against the eigendecomposition (the QL path of a
 * tridiagonal pencil with C a multiple of M, O(n^2); zgeev of n when C is
 * a multiple of M; else of the state-space form's 2n), the modal factors
 * and the product back to nout outputs. So a chain with many outputs goes
 * direct without trying the modal plan. DIRECT -> *plan NULL;
 * MODAL, or AUTO when preferred -> a plan, verified against the direct
 * solve (for the load b0 + jW b1, as mhf_freq_modal_verify) at up to six
 * frequencies of the set (w, dw, nw) chosen by mhf_freq_modal_sample (three
 * from 300 DOFs: those nearest the two lowest and the highest mode; one
 * more near a re-orthogonalised near-repeated mode), plus up to four
 * `extra` ones (aliases, say).
 * With MHF_SOLVER_MODAL an ill-conditioned basis is MHF_ESINGULAR and a
 * failed check MHF_ENUMERIC, each saying why (an error, not a wrong
 * answer); so is a linearization without a fixed pencil
 * (MHF_EUNSUPPORTED). With MHF_SOLVER_AUTO the first two become a warning
 * appended to warn (may be NULL) and the direct solver (*plan NULL), the
 * last the direct solver. A direct solve that fails at a verified
 * frequency is returned as is (it fails for both solvers). rep (may be
 * NULL) says what was done. */
MHF_API int mhf_freq_solver_setup(const mhf_linear *L, mhf_solver solver, size_t nsolve,
                                  size_t nout, const double *w, double dw, size_t nw,
                                  const double *extra, size_t nextra, const double *b0,
                                  const double *b1, mhf_freq_modal **plan, mhf_solver_report *rep,
                                  mhf_warnings *warn, mhf_error *err);

/* Ground responses of every DOF at nw frequencies (any sign) with the
 * chosen solver: Y is n x nw, Y[i + k n]. The modal solver is verified at
 * a sample of the frequencies (mhf_freq_solver_setup; its warnings
 * appended to warn, which may be NULL). */
MHF_API int mhf_freq_response(const mhf_linear *L, mhf_solver solver, const double *w, size_t nw,
                              double complex *Y, mhf_solver_report *rep, mhf_warnings *warn,
                              mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
