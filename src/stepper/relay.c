/* relay.c - the relay (friction) problem of a time step (relay.h). */
#include "relay.h"

#include <math.h>
#include <string.h>

#include "base/la.h"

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
      for (size_t j = 0; j < m; j++)
        s -= H[i + j * m] * x[j];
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
    for (size_t j = 0; j < m; j++)
      s -= H[i + j * m] * x[j];
    r[i] = s;
    st[i] = fabs(x[i]) < b[i] * (1 - MHF__RELAY_BOUND_TOL) ? 0 : (x[i] > 0 ? 1 : -1);
    if (st[i] == 0)
      r[i] = 0.0;
  }
  return 0;
}

int mhf__relay_solve(size_t m, const double *H, const double *u, const double *b, double *x,
                     double *r, signed char *st, double *work, size_t *iw, size_t *worst,
                     size_t maxit_cap, size_t sweep_cap, mhf__relay_cache *cache,
                     const size_t *key) {
  double *L = work, *rf = work + m * m;
  size_t maxit = 4 * m + 10;
  if (maxit_cap && maxit_cap < maxit) /* a test hook (stepper_impl.h) */
    maxit = maxit_cap - 1;
  *worst = 0;
  if (m == 1) { /* closed form (relay_one, which the step also calls) */
    x[0] = mhf__relay_one(u[0], H[0], b[0], &st[0]);
    r[0] = st[0] == 0 ? 0.0 : u[0] - H[0] * x[0];
    return 0;
  }
  for (size_t it = 0; it < maxit; it++) {
    size_t nf = 0;
    for (size_t i = 0; i < m; i++) {
      if (st[i] == 0)
        iw[nf++] = i;
      else
        x[i] = st[i] * b[i];
    }
    /* every unknown free, and H's factor kept under this key */
    int cached = cache && nf == m && cache->m == m && !memcmp(cache->key, key, m * sizeof *key);
    for (size_t a = 0; a < nf; a++) {
      size_t i = iw[a];
      double s = u[i];
      for (size_t j = 0; j < m; j++)
        if (st[j] != 0)
          s -= H[i + j * m] * x[j];
      rf[a] = s;
      for (size_t c = 0; !cached && c < nf; c++)
        L[a + c * nf] = H[i + iw[c] * m];
    }
    if (nf > 0) {
      if (!cached && mhf__chol(nf, L, MHF__RELAY_PIVOT_TOL))
        return relay_pgs(m, H, u, b, x, r, st, worst, sweep_cap);
      if (cache && nf == m && !cached) {
        memcpy(cache->L, L, m * m * sizeof *L);
        memcpy(cache->key, key, m * sizeof *key);
        cache->m = m;
      }
      mhf__chol_solve(nf, cached ? cache->L : L, rf);
      for (size_t a = 0; a < nf; a++)
        x[iw[a]] = rf[a];
    }
    /* primal feasibility: clamp the most violating free unknown (a ratio
     * above 1 + 1e-12 needs |x| > b: the division only then, same result) */
    size_t wi = m;
    double wv = 1.0 + MHF__RELAY_BOUND_TOL;
    for (size_t a = 0; a < nf; a++) {
      size_t i = iw[a];
      if (!(fabs(x[i]) > b[i]))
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
    for (size_t i = 0; nf < m && i < m; i++) {
      double s = u[i];
      for (size_t j = 0; j < m; j++)
        s -= H[i + j * m] * x[j];
      r[i] = s;
    }
    wv = 0.0;
    for (size_t i = 0; nf < m && i < m; i++) {
      if (st[i] == 0)
        continue;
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
