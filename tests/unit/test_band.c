/* test_band.c - the band matrices of the sparse stepper (src/base/band.c)
 * against dense LAPACK and direct sums: factor and solve, refactoring
 * from a column after a change (the stuck set's update), products,
 * quadratic forms, and the band eigenvalue against the dense one. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/band.h"
#include "base/la.h"
#include "harness.h"

static double urand(unsigned *s) {
  *s = *s * 1103515245u + 12345u;
  return ((*s >> 8) & 0xffffff) / (double)0x1000000;
}

/* a random SPD band matrix (dense, n x n) of half-bandwidth b: a chain of
 * springs plus random band entries, diagonally dominant */
static void random_band(size_t n, size_t b, unsigned *seed, double *A) {
  memset(A, 0, n * n * sizeof *A);
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n && i <= j + b; i++) {
      double v = -(0.2 + urand(seed));
      A[i + j * n] = A[j + i * n] = v;
    }
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
      if (j != i)
        s += fabs(A[i + j * n]);
    A[i + i * n] = s + 0.05 + urand(seed);
  }
}

static double max_rel(const double *a, const double *b, size_t len) {
  double m = 0.0, d = 0.0;
  for (size_t i = 0; i < len; i++) {
    m = fmax(m, fabs(b[i]));
    d = fmax(d, fabs(a[i] - b[i]));
  }
  return m > 0 ? d / m : d;
}

static void test_solve(size_t n, size_t b) {
  unsigned seed = (unsigned)(n * 31 + b);
  double *A = malloc(n * n * sizeof *A), *AB = malloc((b + 1) * n * sizeof *AB);
  double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y), *z = malloc(n * sizeof *z);
  random_band(n, b, &seed, A);
  check_true("band width found", mhf__band_width(A, n) == b);
  mhf__band_from_dense(A, n, b, AB);
  for (size_t i = 0; i < n; i++)
    x[i] = urand(&seed) - 0.5;
  /* products and the quadratic form against the dense sums */
  mhf__band_symv(n, b, AB, x, y);
  double q = 0.0;
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
      s += A[i + j * n] * x[j];
    z[i] = s;
    q += x[i] * s;
  }
  char what[96];
  snprintf(what, sizeof what, "n %zu b %zu: band product = dense product", n, b);
  check_le(what, max_rel(y, z, n), 1e-14);
  snprintf(what, sizeof what, "n %zu b %zu: band x^T A x = dense", n, b);
  check_rel(what, mhf__band_quad(n, b, AB, x), q, 1e-13);
  /* the solve against LAPACK's */
  memcpy(z, x, n * sizeof *z);
  mhf__solve_spd(A, n, z, 1);
  check_true("band factor", mhf__band_chol(n, b, AB, 0.0) == 0);
  memcpy(y, x, n * sizeof *y);
  mhf__band_solve(n, b, AB, y);
  snprintf(what, sizeof what, "n %zu b %zu: band solve = dpotrs", n, b);
  check_le(what, max_rel(y, z, n), 1e-13);
  /* a change of A from column p: refactoring from p equals a whole new
   * factor, over many changes (the stuck set of the stepper) */
  double *AB2 = malloc((b + 1) * n * sizeof *AB2), *Au = malloc((b + 1) * n * sizeof *Au);
  mhf__band_from_dense(A, n, b, Au);
  double worst = 0.0;
  for (int rep = 0; rep < 2000; rep++) {
    size_t lo = (size_t)(urand(&seed) * (double)(n - 1)), hi = lo + 2 > n ? n : lo + 2;
    double l[2] = {1.0, -1.0}, w = (urand(&seed) - 0.3) * 0.5;
    /* keep it positive definite: only add, or remove what was added */
    w = fabs(w);
    mhf__band_add_outer(n, b, Au, l, lo, hi, w);
    /* AB: factor before lo kept, A's columns from lo */
    memcpy(AB + lo * (b + 1), Au + lo * (b + 1), (n - lo) * (b + 1) * sizeof *AB);
    if (mhf__band_chol_from(n, b, AB, 0.0, lo))
      break;
    memcpy(AB2, Au, (b + 1) * n * sizeof *AB2);
    mhf__band_chol(n, b, AB2, 0.0);
    worst = fmax(worst, max_rel(AB, AB2, (b + 1) * n));
  }
  snprintf(what, sizeof what, "n %zu b %zu: 2000 refactorings from a column = fresh factors", n, b);
  check_le(what, worst, 1e-13);
  /* not positive definite: refused */
  memcpy(AB2, Au, (b + 1) * n * sizeof *AB2);
  AB2[(n / 2) * (b + 1)] = -1.0;
  check_true("an indefinite band is refused", mhf__band_chol(n, b, AB2, 0.0) != 0);
  free(A), free(AB), free(AB2), free(Au), free(x), free(y), free(z);
}

static void test_eig(size_t n, size_t b, int diag_mass) {
  unsigned seed = (unsigned)(n + 7 * b);
  double *K = malloc(n * n * sizeof *K), *M = calloc(n * n, sizeof *M);
  double *Kb = malloc((b + 1) * n * sizeof *Kb), *Mb = malloc((b + 1) * n * sizeof *Mb);
  double *w2 = malloc(n * sizeof *w2), *Phi = malloc(n * n * sizeof *Phi);
  random_band(n, b, &seed, K);
  if (diag_mass)
    for (size_t i = 0; i < n; i++)
      M[i + i * n] = 0.5 + urand(&seed);
  else
    random_band(n, 1, &seed, M);
  mhf__band_from_dense(K, n, b, Kb);
  mhf__band_from_dense(M, n, b, Mb);
  double wb = 0.0;
  check_true("band eigenproblem", mhf__eig_band_max(Kb, Mb, n, b, &wb) == 0);
  check_true("dense eigenproblem", mhf__eig_sym(K, M, n, w2, Phi) == 0);
  char what[80];
  snprintf(what, sizeof what, "n %zu b %zu: largest w^2 banded = dense (%s M)", n, b,
           diag_mass ? "diagonal" : "banded");
  check_rel(what, wb, w2[n - 1], 1e-12);
  free(K), free(M), free(Kb), free(Mb), free(w2), free(Phi);
}

int main(void) {
  size_t sizes[] = {1, 2, 5, 40, 300};
  for (size_t a = 0; a < sizeof sizes / sizeof sizes[0]; a++)
    for (size_t b = 1; b <= 3; b++)
      if (b < sizes[a] || (b == 1 && sizes[a] > 1))
        test_solve(sizes[a], b);
  test_eig(50, 1, 1);
  test_eig(50, 2, 0);
  test_eig(200, 1, 1);
  return mhf_test_summary();
}
