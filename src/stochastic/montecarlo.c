/* montecarlo.c - the Monte Carlo check of the RVT (mhf/stochastic.h,
 * docs/stochastic.md): stationary motions drawn from the PSD, run through
 * the equivalent linear system (FFT) and the nonlinear stepper, their rms
 * and peaks after the start-up transient. A small driver of its own (one
 * suite of synthetic motions); threads share nothing but the model and the
 * PSD, each has its own plans. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/response.h"
#include "mhf/stochastic.h"

/* Transient: this many time constants 1 / (zeta omega) of the least damped
 * mode (the start-from-rest deficit of the variance is e^{-2 x 5} = 5e-5). */
#define MC_TRANSIENT_TAU 5.0
#define MC_TRANSIENT_MAX 200.0
/* pi / dt at least this many times the highest frequency of interest. */
#define MC_NYQUIST_FACTOR 8.0
#define MC_DT_MAX 0.01

int mhf_synthetic_from_psd(const mhf_psd *psd, double duration, double dt, uint64_t seed,
                           mhf_synthetic *out, mhf_error *err) {
  mhf_synthetic_defaults(out);
  out->duration = duration;
  out->dt = dt;
  out->seed = seed;
  out->envelope = MHF_ENVELOPE_NONE;
  switch (psd->model) {
  case MHF_PSD_KANAI_TAJIMI:
  case MHF_PSD_CLOUGH_PENZIEN:
    if (psd->cutoff > 0)
      return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                           "synthetic motions of a %s PSD with a cutoff are not supported (the "
                           "filters have no cutoff)",
                           mhf_psd_model_name(psd->model));
    out->model =
        psd->model == MHF_PSD_KANAI_TAJIMI ? MHF_SYNTH_KANAI_TAJIMI : MHF_SYNTH_CLOUGH_PENZIEN;
    out->S0 = psd->S0;
    out->omega_g = psd->omega_g;
    out->zeta_g = psd->zeta_g;
    out->omega_f = psd->omega_f;
    out->zeta_f = psd->zeta_f;
    break;
  case MHF_PSD_WHITE:
    out->model = MHF_SYNTH_WHITE;
    out->S0 = psd->S0;
    out->cutoff = psd->cutoff;
    break;
  case MHF_PSD_TABLE:
  case MHF_PSD_RECORD:
    out->model = MHF_SYNTH_TABLE;
    out->pga = 0;
    out->ntab = psd->ntab;
    out->tab_w = psd->tab_w;
    out->tab_phi = psd->tab_phi;
    break;
  }
  double up = mhf_psd_upper(psd);
  if (isfinite(up) && up > M_PI / dt * (1.0 + 1e-12) && psd->model == MHF_PSD_WHITE)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "the PSD's cutoff %g rad/s is above the Nyquist frequency pi/dt = %g "
                         "rad/s of the motions",
                         up, M_PI / dt);
  return MHF_OK;
}

static double auto_dt(const mhf_linear *L, const mhf_psd *psd) {
  double w = 0;
  for (size_t r = 0; r < L->n; r++)
    w = fmax(w, sqrt(fmax(L->modes->omega2[r], 0.0)));
  if (psd->model == MHF_PSD_KANAI_TAJIMI || psd->model == MHF_PSD_CLOUGH_PENZIEN)
    w = fmax(w, psd->omega_g);
  if (psd->model == MHF_PSD_CLOUGH_PENZIEN)
    w = fmax(w, psd->omega_f);
  double dt = MC_DT_MAX;
  while (M_PI / dt < MC_NYQUIST_FACTOR * w && dt > 1e-6)
    dt *= 0.5;
  double up = mhf_psd_upper(psd);
  while (isfinite(up) && M_PI / dt < up && dt > 1e-6)
    dt *= 0.5;
  return dt;
}

typedef struct mc_shared {
  const mhf_model *m;
  const mhf_psd *psd;
  const mhf_montecarlo_options *opt;
  mhf_montecarlo *mc;
  double *Mr;
  atomic_size_t next;
  atomic_int failed;
  pthread_mutex_t lock;
  mhf_error *err; /* the first error, under lock */
} mc_shared;

/* rms and peak of every output over the rows at t >= t0 (and the
 * solver's continuous peak when it lies there) */
static void window_stats(const mhf_history *h, const double *Mr, double t0, size_t nout,
                         double *rms, double *peak) {
  size_t n = h->n, nd = h->nd, k0 = (size_t)ceil(t0 / h->dt - 1e-9), cnt = 0;
  memset(rms, 0, nout * sizeof(double));
  memset(peak, 0, nout * sizeof(double));
  for (size_t k = k0; k < h->nt; k++, cnt++) {
    const double *y = h->y + k * n, *a = h->a + k * n, *d = h->d + k * nd, *f = h->f + k * nd;
    double V = 0;
    for (size_t i = 0; i < n; i++) {
      rms[i] += y[i] * y[i];
      rms[n + i] += a[i] * a[i];
      peak[i] = fmax(peak[i], fabs(y[i]));
      peak[n + i] = fmax(peak[n + i], fabs(a[i]));
      V += Mr[i] * a[i];
    }
    for (size_t j = 0; j < nd; j++) {
      rms[2 * n + j] += d[j] * d[j];
      rms[2 * n + nd + j] += f[j] * f[j];
      peak[2 * n + j] = fmax(peak[2 * n + j], fabs(d[j]));
      peak[2 * n + nd + j] = fmax(peak[2 * n + nd + j], fabs(f[j]));
    }
    rms[nout - 1] += V * V;
    peak[nout - 1] = fmax(peak[nout - 1], fabs(V));
  }
  for (size_t o = 0; o < nout; o++)
    rms[o] = cnt ? sqrt(rms[o] / (double)cnt) : NAN;
  const mhf_peaks *p = &h->peaks;
  if (!p->continuous)
    return;
  for (size_t i = 0; i < n; i++) {
    if (p->t_y[i] >= t0)
      peak[i] = fmax(peak[i], p->y[i]);
    if (p->t_a[i] >= t0)
      peak[n + i] = fmax(peak[n + i], p->a[i]);
  }
  for (size_t j = 0; j < nd; j++) {
    if (p->t_d[j] >= t0)
      peak[2 * n + j] = fmax(peak[2 * n + j], p->d[j]);
    if (p->t_f[j] >= t0)
      peak[2 * n + nd + j] = fmax(peak[2 * n + nd + j], p->f[j]);
  }
  if (p->t_base_shear >= t0)
    peak[nout - 1] = fmax(peak[nout - 1], p->base_shear);
}

static void mc_fail(mc_shared *s, const mhf_error *e, uint64_t seed) {
  pthread_mutex_lock(&s->lock);
  if (!atomic_load(&s->failed)) {
    mhf_error_set(s->err, e->code, e->file[0] ? e->file : NULL, e->line, e->col,
                  "Monte Carlo run with seed %llu: %s", (unsigned long long)seed, e->message);
    atomic_store(&s->failed, 1);
  }
  pthread_mutex_unlock(&s->lock);
}

/* One run: the motion, the two methods, the statistics into the run's rows. */
static int mc_one(mc_shared *s, size_t k, mhf_linear *L, mhf_stepper *st, mhf_error *e) {
  mhf_montecarlo *mc = s->mc;
  uint64_t seed = mc->first_seed + k;
  mhf_synthetic sp;
  int rc = mhf_synthetic_from_psd(s->psd, mc->transient + mc->duration, mc->dt, seed, &sp, e);
  mhf_record *rec = NULL;
  if (!rc)
    rc = mhf_record_synthetic(&sp, &rec, e);
  size_t no = mc->nout;
  double T = rec ? (double)rec->npts * rec->dt : 0.0;
  if (!rc && L) {
    mhf_response_options ro = {.duration = T, .pad = -1.0};
    mhf_history *h = NULL;
    rc = mhf_linear_response(L, rec, NULL, NULL, &ro, &h, NULL, e);
    if (!rc) {
      window_stats(h, s->Mr, mc->transient, no, mc->linear.rms + k * no, mc->linear.peaks + k * no);
    }
    mhf_history_destroy(h);
  }
  if (!rc && st) {
    mhf_excitation ex = {rec->a, rec->npts, rec->dt};
    mhf_history *h = NULL;
    rc = mhf_stepper_run(st, &ex, NULL, NULL, T, &h, NULL, e);
    if (!rc) {
      window_stats(h, s->Mr, mc->transient, no, mc->nonlinear.rms + k * no,
                   mc->nonlinear.peaks + k * no);
    }
    mhf_history_destroy(h);
  }
  mhf_record_destroy(rec);
  if (rc)
    mc_fail(s, e, seed);
  return rc;
}

static void *mc_thread(void *arg) {
  mc_shared *s = arg;
  mhf_error e;
  mhf_error_clear(&e);
  mhf_linear *L = NULL;
  mhf_stepper *st = NULL;
  if (s->opt->linear && !(L = mhf_linear_create(s->m, &s->opt->linear_options, &e)))
    mc_fail(s, &e, 0);
  mhf_stepper_options so = s->opt->stepper;
  so.progress = NULL;
  so.progress_user = NULL;
  if (!atomic_load(&s->failed) && s->opt->nonlinear && !(st = mhf_stepper_create(s->m, &so, &e)))
    mc_fail(s, &e, 0);
  while (!atomic_load(&s->failed)) {
    size_t k = atomic_fetch_add(&s->next, 1);
    if (k >= s->mc->runs || mc_one(s, k, L, st, &e))
      break;
  }
  mhf_linear_destroy(L);
  mhf_stepper_destroy(st);
  return NULL;
}

static int stats_alloc(mhf_montecarlo_stats *x, size_t runs, size_t nout) {
  x->rms_mean = calloc(4 * nout + 2 * runs * nout, sizeof(double));
  if (!x->rms_mean)
    return -1;
  x->rms_stderr = x->rms_mean + nout;
  x->peak_mean = x->rms_stderr + nout;
  x->peak_stderr = x->peak_mean + nout;
  x->rms = x->peak_stderr + nout;
  x->peaks = x->rms + runs * nout;
  return 0;
}

/* mean and standard error of the mean over the runs of column o */
static void mean_stderr(const double *v, size_t runs, size_t nout, size_t o, double *mean,
                        double *se) {
  double s = 0, q = 0;
  for (size_t k = 0; k < runs; k++)
    s += v[k * nout + o];
  double mu = s / (double)runs;
  for (size_t k = 0; k < runs; k++)
    q += (v[k * nout + o] - mu) * (v[k * nout + o] - mu);
  *mean = mu;
  *se = runs > 1 ? sqrt(q / (double)(runs - 1) / (double)runs) : NAN;
}

static void stats_finish(mhf_montecarlo_stats *x, size_t runs, size_t nout) {
  for (size_t o = 0; o < nout; o++) {
    mean_stderr(x->rms, runs, nout, o, &x->rms_mean[o], &x->rms_stderr[o]);
    mean_stderr(x->peaks, runs, nout, o, &x->peak_mean[o], &x->peak_stderr[o]);
  }
}

void mhf_montecarlo_destroy(mhf_montecarlo *mc) {
  if (!mc)
    return;
  free(mc->linear.rms_mean);
  free(mc->nonlinear.rms_mean);
  free(mc);
}

/* the automatic transient and step, from a plan of the equivalent system */
static int mc_setup(const mhf_model *m, const mhf_psd *psd, const mhf_montecarlo_options *opt,
                    mhf_montecarlo *mc, mhf_error *err) {
  mhf_linear *L = mhf_linear_create(m, &opt->linear_options, err);
  if (!L)
    return err ? err->code : MHF_ENUMERIC;
  mc->dt = opt->dt > 0 ? opt->dt : auto_dt(L, psd);
  if (opt->transient >= 0)
    mc->transient = opt->transient;
  else {
    double sigma = mhf_linear_decay_min(L, NULL);
    mc->transient = sigma > 0 ? fmin(MC_TRANSIENT_TAU / sigma, MC_TRANSIENT_MAX) : MC_TRANSIENT_MAX;
    if (!(sigma > 0) || MC_TRANSIENT_TAU / sigma > MC_TRANSIENT_MAX)
      mhf_warnings_add(&mc->warnings,
                       "the least damped mode decays slowly (rate %g 1/s): the transient "
                       "discarded is capped at %g s",
                       sigma, MC_TRANSIENT_MAX);
  }
  mhf_linear_destroy(L);
  mhf_synthetic sp; /* whether the PSD can be drawn at all, before any run */
  return mhf_synthetic_from_psd(psd, mc->transient + mc->duration, mc->dt, 1, &sp, err);
}

int mhf_montecarlo_run(const mhf_model *m, const mhf_psd *psd, const mhf_montecarlo_options *opt,
                       mhf_montecarlo **out, mhf_error *err) {
  if (!m || !psd || !opt || !out)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_montecarlo_run: NULL argument");
  *out = NULL;
  if (opt->runs < 2)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                         "the Monte Carlo check needs at least 2 runs");
  int rc = mhf_psd_validate(psd, err);
  if (rc)
    return rc;
  mhf_montecarlo *mc = calloc(1, sizeof *mc);
  if (!mc)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  mc->runs = opt->runs;
  mc->n = m->n;
  mc->nd = m->nd;
  mc->nout = 2 * m->n + 2 * m->nd + 1;
  mc->first_seed = opt->first_seed ? opt->first_seed : 1;
  mc->duration = psd->duration;
  mc->has_linear = opt->linear != 0;
  mc->has_nonlinear = opt->nonlinear != 0;
  mc_shared s = {.m = m, .psd = psd, .opt = opt, .mc = mc, .err = err};
  atomic_init(&s.next, 0);
  atomic_init(&s.failed, 0);
  s.Mr = calloc(m->n, sizeof(double));
  if (!s.Mr || stats_alloc(&mc->linear, mc->runs, mc->nout) ||
      stats_alloc(&mc->nonlinear, mc->runs, mc->nout)) {
    free(s.Mr);
    mhf_montecarlo_destroy(mc);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the Monte Carlo runs");
  }
  for (size_t i = 0; i < m->n; i++)
    for (size_t k = 0; k < m->n; k++)
      s.Mr[i] += m->M[i + k * m->n] * m->r[k];
  if ((rc = mc_setup(m, psd, opt, mc, err))) {
    free(s.Mr);
    mhf_montecarlo_destroy(mc);
    return rc;
  }
  pthread_mutex_init(&s.lock, NULL);
  int jobs = opt->jobs > 0 ? opt->jobs : 1;
  if ((size_t)jobs > mc->runs)
    jobs = (int)mc->runs;
  pthread_t th[64];
  int started = 0;
  for (int t = 1; t < jobs && t < 64; t++)
    if (pthread_create(&th[started], NULL, mc_thread, &s) == 0)
      started++;
  mc_thread(&s);
  for (int t = 0; t < started; t++)
    pthread_join(th[t], NULL);
  pthread_mutex_destroy(&s.lock);
  free(s.Mr);
  if (atomic_load(&s.failed)) {
    mhf_montecarlo_destroy(mc);
    return err ? err->code : MHF_ENUMERIC;
  }
  if (mc->has_linear)
    stats_finish(&mc->linear, mc->runs, mc->nout);
  if (mc->has_nonlinear)
    stats_finish(&mc->nonlinear, mc->runs, mc->nout);
  *out = mc;
  return MHF_OK;
}
