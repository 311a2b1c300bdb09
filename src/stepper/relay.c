/* relay.c - the relay (friction) problem of a time step (relay.h). */
#include "relay.h"

#include <math.h>
#include <string.h>

/* Short products (below this many terms) run in one sum: a few unknowns
 * (the six-storey frame's two or three) pay no partial sums' setup. */
#define RELAY_DOT_SHORT 8

/* u - a^T b; with four partial sums from RELAY_DOT_SHORT terms: the
 * residuals' products are bound by the latency of the additions, not by
 * the loads */
static inline double resid(double u, size_t n, const double *a, const double *b) {
  if (n < RELAY_DOT_SHORT) {
    for (size_t j = 0; j < n; j++)
      u -= a[j] * b[j];
    return u;
  }
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    s0 += a[j] * b[j];
    s1 += a[j + 1] * b[j + 1];
    s2 += a[j + 2] * b[j + 2];
    s3 += a[j + 3] * b[j + 3];
  }
  for (; j < n; j++)
    s0 += a[j] * b[j];
  return u - ((s0 + s1) + (s2 + s3));
}

/* Projected Gauss-Seidel = coordinate descent on the convex QP, from the
 * active-set method's last iterate (clipped to the box). */
static int relay_pgs(size_t m, const double *H, const double *u, const double *b, double *x,
                     double *r, signed char *st, size_t *worst, size_t sweep_cap) {
  double scale = 0.0;
  for (size_t i = 0; i < m; i++) {
    if (x[i] > b[i])
      x[i] = b[i];
    if (x[i] < -b[i])
      x[i] = -b[i];
    if (!isfinite(x[i]))
      x[i] = 0.0;
    scale += fabs(u[i]) + H[i + i * m] * b[i];
  }
  size_t maxsweep = MHF__RELAY_SWEEPS;
  if (sweep_cap && sweep_cap < maxsweep)
    maxsweep = sweep_cap;
  double maxd = 0.0;
  int converged = 0;
  for (size_t sw = 0; sw < maxsweep && !converged; sw++) {
    maxd = 0.0;
    for (size_t i = 0; i < m; i++) {
      double s = u[i];
      const double *Hi = H + i * m; /* row i = column i */
      for (size_t j = 0; j < m; j++)
        s -= Hi[j] * x[j];
      double xn = x[i] + s / H[i + i * m];
      if (xn > b[i])
        xn = b[i];
      if (xn < -b[i])
        xn = -b[i];
      double d = fabs(xn - x[i]) * H[i + i * m];
      if (d > maxd) {
        maxd = d;
        *worst = i;
      }
      x[i] = xn;
    }
    converged = maxd <= MHF__RELAY_PGS_TOL * scale;
  }
  if (!converged)
    return 1;
  for (size_t i = 0; i < m; i++) {
    double s = u[i];
    const double *Hi = H + i * m;
    for (size_t j = 0; j < m; j++)
      s -= Hi[j] * x[j];
    r[i] = s;
    st[i] = fabs(x[i]) < b[i] * (1 - MHF__RELAY_BOUND_TOL) ? 0 : (x[i] > 0 ? 1 : -1);
    if (st[i] == 0)
      r[i] = 0.0;
  }
  return 0;
}

/* ------------------------------------------------------------------ */
/* the factor of the free block, kept and updated (relay.h)             */

/* row a of the packed factor */
static inline double *frow(double *L, size_t a) {
  return L + a * (a + 1) / 2;
}

/* Append the row of unknown p (not in the factor) to the factor of the
 * block of c->pos: the forward solve L l = H(pos, p) and the pivot
 * d = H_pp - l^T l (the sums in mhf__chol's order). Returns 0, or 1
 * (factor unchanged) when d is not above lim. */
static int factor_append(mhf__relay_cache *c, size_t m, const double *H, size_t p, double lim) {
  size_t k = c->k;
  double *row = frow(c->L, k);
  const double *Hp = H + p * m; /* H(:, p) = H(p, :) */
  for (size_t j = 0; j < k; j++) {
    const double *lj = frow(c->L, j);
    double s = Hp[c->pos[j]];
    for (size_t q = 0; q < j; q++)
      s -= row[q] * lj[q];
    row[j] = s * lj[j]; /* (the diagonal slot holds 1 / L_jj) */
  }
  double d = Hp[p];
  for (size_t q = 0; q < k; q++)
    d -= row[q] * row[q];
  if (!(d > lim))
    return 1;
  row[k] = 1.0 / sqrt(d);
  c->pos[k] = p;
  c->k = k + 1;
  return 0;
}

/* Delete row and column a of the factor: the rows after it move up one
 * place, and their block after column a takes the rank-one update by the
 * deleted column l (L3' L3'^T = L3 L3^T + l l^T) by Givens rotations of
 * the pairs (column of L3, l), as LINPACK's dchud: each computed on the
 * diagonal and applied row by row (cs, sn hold k - a - 1 of them). The
 * rotations are orthogonal: no pivot can shrink. */
static void factor_delete(mhf__relay_cache *c, size_t a, double *cs, double *sn) {
  size_t k = c->k;
  for (size_t i = a + 1; i < k; i++) {
    /* the new row i - 1 lies before the old row i: a forward copy */
    const double *src = frow(c->L, i);
    double *dst = frow(c->L, i - 1), w = src[a];
    for (size_t j = 0; j < a; j++)
      dst[j] = src[j];
    for (size_t j = a + 1; j < i; j++) {
      size_t t = j - a - 1;
      double l = src[j];
      dst[j - 1] = cs[t] * l + sn[t] * w;
      w = cs[t] * w - sn[t] * l;
    }
    double d = 1.0 / src[i], ir = 1.0 / sqrt(d * d + w * w);
    cs[i - a - 1] = d * ir;
    sn[i - a - 1] = w * ir;
    dst[i - 1] = ir;
  }
  memmove(c->pos + a, c->pos + a + 1, (k - a - 1) * sizeof *c->pos);
  c->k = k - 1;
}

/* Solve L L^T y = y in place (the factor's order; li walks the packed
 * rows). */
static void factor_solve(const mhf__relay_cache *c, double *y) {
  size_t k = c->k;
  const double *li = c->L;
  for (size_t i = 0; i < k; li += ++i) {
    double s = y[i];
    for (size_t q = 0; q < i; q++)
      s -= li[q] * y[q];
    y[i] = s * li[i];
  }
  for (size_t i = k; i-- > 0;) {
    li -= i + 1;
    double yi = y[i] * li[i];
    y[i] = yi;
    for (size_t q = 0; q < i; q++)
      y[q] -= li[q] * yi;
  }
}

/* Form the factor of the free block afresh, in increasing order. 0, or 1
 * when it is singular (nothing kept then). */
static int factor_fresh(mhf__relay_cache *c, size_t m, const double *H, const signed char *st,
                        double lim) {
  c->k = 0;
  c->nupd = 0;
  for (size_t i = 0; i < m; i++)
    if (st[i] == 0 && factor_append(c, m, H, i, lim)) {
      c->k = 0;
      return 1;
    }
  return 0;
}

/* 1 if the factor's rows are the free set {i : st[i] = 0} (nf unknowns;
 * the rows name distinct unknowns) */
static inline int factor_matches(const mhf__relay_cache *c, size_t m, const signed char *st,
                                 size_t nf) {
  if (c->k != nf)
    return 0;
  for (size_t a = 0; a < nf; a++)
    if (!(c->pos[a] < m && st[c->pos[a]] == 0))
      return 0;
  return 1;
}

/* Bring the factor to the free set {i : st[i] = 0} (nf unknowns): delete
 * the rows of the unknowns no longer free, append the new ones, or form
 * it afresh when that costs less (multiply-adds: a deletion with t rows
 * after it about t^2, an append to k rows k^2 / 2, a fresh factor
 * nf^3 / 6), after MHF__RELAY_REFRESH updates, or when an appended pivot
 * is too small. in (m doubles), cs, sn (m - 1 each): scratch. 0, or 1
 * when the fresh factor is singular. */
static int factor_sync(mhf__relay_cache *c, size_t m, const double *H, const signed char *st,
                       size_t nf, double *in, double *cs, double *sn) {
  double dmax = 0.0; /* mhf__chol's scale: the free block's largest diagonal entry */
  for (size_t i = 0; i < m; i++) {
    in[i] = 0.0;
    if (st[i] == 0 && H[i + i * m] > dmax)
      dmax = H[i + i * m];
  }
  double lim = MHF__RELAY_PIVOT_TOL * dmax, cost = 0.0;
  size_t keep = 0, ndel = 0;
  for (size_t a = c->k; a-- > 0;) {
    size_t p = c->pos[a];
    if (p < m && st[p] == 0) {
      in[p] = 1.0;
      keep++;
    } else { /* deleted after the ones behind it */
      double t = (double)(c->k - 1 - a - ndel++);
      cost += t * t;
    }
  }
  if (keep == 0) /* appending every row is the fresh factor */
    return factor_fresh(c, m, H, st, lim);
  for (size_t k = keep; k < nf; k++)
    cost += 0.5 * (double)k * (double)k;
  double fresh = (double)nf * (double)nf * (double)nf / 6.0;
  if (cost >= fresh || c->nupd + ndel + (nf - keep) > MHF__RELAY_REFRESH)
    return factor_fresh(c, m, H, st, lim);
  for (size_t a = c->k; a-- > 0;) {
    size_t p = c->pos[a];
    if (!(p < m && st[p] == 0))
      factor_delete(c, a, cs, sn);
  }
  for (size_t i = 0; i < m; i++)
    if (st[i] == 0 && in[i] == 0.0 && factor_append(c, m, H, i, lim))
      return factor_fresh(c, m, H, st, lim);
  c->nupd += ndel + (nf - keep);
  return 0;
}

/* Take the cache over for a solve with key (m entries): its rows keep
 * their units, found in key (by bisection when key increases, as the
 * stepper's does); the rows of units not in key are marked m (deleted by
 * the first factor_sync). */
static void cache_adopt(mhf__relay_cache *c, size_t m, const size_t *key) {
  size_t same = c->m == m; /* (a loop: the usual key is short) */
  for (size_t i = 0; i < m && same; i++)
    same = c->key[i] == key[i];
  if (same)
    return;
  if (c->m == 0) {
    c->k = 0;
    c->nupd = 0;
  }
  int sorted = 1;
  for (size_t i = 1; i < m && sorted; i++)
    sorted = key[i - 1] < key[i];
  for (size_t a = 0; a < c->k; a++) {
    size_t np = m;
    if (c->pos[a] >= c->m) { /* a unit already gone */
      c->pos[a] = np;
      continue;
    }
    size_t unit = c->key[c->pos[a]];
    if (sorted) {
      size_t lo = 0, hi = m;
      while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (key[mid] < unit)
          lo = mid + 1;
        else
          hi = mid;
      }
      if (lo < m && key[lo] == unit)
        np = lo;
    } else {
      for (size_t i = 0; i < m && np == m; i++)
        if (key[i] == unit)
          np = i;
    }
    c->pos[a] = np;
  }
  memcpy(c->key, key, m * sizeof *key);
  c->m = m;
}

int mhf__relay_solve(size_t m, const double *H, const double *u, const double *b, double *x,
                     double *r, signed char *st, double *work, size_t *iw, size_t *worst,
                     size_t maxit_cap, size_t sweep_cap, mhf__relay_cache *cache,
                     const size_t *key) {
  size_t maxit = 4 * m + 10;
  if (maxit_cap && maxit_cap < maxit) /* a test hook (stepper_impl.h) */
    maxit = maxit_cap - 1;
  *worst = 0;
  if (m == 1) { /* closed form (relay_one, which the step also calls) */
    x[0] = mhf__relay_one(u[0], H[0], b[0], &st[0]);
    r[0] = st[0] == 0 ? 0.0 : u[0] - H[0] * x[0];
    return 0;
  }
  /* work: the packed factor when there is no cache (m (m + 1) / 2), the
   * rotations' sines (m (m - 1) / 2 >= m - 1), the right side and the
   * rotations' cosines (m) */
  double *sn = work + m * (m + 1) / 2, *rf = work + m * m;
  mhf__relay_cache local = {m, NULL, 0, iw, work, 0};
  mhf__relay_cache *c = cache ? cache : &local;
  if (cache)
    cache_adopt(cache, m, key);
  for (size_t it = 0; it < maxit; it++) {
    size_t nf = 0;
    for (size_t i = 0; i < m; i++) {
      if (st[i] == 0)
        nf++;
      else
        x[i] = st[i] * b[i];
    }
    if (nf > 0) { /* r is scratch until the residuals are formed */
      if (!factor_matches(c, m, st, nf) && factor_sync(c, m, H, st, nf, r, rf, sn))
        return relay_pgs(m, H, u, b, x, r, st, worst, sweep_cap);
      /* the demand on the free block: u_F - H_FB x_B, with x_B in r (0
       * for the free unknowns: no branch in the products; H's column i
       * is its row i) */
      if (nf == m) {
        for (size_t a = 0; a < nf; a++)
          rf[a] = u[c->pos[a]];
      } else {
        for (size_t j = 0; j < m; j++)
          r[j] = st[j] != 0 ? x[j] : 0.0;
        for (size_t a = 0; a < nf; a++) {
          size_t i = c->pos[a];
          rf[a] = resid(u[i], m, H + i * m, r);
        }
      }
      factor_solve(c, rf);
      for (size_t a = 0; a < nf; a++)
        x[c->pos[a]] = rf[a];
    }
    /* primal feasibility: clamp the most violating free unknown (a ratio
     * above 1 + 1e-12 needs |x| > b: the division only then, same result) */
    size_t wi = m;
    double wv = 1.0 + MHF__RELAY_BOUND_TOL;
    for (size_t i = 0; i < m; i++) {
      if (st[i] != 0 || !(fabs(x[i]) > b[i]))
        continue;
      double ratio = fabs(x[i]) / b[i];
      if (ratio > wv) {
        wv = ratio;
        wi = i;
      }
    }
    if (wi < m) {
      st[wi] = x[wi] > 0 ? 1 : -1;
      continue;
    }
    /* dual feasibility: release the most violating bound unknown (none
     * when every unknown is free: no residual to form then) */
    wv = 0.0;
    for (size_t i = 0; nf < m && i < m; i++) {
      if (st[i] == 0)
        continue;
      r[i] = resid(u[i], m, H + i * m, x);
      double viol = -st[i] * r[i];
      double tol = MHF__RELAY_DUAL_TOL * (fabs(u[i]) + H[i + i * m] * b[i]);
      if (viol > tol && viol / H[i + i * m] > wv) {
        wv = viol / H[i + i * m];
        wi = i;
      }
    }
    if (wi < m) {
      st[wi] = 0;
      continue;
    }
    for (size_t i = 0; i < m; i++) {
      if (st[i] == 0) {
        r[i] = 0.0;
        if (x[i] > b[i])
          x[i] = b[i];
        if (x[i] < -b[i])
          x[i] = -b[i];
      }
    }
    return 0;
  }
  return relay_pgs(m, H, u, b, x, r, st, worst, sweep_cap);
}
