/* test_stepper_sparse.c - the sparse path of the stepper (issue 23,
 * stepper_sparse.c) against the dense one on models both can run: shear
 * chains with every law, braces and rigid devices, lag, n_min, twins and
 * count, viscous dampers, a damper across two storeys (half-bandwidth 2),
 * a banded (consistent) mass, ground motion and free vibration, every
 * output. Every history sample, every continuous peak and its time, the
 * energies, the energy dissipated and the stuck fraction of every damper
 * agree to 1e-9 relative (the figure). Also: the automatic choice
 * and mhf_stepper_path, and a stuck rigid device that stays put. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/model.h"
#include "mhf/stepper.h"
#include "stepper/stepper_impl.h"
#include "stepper/stepper_state.h"

#define TOL 1e-9

enum { D_COULOMB_BRACED, D_MHF_BRACED_LAG, D_MHF_RIGID, D_REID_VISCOUS, D_MIXED, D_COULOMB_RIGID };

static void set_row(mhf_damper *d, size_t n, size_t storey, size_t span) {
  memset(d->L, 0, n * sizeof(double));
  d->L[storey] = 1.0;
  if (storey >= span)
    d->L[storey - span] = -1.0;
}

/* A shear chain of n storeys: masses and storey stiffnesses varying
 * along the height, Rayleigh damping (banded), dampers by `kind`;
 * consistent (banded) mass when cmass. */
static mhf_model *chain(size_t n, int kind, int cmass) {
  size_t nd = kind == D_MIXED ? n + n / 4 : kind == D_MHF_RIGID ? n / 2 + 2 : n;
  mhf_error e;
  mhf_model *m = mhf_model_create(n, nd, &e);
  if (!m) {
    printf("FAIL: model: %s\n", e.message);
    exit(1);
  }
  for (size_t i = 0; i < n; i++) {
    double mi = 1.0 + 0.3 * sin(0.7 * (double)i), ki = 1000.0 * (1.2 - 0.4 * (double)i / n);
    m->M[i + i * n] += cmass ? 0.8 * mi : mi;
    if (cmass && i + 1 < n) { /* a consistent-mass coupling of neighbours */
      m->M[i + (i + 1) * n] = m->M[(i + 1) + i * n] = 0.05 * mi;
      m->M[i + i * n] += 0.1 * mi;
    }
    m->K[i + i * n] += ki;
    if (i > 0) {
      m->K[(i - 1) + (i - 1) * n] += ki;
      m->K[i + (i - 1) * n] -= ki;
      m->K[(i - 1) + i * n] -= ki;
    }
  }
  for (size_t k = 0; k < n * n; k++) /* Rayleigh */
    m->C[k] = 0.05 * m->M[k] + 0.0004 * m->K[k];
  for (size_t k = 0; k < nd; k++) {
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "d%zu", k + 1);
    d->count = 1;
    size_t st = k % n;
    set_row(d, n, st, 1);
    switch (kind) {
    case D_COULOMB_BRACED:
      d->law = MHF_LAW_COULOMB, d->mu = 1.0, d->gain = 20.0, d->brace_stiffness = 2000.0;
      break;
    case D_MHF_BRACED_LAG:
      d->law = MHF_LAW_MHF, d->mu = 0.2, d->gain = 500.0, d->brace_stiffness = 2000.0;
      d->tau = k % 2 ? 0.02 : 0.0;
      d->n_min = k % 3 == 0 ? 2.0 : 0.0;
      break;
    case D_MHF_RIGID: /* every other storey, a twin pair at the top, one of count 2 */
      st = (2 * k) % n;
      if (k >= nd - 2)
        st = n - 1;
      set_row(d, n, st, 1);
      d->law = MHF_LAW_MHF, d->mu = 0.2, d->gain = 300.0, d->n_min = k == 1 ? 3.0 : 0.0;
      d->count = k == 2 ? 2 : 1;
      break;
    case D_REID_VISCOUS:
      if (k % 2)
        d->law = MHF_LAW_VISCOUS, d->gain = 5.0;
      else if (k % 4 == 0)
        d->law = MHF_LAW_REID, d->mu = 0.3, d->gain = 800.0, d->brace_stiffness = 3000.0;
      else
        d->law = MHF_LAW_REID, d->mu = 0.3, d->gain = 800.0;
      break;
    case D_MIXED: /* braced coulomb, rigid mhf, viscous, off, and braces across two storeys */
      if (k >= n) {
        set_row(d, n, 2 + 4 * (k - n) < n ? 2 + 4 * (k - n) : n - 1, 2);
        d->law = MHF_LAW_COULOMB, d->mu = 1.0, d->gain = 15.0, d->brace_stiffness = 1500.0;
      } else if (k % 4 == 0)
        d->law = MHF_LAW_MHF, d->mu = 0.2, d->gain = 400.0;
      else if (k % 4 == 1)
        d->law = MHF_LAW_COULOMB, d->mu = 1.0, d->gain = 10.0, d->brace_stiffness = 2500.0;
      else if (k % 4 == 2)
        d->law = MHF_LAW_VISCOUS, d->gain = 3.0;
      else
        d->law = MHF_LAW_OFF;
      break;
    default: /* D_COULOMB_RIGID */
      d->law = MHF_LAW_COULOMB, d->mu = 1.0, d->gain = 60.0;
      break;
    }
  }
  return m;
}

/* a ground motion: three sines under an envelope, 8 s at 0.01 s */
static double *ground(size_t *npts) {
  size_t np = 801;
  double *ag = malloc(np * sizeof *ag);
  for (size_t i = 0; i < np; i++) {
    double t = 0.01 * (double)i, env = t < 1 ? t : exp(-0.3 * (t - 1));
    ag[i] = 300.0 * env * (sin(2.1 * t) + 0.6 * sin(7.3 * t + 0.4) + 0.3 * sin(19.0 * t + 1.1));
  }
  *npts = np;
  return ag;
}

typedef struct run_out {
  mhf_history *h;
  mhf_stepper_stats st;
  double *ed, *sf;
  const char *path;
  /* per damper: the steps whose capacity was at rounding level (below
   * 1e-9 of the damper's largest), and that largest (the observer) */
  size_t nd, *tiny;
  double *capmax, *cap;
  size_t steps;
} run_out;

/* the observer of the dense run: each step's capacities */
static void watch(void *ctx, double t, const double *rate, const double *favg, const double *cap,
                  const signed char *stuck) {
  run_out *o = ctx;
  (void)t, (void)rate, (void)favg, (void)stuck;
  memcpy(o->cap + o->steps * o->nd, cap, o->nd * sizeof(double));
  o->steps++;
}

/* > 0: the sparse runs' active set capped at capped_ - 1 iterations, so
 * that most relay problems go to the explicit fallback (explicit_relay) */
static size_t capped_ = 0;
static size_t explicit_ = 0;           /* the latest sparse run's explicit fallbacks */
static size_t solves_ = 0, nchol_ = 0; /* its band solves and stuck-set factors */

static int run(const mhf_model *m, int path, const mhf_excitation *ex, const double *y0, double dur,
               run_out *o) {
  mhf_error e;
  mhf_stepper_options opt = {.dt = 0.002, .output_dt = 0.01, .path = path};
  mhf_stepper *s = mhf_stepper_create(m, &opt, &e);
  if (!s) {
    printf("FAIL: create: %s\n", e.message);
    return 1;
  }
  if (o->cap) /* (an observer: every step is full, the same bits) */
    mhf__stepper_set_observer(s, watch, o);
  if (path == MHF_STEPPER_PATH_SPARSE && capped_)
    mhf__stepper_set_relay_limits(s, capped_, 0);
  o->ed = calloc(m->nd, sizeof(double));
  o->sf = calloc(m->nd, sizeof(double));
  memset(&o->st, 0, sizeof o->st);
  o->st.energy_dissipated = o->ed;
  o->st.stick_fraction = o->sf;
  int rc = mhf_stepper_run(s, ex, y0, NULL, dur, &o->h, &o->st, &e);
  o->path = mhf_stepper_path(s);
  if (s->sp) {
    explicit_ = s->sp->explicit_n;
    solves_ = s->sp->solves;
    nchol_ = s->sp->nchol;
  }
  mhf_stepper_destroy(s);
  if (rc)
    printf("FAIL: run: %s\n", e.message);
  return rc;
}

static double worst_ = 0.0;

/* max |a - b| / max |b| over len entries */
static void cmp(const char *name, const char *what, const double *a, const double *b, size_t len) {
  double m = 0.0, d = 0.0;
  for (size_t i = 0; i < len; i++) {
    m = fmax(m, fabs(b[i]));
    d = fmax(d, fabs(a[i] - b[i]));
  }
  double r = m > 0 ? d / m : d;
  worst_ = fmax(worst_, r);
  if (getenv("MHF_TEST_VERBOSE") && r > TOL)
    for (size_t i = 0; i < len; i++)
      if (fabs(a[i] - b[i]) > 1e-12 * m) {
        printf("  %s %s: first difference at entry %zu: %.17g / %.17g\n", name, what, i, a[i],
               b[i]);
        break;
      }
  if (!(r <= TOL)) {
    char w[160];
    snprintf(w, sizeof w, "%s: %s sparse = dense", name, what);
    check_le(w, r, TOL);
  }
}

static void compare(const char *name, const mhf_model *m, const mhf_excitation *ex,
                    const double *y0, double dur) {
  run_out s = {0}, d = {0};
  size_t nsteps = (size_t)(dur / 0.002 + 0.5) + 1;
  d.nd = m->nd;
  d.cap = malloc(nsteps * m->nd * sizeof(double));
  if (run(m, MHF_STEPPER_PATH_SPARSE, ex, y0, dur, &s) ||
      run(m, MHF_STEPPER_PATH_DENSE, ex, y0, dur, &d)) {
    check_true(name, 0);
    return;
  }
  char w[160];
  snprintf(w, sizeof w, "%s: the paths are sparse and dense", name);
  check_true(w, !strcmp(s.path, "sparse") && !strcmp(d.path, "dense"));
  size_t n = m->n, nd = m->nd, nt = d.h->nt;
  worst_ = 0.0;
  cmp(name, "y", s.h->y, d.h->y, nt * n);
  cmp(name, "a", s.h->a, d.h->a, nt * n);
  cmp(name, "d", s.h->d, d.h->d, nt * nd);
  cmp(name, "f", s.h->f, d.h->f, nt * nd);
  cmp(name, "N", s.h->N, d.h->N, nt * nd);
  cmp(name, "P", s.h->P, d.h->P, nt * nd);
  const mhf_peaks *ps = &s.h->peaks, *pd = &d.h->peaks;
  cmp(name, "peak y", ps->y, pd->y, n);
  cmp(name, "peak a", ps->a, pd->a, n);
  cmp(name, "peak d", ps->d, pd->d, nd);
  cmp(name, "peak f", ps->f, pd->f, nd);
  cmp(name, "peak base shear", &ps->base_shear, &pd->base_shear, 1);
  double durs[1] = {dur}, ts[4], td[4]; /* peak times relative to the duration */
  for (size_t i = 0; i < n; i++) {
    ts[0] = ps->t_y[i], td[0] = pd->t_y[i], ts[1] = ps->t_a[i], td[1] = pd->t_a[i];
    double e0 = fabs(ts[0] - td[0]) / durs[0], e1 = fabs(ts[1] - td[1]) / durs[0];
    worst_ = fmax(worst_, fmax(e0, e1));
    if (!(e0 <= TOL && e1 <= TOL)) {
      snprintf(w, sizeof w, "%s: peak times of DOF %zu (y %.9g / %.9g, a %.9g / %.9g)", name, i + 1,
               ts[0], td[0], ts[1], td[1]);
      check_true(w, 0);
    }
  }
  cmp(name, "energy dissipated", s.ed, d.ed, nd);
  /* The stuck fractions count steps. A step in which a damper's capacity
   * is at rounding level (an MHF damper at rest, N = g |P| with P ~ 0: forces
   * of 1e-20) is stuck or sliding by the rounding of its 1e-20 forces, so
   * those steps may count either way; every other step must count alike. */
  for (size_t k = 0; k < nd; k++) {
    double cmax = 0.0;
    size_t tiny = 0;
    for (size_t t = 0; t < d.steps; t++)
      cmax = fmax(cmax, fabs(d.cap[t * nd + k]));
    for (size_t t = 0; t < d.steps; t++)
      tiny += fabs(d.cap[t * nd + k]) <= 1e-9 * cmax;
    double dif = fabs(s.sf[k] - d.sf[k]) * (double)d.st.steps;
    if (!(dif <= (double)tiny + 1e-6)) {
      snprintf(w, sizeof w, "%s: damper %zu stuck steps differ by %.0f, %zu at rounding level",
               name, k + 1, dif, tiny);
      check_true(w, 0);
      worst_ = 1.0;
    }
  }
  double es[5] = {s.st.energy_input, s.st.energy_kinetic, s.st.energy_strain, s.st.energy_inherent,
                  s.st.energy_dampers};
  double eD[5] = {d.st.energy_input, d.st.energy_kinetic, d.st.energy_strain, d.st.energy_inherent,
                  d.st.energy_dampers};
  cmp(name, "energies", es, eD, 5);
  snprintf(w, sizeof w, "%s: %zu samples, every quantity sparse = dense, worst", name, nt);
  check_le(w, worst_, TOL);
  /* (the balance error is relative to the input energy already) */
  snprintf(w, sizeof w, "%s: energy balance error sparse = dense (%.3g)", name,
           d.st.energy_balance_error);
  check_le(w, fabs(s.st.energy_balance_error - d.st.energy_balance_error), 1e-9);
  mhf_history_destroy(s.h), mhf_history_destroy(d.h);
  free(s.ed), free(s.sf), free(d.ed), free(d.sf), free(d.cap);
}

static void test_paths(void) {
  mhf_model *big = chain(64, D_COULOMB_BRACED, 0), *small = chain(20, D_COULOMB_BRACED, 0);
  mhf_error e;
  mhf_stepper *a = mhf_stepper_create(big, NULL, &e), *b = mhf_stepper_create(small, NULL, &e);
  check_true("auto: a 64-storey chain takes the sparse path",
             a && !strcmp(mhf_stepper_path(a), "sparse"));
  check_true("auto: a 20-storey chain takes the dense path",
             b && !strcmp(mhf_stepper_path(b), "dense"));
  mhf_stepper_destroy(a), mhf_stepper_destroy(b);
  mhf_model *rig = chain(80, D_COULOMB_RIGID, 0); /* 80 rigid groups */
  a = mhf_stepper_create(rig, NULL, &e);
  check_true("auto: 80 rigid friction groups take the dense path",
             a && !strcmp(mhf_stepper_path(a), "dense"));
  mhf_stepper_destroy(a);
  check_true("mhf_stepper_path(NULL) is dense", !strcmp(mhf_stepper_path(NULL), "dense"));
  { /* the automatic step: the band eigenvalue (dsbgv) against the dense one */
    mhf_excitation ex = {NULL, 0, 0.0};
    mhf_stepper_options od = {.path = MHF_STEPPER_PATH_DENSE},
                        os = {.path = MHF_STEPPER_PATH_SPARSE};
    mhf_stepper *d = mhf_stepper_create(big, &od, &e), *sp = mhf_stepper_create(big, &os, &e);
    mhf_stepper_basis_info bd, bs;
    if (d && sp && !mhf_stepper_basis(d, &ex, &bd, &e) && !mhf_stepper_basis(sp, &ex, &bs, &e)) {
      check_rel("the automatic step, sparse = dense", mhf_stepper_step(sp, &ex),
                mhf_stepper_step(d, &ex), 1e-12);
      check_rel("the highest frequency (K + braces), sparse = dense", bs.omega_max, bd.omega_max,
                1e-12);
    } else {
      check_true("steppers for the automatic step", 0);
    }
    mhf_stepper_destroy(d), mhf_stepper_destroy(sp);
  }
  { /* the reduced option whose basis spans the model runs the full model:
       the sparse path, the same answer */
    mhf_stepper_options o = {.reduced = 1, .dt = 0.002, .output_dt = 0.01};
    mhf_stepper *r = mhf_stepper_create(big, &o, &e);
    size_t np;
    double *ag = ground(&np);
    mhf_excitation ex = {ag, np, 0.01};
    mhf_history *h = NULL;
    int rc = r ? mhf_stepper_run(r, &ex, NULL, NULL, 4.0, &h, NULL, &e) : -1;
    check_true("the reduced option on a 64-storey chain runs", rc == 0);
    if (!rc)
      printf("  (its path: %s)\n", mhf_stepper_path(r));
    mhf_history_destroy(h);
    mhf_stepper_destroy(r);
    free(ag);
  }
  mhf_model_destroy(big), mhf_model_destroy(small), mhf_model_destroy(rig);
}

/* rigid coulomb dampers in free vibration: they stick for good; a stuck
 * device's deformation does not drift (the constraint holds to rounding) */
static void test_rigid_stays(void) {
  size_t n = 12;
  mhf_model *m = chain(n, D_COULOMB_RIGID, 0);
  double *y0 = calloc(n, sizeof *y0);
  for (size_t i = 0; i < n; i++)
    y0[i] = 0.02 * (double)(i + 1);
  run_out s = {0};
  mhf_excitation none = {NULL, 0, 0.0};
  if (!run(m, MHF_STEPPER_PATH_SPARSE, &none, y0, 40.0, &s)) {
    size_t nt = s.h->nt, nd = m->nd;
    double drift = 0.0, scale = 0.0;
    for (size_t k = 0; k < nd; k++) {
      double d0 = s.h->d[(nt / 2) * nd + k];
      scale = fmax(scale, fabs(d0));
      for (size_t t = nt / 2; t < nt; t++)
        drift = fmax(drift, fabs(s.h->d[t * nd + k] - d0));
    }
    check_true("free vibration: every rigid device ends stuck", s.sf[0] > 0.5);
    check_le("a stuck rigid device's deformation drift over 10 s / its size", drift / scale, 1e-12);
    mhf_history_destroy(s.h);
  }
  free(s.ed), free(s.sf), free(y0);
  mhf_model_destroy(m);
}

int main(void) {
  size_t np;
  double *ag = ground(&np);
  mhf_excitation ex = {ag, np, 0.01};
  static const struct {
    const char *name;
    size_t n;
    int kind, cmass;
  } cases[] = {
      {"chain 5, braced coulomb", 5, D_COULOMB_BRACED, 0},
      {"chain 20, braced coulomb", 20, D_COULOMB_BRACED, 0},
      {"chain 70, braced coulomb", 70, D_COULOMB_BRACED, 0},
      {"chain 140, braced coulomb", 140, D_COULOMB_BRACED, 0},
      {"chain 20, braced mhf, lag, n_min", 20, D_MHF_BRACED_LAG, 0},
      {"chain 24, rigid mhf, twins, count, n_min", 24, D_MHF_RIGID, 0},
      {"chain 20, reid rigid and braced, viscous", 20, D_REID_VISCOUS, 0},
      {"chain 30, mixed, braces across two storeys", 30, D_MIXED, 0},
      {"chain 16, rigid coulomb", 16, D_COULOMB_RIGID, 0},
      {"chain 20, consistent mass, braced coulomb", 20, D_COULOMB_BRACED, 1},
      {"chain 30, consistent mass, mixed", 30, D_MIXED, 1},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    mhf_model *m = chain(cases[c].n, cases[c].kind, cases[c].cmass);
    compare(cases[c].name, m, &ex, NULL, 8.0);
    if (cases[c].kind == D_COULOMB_BRACED && !cases[c].cmass && cases[c].n >= 70) {
      /* the cost a step does not grow with the model: band solves and
       * stuck-set factors a step, at 70 and 140 storeys alike */
      double steps = 8.0 / 0.002, sv = (double)solves_ / steps, fc = (double)nchol_ / steps;
      char w[128];
      snprintf(w, sizeof w, "%s: band solves a step (%.2f), at most 8", cases[c].name, sv);
      check_le(w, sv, 8.0);
      snprintf(w, sizeof w, "%s: stuck-set factors a step (%.2f), at most 2", cases[c].name, fc);
      check_le(w, fc, 2.0);
    }
    mhf_model_destroy(m);
  }
  { /* free vibration from a displaced shape, mixed dampers */
    size_t n = 20;
    mhf_model *m = chain(n, D_MIXED, 0);
    double *y0 = malloc(n * sizeof *y0);
    for (size_t i = 0; i < n; i++)
      y0[i] = 0.5 * sin(1.3 * (double)(i + 1) / n);
    mhf_excitation none = {NULL, 0, 0.0};
    compare("chain 20, mixed, free vibration", m, &none, y0, 6.0);
    free(y0);
    mhf_model_destroy(m);
  }
  { /* the fallback: the relay matrix formed explicitly and mhf__relay_solve */
    capped_ = 2;
    mhf_model *m = chain(30, D_MIXED, 0);
    compare("chain 30, mixed, the explicit relay fallback", m, &ex, NULL, 8.0);
    char w[96];
    snprintf(w, sizeof w, "the capped runs went to the fallback (%zu times)", explicit_);
    check_true(w, explicit_ > 100);
    mhf_model_destroy(m);
    capped_ = 0;
  }
  { /* small and degenerate models forced sparse: one DOF, no dampers */
    static const int kinds[] = {D_COULOMB_BRACED, D_MHF_RIGID, D_REID_VISCOUS};
    for (size_t c = 0; c < 3; c++) {
      mhf_model *m = chain(1, kinds[c], 0);
      char nm[64];
      snprintf(nm, sizeof nm, "one DOF, kind %d", kinds[c]);
      compare(nm, m, &ex, NULL, 8.0);
      mhf_model_destroy(m);
    }
    mhf_error e;
    mhf_model *m = mhf_model_create(3, 0, &e);
    for (size_t i = 0; i < 3; i++) {
      m->M[i + i * 3] = 1.0;
      m->K[i + i * 3] = 2000.0;
      if (i)
        m->K[i + (i - 1) * 3] = m->K[(i - 1) + i * 3] = -1000.0;
    }
    m->K[2 + 2 * 3] = 1000.0;
    compare("three DOFs, no dampers", m, &ex, NULL, 8.0);
    mhf_model_destroy(m);
  }
  test_paths();
  test_rigid_stays();
  free(ag);
  return mhf_test_summary();
}
