/* la.h - the thin internal layer over LAPACKE/CBLAS. Only la.c includes
 * lapacke.h. Matrices are column-major n x n. Functions return 0 on success,
 * > 0 for a numerical failure (LAPACK's info), < 0 for no memory, unless
 * documented otherwise. Internal: not part of the public API.
 */
#ifndef MHF_LA_H
#define MHF_LA_H

#include <complex.h>
#include <stddef.h>

/* Largest model handled (dense n x n matrices). */
#define MHF__MAX_DOF 20000

/* 1 if symmetric A (n x n) is positive definite, 0 if not, -1 no memory. */
int mhf__is_positive_definite(const double *A, size_t n);

/* Generalized symmetric-definite eigenproblem K phi = w2 M phi.
 * w2[n] ascending; Phi (n x n, column-major) M-orthonormal (Phi^T M Phi = I),
 * each column signed so that its largest-magnitude entry is positive.
 * work may be NULL (allocated inside). */
int mhf__eig_sym(const double *K, const double *M, size_t n, double *w2, double *Phi);

/* Solve the real symmetric positive definite system A X = B (B n x nrhs,
 * overwritten with X). A is not modified. */
int mhf__solve_spd(const double *A, size_t n, double *B, size_t nrhs);

/* Complex symmetric (not Hermitian) factor-and-solve workspace (zsytrf/zsytrs). */
typedef struct mhf__zsym {
  size_t n;
  double complex *A;  /* n x n factor storage */
  int *ipiv;
  double complex *work;
  size_t lwork;
  double *rwork; /* 2n for zsycon */
} mhf__zsym;

int mhf__zsym_init(mhf__zsym *w, size_t n);
void mhf__zsym_free(mhf__zsym *w);
/* Factor w->A in place (upper triangle used). Returns LAPACK info (> 0:
 * exactly singular). anorm receives the 1-norm of A before factoring, rcond
 * the reciprocal condition estimate (pass NULL to skip the estimate). */
int mhf__zsym_factor(mhf__zsym *w, double *rcond);
/* Solve with the factor; B is n x nrhs column-major, overwritten. */
int mhf__zsym_solve(mhf__zsym *w, double complex *B, size_t nrhs);

/* y = A x for real column-major A (m x n). */
void mhf__dgemv(size_t m, size_t n, const double *A, const double *x, double *y);

/* ---- added for the time-stepper (src/stepper.c): no-allocation variant ---- */

/* As mhf__solve_spd, but the factor is formed in caller workspace `work`
 * (n * n doubles) so nothing is allocated. A is not modified. */
int mhf__solve_spd_work(const double *A, size_t n, double *B, size_t nrhs, double *work);

#endif
