/* test_eig.c - mhf__eig_sym (src/base/la.c: the lumped-mass path by dsyevd and
 * the general one by dsygvd, see check_sym), and mhf__zgeev on complex
 * symmetric tridiagonal matrices, where it takes the O(n^2) path (QL with
 * complex orthogonal rotations and inverse iteration,
 * mhf__zeig_csym_tridiagonal, also checked on its own) or, where that
 * declines, zgeev's steps without the Hessenberg reduction (zhseqr from
 * Z = I, ztrevc3), against zgeev proper on the same matrix permuted
 * (P A P^T has the same eigenvalues and not the form): shear buildings'
 * K + jS, with the stiffness graded over 6 decades either way, two
 * decoupled chains, two identical ones (every eigenvalue twice), a
 * defective 2 x 2 chain (the QL path must decline it), 600 random complex
 * symmetric tridiagonal ones; and a general Hessenberg matrix (zgeev on
 * both sides). Eigenvalues within 1e-12 of the
 * spectral scale, residuals ||A v - lambda v|| <= 1e-12 ||A|| and unit
 * 2-norms from every path. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "base/la.h"

static unsigned long long rs = 0x2545f4914f6cdd1dULL;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0;
}

/* largest ||A v_r - lambda_r v_r||_inf / ||A||_max and largest | ||v_r||_2 - 1 | */
static void residuals(const double complex *A, size_t n, const double complex *lam,
                      const double complex *V, double *res, double *unit) {
  double amax = 0;
  for (size_t k = 0; k < n * n; k++)
    amax = fmax(amax, cabs(A[k]));
  *res = 0;
  *unit = 0;
  for (size_t r = 0; r < n; r++) {
    const double complex *v = V + r * n;
    double nv = 0;
    for (size_t i = 0; i < n; i++) {
      double complex s = -lam[r] * v[i];
      for (size_t j = 0; j < n; j++)
        s += A[i + j * n] * v[j];
      *res = fmax(*res, cabs(s) / amax);
      nv += creal(v[i] * conj(v[i]));
    }
    *unit = fmax(*unit, fabs(sqrt(nv) - 1));
  }
}

/* the largest distance from an eigenvalue of either set to the nearest of
 * the other (sorting would pair eigenvalues whose real parts tie to
 * rounding in different orders) */
static double spectrum_distance(const double complex *l1, const double complex *l2, size_t n) {
  double d = 0;
  for (int way = 0; way < 2; way++) {
    const double complex *a = way ? l2 : l1, *b = way ? l1 : l2;
    for (size_t r = 0; r < n; r++) {
      double best = INFINITY;
      for (size_t s = 0; s < n; s++)
        best = fmin(best, cabs(a[r] - b[s]));
      d = fmax(d, best);
    }
  }
  return d;
}

/* ql: 1 when mhf__zeig_csym_tridiagonal must vouch for its result on A0
 * (then checked like the others), 0 when it must decline, -1 when A0 is
 * not its kind */
static void check_case(const char *what, const double complex *A0, size_t n, int ql) {
  size_t nn = n * n;
  double complex *A = malloc(nn * sizeof(double complex)), *V = malloc(nn * sizeof(double complex));
  double complex *P0 = malloc(nn * sizeof(double complex));
  double complex *l1 = malloc(n * sizeof(double complex)), *l2 = malloc(n * sizeof(double complex));
  size_t *perm = malloc(n * sizeof(size_t));
  char w[160];
  /* the shortcut */
  memcpy(A, A0, nn * sizeof(double complex));
  int rc = mhf__zgeev(n, A, l1, V);
  snprintf(w, sizeof w, "%s (n=%zu), Hessenberg path: converged", what, n);
  check_true(w, rc == 0);
  double res, unit;
  residuals(A0, n, l1, V, &res, &unit);
  snprintf(w, sizeof w, "%s (n=%zu), Hessenberg path: residual", what, n);
  check_le(w, res, 1e-12);
  snprintf(w, sizeof w, "%s (n=%zu), Hessenberg path: unit 2-norms", what, n);
  check_le(w, unit, 1e-13);
  /* zgeev proper on P A P^T: random permutations until one leaves the
   * form (at n = 3 some keep it) */
  int hess = 1;
  for (int tries = 0; hess && tries < 100; tries++) {
    for (size_t i = 0; i < n; i++)
      perm[i] = i;
    for (size_t i = n - 1; i > 0; i--) {
      size_t j = (size_t)(rnd() * (double)(i + 1));
      size_t t = perm[i];
      perm[i] = perm[j];
      perm[j] = t;
    }
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        P0[perm[i] + perm[j] * n] = A0[i + j * n];
    hess = 1;
    for (size_t j = 0; j + 2 < n; j++)
      for (size_t i = j + 2; i < n; i++)
        hess &= P0[i + j * n] == 0;
  }
  snprintf(w, sizeof w, "%s (n=%zu): the permuted matrix is not Hessenberg", what, n);
  check_true(w, !hess);
  memcpy(A, P0, nn * sizeof(double complex));
  rc = mhf__zgeev(n, A, l2, V);
  snprintf(w, sizeof w, "%s (n=%zu), zgeev on P A P^T: converged", what, n);
  check_true(w, rc == 0);
  residuals(P0, n, l2, V, &res, &unit);
  snprintf(w, sizeof w, "%s (n=%zu), zgeev on P A P^T: residual", what, n);
  check_le(w, res, 1e-12);
  /* the same spectrum: each eigenvalue of one path next to one of the
   * other, both ways */
  double scale = 0;
  for (size_t r = 0; r < n; r++)
    scale = fmax(scale, cabs(l2[r]));
  double d = spectrum_distance(l1, l2, n);
  snprintf(w, sizeof w, "%s (n=%zu): both paths give the same eigenvalues", what, n);
  check_le(w, d / scale, 1e-12);
  if (ql >= 0) {
    /* the O(n^2) path on its own: QL and inverse iteration */
    rc = mhf__zeig_csym_tridiagonal(n, A0, l1, V);
    snprintf(w, sizeof w, "%s (n=%zu), QL path: %s", what, n, ql ? "vouches" : "declines");
    check_true(w, ql ? rc == 0 : rc == 1);
    if (rc == 0) {
      residuals(A0, n, l1, V, &res, &unit);
      snprintf(w, sizeof w, "%s (n=%zu), QL path: residual", what, n);
      check_le(w, res, 1e-12);
      snprintf(w, sizeof w, "%s (n=%zu), QL path: unit 2-norms", what, n);
      check_le(w, unit, 1e-13);
      d = spectrum_distance(l1, l2, n);
      snprintf(w, sizeof w, "%s (n=%zu): QL gives zgeev's eigenvalues", what, n);
      check_le(w, d / scale, 1e-12);
    }
  }
  free(A);
  free(V);
  free(P0);
  free(l1);
  free(l2);
  free(perm);
}

/* a shear building's K + jS (unit masses): storey stiffness k_i graded by
 * `grade` decades from the base up, hysteretic damping 2 zeta k_i with
 * zeta 0.02-0.12; storey `cut` (if < n) has no stiffness: two decoupled
 * chains */
static void shear(double complex *A, size_t n, double grade, size_t cut) {
  memset(A, 0, n * n * sizeof(double complex));
  for (size_t i = 0; i < n; i++) {
    double k = 2000.0 * pow(10.0, -grade * (double)i / (double)n) * (1.0 + 0.2 * (rnd() - 0.5));
    double complex kc = i == cut ? 0 : k * (1.0 + I * (0.04 + 0.2 * rnd()));
    A[i + i * n] += kc + (i == cut ? 1.0 : 0.0);
    if (i > 0) {
      A[(i - 1) + (i - 1) * n] += kc;
      A[(i - 1) + i * n] -= kc;
      A[i + (i - 1) * n] -= kc;
    }
  }
}

/* shear() for n / 2 storeys, twice, decoupled: identical chains */
static void twin_chains(double complex *A, size_t n) {
  size_t h = n / 2;
  double complex *B = malloc(h * h * sizeof(double complex));
  shear(B, h, 1.0, h);
  memset(A, 0, n * n * sizeof(double complex));
  for (size_t j = 0; j < h; j++)
    for (size_t i = 0; i < h; i++) {
      A[i + j * n] = B[i + j * h];
      A[(h + i) + (h + j) * n] = B[i + j * h];
    }
  for (size_t i = 2 * h; i < n; i++)
    A[i + i * n] = 3000.0 * (1.0 + 0.05 * I); /* n odd: one more, on its own */
  free(B);
}

/* A defective chain: [[k0 + 2jk, -k], [-k, k0]] has the double eigenvalue
 * k0 + jk with one eigenvector (x^T x = 0). The QL path must decline it;
 * mhf__zgeev then takes the QR path and its residuals are still small. */
static void test_defective(void) {
  double k0 = 1000, k = 300;
  double complex A0[4] = {k0 + 2 * I * k, -k, -k, k0}, A[4], w[2], V[4];
  int rc = mhf__zeig_csym_tridiagonal(2, A0, w, V);
  check_true("defective 2 x 2 chain: the QL path declines", rc == 1);
  memcpy(A, A0, sizeof A);
  rc = mhf__zgeev(2, A, w, V);
  check_true("defective 2 x 2 chain: mhf__zgeev converges", rc == 0);
  double res, unit;
  residuals(A0, 2, w, V, &res, &unit);
  check_le("defective 2 x 2 chain: mhf__zgeev residual", res, 1e-12);
}

/* mhf__zeig_csym_tridiagonal on 600 random complex symmetric tridiagonal
 * matrices of orders 3-42 (entries complex, real, imaginary, graded; some
 * off-diagonals zero): where it vouches (most of the time: at least 80 %),
 * residuals <= 1e-12 ||A||, unit 2-norms and the eigenvalues of zgeev on
 * the matrix permuted within 1e-11 of ||A||; where it declines, nothing
 * to check but that mhf__zgeev still answers (the QR path) */
static void test_random_tridiagonal(void) {
  int vouched = 0, total = 600;
  double worst_res = 0, worst_unit = 0, worst_eig = 0;
  for (int t = 0; t < total; t++) {
    size_t n = 3 + (size_t)(rnd() * 40);
    double complex *A = calloc(n * n, sizeof *A), *V = malloc(n * n * sizeof *V);
    double complex *P = calloc(n * n, sizeof *P), *W = malloc(n * n * sizeof *W);
    double complex *l1 = malloc(n * sizeof *l1), *l2 = malloc(n * sizeof *l2);
    size_t *pm = malloc(n * sizeof *pm);
    int kind = t % 4;
    for (size_t i = 0; i < n; i++) {
      double a = rnd() - 0.5, b = rnd() - 0.5;
      A[i + i * n] = kind == 0   ? a + I * b
                     : kind == 1 ? (double)(1 + i) * (1 + 0.1 * I * b)
                     : kind == 2 ? I * a
                                 : a;
      if (i + 1 < n) {
        double complex e = kind == 3 ? I * (rnd() - 0.5) : (rnd() - 0.5) + I * (rnd() - 0.5);
        if (t % 5 == 0 && rnd() > 0.7)
          e = 0;
        A[i + (i + 1) * n] = A[(i + 1) + i * n] = e;
      }
    }
    int rc = mhf__zeig_csym_tridiagonal(n, A, l1, V);
    if (rc == 0) {
      vouched++;
      double res, unit;
      residuals(A, n, l1, V, &res, &unit);
      worst_res = fmax(worst_res, res);
      worst_unit = fmax(worst_unit, unit);
      for (size_t i = 0; i < n; i++)
        pm[i] = i;
      for (size_t i = n - 1; i > 0; i--) {
        size_t j = (size_t)(rnd() * (double)(i + 1)), q = pm[i];
        j = j > i ? i : j;
        pm[i] = pm[j];
        pm[j] = q;
      }
      for (size_t j = 0; j < n; j++)
        for (size_t i = 0; i < n; i++)
          P[pm[i] + pm[j] * n] = A[i + j * n];
      double amax = 0;
      for (size_t k = 0; k < n * n; k++)
        amax = fmax(amax, cabs(A[k]));
      worst_eig = mhf__zgeev(n, P, l2, W) == 0
                      ? fmax(worst_eig, spectrum_distance(l1, l2, n) / amax)
                      : INFINITY;
    } else {
      memcpy(P, A, n * n * sizeof *P);
      char w[120];
      snprintf(w, sizeof w, "random tridiagonal %d (n=%zu), declined: mhf__zgeev answers", t, n);
      check_true(w, mhf__zgeev(n, P, l2, W) == 0);
    }
    free(A);
    free(V);
    free(P);
    free(W);
    free(l1);
    free(l2);
    free(pm);
  }
  check_true("random tridiagonal: QL vouches for at least 80 %", vouched >= total * 8 / 10);
  check_le("random tridiagonal, QL vouched: residual", worst_res, 1e-12);
  check_le("random tridiagonal, QL vouched: unit 2-norms", worst_unit, 1e-13);
  check_le("random tridiagonal, QL vouched: zgeev's eigenvalues", worst_eig, 1e-11);
}

/* mhf__eig_sym: K phi = omega^2 M phi by dsyevd on the scaled pencil (M
 * diagonal) or by dsygvd (any other M): residuals ||K phi - w2 M phi|| <=
 * 1e-12 ||K|| ||phi|| n, Phi^T M Phi = I to 1e-12, ascending w2, each
 * vector's largest entry positive (w2out: the eigenvalues, or NULL) */
static void check_sym(const char *what, const double *K, const double *M, size_t n, double *w2out) {
  double *w2 = malloc(n * sizeof(double)), *Phi = malloc(n * n * sizeof(double));
  char w[200];
  snprintf(w, sizeof w, "%s (n=%zu): mhf__eig_sym succeeds", what, n);
  if (!check_true(w, mhf__eig_sym(K, M, n, w2, Phi) == 0)) {
    free(w2);
    free(Phi);
    return;
  }
  double kn = 0, res = 0, orth = 0;
  int sign_ok = 1, asc = 1;
  for (size_t k = 0; k < n * n; k++)
    kn = fmax(kn, fabs(K[k]));
  for (size_t r = 0; r < n; r++) {
    const double *p = Phi + r * n;
    double pn = 0, big = 0;
    for (size_t i = 0; i < n; i++) {
      double kp = 0, mp = 0;
      for (size_t j = 0; j < n; j++) {
        kp += K[i + j * n] * p[j];
        mp += M[i + j * n] * p[j];
      }
      res = fmax(res, fabs(kp - w2[r] * mp));
      pn = fmax(pn, fabs(p[i]));
      if (fabs(p[i]) > fabs(big) * (1 + 1e-9))
        big = p[i];
    }
    res /= kn * pn * (double)n;
    sign_ok &= big > 0;
    asc &= r == 0 || w2[r] >= w2[r - 1];
    for (size_t s = 0; s < n; s++) {
      const double *q = Phi + s * n;
      double g = 0;
      for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
          g += p[i] * M[i + j * n] * q[j];
      orth = fmax(orth, fabs(g - (r == s ? 1.0 : 0.0)));
    }
  }
  snprintf(w, sizeof w, "%s (n=%zu): residuals K phi - w2 M phi", what, n);
  check_le(w, res, 1e-12);
  snprintf(w, sizeof w, "%s (n=%zu): Phi^T M Phi = I", what, n);
  check_le(w, orth, 1e-12);
  snprintf(w, sizeof w, "%s (n=%zu): ascending, largest entry of each vector positive", what, n);
  check_true(w, asc && sign_ok);
  if (w2out)
    memcpy(w2out, w2, n * sizeof(double));
  free(w2);
  free(Phi);
}

static void test_sym(size_t n) {
  double *K = calloc(n * n, sizeof(double)), *M = calloc(n * n, sizeof(double)),
         *Mc = calloc(n * n, sizeof(double)), *a = malloc(n * sizeof(double)),
         *b = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++) { /* a shear building, masses 0.5-2.5 */
    double k = 1000.0 * (1.0 + rnd());
    K[i + i * n] += k;
    if (i > 0) {
      K[(i - 1) + (i - 1) * n] += k;
      K[(i - 1) + i * n] -= k;
      K[i + (i - 1) * n] -= k;
    }
    M[i + i * n] = 0.5 + 2.0 * rnd();
  }
  check_sym("lumped M (dsyevd of the scaled pencil)", K, M, n, a);
  /* a consistent M (tridiagonal, diagonally dominant): dsygvd */
  for (size_t i = 0; i < n; i++) {
    Mc[i + i * n] = M[i + i * n];
    if (i > 0)
      Mc[(i - 1) + i * n] = Mc[i + (i - 1) * n] =
          0.2 * fmin(M[i + i * n], M[(i - 1) + (i - 1) * n]);
  }
  check_sym("consistent M (dsygvd)", K, Mc, n, NULL);
  /* the lumped path against the general one: the scaled pencil by hand
   * (K' = D^-1 K D^-1, M = I) with one off-diagonal 1e-300 in M, which
   * sends it to dsygvd with the same pencil to rounding */
  double *Ks = malloc(n * n * sizeof(double)), *Me = calloc(n * n, sizeof(double));
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      Ks[i + j * n] = K[i + j * n] / sqrt(M[i + i * n] * M[j + j * n]);
  for (size_t i = 0; i < n; i++)
    Me[i + i * n] = 1.0;
  if (n > 1)
    Me[1] = Me[n] = 1e-300; /* not diagonal: dsygvd, with the same pencil to rounding */
  check_sym("scaled pencil, near-identity M (dsygvd)", Ks, Me, n, b);
  double d = 0;
  for (size_t r = 0; r < n; r++)
    d = fmax(d, fabs(a[r] - b[r]));
  char w[200];
  snprintf(w, sizeof w, "lumped M (n=%zu): dsyevd's eigenvalues = dsygvd's of the scaled pencil",
           n);
  check_le(w, d / fabs(b[n - 1]), 1e-13);
  free(K);
  free(M);
  free(Mc);
  free(Ks);
  free(Me);
  free(a);
  free(b);
}

int main(void) {
  test_defective();
  test_random_tridiagonal();
  test_sym(1);
  test_sym(9);
  test_sym(120);
  const size_t ns[] = {3, 7, 60, 300};
  for (size_t q = 0; q < 4; q++) {
    size_t n = ns[q], nn = n * n;
    double complex *A = calloc(nn, sizeof(double complex));
    shear(A, n, 0.0, n);
    check_case("shear K + jS", A, n, 1);
    shear(A, n, 6.0, n);
    check_case("shear K + jS, stiffness over 6 decades", A, n, 1);
    shear(A, n, -6.0, n);
    check_case("shear K + jS, stiffness over 6 decades, stiffest on top", A, n, 1);
    shear(A, n, 1.0, n / 2);
    check_case("two decoupled chains", A, n, 1);
    if (n >= 6) {
      twin_chains(A, n);
      check_case("two identical decoupled chains (every eigenvalue twice)", A, n, 1);
    }
    /* not the shortcut's (no symmetry): zgeev on both sides */
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i <= j + 1 && i < n; i++)
        A[i + j * n] =
            i == j ? (double)(j + 1) * (1.0 + 0.3 * I) : 0.5 * ((rnd() - 0.5) + I * (rnd() - 0.5));
    check_case("general Hessenberg", A, n, -1);
    free(A);
  }
  return mhf_test_summary();
}
