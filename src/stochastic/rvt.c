/* rvt.c - spectral moments of every output of the equivalent linear system
 * (E10) under a ground-motion PSD, by adaptive Gauss-Kronrod quadrature
 * (mhf/stochastic.h, docs/stochastic.md). */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/stochastic.h"

#include "base/la.h"

#define RVT_TOL_DEFAULT 1e-6
#define RVT_MAX_INTERVALS_DEFAULT 20000
/* Split points around each mode: omega_r (1 +- k zeta_r) for these k (the
 * half-power points are k = 1; 3 and 10 follow the Lorentzian flanks). */
static const double mode_offsets[] = {0.0, 1.0, 3.0, 10.0};
/* Break points closer than this (relative) are merged. */
#define RVT_MERGE 1e-9
/* Last break times this starts the mapped tail [W_t, inf) (W = W_t / t). */
#define RVT_TAIL_FACTOR 4.0
/* A mode with less damping than this (inherent plus equivalent ratio) is
 * undamped: its variance under a PSD is infinite. */
#define RVT_UNDAMPED 1e-12
/* Damping ratio assumed for an undamped mode when placing split points. */
#define RVT_ZETA_FLOOR 1e-4

/* Gauss-Kronrod 7-15: the Kronrod abscissae (descending, last 0) and
 * weights; Gauss weights of the abscissae xgk[1], xgk[3], xgk[5], xgk[7]. */
static const double xgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double wgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg7[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* node i = 0..14 of the ascending rule: offset s_i in [-1, 1], Kronrod and
 * Gauss weights */
static void gk_node(int i, double *s, double *wk, double *wgs) {
  int j = i < 7 ? i : 14 - i; /* index into xgk */
  *s = i < 7 ? -xgk[j] : xgk[j];
  *wk = wgk[j];
  *wgs = (j % 2 == 1) ? wg7[j / 2] : 0.0;
}

typedef struct interval {
  double a, b; /* in W (finite) or in t (tail: W = w_tail / t) */
  int tail;
} interval;

typedef struct quad {
  mhf_linear *L;
  const mhf_psd *psd;
  size_t n, nd, nout, nc; /* nc = 3 (nout + 1): moments 0..2 of Phi and every output */
  double w_tail;
  double complex *Y, *R;
  mhf_linear_work *work; /* the solves' workspace (the plan itself is only read) */
  double *Mr, *Minv;
  double *p;    /* nout + 1: the integrands at one node */
  double *gbuf; /* 15 x nc: the weighted integrands of one interval */
  size_t cap, nint;
  interval *iv;
  double *est, *err;  /* cap x nc */
  double *vals;       /* cap x 15 x (nout + 1) when spectra are kept, else NULL */
  double *tot, *etot; /* nc */
  int ground_moments; /* 1: lambda_1, lambda_2 of Phi itself are finite (a bounded PSD) */
  size_t evaluations;
} quad;

/* Phi(W) and |H_x(W)|^2 Phi(W) for every output x into q->p */
static int integrand(quad *q, double w, mhf_error *err) {
  size_t n = q->n, nd = q->nd;
  double phi = mhf_psd_eval(q->psd, w);
  double *p = q->p;
  memset(p, 0, (q->nout + 1) * sizeof(double));
  p[0] = phi;
  if (!(phi > 0))
    return MHF_OK;
  int rc = mhf_linear_ground(q->L, q->work, w, q->Y, err);
  if (rc)
    return rc;
  q->evaluations++;
  const mhf_linear *L = q->L;
  const mhf_model *m = L->model;
  const double complex *Y = q->Y;
  double sg = w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0;
  /* the restoring force R = (K + jW C + j sgn(W) S) Y (+ the causal part
   * of the dampers below): a = -M^{-1} R and V = -r^T R by equilibrium,
   * not r - W^2 Y, which cancels to rounding at high W */
  for (size_t i = 0; i < n; i++) {
    double complex s = 0;
    for (size_t k = 0; k < n; k++)
      s += (L->K[i + k * n] + I * (w * L->C[i + k * n] + sg * L->S[i + k * n])) * Y[k];
    q->R[i] = s;
  }
  for (size_t j = 0; j < nd; j++) {
    const double *Lj = m->dampers[j].L;
    double complex d = 0;
    for (size_t i = 0; i < n; i++)
      d += Lj[i] * Y[i];
    double complex extra = mhf_linear_force_extra(L, j, w);
    double complex f = (extra + I * (sg * L->s_damper[j] + w * L->c_damper[j])) * d;
    p[1 + 2 * n + j] = phi * (creal(d) * creal(d) + cimag(d) * cimag(d));
    p[1 + 2 * n + nd + j] = phi * (creal(f) * creal(f) + cimag(f) * cimag(f));
    double complex cz = (extra - L->k_damper[j]) * d; /* causal: s_j (kappa - j sgn) d_j */
    if (cz != 0)
      for (size_t i = 0; i < n; i++)
        q->R[i] += Lj[i] * cz;
  }
  double complex V = 0;
  for (size_t i = 0; i < n; i++) {
    double complex a = 0;
    for (size_t k = 0; k < n; k++)
      a -= q->Minv[i + k * n] * q->R[k];
    p[1 + i] = phi * (creal(Y[i]) * creal(Y[i]) + cimag(Y[i]) * cimag(Y[i]));
    p[1 + n + i] = phi * (creal(a) * creal(a) + cimag(a) * cimag(a));
    V -= m->r[i] * q->R[i];
  }
  p[q->nout] = phi * (creal(V) * creal(V) + cimag(V) * cimag(V));
  return MHF_OK;
}

/* Integrate interval k: est, and err by QUADPACK's estimate from the
 * Kronrod-Gauss difference (Piessens et al. 1983, qk15):
 *   err = resasc min(1, (200 |K15 - G7| / resasc)^1.5),
 *   resasc = sum_i wk_i |g_i - K15 / (b - a)| (b - a) / 2,
 * which tracks the true error of K15 closely once the integrand is
 * resolved (|K15 - G7| alone is the error of G7, orders larger). */
static int eval_interval(quad *q, size_t k, mhf_error *err) {
  const interval *v = &q->iv[k];
  size_t nc = q->nc, no = q->nout + 1;
  double *est = q->est + k * nc, *ge = q->err + k * nc, *g = q->gbuf;
  memset(est, 0, nc * sizeof(double));
  memset(ge, 0, nc * sizeof(double)); /* the Gauss sums first */
  double c = 0.5 * (v->a + v->b), h = 0.5 * (v->b - v->a);
  for (int i = 0; i < 15; i++) {
    double s, wk, wgs;
    gk_node(i, &s, &wk, &wgs);
    double u = c + h * s, w = u, jac = h;
    if (v->tail) {
      w = q->w_tail / u;
      jac = h * q->w_tail / (u * u);
    }
    int rc = integrand(q, w, err);
    if (rc)
      return rc;
    if (q->vals)
      memcpy(q->vals + (k * 15 + (size_t)i) * no, q->p, no * sizeof(double));
    double pw[3] = {jac, jac * w, jac * w * w};
    for (size_t o = 0; o < no; o++)
      for (int mo = 0; mo < 3; mo++) {
        size_t e = 3 * o + (size_t)mo;
        double gv = pw[mo] * q->p[o];
        g[(size_t)i * nc + e] = gv;
        est[e] += wk * gv;
        ge[e] += wgs * gv;
      }
  }
  for (size_t e = 0; e < nc; e++) {
    double diff = fabs(est[e] - ge[e]), mean = 0.5 * est[e], resasc = 0;
    for (int i = 0; i < 15; i++) {
      double s, wk, wgs;
      gk_node(i, &s, &wk, &wgs);
      resasc += wk * fabs(g[(size_t)i * nc + e] - mean);
    }
    ge[e] = resasc > 0 && diff > 0 ? resasc * fmin(1.0, pow(200.0 * diff / resasc, 1.5)) : diff;
  }
  return MHF_OK;
}

static int grow(quad *q, size_t need, mhf_error *err) {
  if (need <= q->cap)
    return MHF_OK;
  size_t cap = q->cap ? q->cap : 64;
  while (cap < need)
    cap *= 2;
  size_t no = q->nout + 1;
  interval *iv = realloc(q->iv, cap * sizeof *iv);
  if (iv)
    q->iv = iv;
  double *e1 = iv ? realloc(q->est, cap * q->nc * sizeof(double)) : NULL;
  if (e1)
    q->est = e1;
  double *e2 = e1 ? realloc(q->err, cap * q->nc * sizeof(double)) : NULL;
  if (e2)
    q->err = e2;
  double *e3 = NULL;
  if (e2 && q->vals) {
    e3 = realloc(q->vals, cap * 15 * no * sizeof(double));
    if (e3)
      q->vals = e3;
  }
  if (!iv || !e1 || !e2 || (q->vals && !e3))
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory in the RVT quadrature");
  q->cap = cap;
  return MHF_OK;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The first intervals: [0, W_top] split at the modes and the PSD's
 * features, then the tail when the PSD has no upper limit. */
static int initial_intervals(quad *q, mhf_error *err) {
  const mhf_linear *L = q->L;
  size_t nb_psd = mhf_psd_breaks(q->psd, NULL, 0), nm = sizeof mode_offsets / sizeof *mode_offsets;
  size_t cap = nb_psd + 2 * nm * q->n + 2;
  double *br = malloc(cap * sizeof(double));
  if (!br)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory in the RVT quadrature");
  size_t nb = mhf_psd_breaks(q->psd, br, nb_psd);
  for (size_t r = 0; r < q->n; r++) {
    double w = sqrt(fmax(L->modes->omega2[r], 0.0));
    double z = fmax(L->zeta_inherent[r] + L->zeta_equivalent[r], RVT_ZETA_FLOOR);
    for (size_t k = 0; w > 0 && k < nm; k++) {
      double lo = w * (1.0 - mode_offsets[k] * z), hi = w * (1.0 + mode_offsets[k] * z);
      if (lo > 0)
        br[nb++] = lo;
      if (k > 0)
        br[nb++] = hi;
    }
  }
  double upper = mhf_psd_upper(q->psd);
  qsort(br, nb, sizeof *br, cmp_double);
  size_t m = 0;
  for (size_t i = 0; i < nb; i++) {
    if (!(br[i] > 0) || br[i] >= upper || (m && br[i] <= br[m - 1] * (1.0 + RVT_MERGE)))
      continue;
    br[m++] = br[i];
  }
  double top = isfinite(upper) ? upper : RVT_TAIL_FACTOR * (m ? br[m - 1] : 1.0);
  q->w_tail = top;
  int rc = grow(q, m + 2, err);
  double a = 0.0;
  for (size_t i = 0; !rc && i <= m; i++) {
    double b = i < m ? br[i] : top;
    q->iv[q->nint++] = (interval){a, b, 0};
    a = b;
  }
  if (!rc && !isfinite(upper))
    q->iv[q->nint++] = (interval){0.0, 1.0, 1};
  free(br);
  for (size_t k = 0; !rc && k < q->nint; k++)
    rc = eval_interval(q, k, err);
  return rc;
}

static void totals(quad *q) {
  memset(q->tot, 0, q->nc * sizeof(double));
  memset(q->etot, 0, q->nc * sizeof(double));
  for (size_t k = 0; k < q->nint; k++)
    for (size_t e = 0; e < q->nc; e++) {
      q->tot[e] += q->est[k * q->nc + e];
      q->etot[e] += q->err[k * q->nc + e];
    }
}

/* the moment with the largest relative error, and that error */
static double worst(const quad *q, size_t *which) {
  double r = 0;
  *which = 0;
  for (size_t e = 0; e < q->nc; e++) {
    if (!q->ground_moments && (e == 1 || e == 2))
      continue;
    double t = fabs(q->tot[e]), x = q->etot[e];
    double rel = x == 0 ? 0 : t > 0 ? x / t : INFINITY;
    if (rel > r) {
      r = rel;
      *which = e;
    }
  }
  return r;
}

/* Bisect the worst intervals until every moment meets tol. */
static int adapt(quad *q, double tol, size_t max_int, double *rel, mhf_error *err) {
  totals(q);
  size_t e;
  *rel = worst(q, &e);
  while (*rel > tol && q->nint + 1 <= max_int) {
    size_t kb = 0;
    double eb = -1;
    for (size_t k = 0; k < q->nint; k++)
      if (q->err[k * q->nc + e] > eb) {
        eb = q->err[k * q->nc + e];
        kb = k;
      }
    int rc = grow(q, q->nint + 1, err);
    if (rc)
      return rc;
    interval v = q->iv[kb];
    double mid = 0.5 * (v.a + v.b);
    for (size_t x = 0; x < q->nc; x++) {
      q->tot[x] -= q->est[kb * q->nc + x];
      q->etot[x] -= q->err[kb * q->nc + x];
    }
    q->iv[kb] = (interval){v.a, mid, v.tail};
    q->iv[q->nint] = (interval){mid, v.b, v.tail};
    size_t kn = q->nint++;
    if ((rc = eval_interval(q, kb, err)) || (rc = eval_interval(q, kn, err)))
      return rc;
    for (size_t x = 0; x < q->nc; x++) {
      q->tot[x] += q->est[kb * q->nc + x] + q->est[kn * q->nc + x];
      q->etot[x] += q->err[kb * q->nc + x] + q->err[kn * q->nc + x];
    }
    if (q->nint % 64 == 0)
      totals(q); /* keep the running sums from drifting */
    *rel = worst(q, &e);
  }
  totals(q);
  *rel = worst(q, &e);
  return MHF_OK;
}

typedef struct order {
  int tail;
  double key;
  size_t k;
} order;

/* ascending W: finite intervals by a, then the tail by decreasing t */
static int cmp_order(const void *x, const void *y) {
  const order *a = x, *b = y;
  if (a->tail != b->tail)
    return a->tail - b->tail;
  return a->key < b->key ? -1 : a->key > b->key;
}

/* the kept node values in ascending W into r->w, r->spec */
static int keep_spectra(const quad *q, mhf_rvt *r, mhf_error *err) {
  size_t no = q->nout + 1, nf = q->nint * 15;
  order *ord = malloc(q->nint * sizeof *ord);
  r->w = malloc(nf * sizeof(double));
  r->spec = malloc(nf * no * sizeof(double));
  if (!ord || !r->w || !r->spec) {
    free(ord);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory keeping the spectra");
  }
  for (size_t k = 0; k < q->nint; k++)
    ord[k] = (order){q->iv[k].tail, q->iv[k].tail ? -q->iv[k].a : q->iv[k].a, k};
  qsort(ord, q->nint, sizeof *ord, cmp_order);
  size_t row = 0;
  for (size_t t = 0; t < q->nint; t++) {
    const interval *v = &q->iv[ord[t].k];
    for (int i = 0; i < 15; i++) {
      int ii = v->tail ? 14 - i : i;
      double s, wk, wgs;
      gk_node(ii, &s, &wk, &wgs);
      double u = 0.5 * (v->a + v->b) + 0.5 * (v->b - v->a) * s;
      r->w[row] = v->tail ? q->w_tail / u : u;
      memcpy(r->spec + row * no, q->vals + (ord[t].k * 15 + (size_t)ii) * no, no * sizeof(double));
      row++;
    }
  }
  r->nfreq = row;
  free(ord);
  return MHF_OK;
}

size_t mhf_rvt_index(const mhf_rvt *r, int kind, size_t j) {
  switch (kind) {
  case 0:
    return j;
  case 1:
    return r->n + j;
  case 2:
    return 2 * r->n + j;
  case 3:
    return 2 * r->n + r->nd + j;
  default:
    return r->nout - 1;
  }
}

void mhf_rvt_destroy(mhf_rvt *r) {
  if (!r)
    return;
  free(r->lambda);
  free(r->w);
  free(r->spec);
  free(r);
}

static mhf_rvt *rvt_alloc(size_t n, size_t nd, mhf_error *err) {
  mhf_rvt *r = calloc(1, sizeof *r);
  size_t nout = 2 * n + 2 * nd + 1;
  if (r)
    r->lambda = calloc(8 * nout, sizeof(double));
  if (!r || !r->lambda) {
    free(r);
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the RVT results");
    return NULL;
  }
  r->n = n;
  r->nd = nd;
  r->nout = nout;
  r->rms = r->lambda + 3 * nout;
  r->nu = r->rms + nout;
  r->delta = r->nu + nout;
  r->peak_factor = r->delta + nout;
  r->peak = r->peak_factor + nout;
  return r;
}

/* rms, nu, delta and the expected peak of every output from its moments */
static void statistics(mhf_rvt *r) {
  int clamped = 0;
  for (size_t k = 0; k < r->nout; k++) {
    const double *l = r->lambda + 3 * k;
    r->rms[k] = sqrt(l[0]);
    r->nu[k] = l[0] > 0 ? sqrt(l[2] / l[0]) / M_PI : NAN;
    double q = l[0] > 0 && l[2] > 0 ? 1.0 - l[1] * l[1] / (l[0] * l[2]) : NAN;
    r->delta[k] = q > 0 ? sqrt(q) : q == q ? 0.0 : NAN;
    r->peak_factor[k] =
        mhf_peak_factor(r->peak_method, r->nu[k], r->delta[k], r->duration, &clamped);
    /* an output that never moves (a force of zero gain) peaks at 0 */
    r->peak[k] = r->rms[k] == 0 ? 0.0 : r->peak_factor[k] * r->rms[k];
  }
  if (clamped)
    mhf_warnings_add(&r->warnings,
                     "some outputs cross zero fewer than 1.33 times over the duration %g s: "
                     "their peak factor is taken at 1.33 crossings (outside the formula's range)",
                     r->duration);
}

static void quad_free(quad *q) {
  mhf_linear_work_destroy(q->work);
  q->work = NULL;
  free(q->Y);
  free(q->R);
  free(q->Minv);
  free(q->p);
  free(q->gbuf);
  free(q->iv);
  free(q->est);
  free(q->err);
  free(q->vals);
  free(q->tot);
}

int mhf_rvt_compute(mhf_linear *L, const mhf_psd *psd, const mhf_rvt_options *opt, mhf_rvt **out,
                    mhf_error *err) {
  if (!out || !L || !psd)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_rvt_compute: NULL argument");
  *out = NULL;
  int rc = mhf_psd_validate(psd, err);
  if (rc)
    return rc;
  if (L->n_amplitude > 0)
    return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                         "the RVT needs amplitude-free dampers: %zu damper(s) (coulomb or n_min) "
                         "have an amplitude-dependent equivalent",
                         L->n_amplitude);
  /* an undamped mode the PSD excites has an infinite stationary variance
   * (C and S are positive semidefinite: phi^T C phi = phi^T S phi = 0 means
   * C phi = S phi = 0, a mode nothing damps) */
  for (size_t r = 0; r < L->n; r++) {
    double w = sqrt(fmax(L->modes->omega2[r], 0.0));
    if (L->zeta_inherent[r] + L->zeta_equivalent[r] <= RVT_UNDAMPED && w > 0 &&
        mhf_psd_eval(psd, w) > 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                           "mode %zu (%g Hz) has no damping, inherent or equivalent: its "
                           "stationary response to the PSD is unbounded",
                           r + 1, w / (2.0 * M_PI));
  }
  mhf_rvt_options o = {MHF_PEAK_DER_KIUREGHIAN, 0, 0, 0};
  if (opt)
    o = *opt;
  double tol = o.rel_tol > 0 ? o.rel_tol : RVT_TOL_DEFAULT;
  size_t maxi = o.max_intervals ? o.max_intervals : RVT_MAX_INTERVALS_DEFAULT;
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd;
  mhf_rvt *r = rvt_alloc(n, nd, err);
  if (!r)
    return MHF_ENOMEM;
  r->peak_method = o.peak;
  r->duration = psd->duration;
  quad q = {0};
  q.L = L;
  if (!(q.work = mhf_linear_work_create(L, err))) {
    mhf_rvt_destroy(r);
    return err ? err->code : MHF_ENOMEM;
  }
  q.psd = psd;
  q.n = n;
  q.nd = nd;
  q.nout = r->nout;
  q.nc = 3 * (r->nout + 1);
  q.Y = malloc(n * sizeof(double complex));
  q.R = malloc(n * sizeof(double complex));
  q.Minv = calloc(n * n, sizeof(double));
  q.p = malloc((r->nout + 1) * sizeof(double));
  q.gbuf = malloc(15 * q.nc * sizeof(double));
  q.tot = malloc(2 * q.nc * sizeof(double));
  q.etot = q.tot ? q.tot + q.nc : NULL;
  if (o.keep_spectra)
    q.vals = malloc(64 * 15 * (r->nout + 1) * sizeof(double));
  if (!q.Y || !q.R || !q.Minv || !q.p || !q.gbuf || !q.tot || (o.keep_spectra && !q.vals)) {
    rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory in the RVT quadrature");
    goto fail;
  }
  if (q.vals)
    q.cap = 0; /* grow() reallocates every array together */
  for (size_t i = 0; i < n; i++)
    q.Minv[i + i * n] = 1.0;
  int sp = mhf__solve_spd(m->M, n, q.Minv, n);
  if (sp != 0) {
    rc = sp < 0 ? mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory in the RVT")
                : mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                                "the mass matrix is not positive definite");
    goto fail;
  }
  /* Phi ~ W^-2 at high W (Kanai-Tajimi, Clough-Penzien): its own lambda_1
   * and lambda_2 diverge, and only its variance is a target */
  q.ground_moments = isfinite(mhf_psd_upper(psd));
  double rel = 0;
  if ((rc = initial_intervals(&q, err)) || (rc = adapt(&q, tol, maxi, &rel, err)))
    goto fail;
  for (int mo = 0; mo < 3; mo++)
    r->ground_lambda[mo] = mo == 0 || q.ground_moments ? 2.0 * q.tot[mo] : INFINITY;
  for (size_t k = 0; k < r->nout; k++)
    for (int mo = 0; mo < 3; mo++)
      r->lambda[3 * k + (size_t)mo] = 2.0 * q.tot[3 * (k + 1) + (size_t)mo];
  r->evaluations = q.evaluations;
  r->intervals = q.nint;
  r->rel_error = rel;
  r->converged = rel <= tol;
  if (!r->converged)
    mhf_warnings_add(&r->warnings,
                     "the quadrature stopped at %zu intervals with an estimated relative error "
                     "%.3g above the tolerance %.3g",
                     q.nint, rel, tol);
  if (o.keep_spectra && (rc = keep_spectra(&q, r, err)))
    goto fail;
  statistics(r);
  /* a PSD table reaching 1e150 Hz overflowed lambda_2 and gave NaN peaks
   * with exit status 0 (found by fuzz_psd's review) */
  for (size_t k = 0; k < r->nout; k++)
    if (!isfinite(r->rms[k]) || !isfinite(r->peak[k])) {
      rc = mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the RVT's result is not finite (output %zu: rms %g, peak %g): the "
                         "spectral moments overflow, the PSD reaching %g rad/s",
                         k + 1, r->rms[k], r->peak[k], q.w_tail);
      goto fail;
    }
  quad_free(&q);
  *out = r;
  return MHF_OK;
fail:
  quad_free(&q);
  mhf_rvt_destroy(r);
  return rc;
}
