/* la.h - the thin internal layer over LAPACK and CBLAS (OpenBLAS). Only
 * la.c calls them. Matrices are column-major n x n. Functions that return
 * an int return 0 on success, > 0 for a numerical failure (LAPACK's info),
 * MHF__LA_NOMEM (-1) when memory ran out and MHF__LA_NAN (-2) when an
 * input matrix holds a NaN, unless documented otherwise. Internal: not
 * part of the public API.
 *
 * Thread safety: the functions keep no state; whether LAPACK and BLAS run
 * threads is the caller's choice (the CLI pins OpenBLAS to one thread,
 * mhf__blas_threads in tool.h: small problems are fastest that way).
 */
#ifndef MHF_LA_H
#define MHF_LA_H

#include <complex.h>
#include <stddef.h>

#include "tool/tool.h"

/* Negative returns (see above). */
#define MHF__LA_NOMEM (-1)
#define MHF__LA_NAN (-2)

/* Largest model handled (dense n x n matrices). */
#define MHF__MAX_DOF 20000

/* In-place Cholesky of an m x m column-major symmetric matrix, without
 * LAPACK: the lower factor from the lower triangle. Returns 0, or 1 if a
 * pivot is not above rtol times the largest diagonal entry (rtol = 0: A is
 * not positive definite, or has a NaN). O(m^3 / 3), for small m. */
int mhf__chol(size_t m, double *H, double rtol);

/* The 1-norm (largest column sum of |a_ij|) of a real n x n column-major
 * matrix. */
double mhf__norm1(const double *A, size_t n);

/* Solve L L^T x = b in place (b, m entries) with mhf__chol's factor L. */
void mhf__chol_solve(size_t m, const double *L, double *b);

/* Up to this size mhf__is_positive_definite uses mhf__chol. */
#define MHF__CHOL_SMALL_N 64

/* 1 if symmetric A (n x n) is positive definite, 0 if not, -1 no memory. */
int mhf__is_positive_definite(const double *A, size_t n);

/* Generalized symmetric-definite eigenproblem K phi = w2 M phi (dsyevd
 * for a diagonal M, else dsygvd). w2[n] ascending; Phi (n x n,
 * column-major) M-orthonormal (Phi^T M Phi = I), each column signed so
 * that its largest-magnitude entry is positive. Returns 0, LAPACK's info
 * (> 0: no convergence, or M not positive definite when info > n),
 * MHF__LA_NOMEM or MHF__LA_NAN (K or M holds a NaN). Its workspace is
 * allocated inside. With one BLAS thread it is as fast as an inline
 * Jacobi at n = 6 (bench/README.md): there is no small-size variant. */
int mhf__eig_sym(const double *K, const double *M, size_t n, double *w2, double *Phi);

/* The largest eigenvalue of the band pencil K phi = w2 M phi (K, M in
 * band.h's lower band storage of half-bandwidth b, M positive definite),
 * by dsbgv without vectors: O(n^2 b), no n x n matrix. Returns as
 * mhf__eig_sym. */
int mhf__eig_band_max(const double *Kb, const double *Mb, size_t n, size_t b, double *w2max);

/* Solve the real symmetric positive definite system A X = B (B n x nrhs,
 * overwritten with X). A is not modified. */
int mhf__solve_spd(const double *A, size_t n, double *B, size_t nrhs);

/* Complex symmetric (not Hermitian) factor-and-solve workspace (zsytrf/zsytrs). */
typedef struct mhf__zsym {
  size_t n;
  double complex *A; /* n x n factor storage */
  int *ipiv;
  double complex *work;
  size_t lwork;
  double *rwork; /* 2n for zsycon */
  int tri;       /* the last factor was of a tridiagonal A (zgttrf, in work) */
} mhf__zsym;

int mhf__zsym_init(mhf__zsym *w, size_t n);
void mhf__zsym_free(mhf__zsym *w);
/* Factor w->A in place (upper triangle used). Returns LAPACK info (> 0:
 * exactly singular). rcond receives the reciprocal condition number in the
 * 1-norm: LAPACK's estimate (zsycon; zgtcon for a tridiagonal A, factored
 * by zgttrf in O(n)), or up to order 8, where inline code does the work
 * (LU with partial pivoting), the exact value (pass NULL to skip it). The
 * factor lives in w (A, ipiv and, at order <= 8 or tridiagonal, work)
 * until the next factor. */
int mhf__zsym_factor(mhf__zsym *w, double *rcond);
/* Solve with the factor; B is n x nrhs column-major, overwritten. */
int mhf__zsym_solve(mhf__zsym *w, double complex *B, size_t nrhs);

/* Complex symmetric banded factor-and-solve workspace: A(i, j) = 0 for
 * |i - j| > b. b <= 1 (a chain: lumped masses, springs between
 * neighbours) is the tridiagonal LU of zgttrf (O(n)), b >= 2 LAPACK's band
 * LU with partial pivoting, zgbtrf (O(n b^2)); both with the 1-norm
 * reciprocal condition estimate (zgtcon, zgbcon). The caller writes the
 * upper band (i <= j <= i + b) through mhf__zband_upper; the factor
 * mirrors it (the matrix is symmetric). */
typedef struct mhf__zband {
  size_t n, b; /* order, half-bandwidth */
  size_t ldab; /* b >= 2: leading dimension of AB, 3b + 1 (b rows for the fill) */
  double complex
      *AB; /* b >= 2: A(i, j) at AB[2b + i - j + j ldab]; b <= 1: dl, d, du, du2 (n each) */
  int *ipiv;
  double complex *work; /* 2n (zgtcon, zgbcon) */
  double *rwork;        /* n (zgbcon) */
} mhf__zband;

int mhf__zband_init(mhf__zband *w, size_t n, size_t b);
void mhf__zband_free(mhf__zband *w);
/* Where the entry (i, j) of the upper band goes (i <= j <= i + b). */
static inline double complex *mhf__zband_upper(mhf__zband *w, size_t i, size_t j) {
  if (w->b <= 1)
    return w->AB + (i == j ? w->n : 2 * w->n) + i; /* d[i], du[i] */
  return w->AB + 2 * w->b + i + j * (w->ldab - 1);
}
/* Factor the band in place. Returns LAPACK's info (> 0: exactly singular);
 * rcond (NULL: skipped) receives the reciprocal condition estimate in the
 * 1-norm. The factor lives in w until the next factor. */
int mhf__zband_factor(mhf__zband *w, double *rcond);
/* Solve with the factor; B is n x nrhs column-major, overwritten. */
int mhf__zband_solve(mhf__zband *w, double complex *B, size_t nrhs);
/* b <= 1, no condition estimate wanted: factor and solve in one pass (the
 * pivots of zgttrf applied to B as the elimination goes, one reciprocal a
 * row instead of zgttrf's and zgtts2's two divisions: about half the time
 * of mhf__zband_factor and mhf__zband_solve). Returns > 0 when a pivot is
 * exactly zero (singular). The band is consumed: no factor is kept. */
int mhf__zband_tri_solve(mhf__zband *w, double complex *B, size_t nrhs);
/* k independent tridiagonal systems (b <= 1, the same n), one
 * right-hand side b[q] each: mhf__zband_tri_solve of each, interleaved row
 * by row so that one system's reciprocals overlap the others' (a single
 * system is a chain of dependent divisions); the same arithmetic, so the
 * same bits. info[q] > 0 when system q is singular (its b[q] then
 * unspecified); returns the number of singular systems. */
int mhf__zband_tri_solve_k(mhf__zband *const *w, double complex *const *b, size_t k, int *info);

/* The half-bandwidth of a real n x n matrix: the largest |i - j| of a
 * nonzero entry (0 for a diagonal or zero matrix). O(n^2). */
size_t mhf__bandwidth(const double *A, size_t n);

/* y = A x for real column-major A (m x n). */
void mhf__dgemv(size_t m, size_t n, const double *A, const double *x, double *y);

/* As mhf__solve_spd, but the factor is formed in caller workspace `work`
 * (n * n doubles) so nothing is allocated. A is not modified. */
int mhf__solve_spd_work(const double *A, size_t n, double *B, size_t nrhs, double *work);

/* Eigenvalues w[n] and right eigenvectors V (n x n, column-major, each of
 * unit 2-norm) of a general complex A (zgeev; A is destroyed). A complex
 * symmetric tridiagonal A (a chain: a shear building's mass-normalised
 * K + jS) goes by mhf__zeig_csym_tridiagonal when that vouches for its
 * result, else by zgeev's steps without the Hessenberg reduction. */
int mhf__zgeev(size_t n, double complex *A, double complex *w, double complex *V);

/* The O(n^2) path of mhf__zgeev for a complex symmetric tridiagonal A (not
 * changed; its norm between 1e-100 and 1e100): QL with complex orthogonal
 * rotations, inverse iteration. 0: done (vectors of unit 2-norm, each
 * residual within 1e3 eps ||A||); 1: it cannot vouch for the result (w, V
 * unspecified); -1: out of memory. (Exposed for the tests.) */
int mhf__zeig_csym_tridiagonal(size_t n, const double complex *A, double complex *w,
                               double complex *V);

/* 1 when M (n x n) is diagonal with a positive diagonal, d then holding
 * its square roots (M = D^2, a lumped mass); else 0 (d unspecified). */
int mhf__diag_sqrt(const double *M, size_t n, double *d);

/* Cholesky factor of symmetric positive definite M: M = U^T U, U upper
 * triangular (n x n, zeros below the diagonal). */
int mhf__chol_upper(const double *M, size_t n, double *U);

/* A := U^-T A U^-1 for symmetric A (full storage in and out; dsygst). */
int mhf__sygst_upper(double *A, const double *U, size_t n);

/* B := U^-1 B for real upper triangular U (n x n) and complex B (n x ncol,
 * leading dimension n); Uc is caller workspace of n * n complex. */
void mhf__trsm_upper_complex(const double *U, size_t n, double complex *B, size_t ncol,
                             double complex *Uc);

/* C := alpha op(A) op(B) + beta C for real matrices (dgemm; as mhf__zgemm) */
void mhf__dgemm(char ta, char tb, size_t m, size_t n, size_t k, double alpha, const double *A,
                size_t lda, const double *B, size_t ldb, double beta, double *C, size_t ldc);

/* C := alpha op(A) op(B) + beta C (zgemm; ta, tb are 'N' or 'T'; column-major
 * with the given leading dimensions). */
void mhf__zgemm(char ta, char tb, size_t m, size_t n, size_t k, double complex alpha,
                const double complex *A, size_t lda, const double complex *B, size_t ldb,
                double complex beta, double complex *C, size_t ldc);

/* The same product, by the 3M method when three_m is set (OpenBLAS's
 * zgemm3m: three real products instead of four, normwise as accurate;
 * faster for large products only, see freq_modal.c). */
void mhf__zgemm_alg(int three_m, char ta, char tb, size_t m, size_t n, size_t k,
                    double complex alpha, const double complex *A, size_t lda,
                    const double complex *B, size_t ldb, double complex beta, double complex *C,
                    size_t ldc);

/* Upper triangle of C := A^T A (unconjugated; zsyrk), A k x n, C n x n. */
void mhf__zsyrk_t(size_t n, size_t k, const double complex *A, size_t lda, double complex *C,
                  size_t ldc);

/* One-shot complex solves A X = B (A destroyed, B n x nrhs overwritten):
 * the symmetric one (zsysv: upper triangle of A used) and the general one
 * (zgesv). ipiv: n ints of caller workspace. Return LAPACK's info. */
int mhf__zsysv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv);
int mhf__zgesv(size_t n, double complex *A, double complex *B, size_t nrhs, int *ipiv);

/* mhf__blas_threads: src/tool/tool.h */

#endif
