/* test_stepper_reduced.c - the reduced (Ritz) stepper option against the
 * full stepper on a 60-DOF shear building with MHF dampers under El Centro
 * (a synthetic motion when the record is missing).
 *
 * The full stepper is the reference: it is checked against closed forms
 * elsewhere (test_stepper_sdof.c, _mdof.c), and both run at the same step,
 * so the differences below are the truncation error of the basis alone.
 *
 *  - linear (dampers at zero gain): the error falls fast and monotonically
 *    with the number of modes, and is small at the default criterion;
 *  - MHF dampers: the error falls with the basis size (coarse ladder), is
 *    below a stated bound at the default criterion, and the static damper
 *    vectors are what keeps the damper peaks right;
 *  - exactness: all modes; modes plus static vectors that complete the
 *    span; a damper in every storey (the static vectors alone span);
 *  - friction in reduced coordinates: stuck dampers keep delta' = 0 to
 *    rounding, as in the full model;
 *  - the automatic step comes from the highest retained Ritz frequency;
 *  - initial states are projected (a state in the span is kept exactly);
 *  - options are validated.
 */
#include "mhf/modal.h"
#include "stepper/stepper_impl.h"
#include "test_stepper_util.h"

#define N 60

/* n storeys, floor mass 2.5, storey stiffness tapering from k to k/2, k
 * set so that a uniform chain would have period T1; modal damping 2 %; MHF
 * dampers (mu 0.2, brace cosine 0.8) in the storeys listed, with
 * mu g c^2 = ratio * storey stiffness. T1 = 0.5 s gives modes from 2 to
 * 75 Hz: most of them above the record's band (25 Hz Nyquist), the
 * situation a reduced model is for. */
static mhf_model *shear(size_t n, const size_t *st, size_t nd, double T1, double ratio) {
  mhf_error e;
  mhf_model *m = mhf_model_create(n, nd, &e);
  if (!m)
    die_err("model", &e);
  double mass = 2.5, w1 = TPI / T1, k = mass * pow(w1 * (2.0 * (double)n + 1) / TPI, 2);
  for (size_t i = 0; i < n; i++) {
    double ki = k * (1.0 - 0.5 * (double)i / (double)n);
    double kn = i + 1 < n ? k * (1.0 - 0.5 * (double)(i + 1) / (double)n) : 0.0;
    m->M[i + i * n] = mass;
    m->K[i + i * n] = ki + kn;
    if (i + 1 < n)
      m->K[i + (i + 1) * n] = m->K[i + 1 + i * n] = -kn;
  }
  mhf_modes *md = mhf_modes_create(m->K, m->M, n, &e);
  if (!md)
    die_err("modes", &e);
  double *z = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    z[i] = 0.02;
  if (mhf_modes_damping(md, m->M, z, m->C, &e))
    die_err("damping", &e);
  free(z);
  mhf_modes_destroy(md);
  for (size_t j = 0; j < nd; j++) {
    size_t s = st[j];
    mhf_damper *d = &m->dampers[j];
    snprintf(d->name, sizeof d->name, "s%zu", s + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->count = 1;
    d->gain = ratio * k * (1.0 - 0.5 * (double)s / (double)n) / (0.2 * 0.64);
    d->L[s] = 0.8;
    if (s > 0)
      d->L[s - 1] = -0.8;
  }
  return m;
}

typedef struct run_out {
  mhf_history *h;
  mhf_stepper_stats st;
  mhf_stepper_basis_info bi;
  double hstep; /* mhf_stepper_step before the run */
} run_out;

/* keep: the reduced coordinates even for a basis that spans the model
 * (mhf__stepper_set_keep_reduced), which otherwise runs the full model */
static run_out run_k(const mhf_model *m, mhf_stepper_options o, const mhf_excitation *ex,
                     double dur, int keep) {
  run_out r;
  memset(&r, 0, sizeof r);
  mhf_error e;
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  if (keep)
    mhf__stepper_set_keep_reduced(s, 1);
  r.hstep = mhf_stepper_step(s, ex);
  if (mhf_stepper_run(s, ex, NULL, NULL, dur, &r.h, &r.st, &e))
    die_err("run", &e);
  if (mhf_stepper_basis(s, ex, &r.bi, &e))
    die_err("basis", &e);
  mhf_stepper_destroy(s);
  return r;
}

static run_out run(const mhf_model *m, mhf_stepper_options o, const mhf_excitation *ex,
                   double dur) {
  return run_k(m, o, ex, dur, 0);
}

/* a and b the same histories and dissipated energy, bit for bit */
static int same_bits(const run_out *a, const run_out *b) {
  const mhf_history *ha = a->h, *hb = b->h;
  return ha->nt == hb->nt && ha->n == hb->n && ha->nd == hb->nd &&
         !memcmp(ha->y, hb->y, ha->nt * ha->n * sizeof(double)) &&
         !memcmp(ha->d, hb->d, ha->nt * ha->nd * sizeof(double)) &&
         !memcmp(ha->f, hb->f, ha->nt * ha->nd * sizeof(double)) &&
         a->st.energy_dampers == b->st.energy_dampers;
}

/* errors of a against the reference b */
typedef struct errs {
  double roof;   /* roof displacement history, max |diff| / max |ref|   */
  double all;    /* every DOF's history, max |diff| / max |ref| over all */
  double drift;  /* peak storey drifts, max |diff| / max peak drift      */
  double defo;   /* peak damper deformations, max over dampers, relative */
  double energy; /* energy dissipated by the dampers, relative           */
} errs;

static errs compare(const run_out *a, const run_out *b) {
  errs e = {0};
  const mhf_history *ha = a->h, *hb = b->h;
  size_t n = hb->n, nt = hb->nt, nd = hb->nd;
  double d = 0, sc = 0, da = 0, sa = 0;
  for (size_t k = 0; k < nt; k++) {
    double x = ha->y[k * n + n - 1], y = hb->y[k * n + n - 1];
    if (!(fabs(x - y) <= d))
      d = fabs(x - y);
    if (fabs(y) > sc)
      sc = fabs(y);
    for (size_t i = 0; i < n; i++) {
      double u = ha->y[k * n + i], w = hb->y[k * n + i];
      if (!(fabs(u - w) <= da))
        da = fabs(u - w);
      if (fabs(w) > sa)
        sa = fabs(w);
    }
  }
  e.roof = d / sc;
  e.all = da / sa;
  double dmax = 0, ddif = 0;
  for (size_t i = 0; i < n; i++) {
    double pa = 0, pb = 0;
    for (size_t k = 0; k < nt; k++) {
      double xa = ha->y[k * n + i] - (i ? ha->y[k * n + i - 1] : 0.0);
      double xb = hb->y[k * n + i] - (i ? hb->y[k * n + i - 1] : 0.0);
      if (!(fabs(xa) <= pa))
        pa = fabs(xa);
      if (fabs(xb) > pb)
        pb = fabs(xb);
    }
    if (!(fabs(pa - pb) <= ddif))
      ddif = fabs(pa - pb);
    if (pb > dmax)
      dmax = pb;
  }
  e.drift = ddif / dmax;
  if (nd) {
    double *pa = malloc(2 * nd * sizeof(double)), *pb = pa + nd;
    mhf_history_peaks(ha, NULL, NULL, pa, NULL);
    mhf_history_peaks(hb, NULL, NULL, pb, NULL);
    for (size_t j = 0; j < nd; j++) {
      double r = pb[j] > 0 ? fabs(pa[j] - pb[j]) / pb[j] : fabs(pa[j]);
      if (!(r <= e.defo))
        e.defo = r;
    }
    free(pa);
    double ea = a->st.energy_dampers, eb = b->st.energy_dampers;
    e.energy = eb > 0 ? fabs(ea - eb) / eb : fabs(ea);
  }
  return e;
}

static void print_errs(const char *what, const run_out *r, const errs *e) {
  printf(
      "  %-34s basis %3zu = %2zu modes + %zu static (%.4f mass, highest mode %.0f rad/s, "
      "integrated up to %.0f rad/s): roof %.2e  all %.2e  drift %.2e  defo %.2e  energy "
      "%.2e\n",
      what, r->bi.size, r->bi.modes, r->bi.statics, r->bi.mass_fraction, r->bi.omega_mode,
      r->bi.omega_max, e->roof, e->all, e->drift, e->defo, e->energy);
}

static mhf_excitation g_ex;
static int g_elcentro = 0;
static const double DUR = 30.0, DT = 0.001;

/* ---------------------------------------------------------------------- */

static void test_linear(void) {
  const size_t st[6] = {0, 10, 20, 30, 40, 50};
  mhf_model *m = shear(N, st, 6, 0.5, 0.0); /* dampers at zero gain: linear */
  mhf_stepper_options of = {.dt = DT};
  run_out full = run(m, of, &g_ex, DUR);
  printf("linear (dampers off), reduced vs full, %g s at dt = %g:\n", DUR, DT);
  /* (beyond ~12 modes the roof error levels off near 1e-6: the static
   * vectors' own dynamics, (f / f_mode)^2 of a small truncated part) */
  const size_t ps[] = {3, 6, 12};
  double prev_roof = INFINITY, prev_all = INFINITY;
  int mono = 1;
  for (size_t i = 0; i < 3; i++) {
    mhf_stepper_options o = {.dt = DT, .reduced = 1, .modes = ps[i]};
    run_out r = run(m, o, &g_ex, DUR);
    errs e = compare(&r, &full);
    char what[64];
    snprintf(what, sizeof what, "modes = %zu", ps[i]);
    print_errs(what, &r, &e);
    if (!(e.roof < prev_roof && e.all < prev_all))
      mono = 0;
    prev_roof = e.roof;
    prev_all = e.all;
    mhf_history_destroy(r.h);
  }
  check_true("linear: roof and all-DOF errors fall strictly with the number of modes (3, 6, 12)",
             mono);
  mhf_stepper_options od = {.dt = DT, .reduced = 1};
  run_out r = run(m, od, &g_ex, DUR);
  errs e = compare(&r, &full);
  print_errs("default (modes <= record Nyquist)", &r, &e);
  /* measured 1.7e-5 / 5.8e-5: the truncated modes (above 25 Hz) respond
   * quasi-statically to a record without content there, and the static
   * vector K^-1 M r carries that part exactly; 1e-4 allows the dynamic
   * residue ((f / f_cut)^2 of the truncated response) */
  check_le("linear, default criterion: roof history error", e.roof, 1e-4);
  check_le("linear, default criterion: all-DOF history error", e.all, 1e-4);
  check_true("linear, default criterion keeps fewer coordinates than DOFs", r.bi.size < N);
  mhf_history_destroy(r.h);
  mhf_history_destroy(full.h);
  mhf_model_destroy(m);
}

static void test_nonlinear(void) {
  const size_t st[6] = {0, 10, 20, 30, 40, 50};
  mhf_model *m = shear(N, st, 6, 0.5, 0.1);
  mhf_stepper_options of = {.dt = DT};
  run_out full = run(m, of, &g_ex, DUR);
  printf(
      "MHF dampers in 6 storeys, reduced vs full, %g s at dt = %g (full: energy balance "
      "%.2g):\n",
      DUR, DT, full.st.energy_balance_error);

  /* the model's own sensitivity, for scale: the full model with K * 1.001 */
  {
    mhf_model *mk = mhf_model_copy(m, NULL);
    for (size_t i = 0; i < N * N; i++)
      mk->K[i] *= 1.001;
    run_out rk = run(mk, of, &g_ex, DUR);
    errs e = compare(&rk, &full);
    print_errs("(full model, K x 1.001)", &rk, &e);
    mhf_history_destroy(rk.h);
    mhf_model_destroy(mk);
  }

  /* a coarse ladder: 1 mode, 3 modes, the default, all modes */
  mhf_stepper_options o1 = {.dt = DT, .reduced = 1, .modes = 1};
  mhf_stepper_options o3 = {.dt = DT, .reduced = 1, .modes = 3};
  mhf_stepper_options od = {.dt = DT, .reduced = 1};
  mhf_stepper_options on = {.dt = DT, .reduced = 1, .modes = N};
  run_out r1 = run(m, o1, &g_ex, DUR), r3 = run(m, o3, &g_ex, DUR);
  run_out rd = run(m, od, &g_ex, DUR), rn = run_k(m, on, &g_ex, DUR, 1);
  errs e1 = compare(&r1, &full), e3 = compare(&r3, &full);
  errs ed = compare(&rd, &full), en = compare(&rn, &full);
  print_errs("modes = 1", &r1, &e1);
  print_errs("modes = 3", &r3, &e3);
  print_errs("default (modes <= record Nyquist)", &rd, &ed);
  print_errs("modes = n", &rn, &en);
  check_true("MHF: roof history error falls with the basis (1 mode > 3 > default > all)",
             e1.roof > e3.roof && e3.roof > ed.roof && ed.roof > en.roof);
  check_true("MHF: peak drift error falls with the basis (1 mode > 3 > default > all)",
             e1.drift > e3.drift && e3.drift > ed.drift && ed.drift > en.drift);
  /* Bounds at the default criterion (measured with El Centro; with the
   * synthetic fallback they are printed, not checked). The nonlinear error
   * is far above the linear one (2e-5): a friction force jump excites
   * every mode, the static vectors carry only the quasi-static part of
   * that, so stick and breakaway instants move a little.
   *  - roof, drift, damper peaks 3e-2: three times the change a 0.1 %
   *    stiffness perturbation of the full model makes to the roof history
   *    (printed above, 1e-2), i.e. within the model's own sensitivity;
   *    measured 1.3e-2, 4.6e-3, 4.0e-3.
   *  - damper energy 6e-2 (measured 4.2e-2, the reduced model dissipating
   *    less): the dampers also take out the energy of the local
   *    high-frequency vibration their force jumps excite, which only a
   *    basis close to the full one carries (2 % with 34 of 60 modes, 0.1 %
   *    with 46); without the static vectors it is 9 %. */
  if (g_elcentro) {
    check_le("MHF, default criterion: roof history error", ed.roof, 3e-2);
    check_le("MHF, default criterion: peak storey drift error", ed.drift, 3e-2);
    check_le("MHF, default criterion: peak damper deformation error", ed.defo, 3e-2);
    check_le("MHF, default criterion: damper energy error", ed.energy, 6e-2);
  }
  check_le("MHF, default criterion: energy balance of the reduced run", rd.st.energy_balance_error,
           1e-3);

  /* the static damper vectors: without them (same modes) the damper
   * flexibility of the truncated modes is missing */
  mhf_stepper_options om = {.dt = DT, .reduced = 1, .modes = rd.bi.modes, .modes_only = 1};
  run_out rm = run(m, om, &g_ex, DUR);
  errs em = compare(&rm, &full);
  print_errs("same modes, no static vectors", &rm, &em);
  check_true(
      "MHF: the static vectors reduce the damper energy and peak deformation errors "
      "(default modes)",
      ed.energy < em.energy && ed.defo < em.defo);
  mhf_history_destroy(rm.h);

  /* all modes: the full model in modal coordinates; rounding only
   * (measured 4e-13: the trapezoidal rule and the relay are invariant
   * under a change of coordinates; 1e-10 allows the rounding of the basis
   * transform accumulated over 30000 steps) */
  check_le("MHF, all modes: roof history = full", en.roof, 1e-10);
  check_le("MHF, all modes: peak damper deformation = full", en.defo, 1e-10);

  /* modes + static vectors that complete the span: exact again */
  mhf_stepper_options oc = {.dt = DT, .reduced = 1, .modes = N - 7};
  run_out rc = run_k(m, oc, &g_ex, DUR, 1);
  errs ec = compare(&rc, &full);
  print_errs("53 modes + 7 static = everything", &rc, &ec);
  check_true("53 modes + static vectors span all 60 DOFs", rc.bi.size == N && rc.bi.statics == 7);
  check_le("modes + static vectors spanning everything: roof history = full", ec.roof, 1e-10);
  check_le("modes + static vectors spanning everything: damper peaks = full", ec.defo, 1e-10);

  /* ... so without the test hook a spanning basis runs the full model
   * itself: its answer bit for bit, the basis still described as planned */
  run_out rcf = run(m, oc, &g_ex, DUR), rnf = run(m, on, &g_ex, DUR);
  check_true("spanning basis (53 modes + 7 static): the full model's bits", same_bits(&rcf, &full));
  check_true("spanning basis (all modes): the full model's bits", same_bits(&rnf, &full));
  check_true("spanning basis: described as planned (60 = 53 modes + 7 static, 60 = 60 + 0)",
             rcf.bi.size == N && rcf.bi.modes == N - 7 && rcf.bi.statics == 7 && rnf.bi.size == N &&
                 rnf.bi.modes == N && rnf.bi.statics == 0 &&
                 rcf.bi.omega_mode == rc.bi.omega_mode && rcf.bi.omega_max == full.bi.omega_max);
  mhf_history_destroy(rcf.h);
  mhf_history_destroy(rnf.h);

  /* the automatic step: the reduced model's highest frequency sets it */
  mhf_stepper_options oa = {.reduced = 1}, ofa = {0};
  mhf_error err;
  mhf_stepper *sa = mhf_stepper_create(m, &oa, &err), *sf = mhf_stepper_create(m, &ofa, &err);
  if (!sa || !sf)
    die_err("create", &err);
  mhf_stepper_basis_info ba, bf;
  if (mhf_stepper_basis(sa, &g_ex, &ba, &err) || mhf_stepper_basis(sf, &g_ex, &bf, &err))
    die_err("basis", &err);
  double ha = mhf_stepper_step(sa, &g_ex), hf = mhf_stepper_step(sf, &g_ex);
  printf(
      "  automatic step: full %.4g s (omega_max %.1f rad/s), reduced %.4g s (omega_max %.1f "
      "rad/s, highest retained mode %.1f)\n",
      hf, bf.omega_max, ha, ba.omega_max, ba.omega_mode);
  check_true("reduced: highest integrated frequency <= the full model's (Rayleigh-Ritz)",
             ba.omega_max <= bf.omega_max * (1 + 1e-12));
  check_true("reduced: automatic step <= T_min/100 of the reduced model and >= the full one",
             ha <= TPI / ba.omega_max / 100 * (1 + 1e-12) && ha >= hf);
  mhf_stepper_destroy(sa);
  mhf_stepper_destroy(sf);

  mhf_history_destroy(r1.h);
  mhf_history_destroy(r3.h);
  mhf_history_destroy(rd.h);
  mhf_history_destroy(rn.h);
  mhf_history_destroy(rc.h);
  mhf_history_destroy(full.h);
  mhf_model_destroy(m);
}

/* a damper in every storey: the static vectors alone span everything */
static void test_every_storey(void) {
  size_t st[N];
  for (size_t i = 0; i < N; i++)
    st[i] = i;
  mhf_model *m = shear(N, st, N, 0.5, 0.1);
  double dur = 10.0;
  mhf_stepper_options of = {.dt = DT}, od = {.dt = DT, .reduced = 1};
  run_out full = run(m, of, &g_ex, dur), rd = run_k(m, od, &g_ex, dur, 1);
  errs e = compare(&rd, &full);
  print_errs("damper in every storey, default", &rd, &e);
  check_true("damper in every storey: the basis is all 60 DOFs", rd.bi.size == N);
  check_le("damper in every storey: roof history = full", e.roof, 1e-10);
  check_le("damper in every storey: damper peaks = full", e.defo, 1e-10);
  run_out rf = run(m, od, &g_ex, dur); /* without the hook: the full model itself */
  check_true("damper in every storey: the full model's bits, the basis as planned",
             same_bits(&rf, &full) && rf.bi.size == N && rf.bi.statics == rd.bi.statics &&
                 rf.bi.modes == rd.bi.modes);
  mhf_history_destroy(rf.h);
  mhf_history_destroy(rd.h);
  mhf_history_destroy(full.h);
  mhf_model_destroy(m);
}

/* stuck dampers keep delta' = 0 in reduced coordinates (E2) */
typedef struct stickobs {
  double stuck_rate, max_rate;
  size_t stuck_steps;
} stickobs;

static void obs_fn(void *ctx, double t, const double *rate, const double *favg, const double *cap,
                   const signed char *stuck) {
  (void)t;
  (void)favg;
  (void)cap;
  stickobs *o = ctx;
  for (size_t j = 0; j < 6; j++) {
    if (fabs(rate[j]) > o->max_rate)
      o->max_rate = fabs(rate[j]);
    if (stuck[j]) {
      o->stuck_steps++;
      if (!(fabs(rate[j]) <= o->stuck_rate))
        o->stuck_rate = fabs(rate[j]);
    }
  }
}

static void test_stick(void) {
  const size_t st[6] = {0, 10, 20, 30, 40, 50};
  mhf_model *m = shear(N, st, 6, 0.5, 0.1);
  mhf_stepper_options o = {.dt = DT, .reduced = 1};
  mhf_error e;
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  stickobs ob = {0};
  mhf__stepper_set_observer(s, obs_fn, &ob);
  mhf_history *h;
  if (mhf_stepper_run(s, &g_ex, NULL, NULL, 15.0, &h, NULL, &e))
    die_err("run", &e);
  printf("  reduced: %zu damper-steps stuck\n", ob.stuck_steps);
  check_true("reduced: the dampers stick", ob.stuck_steps > 100);
  /* the full model measures <= 6e-18 (docs/stepper.md 6); 1e-14 leaves
   * room for the rounding of the reduced rows L Psi */
  check_le("reduced: rate while stuck / max rate", ob.stuck_rate / ob.max_rate, 1e-14);
  mhf_history_destroy(h);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
}

/* initial states: projected with Psi^T M; a state in the span is kept */
static void test_initial_state(void) {
  const size_t st[6] = {0, 10, 20, 30, 40, 50};
  mhf_model *m = shear(N, st, 6, 0.5, 0.1);
  /* y0 = K^-1 L_3^T: a static vector, in every basis with static vectors */
  double *y0 = malloc(N * sizeof(double));
  memcpy(y0, m->dampers[2].L, N * sizeof(double));
  if (mhf__solve_spd(m->K, N, y0, 1)) {
    printf("FAIL: solve\n");
    exit(1);
  }
  mhf_stepper_options o = {.dt = DT, .output_dt = 0.01, .reduced = 1, .modes = 4};
  mhf_error e;
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  mhf_history *h;
  if (mhf_stepper_run(s, NULL, y0, NULL, 1.0, &h, NULL, &e))
    die_err("run", &e);
  double d = 0, sc = 0;
  for (size_t i = 0; i < N; i++) {
    if (!(fabs(h->y[i] - y0[i]) <= d))
      d = fabs(h->y[i] - y0[i]);
    if (fabs(y0[i]) > sc)
      sc = fabs(y0[i]);
  }
  /* rounding of the projection Psi Psi^T M y0 (60-term sums) */
  check_le("reduced: an initial state in the span is kept (free vibration, 4 modes)", d / sc,
           1e-12);
  mhf_history_destroy(h);
  mhf_stepper_destroy(s);

  /* free vibration with the default criterion: nothing says which modes
   * are negligible, so all are kept */
  mhf_stepper_options od = {.dt = DT, .reduced = 1};
  s = mhf_stepper_create(m, &od, &e);
  if (!s)
    die_err("create", &e);
  mhf_stepper_basis_info bi;
  if (mhf_stepper_basis(s, NULL, &bi, &e))
    die_err("basis", &e);
  check_true("free vibration, default criterion: all modes", bi.size == N && bi.modes == N);
  mhf_stepper_destroy(s);
  free(y0);
  mhf_model_destroy(m);
}

static void test_options(void) {
  const size_t st[1] = {0};
  mhf_model *m = shear(8, st, 1, 0.5, 0.1);
  mhf_error e;
  mhf_stepper_options bad1 = {.reduced = 1, .mass_fraction = 1.5};
  mhf_stepper_options bad2 = {.reduced = 1, .cutoff = -1.0};
  mhf_stepper_options bad3 = {.reduced = 1, .cutoff = NAN};
  mhf_stepper *s = mhf_stepper_create(m, &bad1, &e);
  check_true("reduced: mass_fraction > 1 is refused (MHF_EINPUT)", !s && e.code == MHF_EINPUT);
  mhf_stepper_destroy(s);
  s = mhf_stepper_create(m, &bad2, &e);
  check_true("reduced: a negative cutoff is refused (MHF_EINPUT)", !s && e.code == MHF_EINPUT);
  mhf_stepper_destroy(s);
  s = mhf_stepper_create(m, &bad3, &e);
  check_true("reduced: a NaN cutoff is refused (MHF_EINPUT)", !s && e.code == MHF_EINPUT);
  mhf_stepper_destroy(s);
  /* criteria are lower bounds: the largest wins */
  mhf_stepper_options both = {.reduced = 1, .modes = 2, .mass_fraction = 0.999};
  s = mhf_stepper_create(m, &both, &e);
  mhf_stepper_basis_info bi;
  if (!s || mhf_stepper_basis(s, NULL, &bi, &e))
    die_err("create", &e);
  check_true("reduced: the criteria are lower bounds (mass 0.999 needs more than 2 modes)",
             bi.modes > 2 && bi.mass_fraction >= 0.999);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
}

int main(void) {
  const char *dir = mhf_test_records_dir();
  size_t npts = 0;
  double *ag = NULL;
  char path[1024];
  if (dir) {
    snprintf(path, sizeof path, "%s/elcentro_1940_s00e_caltech_m_s2.txt", dir);
    ag = read_column(path, &npts);
  }
  if (ag) {
    for (size_t k = 0; k < npts; k++)
      ag[k] *= 100.0; /* m/s^2 -> cm/s^2 */
    printf("El Centro 1940 S00E, %zu samples at 0.02 s\n", npts);
    g_elcentro = 1;
  } else {
    printf(
        "NOTE: El Centro record not found: a synthetic motion instead (the bounds were "
        "measured with El Centro)\n");
    npts = 1500;
    ag = synthetic_motion(npts, 0.02, 300.0);
  }
  g_ex = (mhf_excitation){ag, npts, 0.02};
  test_linear();
  test_nonlinear();
  test_every_storey();
  test_stick();
  test_initial_state();
  test_options();
  free(ag);
  return mhf_test_summary();
}
