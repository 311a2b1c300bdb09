/* design.c - the gain factor that meets a target (mhf/design.h;
 * docs/design.md): the targets, the gain distributions, one evaluation at
 * a scale (the case run as `mhf run` runs it, design_impl.h) and the
 * search: a scan over [0, lock], a bracketed root search on the linear
 * estimate in the first bracket (the smallest scale that meets the target,
 * whether or not the quantity is monotone), then secant steps on the
 * stepper for a nonlinear design. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/util.h"
#include "design/design_impl.h"

/* the scan: 0 and DESIGN_SCAN scales log-spaced over DESIGN_SPAN decades below lock */
#define DESIGN_SCAN 24
#define DESIGN_SPAN 4.0
/* root search on the linear estimate: relative to the value */
#define DESIGN_LINEAR_TOL 1e-7
#define DESIGN_LINEAR_MAX_IT 80
/* nonlinear refinement: aim, acceptable, runs */
#define DESIGN_NL_AIM 5e-4
#define DESIGN_NL_ACCEPT 5e-3
#define DESIGN_NL_MAX_RUNS 12

int mhf_design_target_parse(const char *s, size_t n, mhf_design_target *t, mhf_error *err) {
  memset(t, 0, sizeof *t);
  const char *eq = s ? strchr(s, '=') : NULL;
  if (!eq || eq == s || (size_t)(eq - s) >= sizeof t->name)
    return mhf_error_set(
        err, MHF_EUSAGE, NULL, 0, 0,
        "--target needs KEY=VALUE (y<k>, drift, a<k>, base_shear, zeta<r>), not '%s'", s ? s : "");
  memcpy(t->name, s, (size_t)(eq - s));
  t->name[eq - s] = '\0';
  const char *k = t->name;
  size_t idx = 0;
  int has_idx = 0;
  if (strcmp(k, "drift") == 0)
    t->key = MHF_TARGET_DRIFT;
  else if (strcmp(k, "base_shear") == 0)
    t->key = MHF_TARGET_BASE_SHEAR;
  else {
    const char *digits = NULL;
    if (k[0] == 'y' || k[0] == 'a') {
      t->key = k[0] == 'y' ? MHF_TARGET_Y : MHF_TARGET_A;
      digits = k + 1;
    } else if (strncmp(k, "zeta", 4) == 0) {
      t->key = MHF_TARGET_ZETA;
      digits = k + 4;
    }
    if (!digits || !*digits)
      return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                           "--target: unknown key '%s' (y<k>, drift, a<k>, base_shear, zeta<r>)",
                           k);
    for (const char *p = digits; *p; p++) {
      if (!isdigit((unsigned char)*p) || idx > 1000000)
        return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                             "--target: unknown key '%s' (y<k>, drift, a<k>, base_shear, zeta<r>)",
                             k);
      idx = idx * 10 + (size_t)(*p - '0');
    }
    has_idx = 1;
  }
  if (has_idx && (idx < 1 || idx > n))
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                         "--target %s: %s %zu does not exist (the model has %zu)", k,
                         t->key == MHF_TARGET_ZETA ? "mode" : "DOF", idx, n);
  t->index = has_idx ? idx - 1 : 0;
  size_t used = 0;
  if (mhf__parse_double(eq + 1, &t->value, &used) != 0 || eq[1 + used] != '\0' ||
      !isfinite(t->value) || !(t->value > 0))
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                         "--target %s: the value must be a number > 0, not '%s'", k, eq + 1);
  if (t->key == MHF_TARGET_ZETA && !(t->value < 1))
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                         "--target %s: a damping ratio below 1, not %g", k, t->value);
  return MHF_OK;
}

/* L K L^T and |L|^2 of damper j */
static void row_stiffness(const mhf_model *m, size_t j, double *lkl, double *ll) {
  size_t n = m->n;
  const double *L = m->dampers[j].L;
  double s = 0.0, q = 0.0;
  for (size_t c = 0; c < n; c++) {
    double kc = 0.0;
    for (size_t r = 0; r < n; r++)
      kc += m->K[r + c * n] * L[r];
    s += kc * L[c];
    q += L[c] * L[c];
  }
  *lkl = s;
  *ll = q;
}

int mhf_design_shape(const mhf_model *m, mhf_distribution d, double *shape, mhf_error *err) {
  size_t nd = m->nd, nm = 0;
  double gsum = 0.0, ksum = 0.0;
  for (size_t j = 0; j < nd; j++) {
    shape[j] = 0.0;
    if (m->dampers[j].law != MHF_LAW_MHF)
      continue;
    double lkl, ll;
    row_stiffness(m, j, &lkl, &ll);
    nm++;
    gsum += m->dampers[j].gain;
    ksum += lkl;
  }
  if (nm == 0)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "the case has no mhf damper: there is no gain to design");
  double gmean = gsum / (double)nm;
  if (d == MHF_DISTRIBUTION_AS_GIVEN && !(gmean > 0))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "every mhf gain of the case is 0: --distribution as-given has no shape "
                         "(use uniform or stiffness)");
  double mean = gmean > 0 ? gmean : 1.0;
  for (size_t j = 0; j < nd; j++) {
    if (m->dampers[j].law != MHF_LAW_MHF)
      continue;
    double lkl, ll;
    row_stiffness(m, j, &lkl, &ll);
    shape[j] = d == MHF_DISTRIBUTION_AS_GIVEN  ? m->dampers[j].gain
               : d == MHF_DISTRIBUTION_UNIFORM ? mean
               : ksum > 0                      ? mean * lkl * (double)nm / ksum
                                               : 0.0;
  }
  return MHF_OK;
}

double mhf_design_lock_scale(const mhf_model *m, const double *shape) {
  double lock = 0.0;
  for (size_t j = 0; j < m->nd; j++) {
    const mhf_damper *d = &m->dampers[j];
    if (!(shape[j] > 0) || d->law != MHF_LAW_MHF || !(d->mu > 0))
      continue;
    double lkl, ll;
    row_stiffness(m, j, &lkl, &ll);
    if (!(ll > 0))
      continue;
    double k = lkl / (ll * ll);
    lock = fmax(lock, k / (d->mu * d->count * shape[j]));
  }
  return lock;
}

mhf_design_response *mhf_design_response_create(size_t n, size_t nd, mhf_error *err) {
  mhf_design_response *r = calloc(1, sizeof *r);
  double *x = calloc(3 * n + 2 * nd + 1, sizeof(double));
  if (!r || !x) {
    free(r);
    free(x);
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    return NULL;
  }
  r->n = n, r->nd = nd;
  r->y = x, r->a = x + n, r->drift = x + 2 * n, r->d = x + 3 * n, r->f = r->d + nd;
  return r;
}

void mhf_design_response_destroy(mhf_design_response *r) {
  if (!r)
    return;
  free(r->y);
  free(r);
}

/* the model with gains scale * shape */
static mhf_model *scaled_model(const mhf_design_problem *p, double scale, mhf_error *err) {
  mhf_model *m = mhf_model_copy(p->cs->model, err);
  if (!m)
    return NULL;
  for (size_t j = 0; j < m->nd; j++)
    if (p->shape[j] > 0)
      m->dampers[j].gain = scale * p->shape[j];
  return m;
}

static void drifts_of(const mhf_history *h, const double *heights, double *drift) {
  size_t n = h->n;
  for (size_t i = 0; i < n; i++)
    drift[i] = 0.0;
  if (!heights)
    return;
  for (size_t k = 0; k < h->nt; k++) {
    const double *y = h->y + k * n;
    for (size_t i = 0; i < n; i++) {
      double v = fabs(y[i] - (i ? y[i - 1] : 0.0)) / heights[i];
      if (v > drift[i])
        drift[i] = v;
    }
  }
}

static double value_of(const mhf_design_problem *p, const mhf_design_response *r, int method) {
  const mhf_design_target *t = &p->target;
  double v = 0.0;
  switch (t->key) {
  case MHF_TARGET_Y:
    return r->y[t->index];
  case MHF_TARGET_A:
    return r->a[t->index];
  case MHF_TARGET_BASE_SHEAR:
    return r->base_shear;
  case MHF_TARGET_DRIFT:
    for (size_t i = 0; i < r->n; i++)
      v = fmax(v, r->drift[i]);
    return v;
  case MHF_TARGET_ZETA:
    return method == MHF_DESIGN_LINEAR ? r->zeta : NAN;
  }
  return NAN;
}

/* the peaks of m under rec into r (drifts from the rows) */
static int run_one(const mhf_design_problem *p, const mhf_model *m, const mhf_record *rec,
                   int method, mhf_design_response *r, mhf_warnings *warn, mhf_error *err) {
  mhf__run_settings s;
  mhf__run_settings_from_case(p->cs, &s);
  if (p->duration > 0)
    s.duration = p->duration;
  s.warn = warn;
  double duration = 0.0;
  mhf_history *h = NULL;
  int rc = mhf__run_duration(m, rec, &s, &duration, err);
  if (!rc)
    rc = mhf__run(m, rec, &s, duration, method, &h, err);
  if (!rc) {
    mhf_history_peaks(h, r->y, r->a, r->d, r->f);
    r->base_shear = h->peaks.base_shear;
    drifts_of(h, p->storey_heights, r->drift);
  }
  mhf_history_destroy(h);
  return rc;
}

/* A suite: every peak the median over the records (elementwise, as mhf
 * suite's statistics). The response's values are contiguous from r->y:
 * y, a, drift (n each), d, f (nd each), then the base shear apart. */
static int run_suite(const mhf_design_problem *p, const mhf_model *m, int method,
                     mhf_design_response *r, mhf_warnings *warn, mhf_error *err) {
  size_t nr = p->nrecords, nv = 3 * r->n + 2 * r->nd + 1;
  double *all = malloc((nr * nv + 2 * nr + 1) * sizeof(double));
  if (!all)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  double *x = all + nr * nv, *scratch = x + nr;
  int rc = MHF_OK;
  for (size_t k = 0; k < nr && !rc; k++) {
    rc = run_one(p, m, p->records[k], method, r, warn, err);
    if (!rc) {
      memcpy(all + k * nv, r->y, (nv - 1) * sizeof(double));
      all[k * nv + nv - 1] = r->base_shear;
    }
  }
  for (size_t v = 0; v < nv && !rc; v++) {
    for (size_t k = 0; k < nr; k++)
      x[k] = all[k * nv + v];
    mhf_suite_stat st;
    mhf_suite_statistics(x, nr, scratch, &st);
    if (v + 1 < nv)
      r->y[v] = st.median;
    else
      r->base_shear = st.median;
  }
  free(all);
  return rc;
}

/* respond: 0 = only what the target needs (zeta: no response) */
static int evaluate(const mhf_design_problem *p, double scale, int method, int respond,
                    mhf_design_response *r, mhf_warnings *warn, mhf_error *err) {
  const mhf_case *cs = p->cs;
  if (!cs->record && p->nrecords == 0)
    return mhf_error_set(err, MHF_EINPUT, cs->path,
                         cs->line_excitation > 0 ? cs->line_excitation : 1, 1,
                         "a design needs a ground excitation (the case has none)");
  if (p->target.key == MHF_TARGET_DRIFT && !p->storey_heights)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                         "--target drift needs the storey heights (--storey-heights H1,H2,...)");
  mhf_model *m = scaled_model(p, scale, err);
  if (!m)
    return err->code;
  int rc = MHF_OK;
  r->zeta = NAN;
  if (p->target.key == MHF_TARGET_ZETA || respond) {
    mhf_model *mz = mhf_model_copy(m, err);
    rc = mz ? mhf__run_zeta(mz, p->target.key == MHF_TARGET_ZETA ? p->target.index : 0, &r->zeta,
                            err)
            : err->code;
    mhf_model_destroy(mz);
  }
  if (!rc && (respond || p->target.key != MHF_TARGET_ZETA))
    rc = p->nrecords ? run_suite(p, m, method, r, warn, err)
                     : run_one(p, m, cs->record, method, r, warn, err);
  mhf_model_destroy(m);
  if (!rc) {
    r->value = value_of(p, r, method);
    if (!isfinite(r->value) && !(p->target.key == MHF_TARGET_ZETA && method != MHF_DESIGN_LINEAR))
      rc = mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the response at scale %g is not finite (%g)", scale, r->value);
  }
  return rc;
}

int mhf_design_evaluate(const mhf_design_problem *p, double scale, int method,
                        mhf_design_response *r, mhf_error *err) {
  mhf_error_clear(err);
  return evaluate(p, scale, method, 1, r, NULL, err);
}

/* g(scale) = quantity - value (falls through 0 at a design) or value -
 * quantity for zeta; *q the quantity */
typedef struct search {
  const mhf_design_problem *p;
  mhf_design_response *r;
  mhf_design_result *res;
  mhf_error *err;
} search;

static int g_of(search *S, double scale, int method, double *g, double *q) {
  int rc = evaluate(S->p, scale, method, 0, S->r, NULL, S->err);
  S->res->evaluations++;
  if (rc)
    return rc;
  *q = S->r->value;
  double v = S->p->target.value;
  *g = S->p->target.key == MHF_TARGET_ZETA ? v - *q : *q - v;
  return MHF_OK;
}

/* Illinois false position on [a, b] with g(a) > 0 >= g(b): the root */
static int bracket_root(search *S, int method, double a, double ga, double b, double gb, double tol,
                        int max_it, double *root, double *groot) {
  double v = S->p->target.value;
  int side = 0;
  for (int it = 0; it < max_it; it++) {
    if (fabs(gb) <= tol * v || b - a <= 1e-12 * fmax(b, 1e-300))
      break;
    double c = b - gb * (b - a) / (gb - ga);
    if (!(c > a && c < b))
      c = 0.5 * (a + b);
    double gc, q;
    int rc = g_of(S, c, method, &gc, &q);
    if (rc)
      return rc;
    if (gc > 0) {
      a = c, ga = gc;
      if (side == -1)
        gb *= 0.5;
      side = -1;
    } else {
      b = c, gb = gc;
      if (side == 1)
        ga *= 0.5;
      side = 1;
    }
  }
  *root = b;
  *groot = gb;
  return MHF_OK;
}

/* Scan 0 and the log grid: scales, g, quantities; reachable and monotone. */
static int scan(search *S, int method, double lock, double *sc, double *gs, double *qs) {
  mhf_design_result *res = S->res;
  res->reachable[0] = INFINITY;
  res->reachable[1] = -INFINITY;
  res->monotone = 1;
  int dir = 0;
  for (int k = 0; k <= DESIGN_SCAN; k++) {
    sc[k] =
        k == 0 ? 0.0 : lock * pow(10.0, -DESIGN_SPAN + DESIGN_SPAN * (k - 1) / (DESIGN_SCAN - 1));
    int rc = g_of(S, sc[k], method, &gs[k], &qs[k]);
    if (rc)
      return rc;
    res->reachable[0] = fmin(res->reachable[0], qs[k]);
    res->reachable[1] = fmax(res->reachable[1], qs[k]);
    if (k > 0) {
      double dq = qs[k] - qs[k - 1];
      int d = fabs(dq) <= 1e-9 * fabs(qs[k]) ? 0 : dq > 0 ? 1 : -1;
      if (d && dir && d != dir)
        res->monotone = 0;
      if (d)
        dir = d;
    }
  }
  return MHF_OK;
}

/* The smallest scale of the scan that meets the target, refined: *found 0
 * when none does (res->scale then the scan's closest). */
static int first_root(search *S, int method, const double *sc, const double *gs, const double *qs,
                      double tol, int max_it, int *found) {
  mhf_design_result *res = S->res;
  *found = 0;
  int best = 0;
  for (int k = 0; k <= DESIGN_SCAN; k++) {
    if (fabs(gs[k]) < fabs(gs[best]))
      best = k;
    if (gs[k] > 0)
      continue;
    *found = 1;
    if (k == 0) {
      res->scale = 0.0;
      res->met_at_zero = 1;
      return MHF_OK;
    }
    double root = sc[k], groot = gs[k];
    int rc =
        bracket_root(S, method, sc[k - 1], gs[k - 1], sc[k], gs[k], tol, max_it, &root, &groot);
    res->scale = root;
    return rc;
  }
  res->scale = sc[best];
  (void)qs;
  return MHF_OK;
}

/* Secant steps in log scale on the stepper's g from the linear design s0
 * (bracketed by Illinois once g changes sign). */
static int refine_nonlinear(search *S, double s0, double lock) {
  mhf_design_result *res = S->res;
  double v = S->p->target.value, g0, q;
  int rc;
  if (res->met_at_zero) {
    if ((rc = g_of(S, 0.0, MHF_DESIGN_NONLINEAR, &g0, &q)))
      return rc;
    if (g0 <= 0)
      return MHF_OK; /* met without dampers by the stepper too */
    res->met_at_zero = 0;
  }
  if (!(s0 > 0))
    s0 = lock * pow(10.0, -DESIGN_SPAN);
  if ((rc = g_of(S, s0, MHF_DESIGN_NONLINEAR, &g0, &q)))
    return rc;
  /* the slope of the linear estimate at s0, for the first step */
  double gl0, gl1, u0 = log(s0), du = 0.02;
  if ((rc = g_of(S, s0, MHF_DESIGN_LINEAR, &gl0, &q)) ||
      (rc = g_of(S, s0 * exp(du), MHF_DESIGN_LINEAR, &gl1, &q)))
    return rc;
  double slope = (gl1 - gl0) / du;
  double lo = -INFINITY, glo = 0, hi = INFINITY, ghi = 0; /* g(lo) > 0 >= g(hi), in log scale */
  double u = u0, g = g0, up = NAN, gp = NAN;
  res->scale = s0;
  res->tolerance_met = fabs(g0) / v;
  double ulock = log(lock);
  for (int runs = 1; runs < DESIGN_NL_MAX_RUNS && fabs(g) > DESIGN_NL_AIM * v; runs++) {
    if (g > 0)
      lo = u, glo = g;
    else
      hi = u, ghi = g;
    double un;
    if (isfinite(lo) && isfinite(hi))
      un = hi - ghi * (hi - lo) / (ghi - glo);
    else if (isfinite(up) && gp != g)
      un = u - g * (u - up) / (g - gp);
    else
      un = u - g / (slope < 0 ? slope : -fabs(g) / 0.1);
    if (isfinite(lo) && isfinite(hi) && !(un > fmin(lo, hi) && un < fmax(lo, hi)))
      un = 0.5 * (lo + hi);
    if (!isfinite(un))
      break;
    un = fmin(un, ulock);
    un = fmax(un, u - 2.0);
    un = fmin(un, u + 2.0);
    up = u, gp = g;
    u = un;
    if ((rc = g_of(S, exp(u), MHF_DESIGN_NONLINEAR, &g, &q)))
      return rc;
    if (fabs(g) < res->tolerance_met * v) {
      res->scale = exp(u);
      res->tolerance_met = fabs(g) / v;
    }
  }
  return MHF_OK;
}

int mhf_design_solve(const mhf_design_problem *p, int method, mhf_design_result *res,
                     mhf_error *err) {
  mhf_error_clear(err);
  memset(res, 0, sizeof *res);
  res->scale = NAN;
  res->achieved_linear = res->achieved_nonlinear = NAN;
  const mhf_model *m0 = p->cs->model;
  mhf_design_response *r = mhf_design_response_create(m0->n, m0->nd, err);
  if (!r)
    return err->code;
  search S = {p, r, res, err};
  double sc[DESIGN_SCAN + 1], gs[DESIGN_SCAN + 1], qs[DESIGN_SCAN + 1];
  double lock = mhf_design_lock_scale(m0, p->shape);
  res->lock_scale = lock;
  int rc = MHF_OK, found = 0;
  if (!(lock > 0))
    rc = mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                       "no mhf damper can lock (zero friction or rows): nothing to design");
  int nl = method == MHF_DESIGN_NONLINEAR && p->target.key != MHF_TARGET_ZETA;
  if (!rc)
    rc = scan(&S, MHF_DESIGN_LINEAR, lock, sc, gs, qs);
  if (!rc)
    rc = first_root(&S, MHF_DESIGN_LINEAR, sc, gs, qs, DESIGN_LINEAR_TOL, DESIGN_LINEAR_MAX_IT,
                    &found);
  if (!rc && nl && found)
    rc = refine_nonlinear(&S, res->scale, lock);
  if (!rc && nl && (!found || !(res->tolerance_met <= DESIGN_NL_ACCEPT))) {
    /* the linear estimate cannot reach the target, or the secant steps
     * from its design did not settle (the stepper's response need not be
     * smooth in the factor): the stepper's own scan and first bracket */
    res->met_at_zero = 0;
    if (!(rc = scan(&S, MHF_DESIGN_NONLINEAR, lock, sc, gs, qs)))
      rc = first_root(&S, MHF_DESIGN_NONLINEAR, sc, gs, qs, DESIGN_NL_AIM, DESIGN_NL_MAX_RUNS,
                      &found);
  }
  if (!rc) {
    double s = res->scale;
    if (!(rc = evaluate(p, s, MHF_DESIGN_LINEAR, 0, r, &res->warnings, err)))
      res->achieved_linear = r->value;
    res->evaluations++;
    if (!rc && p->target.key != MHF_TARGET_ZETA) {
      if (!(rc = evaluate(p, s, MHF_DESIGN_NONLINEAR, 0, r, &res->warnings, err)))
        res->achieved_nonlinear = r->value;
      res->evaluations++;
    }
    if (nl && !rc && found) {
      res->tolerance_met = fabs(res->achieved_nonlinear - p->target.value) / p->target.value;
      found = res->tolerance_met <= DESIGN_NL_ACCEPT ||
              (res->met_at_zero && res->achieved_nonlinear <= p->target.value);
    }
    res->feasible = found;
  }
  mhf_design_response_destroy(r);
  return rc;
}
