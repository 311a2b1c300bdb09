/* test_banded.c - the banded direct solver (la.c mhf__zband_*, the banded
 * path of mhf_linear_solve) and auto's choice by cost:
 *  - mhf__zband on random complex symmetric band matrices, half-bandwidths
 *    0 to 5 and orders 9 to 200: residuals 1e-15 of |A| |x| n, zgbcon's and
 *    zgtcon's estimates within [exact, 10 exact] of the condition from an
 *    inverse made independently (zgesv), a singular band refused; the
 *    one-pass tridiagonal solve the same, with a zero diagonal too (every
 *    row interchanged);
 *  - mhf__bandwidth against the pattern it was built with;
 *  - shear chains whose dampers span one or two storeys (braces, Rayleigh
 *    damping with a stiffness part: b = 1 and 2): the banded solves and the
 *    FFT time response with the direct solver against the dense symmetric
 *    path forced (mhf__linear_banded = 0), 1e-10 of each output's peak on
 *    every output (a different factorisation of the same matrices: both
 *    are backward stable, they agree to rounding times the condition);
 *  - the lower bound of the reciprocal condition that lets a solve skip
 *    the estimate never above the exact value (dense inverse), and zero
 *    when there is no inherent damping, so that an undamped resonance is
 *    still refused;
 *  - auto: a 300-storey chain with every output goes direct with no modal
 *    plan tried (no basis measured), with one output modal; the frame
 *    keeps the modal solver. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"
#include "frame6.h"
#include "harness.h"
#include "linear/linear_impl.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/response.h"

/* Residuals of a band solve: rounding of a backward stable LU of order n
 * with growth bounded by the band */
#define RESID_TOL 1e-15
/* banded vs dense factorisation of the same E10: rounding times the
 * condition (about 1e4 near the resonances of these chains) */
#define PATHS_TOL 1e-10

static unsigned long long rs = 2024;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0 - 0.5;
}

/* exact rcond (1-norm) of A (n x n) from its inverse by zgesv */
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

/* the band matrix A (full storage, symmetric) factored and solved by
 * mhf__zband: the worst relative residual of two right-hand sides */
static int band_case(const double complex *A, size_t n, size_t b, int fused, double *resid,
                     double *rcond) {
  mhf__zband zb;
  if (mhf__zband_init(&zb, n, b))
    return -1;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j > b ? j - b : 0; i <= j; i++)
      *mhf__zband_upper(&zb, i, j) = A[i + j * n];
  double complex *B = malloc(2 * n * sizeof *B), *X = malloc(2 * n * sizeof *X);
  for (size_t i = 0; i < 2 * n; i++)
    B[i] = X[i] = rnd() + I * rnd();
  int info = fused ? mhf__zband_tri_solve(&zb, X, 2) : mhf__zband_factor(&zb, rcond);
  if (info) {
    mhf__zband_free(&zb);
    free(B);
    free(X);
    return info;
  }
  if (!fused)
    mhf__zband_solve(&zb, X, 2);
  double an = 0;
  for (size_t k = 0; k < n * n; k++)
    an = fmax(an, cabs(A[k]));
  *resid = 0;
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
  mhf__zband_free(&zb);
  return 0;
}

static void test_zband(void) {
  const size_t ns[] = {9, 12, 20, 60, 200};
  for (size_t a = 0; a < sizeof ns / sizeof *ns; a++)
    for (size_t b = 0; b <= 5; b++) {
      size_t n = ns[a];
      double complex *A = calloc(n * n, sizeof *A);
      double *Ar = calloc(n * n, sizeof *Ar);
      for (size_t j = 0; j < n; j++)
        for (size_t i = j > b ? j - b : 0; i <= j; i++) {
          double complex v = rnd() + I * rnd() + (i == j ? 1.0 : 0.0);
          A[i + j * n] = A[j + i * n] = v;
          Ar[i + j * n] = Ar[j + i * n] = creal(v) != 0 ? creal(v) : 1.0;
        }
      char w[160];
      snprintf(w, sizeof w, "mhf__bandwidth of a band of %zu, n = %zu", b, n);
      check_true(w, mhf__bandwidth(Ar, n) == b);
      double resid = 0, rc = 0, rex = rcond_exact(A, n);
      int info = band_case(A, n, b, 0, &resid, &rc);
      snprintf(w, sizeof w, "band %zu, n = %zu: factored", b, n);
      if (check_true(w, info == 0)) {
        snprintf(w, sizeof w, "band %zu, n = %zu: residual / (|A| |x| n)", b, n);
        check_le(w, resid, RESID_TOL);
        snprintf(w, sizeof w, "band %zu, n = %zu: rcond estimate within [exact, 10 exact]", b, n);
        check_true(w, rc >= rex * (1 - 1e-8) && rc <= 10 * rex);
      }
      if (b <= 1) /* the one-pass LU, with a zero diagonal too (every row interchanged) */
        for (int zd = 0; zd < 2; zd++) {
          double complex *Az = malloc(n * n * sizeof *Az);
          memcpy(Az, A, n * n * sizeof *Az);
          for (size_t i = 0; zd && i < n; i++)
            Az[i + i * n] = 0;
          info = band_case(Az, n, b, 1, &resid, NULL);
          int sing = zd && (b == 0 || n % 2); /* det = 0: odd n, or diagonal */
          snprintf(w, sizeof w, "band %zu, n = %zu%s, one pass: %s", b, n,
                   zd ? ", zero diagonal" : "", sing ? "singular, refused" : "solved");
          if (sing)
            check_true(w, info > 0 || resid > 1e-3);
          else if (check_true(w, info == 0)) {
            snprintf(w, sizeof w, "band %zu, n = %zu%s, one pass: residual / (|A| |x| n)", b, n,
                     zd ? ", zero diagonal" : "");
            check_le(w, resid, RESID_TOL);
          }
          free(Az);
        }
      /* a zero row and column: singular */
      for (size_t i = 0; i < n; i++)
        A[i + (n / 2) * n] = A[n / 2 + i * n] = 0;
      rc = 1;
      info = band_case(A, n, b, 0, &resid, &rc);
      snprintf(w, sizeof w, "band %zu, n = %zu, a zero row and column: refused", b, n);
      check_true(w, info > 0 || rc < 1e-13);
      if (b <= 1) {
        info = band_case(A, n, b, 1, &resid, NULL);
        snprintf(w, sizeof w, "band %zu, n = %zu, a zero row and column: one pass refuses", b, n);
        check_true(w, info > 0);
      }
      free(A);
      free(Ar);
    }
}

/* A shear chain of n storeys (masses near 1, storey stiffness near 1000),
 * Rayleigh damping C = a0 M + a1 K (a1 = 0: none when a0 = 0 too), an MHF
 * damper on a brace in every storey spanning `span` storeys (its row
 * y_k - y_(k - span)): K_eq and S have half-bandwidth span. */
static mhf_model *chain(size_t n, size_t span, double a0, double a1) {
  mhf_model *m = mhf_model_create(n, n, NULL);
  double *ks = malloc(n * sizeof *ks); /* storey i joins floors i - 1 and i */
  for (size_t i = 0; i < n; i++)
    ks[i] = 1000.0 * (1.0 + 0.2 * rnd());
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 1.0 + 0.2 * rnd();
    m->K[i + i * n] = ks[i] + (i + 1 < n ? ks[i + 1] : 0.0);
    if (i + 1 < n)
      m->K[i + (i + 1) * n] = m->K[i + 1 + i * n] = -ks[i + 1];
  }
  free(ks);
  for (size_t k = 0; k < n * n; k++)
    m->C[k] = a0 * m->M[k] + a1 * m->K[k];
  for (size_t k = 0; k < n; k++) {
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "s%zu", k + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = 100.0 * (1.0 + 0.5 * rnd());
    d->brace_stiffness = 2000.0;
    d->L[k] = 1.0;
    if (k >= span)
      d->L[k - span] = -1.0;
  }
  return m;
}

static double *motion(size_t npts, double dt) {
  double *a = malloc(npts * sizeof(double));
  for (size_t k = 0; k < npts; k++) {
    double t = (double)k * dt;
    a[k] = 300.0 * sin(2 * M_PI * 1.3 * t) * exp(-0.5 * t) + 80.0 * rnd();
  }
  return a;
}

/* max over the columns of |a - b| / the column's peak of a */
static double hist_rel(const double *a, const double *b, size_t nt, size_t m) {
  double worst = 0;
  for (size_t c = 0; c < m; c++) {
    double pk = 0, d = 0;
    for (size_t t = 0; t < nt; t++) {
      pk = fmax(pk, fabs(a[t * m + c]));
      d = fmax(d, fabs(a[t * m + c] - b[t * m + c]));
    }
    worst = fmax(worst, pk > 0 ? d / pk : d);
  }
  return worst;
}

static void test_paths(size_t n, size_t span, double a0, double a1) {
  mhf_model *m = chain(n, span, a0, a1);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  char w[200];
  snprintf(w, sizeof w, "chain n = %zu, span %zu: bandwidth %zu", n, span, L ? L->bandwidth : 0);
  if (!check_true(w, L && L->bandwidth == span)) {
    mhf_linear_destroy(L);
    mhf_model_destroy(m);
    return;
  }
  snprintf(w, sizeof w, "chain n = %zu, span %zu: the banded path is chosen", n, span);
  check_true(w, mhf__linear_is_banded(L));
  /* solves at frequencies across the modes, banded against dense */
  double complex *Yb = malloc(n * sizeof *Yb), *Yd = malloc(n * sizeof *Yd);
  double worst = 0, wmax = L->modes->omega[n - 1];
  int ok = 1;
  for (int k = 1; k <= 300; k++) {
    double W = wmax * 1.3 * k / 300.0 * (k % 2 ? 1 : -1);
    mhf__linear_banded = -1;
    ok &= mhf_linear_ground(L, NULL, W, Yb, NULL) == MHF_OK;
    mhf__linear_banded = 0;
    ok &= mhf_linear_ground(L, NULL, W, Yd, NULL) == MHF_OK;
    double dmax = 0, ymax = 0;
    for (size_t i = 0; i < n; i++) {
      dmax = fmax(dmax, cabs(Yb[i] - Yd[i]));
      ymax = fmax(ymax, cabs(Yd[i]));
    }
    worst = fmax(worst, dmax / ymax);
  }
  mhf__linear_banded = -1;
  snprintf(w, sizeof w, "chain n = %zu, span %zu: 300 solves", n, span);
  check_true(w, ok);
  snprintf(w, sizeof w, "chain n = %zu, span %zu: banded vs dense solves, relative", n, span);
  check_le(w, worst, PATHS_TOL);
  /* the time response with the direct solver, every output */
  size_t npts = 800;
  double dt = 0.01;
  mhf_record *rec = mhf_record_create(npts, dt, NULL);
  double *a = motion(npts, dt);
  memcpy(rec->a, a, npts * sizeof(double));
  mhf_response_options o = {0, -1, 0, MHF_SOLVER_DIRECT, NULL, 0, NULL, 0};
  mhf_history *hb = NULL, *hd = NULL;
  int rb = mhf_linear_response(L, rec, NULL, NULL, &o, &hb, NULL, NULL);
  mhf__linear_banded = 0;
  int rd = mhf_linear_response(L, rec, NULL, NULL, &o, &hd, NULL, NULL);
  mhf__linear_banded = -1;
  snprintf(w, sizeof w, "chain n = %zu, span %zu: both responses", n, span);
  if (check_true(w, rb == MHF_OK && rd == MHF_OK)) {
    double e = fmax(hist_rel(hd->y, hb->y, hd->nt, n), hist_rel(hd->a, hb->a, hd->nt, n));
    e = fmax(e, fmax(hist_rel(hd->d, hb->d, hd->nt, n), hist_rel(hd->f, hb->f, hd->nt, n)));
    snprintf(w, sizeof w, "chain n = %zu, span %zu: y, a, d, f banded vs dense, of each peak", n,
             span);
    check_le(w, e, PATHS_TOL);
  }
  mhf_history_destroy(hb);
  mhf_history_destroy(hd);
  mhf_record_destroy(rec);
  free(a);
  free(Yb);
  free(Yd);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

/* the condition bound against the exact rcond of the assembled A(W) */
static void test_rcond_bound(void) {
  for (int rep = 0; rep < 3; rep++) {
    size_t n = 12 + 14 * (size_t)rep;
    mhf_model *m = chain(n, 1 + (size_t)rep % 2, 0.3, 2e-4);
    mhf_linear *L = mhf_linear_create(m, NULL, NULL);
    double complex *A = malloc(n * n * sizeof *A);
    double worst = 0; /* largest bound / exact: at most 1 */
    int some = 0;
    for (int k = 0; k <= 200; k++) {
      double W = L->modes->omega[n - 1] * 1.5 * k / 200.0;
      double sg = W > 0 ? 1.0 : 0.0;
      for (size_t q = 0; q < n * n; q++)
        A[q] = L->K[q] - W * W * m->M[q] + I * (W * L->C[q] + sg * L->S[q]);
      double bnd = mhf__linear_rcond_bound(L, W), ex = rcond_exact(A, n);
      worst = fmax(worst, bnd / ex);
      some |= bnd >= 2e-13;
    }
    char w[160];
    snprintf(w, sizeof w, "damped chain n = %zu: the rcond bound never above the exact rcond", n);
    check_le(w, worst, 1.0);
    snprintf(w, sizeof w, "damped chain n = %zu: the bound skips the estimate somewhere", n);
    check_true(w, some);
    mhf_linear_destroy(L);
    mhf_model_destroy(m);
    free(A);
  }
  /* no inherent damping, dampers off: no bound, and the resonance refused */
  size_t n = 20;
  mhf_model *m = chain(n, 1, 0.0, 0.0);
  for (size_t k = 0; k < n; k++)
    m->dampers[k].law = MHF_LAW_OFF;
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  double w1 = L->modes->omega[0];
  check_abs("undamped chain: no rcond bound", mhf__linear_rcond_bound(L, 1.1 * w1), 0.0, 0.0);
  double complex *Y = malloc(n * sizeof *Y);
  mhf_error e;
  int rc = mhf_linear_ground(L, NULL, w1, Y, &e);
  check_true("undamped chain at its first natural frequency: MHF_ESINGULAR (banded path)",
             mhf__linear_is_banded(L) && rc == MHF_ESINGULAR);
  free(Y);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

/* auto: by the estimate, before any plan */
static void test_auto(void) {
  size_t n = 300, npts = 1000;
  double dt = 0.02;
  mhf_model *m = chain(n, 1, 0.05, 0.0);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  mhf_record *rec = mhf_record_create(npts, dt, NULL);
  double *a = motion(npts, dt);
  memcpy(rec->a, a, npts * sizeof(double));
  mhf_response_options o = {30.0, 20.0, 0, MHF_SOLVER_AUTO, NULL, 0, NULL, 0};
  mhf_response_plan *P = mhf_response_plan_create(L, npts, dt, &o, NULL);
  mhf_response_info info;
  mhf_history *h = NULL;
  int rc = P ? mhf_response_execute(P, rec, NULL, NULL, &h, &info, NULL) : -1;
  check_true("chain n = 300, every output: auto goes direct, no modal plan tried",
             rc == MHF_OK && info.solver.used == MHF_SOLVER_DIRECT && !info.solver.fell_back &&
                 info.solver.basis_defect == 0 && info.solver.condition == 0);
  mhf_history_destroy(h);
  mhf_response_plan_destroy(P);
  size_t top = n - 1;
  o.dofs = &top;
  o.ndofs = 1;
  o.dampers = &top;
  o.ndampers = 0;
  P = mhf_response_plan_create(L, npts, dt, &o, NULL);
  rc = P ? mhf_response_execute(P, rec, NULL, NULL, &h, &info, NULL) : -1;
  check_true("chain n = 300, the top displacement only: auto goes modal",
             rc == MHF_OK && info.solver.used == MHF_SOLVER_MODAL);
  mhf_history_destroy(h);
  mhf_response_plan_destroy(P);
  mhf_record_destroy(rec);
  free(a);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
  /* the frame (dense, 6 DOFs) keeps the modal solver */
  m = test_frame6(490.5, 0.0);
  L = mhf_linear_create(m, NULL, NULL);
  rec = mhf_record_create(2000, 0.02, NULL);
  a = motion(2000, 0.02);
  memcpy(rec->a, a, 2000 * sizeof(double));
  mhf_response_options of = {0, -1, 0, MHF_SOLVER_AUTO, NULL, 0, NULL, 0};
  rc = mhf_linear_response(L, rec, NULL, NULL, &of, &h, &info, NULL);
  check_true("the frame: auto goes modal", rc == MHF_OK && info.solver.used == MHF_SOLVER_MODAL);
  mhf_history_destroy(h);
  mhf_record_destroy(rec);
  free(a);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

int main(void) {
  test_zband();
  test_paths(40, 1, 0.05, 0.0);
  test_paths(40, 2, 0.05, 1e-3);
  test_paths(90, 3, 0.0, 2e-3);
  test_rcond_bound();
  test_auto();
  return mhf_test_summary();
}
