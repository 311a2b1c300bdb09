/* la.c - LAPACK/CBLAS wrappers (see la.h).
 *
 * LAPACK is called through its Fortran interface in OpenBLAS (which holds
 * LAPACK and CBLAS in one library), not LAPACKE: LAPACKE's shared library
 * pulls in a second copy of LAPACK and libtmglib, and loading and binding
 * them was a quarter of a short run's process time. What LAPACKE did for
 * us is done here: workspace queries, and the NaN checks of its high-level
 * functions (a NaN argument returns a negative code, as LAPACKE's -i).
 * Character arguments pass gfortran's hidden lengths. */
#include "la.h"

#include <cblas.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cmplx.h"

typedef int f_int; /* LAPACK's INTEGER: OpenBLAS without 64-bit integers */

/* Elements of slack after every LAPACK workspace and factored matrix:
 * OpenBLAS's zgemv_n kernel, called by zsytrf's zlasyf with a vector of
 * stride LDW = n inside the workspace, loads up to three strides past the
 * vector's last element (seen at n = 1000: 449 elements past the end of
 * the workspace, into an unmapped guard page). Unread by LAPACK itself. */
#define WORK_SLACK(n) (4 * (size_t)(n) + 64)
typedef size_t f_len;

void dpotrf_(const char *uplo, const f_int *n, double *a, const f_int *lda, f_int *info, f_len);
void dsygvd_(const f_int *itype, const char *jobz, const char *uplo, const f_int *n, double *a,
             const f_int *lda, double *b, const f_int *ldb, double *w, double *work,
             const f_int *lwork, f_int *iwork, const f_int *liwork, f_int *info, f_len, f_len);
void dsyevd_(const char *jobz, const char *uplo, const f_int *n, double *a, const f_int *lda,
             double *w, double *work, const f_int *lwork, f_int *iwork, const f_int *liwork,
             f_int *info, f_len, f_len);
void dposv_(const char *uplo, const f_int *n, const f_int *nrhs, double *a, const f_int *lda,
            double *b, const f_int *ldb, f_int *info, f_len);
void dsygst_(const f_int *itype, const char *uplo, const f_int *n, double *a, const f_int *lda,
             const double *b, const f_int *ldb, f_int *info, f_len);
void zsytrf_(const char *uplo, const f_int *n, double complex *a, const f_int *lda, f_int *ipiv,
             double complex *work, const f_int *lwork, f_int *info, f_len);
void zsycon_(const char *uplo, const f_int *n, const double complex *a, const f_int *lda,
             const f_int *ipiv, const double *anorm, double *rcond, double complex *work,
             f_int *info, f_len);
void zsytrs_(const char *uplo, const f_int *n, const f_int *nrhs, const double complex *a,
             const f_int *lda, const f_int *ipiv, double complex *b, const f_int *ldb, f_int *info,
             f_len);
void zsysv_(const char *uplo, const f_int *n, const f_int *nrhs, double complex *a,
            const f_int *lda, f_int *ipiv, double complex *b, const f_int *ldb,
            double complex *work, const f_int *lwork, f_int *info, f_len);
void zgesv_(const f_int *n, const f_int *nrhs, double complex *a, const f_int *lda, f_int *ipiv,
            double complex *b, const f_int *ldb, f_int *info);
void zgeev_(const char *jobvl, const char *jobvr, const f_int *n, double complex *a,
            const f_int *lda, double complex *w, double complex *vl, const f_int *ldvl,
            double complex *vr, const f_int *ldvr, double complex *work, const f_int *lwork,
            double *rwork, f_int *info, f_len, f_len);

void zhseqr_(const char *job, const char *compz, const f_int *n, const f_int *ilo, const f_int *ihi,
             double complex *h, const f_int *ldh, double complex *w, double complex *z,
             const f_int *ldz, double complex *work, const f_int *lwork, f_int *info, f_len, f_len);
void ztrevc3_(const char *side, const char *howmny, const f_int *select, const f_int *n,
              double complex *t, const f_int *ldt, double complex *vl, const f_int *ldvl,
              double complex *vr, const f_int *ldvr, const f_int *mm, f_int *m,
              double complex *work, const f_int *lwork, double *rwork, const f_int *lrwork,
              f_int *info, f_len, f_len);

void zgttrf_(const f_int *n, double complex *dl, double complex *d, double complex *du,
             double complex *du2, f_int *ipiv, f_int *info);
void zgtcon_(const char *norm, const f_int *n, const double complex *dl, const double complex *d,
             const double complex *du, const double complex *du2, const f_int *ipiv,
             const double *anorm, double *rcond, double complex *work, f_int *info, f_len);
void zgttrs_(const char *trans, const f_int *n, const f_int *nrhs, const double complex *dl,
             const double complex *d, const double complex *du, const double complex *du2,
             const f_int *ipiv, double complex *b, const f_int *ldb, f_int *info, f_len);

void zgbtrf_(const f_int *m, const f_int *n, const f_int *kl, const f_int *ku, double complex *ab,
             const f_int *ldab, f_int *ipiv, f_int *info);
void zgbcon_(const char *norm, const f_int *n, const f_int *kl, const f_int *ku,
             const double complex *ab, const f_int *ldab, const f_int *ipiv, const double *anorm,
             double *rcond, double complex *work, double *rwork, f_int *info, f_len);
void zgbtrs_(const char *trans, const f_int *n, const f_int *kl, const f_int *ku, const f_int *nrhs,
             const double complex *ab, const f_int *ldab, const f_int *ipiv, double complex *b,
             const f_int *ldb, f_int *info, f_len);

/* 1 if any of the len doubles is NaN */
static int has_nan(const double *a, size_t len) {
  for (size_t k = 0; k < len; k++)
    if (isnan(a[k]))
      return 1;
  return 0;
}

static f_int dpotrf_upper(double *A, size_t n) {
  f_int ln = (f_int)n, info = 0;
  if (has_nan(A, n * n))
    return MHF__LA_NAN;
  dpotrf_("U", &ln, A, &ln, &info, 1);
  return info;
}

static f_int dposv_upper(double *A, size_t n, double *B, size_t nrhs) {
  f_int ln = (f_int)n, lr = (f_int)nrhs, info = 0;
  if (has_nan(A, n * n) || has_nan(B, n * nrhs))
    return MHF__LA_NAN;
  dposv_("U", &ln, &lr, A, &ln, B, &ln, &info, 1);
  return info;
}

int mhf__chol(size_t m, double *H, double rtol) {
  double dmax = 0.0;
  for (size_t i = 0; i < m; i++)
    if (H[i + i * m] > dmax)
      dmax = H[i + i * m];
  for (size_t j = 0; j < m; j++) {
    double d = H[j + j * m];
    for (size_t k = 0; k < j; k++)
      d -= H[j + k * m] * H[j + k * m];
    if (!(d > rtol * dmax))
      return 1;
    d = sqrt(d);
    H[j + j * m] = d;
    for (size_t i = j + 1; i < m; i++) {
      double s = H[i + j * m];
      for (size_t k = 0; k < j; k++)
        s -= H[i + k * m] * H[j + k * m];
      H[i + j * m] = s / d;
    }
  }
  return 0;
}

double mhf__norm1(const double *A, size_t n) {
  double nm = 0;
  for (size_t j = 0; j < n; j++) {
    double s = 0;
    for (size_t i = 0; i < n; i++)
      s += fabs(A[i + j * n]);
    nm = fmax(nm, s);
  }
  return nm;
}

void mhf__chol_solve(size_t m, const double *L, double *b) {
  for (size_t i = 0; i < m; i++) {
    double s = b[i];
    for (size_t k = 0; k < i; k++)
      s -= L[i + k * m] * b[k];
    b[i] = s / L[i + i * m];
  }
  for (size_t i = m; i-- > 0;) {
    double s = b[i];
    for (size_t k = i + 1; k < m; k++)
      s -= L[k + i * m] * b[k];
    b[i] = s / L[i + i * m];
  }
}

int mhf__is_positive_definite(const double *A, size_t n) {
  double *T = malloc((n ? n * n : 1) * sizeof(double));
  if (!T)
    return -1;
  memcpy(T, A, n * n * sizeof(double));
  /* small matrices without LAPACK: a threaded OpenBLAS woken by dpotrf
   * spins its workers through what the caller does next (a stepper run) */
  int pd = n <= MHF__CHOL_SMALL_N ? !mhf__chol(n, T, 0.0) : dpotrf_upper(T, n) == 0;
  free(T);
  return pd;
}

int mhf__diag_sqrt(const double *M, size_t n, double *d) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      if (i != j && M[i + j * n] != 0.0)
        return 0;
  for (size_t i = 0; i < n; i++) {
    if (!(M[i + i * n] > 0))
      return 0;
    d[i] = sqrt(M[i + i * n]);
  }
  return 1;
}

int mhf__eig_sym(const double *K, const double *M, size_t n, double *w2, double *Phi) {
  if (has_nan(K, n * n) || has_nan(M, n * n))
    return MHF__LA_NAN;
  f_int ln = (f_int)n, one = 1, info = 0, lwq = -1, liwq = -1, iwq = 0;
  double wq = 0;
  double *d = malloc((n ? n : 1) * sizeof(double));
  if (!d)
    return -1;
  int diag = mhf__diag_sqrt(M, n, d);
  if (diag)
    dsyevd_("V", "U", &ln, Phi, &ln, w2, &wq, &lwq, &iwq, &liwq, &info, 1, 1);
  else
    dsygvd_(&one, "V", "U", &ln, Phi, &ln, NULL, &ln, w2, &wq, &lwq, &iwq, &liwq, &info, 1, 1);
  f_int lw = info == 0 ? (f_int)wq : 1 + 6 * ln + 2 * ln * ln;
  f_int liw = info == 0 ? iwq : 3 + 5 * ln;
  size_t nb = diag ? 0 : n * n; /* dsygvd's copy of M */
  double *B = malloc((nb + (size_t)lw + WORK_SLACK(n)) * sizeof(double));
  f_int *iw = malloc((size_t)liw * sizeof(f_int));
  if (!B || !iw) {
    free(B);
    free(iw);
    free(d);
    return -1;
  }
  if (diag) {
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        Phi[i + j * n] = K[i + j * n] / (d[i] * d[j]);
    dsyevd_("V", "U", &ln, Phi, &ln, w2, B, &lw, iw, &liw, &info, 1, 1);
    for (size_t j = 0; info == 0 && j < n; j++)
      for (size_t i = 0; i < n; i++)
        Phi[i + j * n] /= d[i];
  } else {
    memcpy(B, M, n * n * sizeof(double));
    memcpy(Phi, K, n * n * sizeof(double));
    dsygvd_(&one, "V", "U", &ln, Phi, &ln, B, &ln, w2, B + n * n, &lw, iw, &liw, &info, 1, 1);
  }
  free(B);
  free(iw);
  free(d);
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
  f_int info = dposv_upper(T, n, B, nrhs);
  free(T);
  return (int)info;
}

int mhf__zsym_init(mhf__zsym *w, size_t n) {
  memset(w, 0, sizeof *w);
  w->n = n;
  w->A = malloc((n * n + WORK_SLACK(n)) * sizeof(double complex));
  w->ipiv = malloc(n * sizeof(int));
  w->rwork = malloc(2 * n * sizeof(double));
  if (!w->A || !w->ipiv || !w->rwork) {
    mhf__zsym_free(w);
    return -1;
  }
  /* workspace query */
  double complex q = 0;
  f_int ln = (f_int)n, lwq = -1, info = 0;
  zsytrf_("U", &ln, w->A, &ln, w->ipiv, &q, &lwq, &info, 1);
  size_t lw = info == 0 ? (size_t)creal(q) : 64 * n;
  if (lw < 6 * n)
    lw = 6 * n; /* zsycon needs 2n; a tridiagonal factor 4n, and zgtcon 2n */
  w->lwork = lw;
  w->work = malloc((lw + WORK_SLACK(n)) * sizeof(double complex));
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

/* |z|: sqrt(re^2 + im^2) where that can neither overflow nor lose
 * precision to underflow, else cabs (hypot, 4x slower) */
static inline double zabs(double complex z) {
  double a = fabs(creal(z)), b = fabs(cimag(z)), m = a > b ? a : b;
  return m < 1e150 && m > 1e-150 ? sqrt(a * a + b * b) : cabs(z);
}

/* Up to this order the symmetric system is solved by inline code: LU with
 * partial pivoting of the full matrix, and the exact 1-norm of the inverse
 * (n solves) for rcond: at these sizes LAPACK's zsytrf + zsycon + zsytrs
 * are mostly call and workspace-query overheads. */
#define ZSYM_SMALL 8

/* 1 / p without overflow in the intermediate (Smith) */
static inline double complex zrecip(double complex p) {
  double a = creal(p), b = cimag(p);
  if (fabs(a) >= fabs(b)) {
    double r = b / a, d = a + b * r;
    return CMPLX(1.0 / d, -r / d);
  }
  double r = a / b, d = b + a * r;
  return CMPLX(r / d, -1.0 / d);
}

static inline double cabs1(double complex z) {
  return fabs(creal(z)) + fabs(cimag(z));
}

/* the factor of zsym_small_factor applied to B (n x nrhs) */
static void zsym_small_solve(const mhf__zsym *w, double complex *B, size_t nrhs) {
  size_t n = w->n;
  const double complex *A = w->A;
  for (size_t c = 0; c < nrhs; c++) {
    double complex *b = B + c * n;
    for (size_t k = 0; k < n; k++) { /* P b (the rows of L moved with later swaps) */
      size_t p = (size_t)w->ipiv[k];
      double complex t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
    for (size_t k = 0; k < n; k++)
      for (size_t i = k + 1; i < n; i++)
        b[i] -= A[i + k * n] * b[k];
    for (size_t k = n; k-- > 0;) {
      double complex s = b[k];
      for (size_t j = k + 1; j < n; j++)
        s -= A[k + j * n] * b[j];
      b[k] = s * w->work[k]; /* the pivots' reciprocals */
    }
  }
}

static int zsym_small_factor(mhf__zsym *w, double anorm, double *rcond) {
  size_t n = w->n;
  double complex *A = w->A;
  for (size_t j = 0; j < n; j++) /* the lower triangle from the upper */
    for (size_t i = 0; i < j; i++)
      A[j + i * n] = A[i + j * n];
  for (size_t k = 0; k < n; k++) {
    size_t p = k;
    for (size_t i = k + 1; i < n; i++)
      if (cabs1(A[i + k * n]) > cabs1(A[p + k * n]))
        p = i;
    w->ipiv[k] = (int)p;
    if (A[p + k * n] == 0)
      return (int)k + 1; /* exactly singular, as LAPACK's info */
    if (p != k)
      for (size_t j = 0; j < n; j++) {
        double complex t = A[k + j * n];
        A[k + j * n] = A[p + j * n];
        A[p + j * n] = t;
      }
    double complex inv = zrecip(A[k + k * n]);
    w->work[k] = inv;
    for (size_t i = k + 1; i < n; i++)
      A[i + k * n] *= inv;
    for (size_t j = k + 1; j < n; j++) {
      double complex ukj = A[k + j * n];
      for (size_t i = k + 1; i < n; i++)
        A[i + j * n] -= A[i + k * n] * ukj;
    }
  }
  if (rcond) { /* the inverse column by column: its exact 1-norm */
    double complex *e = w->work + n;
    double inorm = 0;
    for (size_t c = 0; c < n; c++) {
      for (size_t i = 0; i < n; i++)
        e[i] = i == c ? 1.0 : 0.0;
      zsym_small_solve(w, e, 1);
      double s = 0;
      for (size_t i = 0; i < n; i++)
        s += zabs(e[i]);
      inorm = s > inorm ? s : inorm;
    }
    *rcond = anorm > 0 && inorm > 0 && isfinite(inorm) ? 1.0 / anorm / inorm : 0.0;
  }
  return 0;
}

/* 1 when the upper triangle of A (n x n) is bidiagonal: A is tridiagonal */
static int upper_bidiagonal(const double complex *A, size_t n) {
  for (size_t j = 2; j < n; j++)
    for (size_t i = 0; i + 1 < j; i++)
      if (A[i + j * n] != 0)
        return 0;
  return 1;
}

/* A tridiagonal A (a chain model: lumped mass, springs between neighbours)
 * by LU with partial pivoting of its three diagonals (zgttrf, zgtcon's
 * 1-norm estimate), O(n) instead of O(n^3) for a shear building. The
 * factor lives in w->work
 * (dl, d, du, du2) and w->ipiv. */
static int zsym_tri_factor(mhf__zsym *w, double *rcond) {
  size_t n = w->n;
  f_int ln = (f_int)n, info = 0;
  double complex *dl = w->work, *d = dl + n, *du = d + n, *du2 = du + n, *wk = du2 + n;
  const double complex *A = w->A;
  for (size_t i = 0; i < n; i++) {
    d[i] = A[i + i * n];
    if (i + 1 < n)
      dl[i] = du[i] = A[i + (i + 1) * n];
  }
  double anorm = 0;
  if (rcond)
    for (size_t j = 0; j < n; j++) {
      double s = zabs(d[j]) + (j > 0 ? zabs(du[j - 1]) : 0) + (j + 1 < n ? zabs(dl[j]) : 0);
      anorm = s > anorm ? s : anorm;
    }
  zgttrf_(&ln, dl, d, du, du2, w->ipiv, &info);
  if (info != 0)
    return (int)info;
  if (rcond) {
    double rc = 0;
    zgtcon_("1", &ln, dl, d, du, du2, w->ipiv, &anorm, &rc, wk, &info, 1);
    *rcond = info == 0 ? rc : 0.0;
  }
  return 0;
}

int mhf__zsym_factor(mhf__zsym *w, double *rcond) {
  f_int ln = (f_int)w->n, lw = (f_int)w->lwork, info = 0;
  double anorm = 0.0;
  w->tri = w->n > ZSYM_SMALL && upper_bidiagonal(w->A, w->n);
  if (w->tri)
    return zsym_tri_factor(w, rcond);
  if (rcond) {
    /* 1-norm of the symmetric matrix from its upper triangle, read once
     * and down its columns: entry (i, j) counts in columns j and i (the
     * row-wise reads of the lower half and a hypot per entry cost a third
     * of the factorisation at n = 200) */
    size_t n = w->n;
    double *cs = w->rwork;
    memset(cs, 0, n * sizeof(double));
    for (size_t j = 0; j < n; j++) {
      const double complex *col = w->A + j * n;
      double s = 0;
      for (size_t i = 0; i < j; i++) {
        double a = zabs(col[i]);
        s += a;
        cs[i] += a;
      }
      cs[j] += s + zabs(col[j]);
    }
    for (size_t j = 0; j < n; j++)
      if (cs[j] > anorm)
        anorm = cs[j];
  }
  if (w->n <= ZSYM_SMALL)
    return zsym_small_factor(w, anorm, rcond);
  zsytrf_("U", &ln, w->A, &ln, w->ipiv, w->work, &lw, &info, 1);
  if (info != 0)
    return (int)info;
  if (rcond) {
    double rc = 0;
    zsycon_("U", &ln, w->A, &ln, w->ipiv, &anorm, &rc, w->work, &info, 1);
    *rcond = info == 0 ? rc : 0.0;
  }
  return 0;
}

int mhf__zsym_solve(mhf__zsym *w, double complex *B, size_t nrhs) {
  if (w->n <= ZSYM_SMALL) {
    zsym_small_solve(w, B, nrhs);
    return 0;
  }
  f_int ln = (f_int)w->n, lr = (f_int)nrhs, info = 0;
  if (w->tri) {
    size_t n = w->n;
    const double complex *dl = w->work, *d = dl + n, *du = d + n, *du2 = du + n;
    zgttrs_("N", &ln, &lr, dl, d, du, du2, w->ipiv, B, &ln, &info, 1);
    return (int)info;
  }
  zsytrs_("U", &ln, &lr, w->A, &ln, w->ipiv, B, &ln, &info, 1);
  return (int)info;
}

/* ---- complex symmetric banded (mhf__zband): the direct solver of chains
 * and other banded models (src/linear/linear.c) ---- */

int mhf__zband_init(mhf__zband *w, size_t n, size_t b) {
  memset(w, 0, sizeof *w);
  w->n = n;
  w->b = b;
  w->ldab = 3 * b + 1;
  size_t len = b <= 1 ? 4 * n : w->ldab * n;
  w->AB = calloc(len + WORK_SLACK(n), sizeof(double complex));
  w->ipiv = malloc((n ? n : 1) * sizeof(int));
  w->work = malloc((2 * n + WORK_SLACK(n)) * sizeof(double complex));
  w->rwork = malloc((n ? n : 1) * sizeof(double));
  if (!w->AB || !w->ipiv || !w->work || !w->rwork) {
    mhf__zband_free(w);
    return -1;
  }
  return 0;
}

void mhf__zband_free(mhf__zband *w) {
  free(w->AB);
  free(w->ipiv);
  free(w->work);
  free(w->rwork);
  memset(w, 0, sizeof *w);
}

/* b <= 1: the tridiagonal LU of zsym_tri_factor, on the diagonals the
 * caller wrote (the same arithmetic, so a chain's solves keep their bits) */
static int zband_tri_factor(mhf__zband *w, double *rcond) {
  size_t n = w->n;
  f_int ln = (f_int)n, info = 0;
  double complex *dl = w->AB, *d = dl + n, *du = d + n, *du2 = du + n;
  for (size_t i = 0; i + 1 < n; i++)
    dl[i] = du[i];
  double anorm = 0;
  if (rcond)
    for (size_t j = 0; j < n; j++) {
      double s = zabs(d[j]) + (j > 0 ? zabs(du[j - 1]) : 0) + (j + 1 < n ? zabs(dl[j]) : 0);
      anorm = s > anorm ? s : anorm;
    }
  zgttrf_(&ln, dl, d, du, du2, w->ipiv, &info);
  if (info != 0)
    return (int)info;
  if (rcond) {
    double rc = 0;
    zgtcon_("1", &ln, dl, d, du, du2, w->ipiv, &anorm, &rc, w->work, &info, 1);
    *rcond = info == 0 ? rc : 0.0;
  }
  return 0;
}

int mhf__zband_factor(mhf__zband *w, double *rcond) {
  if (w->b <= 1)
    return zband_tri_factor(w, rcond);
  size_t n = w->n, b = w->b, ld = w->ldab;
  double complex *AB = w->AB;
  double anorm = 0;
  for (size_t j = 0; j < n; j++) {
    /* the lower band from the upper: A(j + r, j) = A(j, j + r) */
    for (size_t r = 1; r <= b && j + r < n; r++)
      AB[2 * b + r + j * ld] = AB[2 * b - r + (j + r) * ld];
    if (rcond) {
      double s = 0;
      size_t i0 = j > b ? j - b : 0, i1 = j + b < n ? j + b : n - 1;
      for (size_t i = i0; i <= i1; i++)
        s += zabs(AB[2 * b + i - j + j * ld]);
      anorm = s > anorm ? s : anorm;
    }
  }
  f_int ln = (f_int)n, lb = (f_int)b, lld = (f_int)ld, info = 0;
  zgbtrf_(&ln, &ln, &lb, &lb, AB, &lld, w->ipiv, &info);
  if (info != 0)
    return (int)info;
  if (rcond) {
    double rc = 0;
    zgbcon_("1", &ln, &lb, &lb, AB, &lld, w->ipiv, &anorm, &rc, w->work, w->rwork, &info, 1);
    *rcond = info == 0 ? rc : 0.0;
  }
  return 0;
}

int mhf__zband_solve(mhf__zband *w, double complex *B, size_t nrhs) {
  size_t n = w->n;
  f_int ln = (f_int)n, lr = (f_int)nrhs, info = 0;
  if (w->b <= 1) {
    const double complex *dl = w->AB, *d = dl + n, *du = d + n, *du2 = du + n;
    zgttrs_("N", &ln, &lr, dl, d, du, du2, w->ipiv, B, &ln, &info, 1);
    return (int)info;
  }
  f_int lb = (f_int)w->b, lld = (f_int)w->ldab;
  zgbtrs_("N", &ln, &lb, &lb, &lr, w->AB, &lld, w->ipiv, B, &ln, &info, 1);
  return (int)info;
}

/* a b and a - b c for complex numbers as pairs (no NaN recovery: the
 * inputs are finite) */
static inline double complex zmul(double complex a, double complex b) {
  return CMPLX(creal(a) * creal(b) - cimag(a) * cimag(b),
               creal(a) * cimag(b) + cimag(a) * creal(b));
}
static inline double complex zmsub(double complex a, double complex b, double complex c) {
  return CMPLX(creal(a) - (creal(b) * creal(c) - cimag(b) * cimag(c)),
               cimag(a) - (creal(b) * cimag(c) + cimag(b) * creal(c)));
}

int mhf__zband_tri_solve(mhf__zband *w, double complex *B, size_t nrhs) {
  size_t n = w->n;
  double complex *dl = w->AB, *d = dl + n, *du = d + n, *du2 = du + n, *rp = w->work;
  if (n == 0)
    return 0;
  for (size_t i = 0; i + 1 < n; i++) /* (symmetric; du changes as rows are interchanged) */
    dl[i] = du[i];
  for (size_t i = 0; i + 1 < n; i++) {
    double complex di = d[i], li = dl[i];
    double complex fact;
    if (cabs1(di) >= cabs1(li)) { /* no interchange */
      if (di == 0)
        return (int)i + 1;
      rp[i] = zrecip(di);
      fact = zmul(li, rp[i]);
      d[i + 1] = zmsub(d[i + 1], fact, du[i]);
      du2[i] = 0;
      for (size_t c = 0; c < nrhs; c++)
        B[i + 1 + c * n] = zmsub(B[i + 1 + c * n], fact, B[i + c * n]);
    } else { /* rows i and i + 1 interchanged */
      rp[i] = zrecip(li);
      fact = zmul(di, rp[i]);
      double complex temp = du[i];
      du[i] = d[i + 1];
      d[i + 1] = zmsub(temp, fact, d[i + 1]);
      if (i + 2 < n) {
        du2[i] = du[i + 1];
        du[i + 1] = -zmul(fact, du[i + 1]);
      } else
        du2[i] = 0;
      for (size_t c = 0; c < nrhs; c++) {
        double complex *b = B + c * n, t = b[i];
        b[i] = b[i + 1];
        b[i + 1] = zmsub(t, fact, b[i]);
      }
    }
  }
  if (d[n - 1] == 0)
    return (int)n;
  rp[n - 1] = zrecip(d[n - 1]);
  for (size_t c = 0; c < nrhs; c++) {
    double complex *b = B + c * n;
    b[n - 1] = zmul(b[n - 1], rp[n - 1]);
    if (n > 1)
      b[n - 2] = zmul(zmsub(b[n - 2], du[n - 2], b[n - 1]), rp[n - 2]);
    for (size_t i = n >= 2 ? n - 2 : 0; i-- > 0;)
      b[i] = zmul(zmsub(zmsub(b[i], du[i], b[i + 1]), du2[i], b[i + 2]), rp[i]);
  }
  return 0;
}

/* Up to this many systems are interleaved (the alias solves of a bin) */
#define TRI_K_MAX 32

int mhf__zband_tri_solve_k(mhf__zband *const *w, double complex *const *b, size_t k, int *info) {
  size_t n = k ? w[0]->n : 0, bad = 0;
  if (k > TRI_K_MAX) { /* (not interleaved beyond) */
    for (size_t q = 0; q < k; q++)
      bad += (info[q] = mhf__zband_tri_solve(w[q], b[q], 1)) != 0;
    return (int)bad;
  }
  double complex *dl[TRI_K_MAX], *d[TRI_K_MAX], *du[TRI_K_MAX], *du2[TRI_K_MAX], *rp[TRI_K_MAX];
  for (size_t q = 0; q < k; q++) {
    dl[q] = w[q]->AB, d[q] = dl[q] + n, du[q] = d[q] + n, du2[q] = du[q] + n, rp[q] = w[q]->work;
    info[q] = 0;
    for (size_t i = 0; i + 1 < n; i++)
      dl[q][i] = du[q][i];
  }
  for (size_t i = 0; i + 1 < n; i++)
    for (size_t q = 0; q < k; q++) { /* row i of every system: as mhf__zband_tri_solve */
      if (info[q])
        continue;
      double complex di = d[q][i], li = dl[q][i], fact, *bq = b[q];
      if (cabs1(di) >= cabs1(li)) {
        if (di == 0) {
          info[q] = (int)i + 1;
          continue;
        }
        rp[q][i] = zrecip(di);
        fact = zmul(li, rp[q][i]);
        d[q][i + 1] = zmsub(d[q][i + 1], fact, du[q][i]);
        du2[q][i] = 0;
        bq[i + 1] = zmsub(bq[i + 1], fact, bq[i]);
      } else {
        rp[q][i] = zrecip(li);
        fact = zmul(di, rp[q][i]);
        double complex temp = du[q][i];
        du[q][i] = d[q][i + 1];
        d[q][i + 1] = zmsub(temp, fact, d[q][i + 1]);
        if (i + 2 < n) {
          du2[q][i] = du[q][i + 1];
          du[q][i + 1] = -zmul(fact, du[q][i + 1]);
        } else
          du2[q][i] = 0;
        double complex t = bq[i];
        bq[i] = bq[i + 1];
        bq[i + 1] = zmsub(t, fact, bq[i]);
      }
    }
  for (size_t q = 0; q < k; q++) {
    if (!info[q] && n > 0 && d[q][n - 1] == 0)
      info[q] = (int)n;
    if (info[q] || n == 0) {
      bad += info[q] != 0;
      continue;
    }
    rp[q][n - 1] = zrecip(d[q][n - 1]);
    double complex *bq = b[q];
    bq[n - 1] = zmul(bq[n - 1], rp[q][n - 1]);
    if (n > 1)
      bq[n - 2] = zmul(zmsub(bq[n - 2], du[q][n - 2], bq[n - 1]), rp[q][n - 2]);
  }
  for (size_t i = n >= 2 ? n - 2 : 0; i-- > 0;)
    for (size_t q = 0; q < k; q++)
      if (!info[q])
        b[q][i] =
            zmul(zmsub(zmsub(b[q][i], du[q][i], b[q][i + 1]), du2[q][i], b[q][i + 2]), rp[q][i]);
  return (int)bad;
}

size_t mhf__bandwidth(const double *A, size_t n) {
  size_t b = 0;
  for (size_t j = 0; j < n; j++) {
    const double *col = A + j * n;
    for (size_t i = 0; i + b < j; i++) /* above the band found so far */
      if (col[i] != 0) {
        b = j - i;
        break;
      }
    for (size_t i = n; i-- > j + b + 1;) /* below it */
      if (col[i] != 0) {
        b = i - j;
        break;
      }
  }
  return b;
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

/* ---- added for the time-stepper (src/stepper/stepper.c): no-allocation variant ---- */

int mhf__solve_spd_work(const double *A, size_t n, double *B, size_t nrhs, double *work) {
  memcpy(work, A, n * n * sizeof(double));
  return (int)dposv_upper(work, n, B, nrhs);
}

/* ---- added for the modal frequency solver (src/frequency/freq_modal.c) and bench/ ---- */

/* 1 when A (n x n) is symmetric (exactly) and tridiagonal */
static int is_sym_tridiagonal(const double complex *A, size_t n) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) {
      double complex a = A[i + j * n];
      if (i > j + 1 || j > i + 1 ? a != 0 : i == j + 1 && a != A[j + i * n])
        return 0;
    }
  return 1;
}

/* ---- complex symmetric tridiagonal: QL, then inverse iteration ---- */

/* sqrt(a^2 + b^2), unconjugated (the "length" of complex orthogonal
 * rotations); the caller keeps |a|, |b| below 1e100 */
static double complex csym_hyp(double complex a, double complex b) {
  return csqrt(a * a + b * b);
}

/* 1 when the off-diagonal e between diagonal entries a and b is negligible
 * (the QL iteration deflates there, the blocks are split there); cabs1, not
 * cabs, in this test and the others of the O(n^2) path: cabs's hypot was a
 * third of its time */
static inline int negligible(double complex e, double complex a, double complex b) {
  return cabs1(e) <= 0x1p-52 * (cabs1(a) + cabs1(b));
}

/* The eigenvalues of the complex symmetric tridiagonal matrix (d[0..m),
 * e[i] coupling i and i + 1, e[m - 1] scratch) in d, by the implicit QL
 * algorithm with Wilkinson's shift (EISPACK's tql1; in complex arithmetic
 * Cullum and Willoughby's CMTQL1): the rotations are complex orthogonal
 * (c^2 + s^2 = 1) and keep the matrix complex symmetric and tridiagonal,
 * so an iteration costs O(m) and the whole O(m^2). Unlike unitary ones they
 * are not bounded: a rotation with |c|, |s| above 1e8 (f^2 + g^2 ~ 0 for
 * f, g not small) or no convergence in 60 iterations is a failure (1), and
 * the caller checks every result by its residual anyway. e is destroyed. */
static int csym_tql(double complex *d, double complex *e, size_t m) {
  e[m - 1] = 0;
  for (size_t l = 0; l < m; l++) {
    for (int iter = 0;; iter++) {
      size_t k = l;
      for (; k + 1 < m; k++)
        if (negligible(e[k], d[k], d[k + 1]))
          break;
      if (k == l)
        break;
      if (iter == 60)
        return 1;
      double complex g = (d[l + 1] - d[l]) / (2.0 * e[l]);
      double complex r = csym_hyp(g, 1.0);
      if (creal(conj(g) * r) < 0) /* the root of g + r without cancellation */
        r = -r;
      g = d[k] - d[l] + e[l] / (g + r);
      double complex s = 1, c = 1, p = 0;
      int under = 0;
      for (size_t i = k; i-- > l;) {
        double complex f = s * e[i], b = c * e[i];
        r = csym_hyp(f, g);
        e[i + 1] = r;
        if (f == 0 && g == 0) { /* underflow: as tql1, deflate here */
          d[i + 1] -= p;
          e[k] = 0;
          under = 1;
          break;
        }
        if (!(cabs1(r) >= 1e-8 * (cabs1(f) + cabs1(g))))
          return 1;
        double complex ir = 1.0 / r;
        s = f * ir;
        c = g * ir;
        g = d[i + 1] - p;
        r = (d[i] - g) * s + 2.0 * c * b;
        p = s * r;
        d[i + 1] = g + p;
        g = c * r - b;
      }
      if (under)
        continue;
      d[l] -= p;
      e[l] = g;
      e[k] = 0;
    }
  }
  for (size_t i = 0; i < m; i++)
    if (!isfinite(creal(d[i])) || !isfinite(cimag(d[i])))
      return 1;
  return 0;
}

/* The eigenvector of lam of the irreducible block (d, e, m) by inverse
 * iteration (two solves with (T - lam I) factored by zgttrf, from a fixed
 * start), unit 2-norm in x; lam replaced by the Rayleigh quotient
 * x^T T x / x^T x when that has the smaller residual. Returns the residual
 * max_i |T x - lam x|_1 (cabs1), or INFINITY when the factorisation
 * failed. w: 5 m complex + m f_int of scratch. */
static double csym_vector(const double complex *d, const double complex *e, size_t m,
                          double complex *lam, double tnorm, double complex *x, double complex *w,
                          f_int *ipiv) {
  if (m == 1) {
    x[0] = 1;
    *lam = d[0];
    return 0;
  }
  double complex *dl = w, *dd = w + m, *du = w + 2 * m, *du2 = w + 3 * m, *tx = w + 4 * m;
  f_int lm = (f_int)m, one = 1, info = 0;
  double complex shift = *lam;
  for (int attempt = 0; attempt < 2; attempt++) {
    for (size_t i = 0; i < m; i++) {
      dd[i] = d[i] - shift;
      if (i + 1 < m)
        dl[i] = du[i] = e[i];
    }
    zgttrf_(&lm, dl, dd, du, du2, ipiv, &info);
    if (info == 0) {
      /* a singular U to rounding gives a huge solve, which is the point of
       * inverse iteration; an exact zero pivot cannot be divided by */
      int zero = 0;
      for (size_t i = 0; i < m; i++)
        zero |= dd[i] == 0;
      if (!zero)
        break;
    }
    if (info < 0)
      return INFINITY;
    info = 1;
    shift += 0x1p-52 * tnorm; /* off an exact eigenvalue */
  }
  if (info != 0)
    return INFINITY;
  unsigned long long st = 0x9e3779b97f4a7c15ULL;
  for (size_t i = 0; i < m; i++) {
    st = st * 6364136223846793005ULL + 1442695040888963407ULL;
    x[i] = 0.5 + (double)(st >> 11) / 9007199254740992.0; /* in [0.5, 1.5) */
  }
  for (int it = 0; it < 2; it++) {
    zgttrs_("N", &lm, &one, dl, dd, du, du2, ipiv, x, &lm, &info, 1);
    double mx = 0;
    for (size_t i = 0; i < m; i++)
      mx = fmax(mx, cabs1(x[i]));
    if (!(mx > 0) || !isfinite(mx))
      return INFINITY;
    for (size_t i = 0; i < m; i++)
      x[i] /= mx;
  }
  double nx = 0;
  for (size_t i = 0; i < m; i++)
    nx += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
  nx = 1.0 / sqrt(nx);
  double complex xtx = 0, xtax = 0;
  for (size_t i = 0; i < m; i++) {
    x[i] *= nx;
    xtx += x[i] * x[i];
  }
  for (size_t i = 0; i < m; i++) {
    double complex t = d[i] * x[i];
    if (i > 0)
      t += e[i - 1] * x[i - 1];
    if (i + 1 < m)
      t += e[i] * x[i + 1];
    tx[i] = t;
    xtax += x[i] * t;
  }
  double complex cand[2] = {*lam, cabs(xtx) > 0.5 ? xtax / xtx : *lam};
  double best = INFINITY;
  for (int c = 0; c < 2; c++) {
    double res = 0;
    for (size_t i = 0; i < m; i++)
      res = fmax(res, cabs1(tx[i] - cand[c] * x[i]));
    if (res < best) {
      best = res;
      *lam = cand[c];
    }
  }
  return best;
}

/* All eigenpairs of a complex symmetric tridiagonal A (n x n, its norm in
 * range): the matrix split where an off-diagonal is negligible, each block
 * by csym_tql and csym_vector, vectors of unit 2-norm (zero outside their
 * block, so blocks with equal eigenvalues - identical decoupled chains -
 * have independent vectors). O(n^2) instead of the O(n^3) of the QR
 * iteration and its vectors (3.7 s at n = 1000 on the machine of
 * bench/README.md). Returns 1, and writes nothing certain, when it cannot
 * vouch for the result: a QL failure, a residual above 1e3 eps ||A||, two
 * eigenvalues of one block closer than 1e-9 ||A|| (inverse iteration would
 * find one vector for both), or eigenvalues that do not sum to the trace
 * (one lost or doubled); the caller then takes the QR path. -1: out of
 * memory. */
static int csym_tridiagonal_eig(size_t n, const double complex *A, double tnorm, double complex *w,
                                double complex *V) {
  if (n == 0)
    return 0;
  double complex *d = malloc(n * sizeof(double complex)), *e = malloc(n * sizeof(double complex));
  double complex *d0 = malloc(n * sizeof(double complex)), *e0 = malloc(n * sizeof(double complex));
  double complex *ws = malloc(5 * n * sizeof(double complex));
  f_int *ipiv = malloc(n * sizeof(f_int));
  int rc = 0;
  if (!d || !e || !d0 || !e0 || !ws || !ipiv) {
    rc = -1;
    goto done;
  }
  for (size_t i = 0; i < n; i++) {
    d0[i] = A[i + i * n];
    e0[i] = i + 1 < n ? A[(i + 1) + i * n] : 0;
  }
  memset(V, 0, n * n * sizeof(double complex));
  const double eps = 0x1p-52, gap2 = 1e-18 * tnorm * tnorm;
  for (size_t lo = 0; lo < n && rc == 0;) {
    size_t hi = lo + 1; /* the block [lo, hi) */
    while (hi < n && !negligible(e0[hi - 1], d0[hi - 1], d0[hi]))
      hi++;
    size_t m = hi - lo;
    memcpy(d + lo, d0 + lo, m * sizeof(double complex));
    memcpy(e + lo, e0 + lo, m * sizeof(double complex));
    if (m > 1 && csym_tql(d + lo, e + lo, m)) {
      rc = 1;
      break;
    }
    for (size_t a = lo; a < hi && rc == 0; a++)
      for (size_t b = lo; b < a; b++) {
        double complex z = d[a] - d[b];
        if (creal(z) * creal(z) + cimag(z) * cimag(z) < gap2) {
          rc = 1;
          break;
        }
      }
    double complex tr = 0, sum = 0; /* the trace: no eigenvalue lost or doubled */
    for (size_t r = lo; r < hi && rc == 0; r++) {
      w[r] = d[r];
      double res = csym_vector(d0 + lo, e0 + lo, m, &w[r], tnorm, V + r * n + lo, ws, ipiv);
      if (!(res <= 1e3 * eps * tnorm))
        rc = 1;
      tr += d0[r];
      sum += w[r];
    }
    if (rc == 0 && !(cabs1(tr - sum) <= 1e3 * eps * tnorm * (double)m))
      rc = 1;
    lo = hi;
  }
done:
  free(d);
  free(e);
  free(d0);
  free(e0);
  free(ws);
  free(ipiv);
  return rc;
}

/* the largest |a_ij| of a tridiagonal A (the rest is zero) */
static double tridiagonal_max(const double complex *A, size_t n) {
  double amax = 0;
  for (size_t i = 0; i < n; i++)
    for (size_t j = i > 0 ? i - 1 : 0; j <= i + 1 && j < n; j++) {
      double a = cabs(A[i + j * n]);
      amax = a > amax ? a : amax;
    }
  return amax;
}

int mhf__zeig_csym_tridiagonal(size_t n, const double complex *A, double complex *w,
                               double complex *V) {
  double amax = tridiagonal_max(A, n);
  if (!(amax > 1e-100 && amax < 1e100))
    return 1;
  return csym_tridiagonal_eig(n, A, amax, w, V);
}

/* zgeev's steps without the Hessenberg reduction, for a complex symmetric
 * tridiagonal A (a chain-like model: a shear building's mass-normalised
 * K + jS), which has the form already: the Schur form from Z = I, the
 * vectors, unit 2-norms. zgeev's balancing does nothing to a symmetric
 * matrix (its row and column norms are equal) but permute out isolated
 * eigenvalues, which the QR iteration deflates as well. The reduction is
 * 16 % of zgeev at n = 1000. Limited to the symmetric form: on badly
 * scaled general Hessenberg matrices, skipping the balancing lost an order
 * of accuracy. Returns 1 when A's norm is outside the range where zgeev
 * would scale it first: the caller then takes zgeev. */
static int zgeev_tridiagonal(size_t n, double complex *A, double complex *w, double complex *V,
                             int *info_out) {
  double amax = tridiagonal_max(A, n);
  if (!(amax > 1e-100 && amax < 1e100))
    return 1;
  int fast = csym_tridiagonal_eig(n, A, amax, w, V);
  if (fast <= 0) {
    *info_out = fast;
    return 0;
  }
  f_int ln = (f_int)n, ilo = 1, ihi = ln, info = 0, m = 0, lwq = -1;
  double complex q1 = 0, q2 = 0;
  double rq = 0;
  f_int lrq = -1;
  zhseqr_("S", "I", &ln, &ilo, &ihi, A, &ln, w, V, &ln, &q1, &lwq, &info, 1, 1);
  f_int l1 = info == 0 ? (f_int)creal(q1) : ln;
  info = 0;
  ztrevc3_("R", "B", NULL, &ln, A, &ln, NULL, &ln, V, &ln, &ln, &m, &q2, &lwq, &rq, &lrq, &info, 1,
           1);
  f_int l2 = info == 0 ? (f_int)creal(q2) : 2 * ln;
  f_int lw = l1 > l2 ? l1 : l2;
  lw = lw > 2 * ln ? lw : 2 * ln;
  double complex *work = malloc(((size_t)lw + WORK_SLACK(n)) * sizeof(double complex));
  double *rwork = malloc((2 * n + WORK_SLACK(n)) * sizeof(double));
  if (!work || !rwork) {
    free(work);
    free(rwork);
    *info_out = -1;
    return 0;
  }
  zhseqr_("S", "I", &ln, &ilo, &ihi, A, &ln, w, V, &ln, work, &lw, &info, 1, 1);
  if (info == 0) {
    f_int lrw = ln;
    ztrevc3_("R", "B", NULL, &ln, A, &ln, NULL, &ln, V, &ln, &ln, &m, work, &lw, rwork, &lrw, &info,
             1, 1);
  }
  free(work);
  free(rwork);
  for (size_t r = 0; info == 0 && r < n; r++) {
    double complex *v = V + r * n;
    double s = 0;
    for (size_t i = 0; i < n; i++)
      s += creal(v[i]) * creal(v[i]) + cimag(v[i]) * cimag(v[i]);
    s = s > 0 ? 1.0 / sqrt(s) : 1.0;
    for (size_t i = 0; i < n; i++)
      v[i] *= s;
  }
  *info_out = info < 0 ? -1 : (int)info;
  return 0;
}

int mhf__zgeev(size_t n, double complex *A, double complex *w, double complex *V) {
  if (has_nan((const double *)A, 2 * n * n))
    return MHF__LA_NAN;
  int rc = 0;
  if (n > 2 && is_sym_tridiagonal(A, n) && zgeev_tridiagonal(n, A, w, V, &rc) == 0)
    return rc;
  f_int ln = (f_int)n, one = 1, lwq = -1, info = 0;
  double complex q = 0, vl = 0;
  double rq[2] = {0, 0};
  zgeev_("N", "V", &ln, A, &ln, w, &vl, &one, V, &ln, &q, &lwq, rq, &info, 1, 1);
  f_int lw =
      info == 0 && creal(q) >= (double)(2 * n) ? (f_int)creal(q) : (f_int)(2 * n > 1 ? 2 * n : 1);
  double complex *work = malloc(((size_t)lw + WORK_SLACK(n)) * sizeof(double complex));
  double *rwork = malloc((2 * n + WORK_SLACK(n)) * sizeof(double));
  if (!work || !rwork) {
    free(work);
    free(rwork);
    return -1;
  }
  zgeev_("N", "V", &ln, A, &ln, w, &vl, &one, V, &ln, work, &lw, rwork, &info, 1, 1);
  free(work);
  free(rwork);
  return info < 0 ? -1 : (int)info;
}

int mhf__chol_upper(const double *M, size_t n, double *U) {
  memcpy(U, M, n * n * sizeof(double));
  f_int info = dpotrf_upper(U, n);
  if (info != 0)
    return info < 0 ? -1 : (int)info;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n; i++)
      U[i + j * n] = 0.0;
  return 0;
}

int mhf__sygst_upper(double *A, const double *U, size_t n) {
  if (has_nan(A, n * n) || has_nan(U, n * n))
    return MHF__LA_NAN;
  f_int ln = (f_int)n, one = 1, info = 0;
  dsygst_(&one, "U", &ln, A, &ln, U, &ln, &info, 1);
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

void mhf__zgemm_alg(int three_m, char ta, char tb, size_t m, size_t n, size_t k,
                    double complex alpha, const double complex *A, size_t lda,
                    const double complex *B, size_t ldb, double complex beta, double complex *C,
                    size_t ldc) {
  if (m == 0 || n == 0)
    return;
  (three_m ? cblas_zgemm3m : cblas_zgemm)(
      CblasColMajor, ta == 'T' ? CblasTrans : CblasNoTrans, tb == 'T' ? CblasTrans : CblasNoTrans,
      (int)m, (int)n, (int)k, &alpha, A, (int)lda, B, (int)ldb, &beta, C, (int)ldc);
}

void mhf__zgemm(char ta, char tb, size_t m, size_t n, size_t k, double complex alpha,
                const double complex *A, size_t lda, const double complex *B, size_t ldb,
                double complex beta, double complex *C, size_t ldc) {
  mhf__zgemm_alg(0, ta, tb, m, n, k, alpha, A, lda, B, ldb, beta, C, ldc);
}

void mhf__dgemm(char ta, char tb, size_t m, size_t n, size_t k, double alpha, const double *A,
                size_t lda, const double *B, size_t ldb, double beta, double *C, size_t ldc) {
  if (m == 0 || n == 0)
    return;
  cblas_dgemm(CblasColMajor, ta == 'T' ? CblasTrans : CblasNoTrans,
              tb == 'T' ? CblasTrans : CblasNoTrans, (int)m, (int)n, (int)k, alpha, A, (int)lda, B,
              (int)ldb, beta, C, (int)ldc);
}

void mhf__zsyrk_t(size_t n, size_t k, const double complex *A, size_t lda, double complex *C,
                  size_t ldc) {
  const double complex one = 1.0, zero = 0.0;
  cblas_zsyrk(CblasColMajor, CblasUpper, CblasTrans, (int)n, (int)k, &one, A, (int)lda, &zero, C,
              (int)ldc);
}

int mhf__zsysv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv) {
  if (has_nan((const double *)A, 2 * n * n) || has_nan((const double *)B, 2 * n * nrhs))
    return MHF__LA_NAN;
  f_int ln = (f_int)n, lr = (f_int)nrhs, lwq = -1, info = 0;
  double complex q = 0;
  zsysv_("U", &ln, &lr, A, &ln, ipiv, B, &ln, &q, &lwq, &info, 1);
  f_int lw = info == 0 && creal(q) >= 1 ? (f_int)creal(q) : (f_int)(64 * n);
  double complex *work = malloc(((size_t)lw + WORK_SLACK(n)) * sizeof(double complex));
  if (!work)
    return -1;
  zsysv_("U", &ln, &lr, A, &ln, ipiv, B, &ln, work, &lw, &info, 1);
  free(work);
  return (int)info;
}

int mhf__zgesv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv) {
  if (has_nan((const double *)A, 2 * n * n) || has_nan((const double *)B, 2 * n * nrhs))
    return MHF__LA_NAN;
  f_int ln = (f_int)n, lr = (f_int)nrhs, info = 0;
  zgesv_(&ln, &lr, A, &ln, ipiv, B, &ln, &info);
  return (int)info;
}

/* OpenBLAS's own calls, when the BLAS is OpenBLAS (weak: absent otherwise).
 * blas_thread_shutdown_ is what OpenBLAS runs before a fork: it stops its
 * worker threads, which it starts again by itself when more than one
 * thread is asked for. */
int openblas_get_num_threads(void) __attribute__((weak));
void openblas_set_num_threads(int) __attribute__((weak));
int blas_thread_shutdown_(void) __attribute__((weak));

int mhf__blas_threads(int nthreads) {
  int old = openblas_get_num_threads ? openblas_get_num_threads() : 0;
  if (nthreads > 0 && openblas_set_num_threads)
    openblas_set_num_threads(nthreads);
  /* one thread: the idle workers would still spin (sched_yield) for ~0.1 s
   * after start-up and after every threaded call */
  if (nthreads == 1 && old > 1 && blas_thread_shutdown_)
    blas_thread_shutdown_();
  return old;
}

void dsbgv_(const char *jobz, const char *uplo, const f_int *n, const f_int *ka, const f_int *kb,
            double *ab, const f_int *ldab, double *bb, const f_int *ldbb, double *w, double *z,
            const f_int *ldz, double *work, f_int *info, f_len, f_len);

int mhf__eig_band_max(const double *Kb, const double *Mb, size_t n, size_t b, double *w2max) {
  size_t w = b + 1;
  if (has_nan(Kb, w * n) || has_nan(Mb, w * n))
    return MHF__LA_NAN;
  double *buf = malloc((2 * w * n + 4 * n + WORK_SLACK(n) + 1) * sizeof(double));
  if (!buf)
    return MHF__LA_NOMEM;
  double *A = buf, *B = buf + w * n, *ev = B + w * n, *work = ev + n, z = 0.0;
  memcpy(A, Kb, w * n * sizeof(double));
  memcpy(B, Mb, w * n * sizeof(double));
  f_int ln = (f_int)n, lb = (f_int)b, lw = (f_int)w, one = 1, info = 0;
  dsbgv_("N", "L", &ln, &lb, &lb, A, &lw, B, &lw, ev, &z, &one, work, &info, 1, 1);
  *w2max = info == 0 && n > 0 ? ev[n - 1] : 0.0;
  free(buf);
  return info < 0 ? MHF__LA_NOMEM : (int)info;
}
