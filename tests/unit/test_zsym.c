/* test_zsym.c - the complex symmetric solver of la.c (mhf__zsym_*): inline
 * LU with partial pivoting and the exact reciprocal condition number up to
 * order 8, LAPACK's zsytrf/zsycon/zsytrs above, and for a tridiagonal
 * matrix above order 8 zgttrf/zgtcon/zgttrs. For orders 1 to 12, and 20
 * and 60: residuals of the solves, rcond against the exact value from an
 * inverse made independently (zgesv on the identity), matrices that need
 * pivoting (zero diagonal), a dynamic-stiffness matrix at and near an
 * undamped resonance, and an exactly singular one; the tridiagonal path
 * taken exactly when the matrix is tridiagonal. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/cmplx.h"
#include "harness.h"
#include "base/la.h"

static unsigned long long rs = 777;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0 - 0.5;
}

/* exact rcond (1-norm) of the full symmetric A from its inverse by zgesv */
static double rcond_exact(const double complex *A, size_t n) {
  double complex *Ac = malloc(n * n * sizeof *Ac), *X = calloc(n * n, sizeof *X);
  int *ipiv = malloc(n * sizeof(int));
  memcpy(Ac, A, n * n * sizeof *Ac);
  for (size_t i = 0; i < n; i++)
    X[i + i * n] = 1.0;
  double an = 0, xn = 0;
  int rc = mhf__zgesv(n, Ac, X, n, ipiv);
  for (size_t j = 0; j < n; j++) {
    double sa = 0, sx = 0;
    for (size_t i = 0; i < n; i++) {
      sa += cabs(A[i + j * n]);
      sx += cabs(X[i + j * n]);
    }
    an = fmax(an, sa);
    xn = fmax(xn, sx);
  }
  free(Ac);
  free(X);
  free(ipiv);
  return rc == 0 ? 1.0 / (an * xn) : 0.0;
}

/* factor and solve the full symmetric A (n x n) with two right-hand sides:
 * worst relative residual, and rcond */
static int last_tri; /* zs.tri of the last solve_case */
static int solve_case(const double complex *A, size_t n, double *resid, double *rcond) {
  mhf__zsym zs;
  if (mhf__zsym_init(&zs, n))
    return -1;
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) /* the upper triangle, garbage below */
      zs.A[i + j * n] = i <= j ? A[i + j * n] : CMPLX(1e300, -1e300);
  int info = mhf__zsym_factor(&zs, rcond);
  last_tri = zs.tri;
  if (info) {
    mhf__zsym_free(&zs);
    return info;
  }
  double complex *B = malloc(2 * n * sizeof *B), *X = malloc(2 * n * sizeof *X);
  for (size_t i = 0; i < 2 * n; i++)
    B[i] = X[i] = rnd() + I * rnd();
  mhf__zsym_solve(&zs, X, 2);
  *resid = 0;
  double an = 0;
  for (size_t k = 0; k < n * n; k++)
    an = fmax(an, cabs(A[k]));
  for (size_t c = 0; c < 2; c++) {
    double rmax = 0, xmax = 0;
    for (size_t i = 0; i < n; i++) {
      double complex s = B[i + c * n];
      for (size_t j = 0; j < n; j++)
        s -= A[i + j * n] * X[j + c * n];
      rmax = fmax(rmax, cabs(s));
      xmax = fmax(xmax, cabs(X[i + c * n]));
    }
    *resid = fmax(*resid, rmax / (an * xmax * (double)n));
  }
  free(B);
  free(X);
  mhf__zsym_free(&zs);
  return 0;
}

/* 1 when A is tridiagonal */
static int tridiagonal(const double complex *A, size_t n) {
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      if ((i > j + 1 || j > i + 1) && A[i + j * n] != 0)
        return 0;
  return 1;
}

static void check_matrix(const char *what, const double complex *A, size_t n) {
  double resid = 0, rc = 0, rex = rcond_exact(A, n);
  char w[200];
  int info = solve_case(A, n, &resid, &rc);
  snprintf(w, sizeof w, "%s, n = %zu: factored", what, n);
  if (!check_true(w, info == 0))
    return;
  int tri = n > 8 && tridiagonal(A, n);
  snprintf(w, sizeof w, "%s, n = %zu: %s path", what, n,
           tri ? "tridiagonal" : "not the tridiagonal");
  check_true(w, last_tri == tri);
  snprintf(w, sizeof w, "%s, n = %zu: residual / (|A| |x| n)", what, n);
  check_le(w, resid, 1e-15);
  if (n <= 8) {
    snprintf(w, sizeof w, "%s, n = %zu: rcond is the exact one", what, n);
    check_rel(w, rc, rex, 1e-8);
  } else { /* LAPACK's estimate: a lower bound of the inverse's norm */
    snprintf(w, sizeof w, "%s, n = %zu: rcond estimate within [exact, 10 exact]", what, n);
    check_true(w, rc >= rex * (1 - 1e-8) && rc <= 10 * rex);
  }
}

/* -W^2 M + j W C + K + j S of a shear building (diagonal M) */
static void dynamic(size_t n, double w, double zeta, double complex *A) {
  memset(A, 0, n * n * sizeof *A);
  for (size_t i = 0; i < n; i++) {
    double k = 1000.0 * (1.0 + 0.1 * (double)i);
    A[i + i * n] += k * (1 + I * zeta);
    if (i + 1 < n) {
      A[i + 1 + (i + 1) * n] += k * (1 + I * zeta);
      A[i + (i + 1) * n] -= k * (1 + I * zeta);
      A[i + 1 + i * n] -= k * (1 + I * zeta);
    }
    A[i + i * n] -= w * w * 2.0;
  }
}

int main(void) {
  for (size_t n = 1; n <= 60; n = n < 12 ? n + 1 : n < 20 ? 20 : 61) {
    double complex *A = malloc(n * n * sizeof *A);
    for (size_t j = 0; j < n; j++) /* random complex symmetric */
      for (size_t i = 0; i <= j; i++)
        A[i + j * n] = A[j + i * n] = rnd() + I * rnd() + (i == j ? 2.0 : 0.0);
    check_matrix("random symmetric", A, n);
    for (size_t i = 0; i < n; i++) /* a zero diagonal: pivoting needed */
      A[i + i * n] = 0;
    if (n > 1)
      check_matrix("zero diagonal", A, n);
    dynamic(n, 12.0, 0.02, A);
    check_matrix("dynamic stiffness, damped", A, n);
    for (size_t i = 0; i < n; i++) /* tridiagonal, zero diagonal: pivoting needed */
      A[i + i * n] = 0;
    if (n % 2 == 0) {
      check_matrix("dynamic stiffness, zero diagonal", A, n);
    } else { /* then singular: det = 0 for odd n */
      double resid, rc = 1;
      int info = solve_case(A, n, &resid, &rc);
      char w[160];
      snprintf(w, sizeof w, "dynamic stiffness, zero diagonal, n = %zu (odd): singular", n);
      check_true(w, info > 0 || rc < 1e-13);
    }
    free(A);
  }
  /* an undamped shear building at its first natural frequency: exactly
   * singular in exact arithmetic, ill-conditioned in floating point */
  for (size_t n = 3; n <= 40; n = n == 3 ? 10 : 41) {
    double complex *A = malloc(n * n * sizeof *A);
    double *K = calloc(n * n, sizeof *K), *M = calloc(n * n, sizeof *M), *w2 = malloc(n * 8),
           *Phi = malloc(n * n * 8);
    dynamic(n, 0.0, 0.0, A);
    for (size_t k = 0; k < n * n; k++)
      K[k] = creal(A[k]);
    for (size_t i = 0; i < n; i++)
      M[i + i * n] = 2.0;
    mhf__eig_sym(K, M, n, w2, Phi);
    dynamic(n, sqrt(w2[0]), 0.0, A);
    double resid, rc = 1;
    int info = solve_case(A, n, &resid, &rc);
    char w[160];
    snprintf(w, sizeof w, "undamped resonance, n = %zu: singular or rcond < 1e-13", n);
    check_true(w, info > 0 || rc < 1e-13);
    dynamic(n, sqrt(w2[0]) * (1 + 1e-6), 0.0, A); /* near it: solvable, badly conditioned */
    check_matrix("near the undamped resonance", A, n);
    free(A);
    free(K);
    free(M);
    free(w2);
    free(Phi);
  }
  /* exactly singular: a zero row and column */
  {
    size_t n = 5;
    double complex A[25] = {0};
    for (size_t i = 1; i < n; i++)
      A[i + i * n] = 1.0 + I * (double)i;
    double resid, rc = 1;
    int info = solve_case(A, n, &resid, &rc);
    check_true("zero row and column, n = 5: info > 0 (singular)", info > 0);
  }
  return mhf_test_summary();
}
