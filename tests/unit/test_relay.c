/* test_relay.c - the relay (friction) solver of a step (src/stepper/relay.h)
 * against an independent reference: for m = 1 .. 5 unknowns, every one of
 * the 3^m stuck/sliding patterns (free, at -b, at +b) is tried: the free
 * unknowns solved from r = u - H x = 0 (Gaussian elimination written here)
 * with the others at their bounds, and the pattern kept when it satisfies
 * every condition of the relay problem,
 *     |x_i| <= b_i;  r_i = 0 if |x_i| < b_i;  r_i >= 0 at +b_i;  r_i <= 0 at -b_i.
 * For a positive definite H exactly one pattern does (the QP is strictly
 * convex); the solver must find its x and classification. A singular H
 * (dependent damper rows) has many x but one H x: the solver's must
 * satisfy the conditions and give that H x. Also: the cache gives the same
 * bits, the closed form of one unknown agrees, and lowered limits report
 * non-convergence. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "stepper/relay.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;
static double urand(void) { /* [0, 1) */
  rng ^= rng << 13, rng ^= rng >> 7, rng ^= rng << 17;
  return (double)(rng >> 11) / 9007199254740992.0;
}

/* solve A z = c (k x k, row-major copy) by elimination with partial
 * pivoting; 0, or 1 when singular */
static int gauss(size_t k, double *A, double *c) {
  for (size_t j = 0; j < k; j++) {
    size_t p = j;
    for (size_t i = j + 1; i < k; i++)
      if (fabs(A[i * k + j]) > fabs(A[p * k + j]))
        p = i;
    if (fabs(A[p * k + j]) < 1e-300)
      return 1;
    for (size_t c2 = 0; c2 < k; c2++) {
      double t = A[j * k + c2];
      A[j * k + c2] = A[p * k + c2];
      A[p * k + c2] = t;
    }
    double t = c[j];
    c[j] = c[p];
    c[p] = t;
    for (size_t i = j + 1; i < k; i++) {
      double f = A[i * k + j] / A[j * k + j];
      for (size_t c2 = j; c2 < k; c2++)
        A[i * k + c2] -= f * A[j * k + c2];
      c[i] -= f * c[j];
    }
  }
  for (size_t j = k; j-- > 0;) {
    double s = c[j];
    for (size_t c2 = j + 1; c2 < k; c2++)
      s -= A[j * k + c2] * c[c2];
    c[j] = s / A[j * k + j];
  }
  return 0;
}

/* the conditions of the relay problem for x (tolerance tol relative to
 * the scale |u| + H_ii b_i) */
static int satisfies(size_t m, const double *H, const double *u, const double *b, const double *x,
                     double tol) {
  for (size_t i = 0; i < m; i++) {
    double r = u[i], sc = fabs(u[i]) + H[i + i * m] * b[i];
    for (size_t j = 0; j < m; j++)
      r -= H[i + j * m] * x[j];
    if (fabs(x[i]) > b[i] * (1 + tol))
      return 0;
    if (fabs(x[i]) < b[i] * (1 - tol) && fabs(r) > tol * sc)
      return 0;
    if (x[i] >= b[i] * (1 - tol) && r < -tol * sc)
      return 0;
    if (x[i] <= -b[i] * (1 - tol) && r > tol * sc)
      return 0;
  }
  return 1;
}

/* every pattern; the solutions that satisfy the conditions: how many, and
 * the first in xs, its pattern in ps */
static size_t enumerate(size_t m, const double *H, const double *u, const double *b, double *xs,
                        signed char *ps) {
  size_t npat = 1, found = 0;
  for (size_t i = 0; i < m; i++)
    npat *= 3;
  for (size_t code = 0; code < npat; code++) {
    signed char pat[8];
    size_t c = code, fr[8], nf = 0;
    double x[8];
    for (size_t i = 0; i < m; i++, c /= 3) {
      pat[i] = (signed char)((int)(c % 3) - 1);
      x[i] = pat[i] * b[i];
      if (pat[i] == 0)
        fr[nf++] = i;
    }
    double A[64], rhs[8];
    for (size_t a = 0; a < nf; a++) {
      rhs[a] = u[fr[a]];
      for (size_t j = 0; j < m; j++)
        if (pat[j] != 0)
          rhs[a] -= H[fr[a] + j * m] * x[j];
      for (size_t q = 0; q < nf; q++)
        A[a * nf + q] = H[fr[a] + fr[q] * m];
    }
    if (nf && gauss(nf, A, rhs))
      continue;
    for (size_t a = 0; a < nf; a++)
      x[fr[a]] = rhs[a];
    if (!satisfies(m, H, u, b, x, 1e-9))
      continue;
    if (!found) {
      memcpy(xs, x, m * sizeof(double));
      memcpy(ps, pat, (size_t)m);
    }
    found++;
  }
  return found;
}

/* H = A A^T + eps I with A m x k (k < m and eps = 0: singular) */
static void make_H(size_t m, size_t k, double eps, double *H) {
  double A[64];
  for (size_t i = 0; i < m * k; i++)
    A[i] = 2 * urand() - 1;
  for (size_t i = 0; i < m; i++)
    for (size_t j = 0; j < m; j++) {
      double s = i == j ? eps : 0.0;
      for (size_t q = 0; q < k; q++)
        s += A[i * k + q] * A[j * k + q];
      H[i + j * m] = s;
    }
}

static void test_definite(void) {
  size_t cases = 0, unique = 0, agree = 0, cls = 0, cached = 0;
  for (size_t m = 1; m <= 5; m++)
    for (int trial = 0; trial < 200; trial++) {
      double H[64], u[8], b[8], x[8], r[8], work[80], xs[8], xc[8];
      signed char st[8], ps[8], sc[8];
      size_t iw[8], worst, key[8];
      make_H(m, m, 0.05, H);
      for (size_t i = 0; i < m; i++) {
        u[i] = 4 * (2 * urand() - 1);
        b[i] = 0.1 + 2 * urand();
        st[i] = (signed char)((int)(urand() * 3) - 1); /* any starting guess */
        key[i] = i;
      }
      size_t nsol = enumerate(m, H, u, b, xs, ps);
      cases++;
      unique += nsol == 1;
      mhf__relay_cache cache = {0, key + 0, NULL};
      double Lc[64];
      size_t kc[8];
      cache.L = Lc, cache.key = kc;
      memcpy(sc, st, m);
      int rc = mhf__relay_solve(m, H, u, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
      double err = 0, scale = 0;
      for (size_t i = 0; i < m; i++) {
        err = fmax(err, fabs(x[i] - xs[i]));
        scale = fmax(scale, b[i]);
      }
      agree += rc == 0 && err <= 1e-10 * scale;
      cls += rc == 0 && memcmp(st, ps, m) == 0;
      /* again through the cache (kept when every unknown was free) */
      int rc2 = mhf__relay_solve(m, H, u, b, xc, r, sc, work, iw, &worst, 0, 0, &cache, key);
      cached += rc2 == 0 && memcmp(xc, x, m * sizeof(double)) == 0;
    }
  check_true("positive definite H: exactly one pattern satisfies the conditions (every case)",
             unique == cases);
  char what[160];
  snprintf(what, sizeof what, "the solver's x is the enumerated one to 1e-10 (%zu of %zu)", agree,
           cases);
  check_true(what, agree == cases);
  snprintf(what, sizeof what, "the solver's stuck/sliding classification (%zu of %zu)", cls, cases);
  check_true(what, cls == cases);
  snprintf(what, sizeof what, "a second solve with the cache: the same bits (%zu of %zu)", cached,
           cases);
  check_true(what, cached == cases);
}

static void test_singular(void) {
  size_t cases = 0, ok = 0;
  for (size_t m = 2; m <= 5; m++)
    for (int trial = 0; trial < 100; trial++) {
      double H[64], u[8], b[8], x[8], r[8], work[80];
      signed char st[8];
      size_t iw[8], worst;
      make_H(m, m - 1, 0.0, H); /* rank m - 1: dependent rows */
      for (size_t i = 0; i < m; i++) {
        u[i] = 4 * (2 * urand() - 1);
        b[i] = 0.1 + 2 * urand();
        st[i] = 0;
      }
      int rc = mhf__relay_solve(m, H, u, b, x, r, st, work, iw, &worst, 0, 0, NULL, NULL);
      cases++;
      ok += rc == 0 && satisfies(m, H, u, b, x, 1e-8);
    }
  char what[160];
  snprintf(what, sizeof what,
           "singular H (dependent rows): the solver's x satisfies every condition (%zu of %zu)", ok,
           cases);
  check_true(what, ok == cases);
}

static void test_one_and_limits(void) {
  signed char st;
  check_rel("one unknown, free: x = u / H", mhf__relay_one(1.0, 4.0, 1.0, &st), 0.25, 0.0);
  check_true("one unknown, free: stuck", st == 0);
  check_rel("one unknown, above its bound: x = b", mhf__relay_one(10.0, 4.0, 1.0, &st), 1.0, 0.0);
  check_true("one unknown, above its bound: sliding up", st == 1);
  check_rel("one unknown, below: x = -b", mhf__relay_one(-10.0, 4.0, 1.0, &st), -1.0, 0.0);
  check_true("one unknown, below: sliding down", st == -1);
  /* a demand equal to the capacity to rounding stays stuck */
  mhf__relay_one(4.0 * (1 + 0.5 * MHF__RELAY_BOUND_TOL), 4.0, 1.0, &st);
  check_true("a demand at the capacity to rounding: stuck", st == 0);
  /* a singular H and no sweeps: not converged, reported */
  double H[4] = {1, 1, 1, 1}, u[2] = {3, -3}, b[2] = {1, 1}, x[2], r[2], work[6];
  signed char s2[2] = {0, 0};
  size_t iw[2], worst = 99;
  int rc = mhf__relay_solve(2, H, u, b, x, r, s2, work, iw, &worst, 1, 1, NULL, NULL);
  check_true("lowered limits: not converged (1), the worst unknown named", rc == 1 && worst < 2);
}

int main(void) {
  test_definite();
  test_singular();
  test_one_and_limits();
  return mhf_test_summary();
}
