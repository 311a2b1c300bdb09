/* bench_factor.c - the prototype behind docs/scale.md: the step matrix of
 * the sparse stepper, factored once and solved once a step, with LAPACK's
 * banded Cholesky (dpbtrf/dpbtrs), its tridiagonal one (dpttrf/dpttrs),
 * SuiteSparse's CHOLMOD (cholmod_factorize/cholmod_solve2, workspaces
 * reused) and the dense dpotrf/dpotrs of the dense stepper; and a
 * device that sticks or slips as a rank-1 change of the factor
 * (cholmod_updown) against refactoring.
 *
 *   cc -O2 -std=c11 -D_XOPEN_SOURCE=700 -I/usr/include/suitesparse bench/bench_factor.c \
 *      -lcholmod -llapack -lblas -lm -o /tmp/bench_factor
 *   /tmp/bench_factor [n] [bandwidth] [steps]      (default 1000 1 20000)
 *
 * The matrix: A = M + (h/2) C + (h^2/4) (K + K_b) of a shear chain (unit
 * masses, storey stiffness 1000, a brace of 2000 in every storey stuck,
 * C = a0 M, h = 0.001), or with bandwidth b > 1 a "frame" whose every DOF
 * is also joined by springs to the b - 1 next ones beyond its neighbour
 * (a banded SPD matrix of half-bandwidth b). Every solve is checked
 * against the dense one (relative max difference printed). One line per
 * method: microseconds per solve, the factor's time. Not part of the
 * build: the measurement behind the choice of the sparse path's band
 * factor over CHOLMOD (docs/scale.md, "Status"; bench/README.md); needs
 * Debian's libsuitesparse-dev, which mhf itself does not use.
 */
#include <cholmod.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

void dpbtrf_(const char *uplo, const int *n, const int *kd, double *ab, const int *ldab, int *info);
void dpbtrs_(const char *uplo, const int *n, const int *kd, const int *nrhs, const double *ab,
             const int *ldab, double *b, const int *ldb, int *info);
void dpttrf_(const int *n, double *d, double *e, int *info);
void dpttrs_(const int *n, const int *nrhs, const double *d, const double *e, double *b,
             const int *ldb, int *info);
void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a, const int *lda,
             double *b, const int *ldb, int *info);

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* the full matrix A (column-major) of the model above */
static void build(int n, int b, double *A) {
  double h = 0.001, a0 = 0.0099, k = 1000, kb = 2000;
  memset(A, 0, (size_t)n * (size_t)n * sizeof *A);
  for (int i = 0; i < n; i++)
    A[i + (size_t)i * n] = 1.0 + 0.5 * h * a0;
  /* storey springs and the stuck devices' braces (a stuck friction device
   * leaves its brace as a spring beside the storey's) between i-1 and i;
   * the ground for i = 0 */
  for (int i = 0; i < n; i++)
    for (int d = 1; d <= b; d++) {
      int j = i - d; /* the spring between j and i; j < 0: ground (only d = 1) */
      double s = 0.25 * h * h * (d == 1 ? k + kb : 0.05 * k / d);
      if (j < 0) {
        if (d == 1)
          A[i + (size_t)i * n] += s;
        continue;
      }
      A[i + (size_t)i * n] += s;
      A[j + (size_t)j * n] += s;
      A[i + (size_t)j * n] -= s;
      A[j + (size_t)i * n] -= s;
    }
}

static double maxrel(const double *x, const double *y, int n) {
  double d = 0, s = 0;
  for (int i = 0; i < n; i++) {
    d = fmax(d, fabs(x[i] - y[i]));
    s = fmax(s, fabs(y[i]));
  }
  return d / (s > 0 ? s : 1);
}

int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 1000, b = argc > 2 ? atoi(argv[2]) : 1;
  int steps = argc > 3 ? atoi(argv[3]) : 20000, info = 0, one = 1;
  if (n < 2 || b < 1 || b >= n || steps < 1)
    return fprintf(stderr, "usage: bench_factor [n >= 2] [1 <= bandwidth < n] [steps]\n"), 2;
  double *A = malloc((size_t)n * n * sizeof *A), *F = malloc((size_t)n * n * sizeof *A);
  double *rhs = malloc((size_t)n * sizeof *rhs), *xd = malloc((size_t)n * sizeof *xd);
  double *x = malloc((size_t)n * sizeof *x);
  build(n, b, A);
  for (int i = 0; i < n; i++)
    rhs[i] = sin(0.37 * i) + 0.1;
  printf("n %d, half-bandwidth %d, %d solves\n", n, b, steps);

  /* dense dpotrf / dpotrs */
  memcpy(F, A, (size_t)n * n * sizeof *A);
  double t0 = now();
  dpotrf_("L", &n, F, &n, &info);
  double tf = now() - t0;
  t0 = now();
  int dsteps = n >= 500 ? steps / 20 : steps;
  for (int s = 0; s < dsteps; s++) {
    memcpy(xd, rhs, (size_t)n * sizeof *x);
    dpotrs_("L", &n, &one, F, &n, xd, &n, &info);
  }
  printf("dense dpotrf/dpotrs:  %9.3f us a solve, factor %.3f ms (info %d)\n",
         1e6 * (now() - t0) / dsteps, 1e3 * tf, info);

  /* banded dpbtrf / dpbtrs: the lower band in ab (ldab = b + 1) */
  int ldab = b + 1;
  double *ab = calloc((size_t)ldab * n, sizeof *ab);
  for (int j = 0; j < n; j++)
    for (int i = j; i <= j + b && i < n; i++)
      ab[(i - j) + (size_t)j * ldab] = A[i + (size_t)j * n];
  t0 = now();
  dpbtrf_("L", &n, &b, ab, &ldab, &info);
  tf = now() - t0;
  t0 = now();
  for (int s = 0; s < steps; s++) {
    memcpy(x, rhs, (size_t)n * sizeof *x);
    dpbtrs_("L", &n, &b, &one, ab, &ldab, x, &n, &info);
  }
  printf("banded dpbtrf/dpbtrs: %9.3f us a solve, factor %.3f ms (info %d), vs dense %.1e\n",
         1e6 * (now() - t0) / steps, 1e3 * tf, info, maxrel(x, xd, n));

  if (b == 1) { /* tridiagonal SPD: dpttrf / dpttrs */
    double *d = malloc((size_t)n * sizeof *d), *e = malloc((size_t)n * sizeof *e);
    for (int i = 0; i < n; i++) {
      d[i] = A[i + (size_t)i * n];
      e[i] = i + 1 < n ? A[i + 1 + (size_t)i * n] : 0;
    }
    t0 = now();
    dpttrf_(&n, d, e, &info);
    tf = now() - t0;
    t0 = now();
    for (int s = 0; s < steps; s++) {
      memcpy(x, rhs, (size_t)n * sizeof *x);
      dpttrs_(&n, &one, d, e, x, &n, &info);
    }
    printf("tridiagonal dpttrs:   %9.3f us a solve, factor %.3f ms (info %d), vs dense %.1e\n",
           1e6 * (now() - t0) / steps, 1e3 * tf, info, maxrel(x, xd, n));
    free(d);
    free(e);
  }

  /* CHOLMOD: the lower triangle as a sparse symmetric matrix */
  cholmod_common c;
  cholmod_start(&c);
  size_t nnz = 0;
  for (int j = 0; j < n; j++)
    for (int i = j; i <= j + b && i < n; i++)
      nnz += A[i + (size_t)j * n] != 0;
  cholmod_sparse *S = cholmod_allocate_sparse(n, n, nnz, 1, 1, -1, CHOLMOD_REAL, &c);
  int *Sp = S->p, *Si = S->i;
  double *Sx = S->x;
  size_t q = 0;
  for (int j = 0; j < n; j++) {
    Sp[j] = (int)q;
    for (int i = j; i <= j + b && i < n; i++)
      if (A[i + (size_t)j * n] != 0) {
        Si[q] = i;
        Sx[q++] = A[i + (size_t)j * n];
      }
  }
  Sp[n] = (int)q;
  t0 = now();
  cholmod_factor *L = cholmod_analyze(S, &c);
  cholmod_factorize(S, L, &c);
  tf = now() - t0;
  cholmod_dense *B = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &c);
  cholmod_dense *X = NULL, *Y = NULL, *E = NULL;
  t0 = now();
  for (int s = 0; s < steps; s++) {
    memcpy(B->x, rhs, (size_t)n * sizeof *x);
    cholmod_solve2(CHOLMOD_A, L, B, NULL, &X, NULL, &Y, &E, &c);
  }
  double ts = now() - t0;
  printf(
      "CHOLMOD solve2:       %9.3f us a solve, analyse+factor %.3f ms (%s, status %d), vs "
      "dense %.1e\n",
      1e6 * ts / steps, 1e3 * tf, L->is_super ? "supernodal" : "simplicial", c.status,
      maxrel(X->x, xd, n));

  /* a device in storey m slips: its brace leaves the step matrix, a rank-1
   * downdate (h^2/4) kb l l^T with l = e_m - e_(m-1); then sticks again */
  int m = n / 2;
  double w = sqrt(0.25 * 0.001 * 0.001 * 2000);
  cholmod_sparse *C1 = cholmod_allocate_sparse(n, 1, 2, 1, 1, 0, CHOLMOD_REAL, &c);
  int *Cp = C1->p, *Ci = C1->i;
  double *Cx = C1->x;
  Cp[0] = 0;
  Cp[1] = 2;
  /* permuted by the factor's ordering, as cholmod_updown wants */
  int *perm = L->Perm;
  int pm = -1, pm1 = -1;
  for (int k = 0; k < n; k++) {
    if (perm[k] == m)
      pm = k;
    if (perm[k] == m - 1)
      pm1 = k;
  }
  Ci[0] = pm < pm1 ? pm : pm1;
  Ci[1] = pm < pm1 ? pm1 : pm;
  Cx[0] = pm < pm1 ? w : -w;
  Cx[1] = pm < pm1 ? -w : w;
  int ups = 2000;
  t0 = now();
  for (int s = 0; s < ups; s++)
    cholmod_updown(s % 2 == 0 ? 0 : 1, C1, L, &c); /* downdate, then update back */
  double tu = now() - t0;
  cholmod_solve2(CHOLMOD_A, L, B, NULL, &X, NULL, &Y, &E, &c);
  double back = maxrel(X->x, xd, n);
  cholmod_factor *L2 = cholmod_analyze(S, &c);
  t0 = now();
  for (int s = 0; s < 200; s++)
    cholmod_factorize(S, L2, &c);
  double tr = (now() - t0) / 200;
  printf("CHOLMOD rank-1 updown: %8.3f us each (refactor %.3f us), after %d: vs dense %.1e\n",
         1e6 * tu / ups, 1e6 * tr, ups, back);
  /* the banded refactor for comparison */
  t0 = now();
  for (int s = 0; s < 200; s++) {
    for (int j = 0; j < n; j++)
      for (int i = j; i <= j + b && i < n; i++)
        ab[(i - j) + (size_t)j * ldab] = A[i + (size_t)j * n];
    dpbtrf_("L", &n, &b, ab, &ldab, &info);
  }
  printf("banded refactor:      %9.3f us (copy + dpbtrf)\n", 1e6 * (now() - t0) / 200);

  cholmod_free_dense(&X, &c);
  cholmod_free_dense(&Y, &c);
  cholmod_free_dense(&E, &c);
  cholmod_free_dense(&B, &c);
  cholmod_free_sparse(&C1, &c);
  cholmod_free_sparse(&S, &c);
  cholmod_free_factor(&L, &c);
  cholmod_free_factor(&L2, &c);
  cholmod_finish(&c);
  free(ab);
  free(A);
  free(F);
  free(rhs);
  free(xd);
  free(x);
  return 0;
}
