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
 * satisfy the conditions and give that H x. Also: the closed form of one
 * unknown agrees, and lowered limits report non-convergence.
 *
 * The kept factor (mhf__relay_cache), updated as the free set changes:
 * sequences of solves with a cache, each against a cold solve (no cache,
 * from another starting guess) and against the free block solved by
 * elimination written here; the updated factor against a Cholesky factor
 * written here of the same rows after each of 10^4 solves; and dependent
 * rows that enter through an update still go to Gauss-Seidel. */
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
      double Lc[64];
      size_t kc[8], pc[8];
      mhf__relay_cache cache = {0, kc, 0, pc, Lc, 0};
      memcpy(sc, st, m);
      int rc = mhf__relay_solve(m, H, u, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
      double err = 0, scale = 0;
      for (size_t i = 0; i < m; i++) {
        err = fmax(err, fabs(x[i] - xs[i]));
        scale = fmax(scale, b[i]);
      }
      agree += rc == 0 && err <= 1e-10 * scale;
      cls += rc == 0 && memcmp(st, ps, m) == 0;
      /* again from the same guess through the cache, which holds the final
       * free block's factor: updated to the guess's free set */
      int rc2 = mhf__relay_solve(m, H, u, b, xc, r, sc, work, iw, &worst, 0, 0, &cache, key);
      double e2 = 0;
      for (size_t i = 0; i < m; i++)
        e2 = fmax(e2, fabs(xc[i] - x[i]));
      cached += rc2 == 0 && memcmp(sc, st, m) == 0 && e2 <= 1e-12 * scale;
    }
  check_true("positive definite H: exactly one pattern satisfies the conditions (every case)",
             unique == cases);
  char what[160];
  snprintf(what, sizeof what, "the solver's x is the enumerated one to 1e-10 (%zu of %zu)", agree,
           cases);
  check_true(what, agree == cases);
  snprintf(what, sizeof what, "the solver's stuck/sliding classification (%zu of %zu)", cls, cases);
  check_true(what, cls == cases);
  snprintf(what, sizeof what,
           "a second solve with the cache: the same classification, x to 1e-12 (%zu of %zu)",
           cached, cases);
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

/* ------------------------------------------------------------------ */
/* the kept factor and its updates                                      */

#define NMAX 48

/* a master matrix of units G = A A^T / M + 0.05 I (M x M): a relay matrix
 * is its block of the units in a key, as the stepper's */
static void make_master(size_t M, double *G) {
  static double A[NMAX * NMAX];
  for (size_t i = 0; i < M * M; i++)
    A[i] = 2 * urand() - 1;
  for (size_t i = 0; i < M; i++)
    for (size_t j = 0; j < M; j++) {
      double s = i == j ? 0.05 : 0.0;
      for (size_t q = 0; q < M; q++)
        s += A[i * M + q] * A[j * M + q] / (double)M;
      G[i + j * M] = s;
    }
}

static void block_of(size_t M, const double *G, size_t m, const size_t *key, double *H) {
  for (size_t a = 0; a < m; a++)
    for (size_t c = 0; c < m; c++)
      H[a + c * m] = G[key[a] + key[c] * M];
}

/* x of the classification st: the free block solved by elimination (0 =
 * solved, and the conditions of the relay problem hold to tol) */
static int by_elimination(size_t m, const double *H, const double *u, const double *b,
                          const signed char *st, double *x, double tol) {
  static double A[NMAX * NMAX];
  double rhs[NMAX];
  size_t fr[NMAX], nf = 0;
  for (size_t i = 0; i < m; i++) {
    x[i] = st[i] * b[i];
    if (st[i] == 0)
      fr[nf++] = i;
  }
  for (size_t a = 0; a < nf; a++) {
    rhs[a] = u[fr[a]];
    for (size_t j = 0; j < m; j++)
      if (st[j] != 0)
        rhs[a] -= H[fr[a] + j * m] * x[j];
    for (size_t q = 0; q < nf; q++)
      A[a * nf + q] = H[fr[a] + fr[q] * m];
  }
  if (nf && gauss(nf, A, rhs))
    return 1;
  for (size_t a = 0; a < nf; a++)
    x[fr[a]] = rhs[a];
  return !satisfies(m, H, u, b, x, tol);
}

/* the largest |a - b| over the largest |b| */
static double rel_diff(size_t m, const double *a, const double *b) {
  double e = 0, sc = 0;
  for (size_t i = 0; i < m; i++) {
    e = fmax(e, fabs(a[i] - b[i]));
    sc = fmax(sc, fabs(b[i]));
  }
  return sc > 0 ? e / sc : e;
}

/* the free units of the kept factor, as flags over the M units */
static void factor_units(const mhf__relay_cache *c, size_t M, unsigned char *in) {
  memset(in, 0, M);
  for (size_t a = 0; a < c->k; a++)
    in[c->key[c->pos[a]]] = 1;
}

/* Solves with a cache through a sequence of demands and keys: each
 * against a cold solve (no cache, every unknown free at the start) and
 * against elimination. Keys: every unit (calls 0-299), sorted subsets
 * (300-599), shuffled subsets (600-899), a new subset every 15 calls and
 * at the next two, every unit sliding with the second from a guess that
 * is its solution (no factor formed: the rows of the units it dropped are
 * still in the factor at the third key). */
static void test_updates(void) {
  enum { M = 40, T = 900 };
  static double G[M * M], H[M * M];
  double uu[M], bu[M], u[M], b[M], x[M], xc[M], xe[M], r[M], work[M * M + M], Lc[M * M];
  signed char stu[M], st[M], sc[M];
  size_t key[M], kc[M], pc[M], iw[M], worst, m = M;
  unsigned char before[M], after[M];
  mhf__relay_cache cache = {0, kc, 0, pc, Lc, 0};
  make_master(M, G);
  for (size_t i = 0; i < M; i++) {
    uu[i] = 0.25 * (2 * urand() - 1);
    bu[i] = 0.2 + 0.3 * urand();
    stu[i] = 0;
    key[i] = i;
  }
  size_t agree = 0, cls = 0, elim = 0, updated = 0, adds = 0, dels = 0, both = 0, nsolve = 0;
  size_t kfree = 0;
  double worst_cold = 0, worst_elim = 0;
  for (size_t t = 0; t < T; t++) {
    if (t >= 300 && t % 15 <= 2) { /* a new subset of the units (three in a row) */
      m = 0;
      for (size_t i = 0; i < M; i++)
        if (urand() < 0.8)
          key[m++] = i;
      if (t >= 600) /* shuffled: no bisection */
        for (size_t i = m; i-- > 1;) {
          size_t j = (size_t)(urand() * (double)(i + 1)), tmp = key[i];
          key[i] = key[j];
          key[j] = tmp;
        }
    }
    for (size_t i = 0; i < M; i++) { /* a random walk of the demands */
      uu[i] += 0.03 * (2 * urand() - 1);
      uu[i] = fmax(-0.25, fmin(0.25, uu[i]));
    }
    block_of(M, G, m, key, H);
    for (size_t a = 0; a < m; a++) { /* every unit slides with the second */
      u[a] = uu[key[a]] * (t >= 300 && t % 15 == 1 ? 1e4 : 1.0);
      b[a] = bu[key[a]];
      st[a] = stu[key[a]];
      if (t >= 300 && t % 15 == 1) /* the guess is the solution: no free block */
        st[a] = uu[key[a]] > 0 ? 1 : -1;
      sc[a] = 0;
    }
    factor_units(&cache, M, before);
    size_t nupd = cache.nupd;
    int rc = mhf__relay_solve(m, H, u, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
    int rcc = mhf__relay_solve(m, H, u, b, xc, r, sc, work, iw, &worst, 0, 0, NULL, NULL);
    nsolve++;
    factor_units(&cache, M, after);
    updated += cache.nupd > nupd;
    kfree += cache.k;
    size_t na = 0, nd = 0;
    for (size_t i = 0; i < M; i++) {
      na += after[i] && !before[i];
      nd += before[i] && !after[i];
    }
    adds += na && !nd;
    dels += nd && !na;
    both += na && nd;
    double ec = rel_diff(m, x, xc);
    worst_cold = fmax(worst_cold, ec);
    agree += rc == 0 && rcc == 0 && ec <= 1e-12;
    cls += memcmp(st, sc, m) == 0;
    int re = by_elimination(m, H, u, b, st, xe, 1e-10);
    double ee = rel_diff(m, x, xe);
    worst_elim = fmax(worst_elim, ee);
    elim += re == 0 && ee <= 1e-12;
    for (size_t a = 0; a < m; a++)
      stu[key[a]] = st[a];
  }
  char what[200];
  snprintf(what, sizeof what,
           "a cache through %zu solves (keys of 24-40 units): x as a cold solve's to 1e-12 (%zu; "
           "worst %.2g)",
           nsolve, agree, worst_cold);
  check_true(what, agree == nsolve);
  snprintf(what, sizeof what, "... the cold solve's classification (%zu of %zu)", cls, nsolve);
  check_true(what, cls == nsolve);
  snprintf(what, sizeof what,
           "... x of the classification by elimination to 1e-12, the conditions hold (%zu; worst "
           "%.2g)",
           elim, worst_elim);
  check_true(what, elim == nsolve);
  snprintf(what, sizeof what,
           "... %.1f free on average, the factor updated in %zu solves; free units only added "
           "%zu, only removed %zu, both %zu",
           (double)kfree / T, updated, adds, dels, both);
  check_true(what, updated > nsolve / 2 && adds > 20 && dels > 20 && both > 20);
}

/* the Cholesky factor of H(pos, pos), by columns (k x k) */
static int chol_of(size_t m, const double *H, size_t k, const size_t *pos, double *L) {
  for (size_t j = 0; j < k; j++)
    for (size_t i = j; i < k; i++) {
      double s = H[pos[i] + pos[j] * m];
      for (size_t q = 0; q < j; q++)
        s -= L[i + q * k] * L[j + q * k];
      if (i == j) {
        if (!(s > 0))
          return 1;
        L[j + j * k] = sqrt(s);
      } else
        L[i + j * k] = s / L[j + j * k];
    }
  return 0;
}

/* 10^4 solves with random changes: after each, the kept (updated) factor
 * against a factor of the same rows formed here */
static void test_long_sequence(void) {
  enum { M = 40, T = 10000 };
  static double G[M * M], Lr[M * M];
  double u[M], b[M], x[M], r[M], work[M * M + M], Lc[M * M];
  signed char st[M];
  size_t key[M], kc[M], pc[M], iw[M], worst;
  mhf__relay_cache cache = {0, kc, 0, pc, Lc, 0};
  make_master(M, G);
  for (size_t i = 0; i < M; i++) {
    u[i] = 2 * urand() - 1;
    b[i] = 0.2 + 0.3 * urand();
    st[i] = 0;
    key[i] = i;
  }
  size_t ok = 0, updates = 0, maxrun = 0, ksum = 0;
  double drift = 0;
  for (size_t t = 0; t < T; t++) {
    for (size_t c = 0; c < 2; c++) { /* new demands on two units */
      size_t i = (size_t)(urand() * M);
      u[i] = 0.2 * (2 * urand() - 1);
    }
    size_t nupd = cache.nupd;
    int rc = mhf__relay_solve(M, G, u, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
    updates += cache.nupd >= nupd ? cache.nupd - nupd : cache.nupd;
    maxrun = cache.nupd > maxrun ? cache.nupd : maxrun;
    size_t k = cache.k;
    double e = 0, sc = 0;
    if (rc == 0 && !chol_of(M, G, k, cache.pos, Lr))
      for (size_t a = 0; a < k; a++)
        for (size_t j = 0; j <= a; j++) { /* (the diagonal kept as 1 / L_aa) */
          double l = cache.L[a * (a + 1) / 2 + j];
          e = fmax(e, fabs((j == a ? 1.0 / l : l) - Lr[a + j * k]));
          sc = fmax(sc, fabs(Lr[a + j * k]));
        }
    else
      e = INFINITY;
    e = sc > 0 ? e / sc : e;
    drift = fmax(drift, e);
    ok += e <= 1e-12;
    ksum += k;
  }
  char what[200];
  snprintf(what, sizeof what,
           "10^4 solves (40 units, %.1f free on average, %zu rows appended or deleted, up to %zu "
           "between fresh factors): the kept factor within 1e-12 of a fresh one (%zu of 10000; "
           "worst %.2g)",
           (double)ksum / T, updates, maxrun, ok, drift);
  check_true(what, ok == T && updates > 5000 && maxrun > MHF__RELAY_REFRESH / 2);
}

/* Dependent rows entering through an update: a kept factor of units 0, 1
 * and 3 (unit 2 slides), then a solve from a guess with every unit free:
 * unit 2's row (row 0 + row 1) is appended, its pivot zero to rounding
 * (of either sign: 100 random matrices), the fresh factor singular too,
 * and projected Gauss-Seidel still solves the problem. */
static void test_singular_update(void) {
  enum { M = 4, T = 100 };
  size_t first = 0, pgs = 0, cold = 0;
  for (int trial = 0; trial < T; trial++) {
    double A[M * M], H[M * M], x[M], r[M], work[M * M + M], Lc[M * M];
    double b[M] = {1, 1, 1, 1}, u1[M], u2[M];
    signed char st[M] = {0, 0, 1, 0}, s2[M] = {0, 0, 0, 0};
    size_t key[M] = {0, 1, 2, 3}, kc[M], pc[M], iw[M], worst;
    mhf__relay_cache cache = {0, kc, 0, pc, Lc, 0};
    for (size_t i = 0; i < M * M; i++)
      A[i] = 2 * urand() - 1;
    for (size_t q = 0; q < M; q++) /* A's row 2 = row 0 + row 1 */
      A[2 * M + q] = A[0 * M + q] + A[1 * M + q];
    for (size_t i = 0; i < M; i++)
      for (size_t j = 0; j < M; j++) {
        double s = 0;
        for (size_t q = 0; q < M; q++)
          s += A[i * M + q] * A[j * M + q];
        H[i + j * M] = s;
      }
    /* solve 1: x = (0.1, -0.1, ., 0.1) for units 0, 1, 3 with unit 2 at
     * +1 pushed by a large demand */
    double y[M] = {0.1, -0.1, 1.0, 0.1}, y2[M] = {0.2, 0.1, 0.0, -0.3};
    for (size_t i = 0; i < M; i++) {
      u1[i] = u2[i] = 0;
      for (size_t j = 0; j < M; j++) {
        u1[i] += H[i + j * M] * y[j];
        u2[i] += H[i + j * M] * y2[j];
      }
    }
    u1[2] += 10.0;
    int rc1 = mhf__relay_solve(M, H, u1, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
    first += rc1 == 0 && st[0] == 0 && st[1] == 0 && st[2] == 1 && st[3] == 0 && cache.k == 3;
    /* solve 2: a demand inside every bound (u = H y2, |y2| < b), every
     * unit free in the guess (as after Gauss-Seidel) */
    memset(st, 0, M);
    int rc2 = mhf__relay_solve(M, H, u2, b, x, r, st, work, iw, &worst, 0, 0, &cache, key);
    pgs += rc2 == 0 && cache.k == 0 && satisfies(M, H, u2, b, x, 1e-8);
    /* the same solve without a cache */
    int rc3 = mhf__relay_solve(M, H, u2, b, x, r, s2, work, iw, &worst, 0, 0, NULL, NULL);
    cold += rc3 == 0 && satisfies(M, H, u2, b, x, 1e-8);
  }
  char what[200];
  snprintf(what, sizeof what,
           "dependent rows: a first solve keeps the regular factor of units 0, 1, 3 (%zu of %d)",
           first, T);
  check_true(what, first == T);
  snprintf(what, sizeof what,
           "... then every unit free: Gauss-Seidel (no factor kept), the conditions hold to 1e-8 "
           "(%zu of %d)",
           pgs, T);
  check_true(what, pgs == T);
  snprintf(what, sizeof what, "... and the same without a cache (%zu of %d)", cold, T);
  check_true(what, cold == T);
}

int main(void) {
  test_definite();
  test_singular();
  test_one_and_limits();
  test_updates();
  test_long_sequence();
  test_singular_update();
  return mhf_test_summary();
}
