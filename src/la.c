/* la.c - LAPACKE/CBLAS wrappers (see la.h). */
#include "la.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

_Static_assert(sizeof(lapack_int) == sizeof(int), "la.h stores pivots as int");

int mhf__is_positive_definite(const double *A, size_t n) {
  double *T = malloc(n * n * sizeof(double));
  if (!T)
    return -1;
  memcpy(T, A, n * n * sizeof(double));
  lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', (lapack_int)n, T, (lapack_int)n);
  free(T);
  return info == 0;
}

int mhf__eig_sym(const double *K, const double *M, size_t n, double *w2, double *Phi) {
  double *B = malloc(n * n * sizeof(double));
  if (!B)
    return -1;
  memcpy(B, M, n * n * sizeof(double));
  memcpy(Phi, K, n * n * sizeof(double));
  lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, 'V', 'U', (lapack_int)n, Phi,
                                   (lapack_int)n, B, (lapack_int)n, w2);
  free(B);
  if (info != 0)
    return info < 0 ? -1 : (int)info;
  for (size_t j = 0; j < n; j++) {
    double *v = Phi + j * n;
    size_t imax = 0;
    for (size_t i = 1; i < n; i++)
      if (fabs(v[i]) > fabs(v[imax]) * (1 + 1e-12))
        imax = i;
    if (v[imax] < 0)
      for (size_t i = 0; i < n; i++)
        v[i] = -v[i];
  }
  return 0;
}

int mhf__solve_spd(const double *A, size_t n, double *B, size_t nrhs) {
  double *T = malloc(n * n * sizeof(double));
  if (!T)
    return -1;
  memcpy(T, A, n * n * sizeof(double));
  lapack_int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)n, (lapack_int)nrhs, T,
                                  (lapack_int)n, B, (lapack_int)n);
  free(T);
  return (int)info;
}

int mhf__zsym_init(mhf__zsym *w, size_t n) {
  memset(w, 0, sizeof *w);
  w->n = n;
  w->A = malloc(n * n * sizeof(double complex));
  w->ipiv = malloc(n * sizeof(int));
  w->rwork = malloc(2 * n * sizeof(double));
  if (!w->A || !w->ipiv || !w->rwork) {
    mhf__zsym_free(w);
    return -1;
  }
  /* workspace query */
  lapack_complex_double q;
  lapack_int ln = (lapack_int)n;
  lapack_int info =
      LAPACKE_zsytrf_work(LAPACK_COL_MAJOR, 'U', ln, (lapack_complex_double *)w->A, ln,
                          (lapack_int *)w->ipiv, &q, -1);
  size_t lw = info == 0 ? (size_t)creal(q) : 64 * n;
  if (lw < 2 * n)
    lw = 2 * n; /* zsycon needs 2n */
  w->lwork = lw;
  w->work = malloc(lw * sizeof(double complex));
  if (!w->work) {
    mhf__zsym_free(w);
    return -1;
  }
  return 0;
}

void mhf__zsym_free(mhf__zsym *w) {
  free(w->A);
  free(w->ipiv);
  free(w->work);
  free(w->rwork);
  memset(w, 0, sizeof *w);
}

int mhf__zsym_factor(mhf__zsym *w, double *rcond) {
  lapack_int ln = (lapack_int)w->n;
  double anorm = 0.0;
  if (rcond) {
    /* 1-norm of the symmetric matrix from its upper triangle */
    for (size_t j = 0; j < w->n; j++) {
      double s = 0;
      for (size_t i = 0; i < w->n; i++)
        s += cabs(i <= j ? w->A[i + j * w->n] : w->A[j + i * w->n]);
      if (s > anorm)
        anorm = s;
    }
  }
  lapack_int info = LAPACKE_zsytrf_work(LAPACK_COL_MAJOR, 'U', ln, (lapack_complex_double *)w->A,
                                        ln, (lapack_int *)w->ipiv,
                                        (lapack_complex_double *)w->work, (lapack_int)w->lwork);
  if (info != 0)
    return (int)info;
  if (rcond) {
    double rc = 0;
    info = LAPACKE_zsycon_work(LAPACK_COL_MAJOR, 'U', ln, (const lapack_complex_double *)w->A, ln,
                               (const lapack_int *)w->ipiv, anorm, &rc,
                               (lapack_complex_double *)w->work);
    *rcond = info == 0 ? rc : 0.0;
  }
  return 0;
}

int mhf__zsym_solve(mhf__zsym *w, double complex *B, size_t nrhs) {
  lapack_int ln = (lapack_int)w->n;
  return (int)LAPACKE_zsytrs_work(LAPACK_COL_MAJOR, 'U', ln, (lapack_int)nrhs,
                                  (const lapack_complex_double *)w->A, ln,
                                  (const lapack_int *)w->ipiv, (lapack_complex_double *)B, ln);
}

void mhf__dgemv(size_t m, size_t n, const double *A, const double *x, double *y) {
  for (size_t i = 0; i < m; i++)
    y[i] = 0.0;
  for (size_t j = 0; j < n; j++) {
    double xj = x[j];
    if (xj == 0.0)
      continue;
    const double *col = A + j * m;
    for (size_t i = 0; i < m; i++)
      y[i] += col[i] * xj;
  }
}

/* ---- added for the time-stepper (src/stepper.c): no-allocation variant ---- */

int mhf__solve_spd_work(const double *A, size_t n, double *B, size_t nrhs, double *work) {
  memcpy(work, A, n * n * sizeof(double));
  lapack_int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', (lapack_int)n, (lapack_int)nrhs, work,
                                  (lapack_int)n, B, (lapack_int)n);
  return (int)info;
}

/* ---- added for the modal frequency solver (src/freq_modal.c) and bench/ ---- */

/* BLAS-3 through CBLAS: zgemm/zsyrk/ztrsm are BLAS, not LAPACK, so they
 * come from the `blas` pkg-config module linked in CMakeLists.txt. */
#include <cblas.h>

int mhf__zgeev(size_t n, double complex *A, double complex *w, double complex *V) {
  lapack_int ln = (lapack_int)n;
  lapack_int info = LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'V', ln, (lapack_complex_double *)A, ln,
                                  (lapack_complex_double *)w, NULL, 1,
                                  (lapack_complex_double *)V, ln);
  return info < 0 ? -1 : (int)info;
}

int mhf__chol_upper(const double *M, size_t n, double *U) {
  memcpy(U, M, n * n * sizeof(double));
  lapack_int info = LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', (lapack_int)n, U, (lapack_int)n);
  if (info != 0)
    return info < 0 ? -1 : (int)info;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n; i++)
      U[i + j * n] = 0.0;
  return 0;
}

int mhf__sygst_upper(double *A, const double *U, size_t n) {
  lapack_int info = LAPACKE_dsygst(LAPACK_COL_MAJOR, 1, 'U', (lapack_int)n, A, (lapack_int)n, U,
                                   (lapack_int)n);
  if (info != 0)
    return info < 0 ? -1 : (int)info;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n; i++)
      A[i + j * n] = A[j + i * n];
  return 0;
}

void mhf__trsm_upper_complex(const double *U, size_t n, double complex *B, size_t ncol,
                             double complex *Uc) {
  for (size_t k = 0; k < n * n; k++)
    Uc[k] = U[k];
  const double complex one = 1.0;
  cblas_ztrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, (int)n, (int)ncol,
              &one, Uc, (int)n, B, (int)n);
}

void mhf__zgemm(char ta, char tb, size_t m, size_t n, size_t k, double complex alpha,
                const double complex *A, size_t lda, const double complex *B, size_t ldb,
                double complex beta, double complex *C, size_t ldc) {
  if (m == 0 || n == 0)
    return;
  cblas_zgemm(CblasColMajor, ta == 'T' ? CblasTrans : CblasNoTrans,
              tb == 'T' ? CblasTrans : CblasNoTrans, (int)m, (int)n, (int)k, &alpha, A, (int)lda,
              B, (int)ldb, &beta, C, (int)ldc);
}

void mhf__zsyrk_t(size_t n, size_t k, const double complex *A, size_t lda, double complex *C,
                  size_t ldc) {
  const double complex one = 1.0, zero = 0.0;
  cblas_zsyrk(CblasColMajor, CblasUpper, CblasTrans, (int)n, (int)k, &one, A, (int)lda, &zero, C,
              (int)ldc);
}

int mhf__zsysv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv) {
  lapack_int ln = (lapack_int)n;
  return (int)LAPACKE_zsysv(LAPACK_COL_MAJOR, 'U', ln, (lapack_int)nrhs,
                            (lapack_complex_double *)A, ln, (lapack_int *)ipiv,
                            (lapack_complex_double *)B, ln);
}

int mhf__zgesv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv) {
  lapack_int ln = (lapack_int)n;
  return (int)LAPACKE_zgesv(LAPACK_COL_MAJOR, ln, (lapack_int)nrhs, (lapack_complex_double *)A,
                            ln, (lapack_int *)ipiv, (lapack_complex_double *)B, ln);
}
