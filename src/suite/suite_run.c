/* suite_run.c - one run of a record suite (mhf/suite.h): the record at an
 * intensity, the response duration, the case or its baseline solved as
 * `mhf run` solves a case (linear: E8-E10 through the FFT with the
 * amplitude iteration of coulomb dampers; nonlinear: the stepper of
 * MODEL.md 1-2), then the run's peaks and RMS values. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/linear_iter.h"
#include "mhf/response.h"
#include "mhf/stepper.h"
#include "mhf/suite.h"

#ifndef MHF_VERSION
#define MHF_VERSION "unknown"
#endif

/* One solver set: the plans of one case (the suite's case, its baseline). */
typedef struct solver_set {
  const mhf_case *cs; /* borrowed */
  const mhf_model *m; /* the model solved (cs->model or the uncontrolled copy) */
  mhf_linear *lin;    /* linear plan (NULL when not asked for or not supported) */
  size_t lin_nwarn;   /* warnings of the plan's creation, kept run after run */
  mhf_error lin_err;  /* why there is no linear plan (code MHF_OK: not asked for) */
  mhf_stepper *st;    /* nonlinear stepper (NULL when not asked for) */
  int off;            /* the uncontrolled baseline (every damper off) */
} solver_set;

struct mhf_suite_plan {
  const mhf_suite *s; /* borrowed */
  const mhf_case *cs; /* borrowed */
  mhf_suite_layout lay;
  double *mr;          /* n: M r (base shear V = mr^T a) */
  double rmr;          /* r^T M r */
  mhf_linear *lin_dur; /* its plan */
  mhf_model *m_off;    /* the case with every damper off: the uncontrolled baseline */
  solver_set set[3];   /* the case, the uncontrolled baseline, a baseline case */
};

enum { SET_CASE = 0, SET_OFF = 1, SET_BASE = 2 };

static const char *const method_names[] = {"baseline", "baseline_linear", "baseline_nonlinear",
                                           "linear", "nonlinear"};
static const char *const key_names[] = {"displacement",       "absolute_acceleration",
                                        "damper_deformation", "damper_force",
                                        "base_shear",         "drift"};

const char *mhf_suite_method_name(mhf_suite_method m) {
  return (unsigned)m < MHF_SUITE_NMETHODS ? method_names[m] : "unknown";
}

const char *mhf_suite_key_name(mhf_suite_key k) {
  return (unsigned)k < MHF_SUITE_NKEYS ? key_names[k] : "unknown";
}

size_t mhf_suite_methods(const mhf_suite *s, int linear, int nonlinear, mhf_suite_method *out) {
  size_t k = 0;
  if (s->baseline == MHF_SUITE_BASELINE_UNCONTROLLED)
    out[k++] = MHF_SUITE_BASELINE;
  if (s->baseline == MHF_SUITE_BASELINE_CASE && linear)
    out[k++] = MHF_SUITE_BASELINE_LINEAR;
  if (s->baseline == MHF_SUITE_BASELINE_CASE && nonlinear)
    out[k++] = MHF_SUITE_BASELINE_NONLINEAR;
  if (linear)
    out[k++] = MHF_SUITE_LINEAR;
  if (nonlinear)
    out[k++] = MHF_SUITE_NONLINEAR;
  return k;
}

int mhf_suite_baseline_of(const mhf_suite *s, mhf_suite_method m) {
  if (m != MHF_SUITE_LINEAR && m != MHF_SUITE_NONLINEAR)
    return -1;
  if (s->baseline == MHF_SUITE_BASELINE_UNCONTROLLED)
    return MHF_SUITE_BASELINE;
  if (s->baseline == MHF_SUITE_BASELINE_CASE)
    return m == MHF_SUITE_LINEAR ? MHF_SUITE_BASELINE_LINEAR : MHF_SUITE_BASELINE_NONLINEAR;
  return -1;
}

void mhf_suite_layout_make(mhf_suite_layout *lay, size_t n, size_t nd, int drifts) {
  size_t len[MHF_SUITE_NKEYS] = {n, n, nd, nd, 1, drifts ? n : 0};
  lay->n = n, lay->nd = nd, lay->nv = 0;
  for (int k = 0; k < MHF_SUITE_NKEYS; k++) {
    lay->off[k] = lay->nv;
    lay->len[k] = len[k];
    lay->nv += len[k];
  }
}

/* ---- plans ---- */

static void set_destroy(solver_set *x) {
  mhf_linear_destroy(x->lin);
  mhf_stepper_destroy(x->st);
}

/* The plans of one case as cli/run.c makes them. A linear plan the model
 * does not support is not an error here: its runs are error rows. */
static int set_create(solver_set *x, const mhf_case *cs, const mhf_model *m, int linear,
                      int nonlinear, mhf_error *err) {
  memset(x, 0, sizeof *x);
  x->cs = cs, x->m = m;
  if (linear) {
    mhf_linear_options lo;
    mhf_linear_options_from_case(cs, &lo);
    x->lin = mhf_linear_create(m, &lo, &x->lin_err);
    if (!x->lin && x->lin_err.code != MHF_EUNSUPPORTED)
      return mhf_error_set(err, x->lin_err.code, cs->path,
                           x->lin_err.line ? x->lin_err.line : cs->line_dampers, 1, "%s",
                           x->lin_err.message);
    if (x->lin)
      x->lin_nwarn = x->lin->warnings.n;
  }
  if (nonlinear) {
    mhf_stepper_options so = {.dt = cs->dt,
                              .output_dt = cs->output_dt,
                              .reduced = cs->stepper_reduced,
                              .path = cs->stepper_path};
    x->st = mhf_stepper_create(m, &so, err);
    if (!x->st)
      return err ? err->code : MHF_EINPUT;
  }
  return MHF_OK;
}

static int plan_models(mhf_suite_plan *p, mhf_error *err) {
  const mhf_model *m = p->cs->model;
  size_t n = m->n;
  if (!(p->mr = calloc(n, sizeof(double))))
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  for (size_t i = 0; i < n; i++) {
    for (size_t j = 0; j < n; j++)
      p->mr[i] += m->M[i + j * n] * m->r[j];
    p->rmr += m->r[i] * p->mr[i];
  }
  if (!(p->m_off = mhf_model_copy(m, err)))
    return err ? err->code : MHF_ENOMEM;
  for (size_t j = 0; j < m->nd; j++)
    p->m_off->dampers[j].law = MHF_LAW_OFF;
  /* the plan of the default duration: coulomb dampers do not count */
  mhf_linear_options lo = {.kind = p->cs->linearization, .coulomb_off = 1};
  p->lin_dur = mhf_linear_create(m, &lo, err);
  return p->lin_dur ? MHF_OK : (err ? err->code : MHF_EINPUT);
}

mhf_suite_plan *mhf_suite_plan_create(const mhf_suite *s, const mhf_case *cs, const mhf_case *bcs,
                                      int linear, int nonlinear, mhf_error *err) {
  mhf_suite_plan *p = calloc(1, sizeof *p);
  if (!p) {
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    return NULL;
  }
  p->s = s, p->cs = cs;
  mhf_suite_layout_make(&p->lay, cs->model->n, cs->model->nd, s->storey_heights != NULL);
  int rc = plan_models(p, err);
  if (!rc)
    rc = set_create(&p->set[SET_CASE], cs, cs->model, linear, nonlinear, err);
  if (!rc && s->baseline == MHF_SUITE_BASELINE_UNCONTROLLED) {
    rc = set_create(&p->set[SET_OFF], cs, p->m_off, 1, 0, err);
    p->set[SET_OFF].off = 1;
  }
  if (!rc && s->baseline == MHF_SUITE_BASELINE_CASE) {
    if (!bcs || bcs->model->n != cs->model->n || bcs->model->nd != cs->model->nd)
      rc = mhf_error_set(err, MHF_EINPUT, s->path, s->line_baseline, 1,
                         "the baseline case must have the case's %zu DOFs and %zu dampers (the "
                         "outputs share their columns)",
                         cs->model->n, cs->model->nd);
    else
      rc = set_create(&p->set[SET_BASE], bcs, bcs->model, linear, nonlinear, err);
  }
  if (rc) {
    mhf_suite_plan_destroy(p);
    return NULL;
  }
  return p;
}

void mhf_suite_plan_destroy(mhf_suite_plan *p) {
  if (!p)
    return;
  for (int k = 0; k < 3; k++)
    set_destroy(&p->set[k]);
  mhf_linear_destroy(p->lin_dur);
  mhf_model_destroy(p->m_off);
  free(p->mr);
  free(p);
}

const mhf_suite_layout *mhf_suite_plan_layout(const mhf_suite_plan *p) {
  return &p->lay;
}

double mhf_suite_plan_rmr(const mhf_suite_plan *p) {
  return p->rmr;
}

/* ---- records and durations ---- */

int mhf_suite_record_load(const mhf_suite *s, size_t k, double x, const char *const *dirs,
                          size_t ndirs, mhf_record **out, mhf_error *err) {
  const mhf_suite_record *r = &s->records[k];
  mhf_error e2;
  mhf_error_clear(&e2);
  *out = NULL;
  int rc;
  if (r->synthetic) {
    mhf_synthetic p = r->synth;
    p.pga *= x;
    rc = mhf_record_synthetic(&p, out, &e2);
    if (rc)
      return mhf_error_set(err, rc, r->where, r->line, r->col, "record %s: %s", r->name,
                           e2.message);
    return MHF_OK;
  }
  char path[MHF_RECORD_PATH_MAX];
  rc = mhf_record_resolve(r->record, s->dir, dirs, ndirs, path, sizeof path, &e2);
  if (rc)
    return mhf_error_set(err, rc, r->where, r->line, r->col, "record %s: %s", r->name, e2.message);
  mhf_record_options o = r->opt;
  o.scale = (o.scale != 0 ? o.scale : 1.0) * x;
  rc = mhf_record_read(path, &o, out, &e2);
  if (rc == MHF_OK)
    return MHF_OK;
  if (e2.file[0] && e2.line > 0)
    return mhf_error_set(err, rc, e2.file, e2.line, e2.col, "%s", e2.message);
  return mhf_error_set(err, rc, r->where, r->line, r->col, "record %s (%s): %s", r->name, path,
                       e2.message);
}

int mhf_suite_duration(mhf_suite_plan *p, const mhf_record *rec, double *duration, mhf_error *err) {
  (void)err;
  if (p->s->duration > 0)
    *duration = p->s->duration;
  else if (p->cs->duration > 0)
    *duration = p->cs->duration;
  else
    *duration = mhf_default_duration(p->lin_dur, rec);
  return MHF_OK;
}

/* ---- a run ---- */

/* An input error the library could not place is put at the case line it
 * comes from (as mhf run does). */
static int place(mhf_error *err, const mhf_case *cs, long line) {
  if (err && !err->file[0] && (err->code == MHF_EINPUT || err->code == MHF_EUNSUPPORTED)) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    mhf_error_set(err, err->code, cs->path, line > 0 ? line : 1, 1, "%s", msg);
  }
  return err ? err->code : MHF_EINTERNAL;
}

/* The uncontrolled baseline's damper columns, not solved for: d = L y from
 * the rows (the dampers are off: f = 0), their peaks from the rows. */
static void off_dampers(const mhf_model *m, mhf_history *h) {
  size_t n = h->n, nd = h->nd;
  for (size_t j = 0; j < nd; j++) {
    const double *Lj = m->dampers[j].L;
    double pk = 0.0, tpk = 0.0;
    for (size_t k = 0; k < h->nt; k++) {
      double d = 0.0;
      for (size_t i = 0; i < n; i++)
        d += Lj[i] * h->y[k * n + i];
      h->d[k * nd + j] = d;
      h->f[k * nd + j] = 0.0;
      if (fabs(d) > pk)
        pk = fabs(d), tpk = (double)k * h->dt;
    }
    h->peaks.d[j] = pk, h->peaks.t_d[j] = tpk;
    h->peaks.f[j] = 0.0, h->peaks.t_f[j] = 0.0;
  }
}

static int run_linear(solver_set *x, const mhf_record *rec, double duration, mhf_warnings *warn,
                      mhf_history **h, mhf_error *err) {
  const mhf_case *cs = x->cs;
  if (!x->lin)
    return mhf_error_set(err, x->lin_err.code ? x->lin_err.code : MHF_EUNSUPPORTED, cs->path,
                         cs->line_dampers > 0 ? cs->line_dampers : 1, 1, "%s",
                         x->lin_err.code ? x->lin_err.message : "no linear plan");
  x->lin->warnings.n = x->lin_nwarn; /* this run's warnings only */
  /* the uncontrolled baseline: its dampers are off, and their deformations
   * L y are cheaper from the rows than as channels of the response */
  static const size_t no_damper[1] = {0};
  int off = x->off;
  mhf_response_options ro = {.duration = duration,
                             .pad = cs->pad,
                             .dt = rec->dt,
                             .solver = cs->solver,
                             .dampers = off ? no_damper : NULL,
                             .ndampers = 0};
  mhf_linear_iteration it;
  mhf_linear_iteration_from_case(cs, &it);
  mhf_response_info ri;
  memset(&ri, 0, sizeof ri);
  mhf_linear_iteration_info ii;
  int rc = mhf_linear_iterate(x->lin, rec, cs->has_initial ? cs->y0 : NULL,
                              cs->has_initial ? cs->v0 : NULL, &ro, &it, h, &ri, &ii, err);
  if (rc) {
    if (rc == MHF_ESINGULAR && err->detail == MHF_DETAIL_FREE_FLOATING) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err->message);
      mhf_error_set(err, MHF_EINPUT, cs->path, cs->line_stiffness, 1, "%s", msg);
    }
    return place(err, cs, cs->line_analysis);
  }
  if (!isfinite(ri.padding_energy_fraction))
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the linear response overflowed: its energy is not finite");
  for (size_t k = 0; warn && k < x->lin->warnings.n; k++) /* the plan's, then the responses' */
    mhf_warnings_add(warn, "%s", x->lin->warnings.text[k]);
  for (size_t k = 0; warn && k < ri.warnings.n; k++)
    mhf_warnings_add(warn, "%s", ri.warnings.text[k]);
  if (off)
    off_dampers(x->m, *h);
  return MHF_OK;
}

static int run_nonlinear(solver_set *x, const mhf_record *rec, double duration, mhf_warnings *warn,
                         mhf_history **h, mhf_error *err) {
  const mhf_case *cs = x->cs;
  mhf_excitation ex = {rec->a, rec->npts, rec->dt};
  mhf_stepper_stats st;
  memset(&st, 0, sizeof st);
  int rc = mhf_stepper_run(x->st, &ex, cs->has_initial ? cs->y0 : NULL,
                           cs->has_initial ? cs->v0 : NULL, duration, h, &st, err);
  if (rc)
    return place(err, cs, cs->line_analysis);
  double en[] = {st.energy_input,    st.energy_kinetic, st.energy_strain,
                 st.energy_inherent, st.energy_dampers, st.energy_balance_error};
  for (int k = 0; k < 6; k++)
    if (!isfinite(en[k]))
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "the nonlinear response overflowed: its energy is not finite");
  if (st.energy_balance_error > 1e-3 && warn)
    mhf_warnings_add(warn,
                     "the nonlinear energy balance error is %.3g (above 1e-3): try a smaller "
                     "analysis.dt",
                     st.energy_balance_error);
  return MHF_OK;
}

/* The largest |x_k| of a sampled series, refined by the parabola through
 * the largest sample and its neighbours when its vertex lies between
 * them (the continuous peak is at least the largest sample). */
static double refined_peak(double xm, double x0, double xp) {
  double best = fabs(x0);
  double den = xm - 2.0 * x0 + xp;
  if (den != 0.0) {
    double u = 0.5 * (xm - xp) / den; /* vertex at k + u */
    if (u > -1.0 && u < 1.0) {
      double v = fabs(x0 - 0.25 * (xm - xp) * u);
      if (v > best && v <= 2.0 * best)
        best = v;
    }
  }
  return best;
}

/* drifts (peak and RMS) of a history: (y_k - y_(k-1)) / h_k, y_0 = 0 */
static void drift_values(const mhf_history *h, const double *hk, double *peak, double *rms) {
  size_t n = h->n, nt = h->nt;
  double span = nt > 1 ? (double)(nt - 1) * h->dt : 0.0;
  for (size_t k = 0; k < n; k++) {
    size_t best = 0;
    double bv = -1.0, acc = 0.0;
    for (size_t t = 0; t < nt; t++) {
      const double *y = h->y + t * n;
      double d = (y[k] - (k ? y[k - 1] : 0.0)) / hk[k];
      double w = t == 0 || t + 1 == nt ? 0.5 : 1.0;
      acc += w * d * d;
      if (fabs(d) > bv || isnan(d)) {
        bv = isnan(d) ? NAN : fabs(d);
        best = t;
        if (isnan(d))
          break;
      }
    }
    double pk = bv;
    if (isfinite(bv) && best > 0 && best + 1 < nt) {
      const double *a = h->y + (best - 1) * n, *b = a + n, *c = b + n;
      double dm = (a[k] - (k ? a[k - 1] : 0.0)) / hk[k];
      double d0 = (b[k] - (k ? b[k - 1] : 0.0)) / hk[k];
      double dp = (c[k] - (k ? c[k - 1] : 0.0)) / hk[k];
      pk = refined_peak(dm, d0, dp);
    }
    peak[k] = pk;
    rms[k] = span > 0 ? sqrt(acc * h->dt / span) : fabs(nt ? h->y[k] : 0.0);
  }
}

/* sqrt((1/T) int x^2 dt) by the trapezoid over rows, x = column c of a
 * time-major array of m columns */
static double rms_col(const double *x, size_t nt, size_t m, size_t c) {
  if (nt < 2)
    return nt ? fabs(x[c]) : 0.0;
  double acc = 0.5 * (x[c] * x[c] + x[(nt - 1) * m + c] * x[(nt - 1) * m + c]);
  for (size_t t = 1; t + 1 < nt; t++)
    acc += x[t * m + c] * x[t * m + c];
  return sqrt(acc / (double)(nt - 1));
}

static void values(mhf_suite_plan *p, mhf_history *h, double *peak, double *rms) {
  const mhf_suite_layout *L = &p->lay;
  size_t n = h->n, nd = h->nd, nt = h->nt;
  if (h->peaks.continuous < 0)
    mhf_history_sample_peaks(h, p->mr);
  mhf_history_peaks(h, peak + L->off[0], peak + L->off[1], peak + L->off[2], peak + L->off[3]);
  peak[L->off[MHF_SUITE_BASE_SHEAR]] = h->peaks.base_shear;
  for (size_t i = 0; i < n; i++) {
    rms[L->off[0] + i] = rms_col(h->y, nt, n, i);
    rms[L->off[1] + i] = rms_col(h->a, nt, n, i);
  }
  for (size_t j = 0; j < nd; j++) {
    rms[L->off[2] + j] = rms_col(h->d, nt, nd, j);
    rms[L->off[3] + j] = rms_col(h->f, nt, nd, j);
  }
  double acc = 0.0;
  for (size_t t = 0; t < nt; t++) {
    double v = 0.0;
    for (size_t i = 0; i < n; i++)
      v += p->mr[i] * h->a[t * n + i];
    acc += (t == 0 || t + 1 == nt ? 0.5 : 1.0) * v * v;
  }
  rms[L->off[MHF_SUITE_BASE_SHEAR]] =
      nt > 1 ? sqrt(acc / (double)(nt - 1)) : (nt ? sqrt(2.0 * acc) : 0.0);
  if (L->len[MHF_SUITE_DRIFT])
    drift_values(h, p->s->storey_heights, peak + L->off[MHF_SUITE_DRIFT],
                 rms + L->off[MHF_SUITE_DRIFT]);
}

int mhf_suite_run(mhf_suite_plan *p, mhf_suite_method m, const mhf_record *rec, double duration,
                  double *peak, double *rms, mhf_warnings *warn, mhf_history **hist,
                  mhf_error *err) {
  mhf_history *h = NULL;
  if (hist)
    *hist = NULL;
  solver_set *x = m == MHF_SUITE_BASELINE ? &p->set[SET_OFF]
                  : m == MHF_SUITE_BASELINE_LINEAR || m == MHF_SUITE_BASELINE_NONLINEAR
                      ? &p->set[SET_BASE]
                      : &p->set[SET_CASE];
  int lin = m == MHF_SUITE_BASELINE || m == MHF_SUITE_BASELINE_LINEAR || m == MHF_SUITE_LINEAR;
  if (!lin && !x->st)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "the plan has no stepper for %s",
                         mhf_suite_method_name(m));
  int rc = lin ? run_linear(x, rec, duration, warn, &h, err)
               : run_nonlinear(x, rec, duration, warn, &h, err);
  if (rc) {
    mhf_history_destroy(h);
    return rc;
  }
  values(p, h, peak, rms);
  for (size_t k = 0; k < p->lay.nv; k++)
    if (!isfinite(peak[k]) || !isfinite(rms[k])) {
      mhf_history_destroy(h);
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "the %s response overflowed (a peak is not finite): the excitation "
                           "is too large for double precision",
                           lin ? "linear" : "nonlinear");
    }
  if (hist)
    *hist = h;
  else
    mhf_history_destroy(h);
  return MHF_OK;
}

/* ---- hashes ---- */

uint64_t mhf_suite_hash(uint64_t h, const void *data, size_t len) {
  const unsigned char *b = data;
  for (size_t i = 0; i < len; i++) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

uint64_t mhf_suite_run_hash(uint64_t case_hash, const mhf_record *rec, double intensity,
                            mhf_suite_method m, double duration) {
  uint64_t h = mhf_suite_hash(case_hash, MHF_VERSION, sizeof MHF_VERSION);
  uint64_t npts = rec->npts;
  int mi = (int)m;
  h = mhf_suite_hash(h, &npts, sizeof npts);
  h = mhf_suite_hash(h, &rec->dt, sizeof rec->dt);
  h = mhf_suite_hash(h, rec->a, rec->npts * sizeof(double));
  h = mhf_suite_hash(h, &intensity, sizeof intensity);
  h = mhf_suite_hash(h, &mi, sizeof mi);
  return mhf_suite_hash(h, &duration, sizeof duration);
}
