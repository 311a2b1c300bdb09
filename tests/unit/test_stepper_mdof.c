/* test_stepper_mdof.c - multi-DOF checks of the stepper: energy balance on
 * the six-storey frame (MODEL.md 6.2), identical dampers in parallel
 * (singular Delassus matrix), homogeneity of degree one (E5), a free
 * vibration on a mode with classical friction damping (E14), the
 * stick conditions of E2 at every step, and the per-size copies of the
 * step against the generic one. */
#include <time.h>

#include "stepper/stepper_impl.h"
#include "test_stepper_util.h"

static mhf_history *run(const mhf_model *m, const mhf_excitation *ex, const double *y0, double dur,
                        double dt, mhf_stepper_stats *st) {
  mhf_error e;
  mhf_stepper_options o = {.dt = dt};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  mhf_history *h;
  if (mhf_stepper_run(s, ex, y0, NULL, dur, &h, st, &e))
    die_err("run", &e);
  mhf_stepper_destroy(s);
  return h;
}

static double maxabs(const double *x, size_t len) {
  double m = 0;
  for (size_t i = 0; i < len; i++)
    if (fabs(x[i]) > m || isnan(x[i]))
      m = fabs(x[i]);
  return m;
}

/* max |a - b * c| / max |b * c| over an array */
static double scaled_diff(const double *a, const double *b, double c, size_t len) {
  double d = 0, s = 0;
  for (size_t i = 0; i < len; i++) {
    if (fabs(a[i] - c * b[i]) > d || isnan(a[i]))
      d = fabs(a[i] - c * b[i]);
    if (fabs(c * b[i]) > s)
      s = fabs(c * b[i]);
  }
  return s > 0 ? d / s : d;
}

static void test_frame_energy(void) {
  const char *dir = mhf_test_records_dir();
  size_t npts = 0;
  double *ag = NULL;
  char path[1024];
  int elc = 0;
  if (dir) {
    snprintf(path, sizeof path, "%s/elcentro_1940_s00e_caltech_m_s2.txt", dir);
    ag = read_column(path, &npts);
  }
  if (ag) {
    elc = 1;
    for (size_t k = 0; k < npts; k++)
      ag[k] *= 100.0; /* m/s^2 -> cm/s^2 */
  } else {
    printf("NOTE: %s not found: using a synthetic motion for the energy balance\n",
           dir ? path : "the records folder");
    npts = 1500;
    ag = synthetic_motion(npts, 0.02, 300.0);
  }
  mhf_excitation ex = {ag, npts, 0.02};
  const double gains[] = {0.0, 98.1, 490.5};
  const char *names[] = {"Case I", "Case II", "Case III"};
  for (int c = 0; c < 3; c++) {
    mhf_model *m = frame_model(gains[c], 1, 0.005);
    double ed[12], sf[12];
    mhf_stepper_stats st = {0};
    st.energy_dissipated = ed;
    st.stick_fraction = sf;
    mhf_history *h = run(m, &ex, NULL, (double)npts * 0.02 + 10.0, 0.0, &st);
    char what[200];
    snprintf(what, sizeof what,
             "frame %s (%s, default step %.4g s): energy balance error (input %.6g, dampers "
             "%.6g, inherent %.6g)",
             names[c], elc ? "El Centro" : "synthetic", st.dt_step, st.energy_input,
             st.energy_dampers, st.energy_inherent);
    check_le(what, st.energy_balance_error, 1e-3);
    double pk[6], fk[12];
    mhf_history_peaks(h, pk, NULL, NULL, fk);
    printf("  %s: roof peak %.4f cm, peak damper force %.4f kN, storey-1 stick fraction %.3f\n",
           names[c], pk[5], maxabs(fk, 12), sf[0]);
    if (c > 0) {
      /* the two identical dampers of a storey share the force equally */
      double dpair = 0;
      for (size_t k = 0; k < h->nt; k++)
        for (size_t sto = 0; sto < 6; sto++)
          if (fabs(h->f[k * 12 + 2 * sto] - h->f[k * 12 + 2 * sto + 1]) > dpair)
            dpair = fabs(h->f[k * 12 + 2 * sto] - h->f[k * 12 + 2 * sto + 1]);
      snprintf(what, sizeof what, "frame %s: identical dampers carry equal forces", names[c]);
      check_le(what, dpair, 1e-12 * maxabs(fk, 12));
      /* against one damper of count 2 per storey (a different Delassus
       * matrix: 6 x 6 and regular) */
      mhf_model *m2 = frame_model(gains[c], 0, 0.005);
      mhf_history *h2 = run(m2, &ex, NULL, (double)npts * 0.02 + 10.0, 0.0, NULL);
      snprintf(what, sizeof what, "frame %s: 12 dampers (pairs) = 6 dampers of count 2 (y)",
               names[c]);
      check_le(what, scaled_diff(h->y, h2->y, 1.0, h->nt * 6), 1e-10);
      double df = 0;
      for (size_t k = 0; k < h->nt; k++)
        for (size_t sto = 0; sto < 6; sto++) {
          double tot = h->f[k * 12 + 2 * sto] + h->f[k * 12 + 2 * sto + 1];
          if (fabs(tot - h2->f[k * 6 + sto]) > df)
            df = fabs(tot - h2->f[k * 6 + sto]);
        }
      snprintf(what, sizeof what, "frame %s: storey force of the pair = count-2 damper force",
               names[c]);
      check_le(what, df, 1e-10 * maxabs(h2->f, h2->nt * 6));
      mhf_history_destroy(h2);
      mhf_model_destroy(m2);
    }
    mhf_history_destroy(h);
    mhf_model_destroy(m);
  }
  free(ag);
}

static void test_homogeneity(void) {
  /* frame Case III, 12 dampers, synthetic motion, b = 3 and -0.5 (E5) */
  size_t npts = 600;
  double *ag = synthetic_motion(npts, 0.02, 300.0), *agb = malloc(npts * sizeof(double));
  mhf_model *m = frame_model(490.5, 1, 0.005);
  mhf_excitation ex = {ag, npts, 0.02};
  mhf_history *h = run(m, &ex, NULL, 14.0, 0.0, NULL);
  const double bs[] = {3.0, -0.5};
  for (int ib = 0; ib < 2; ib++) {
    double b = bs[ib];
    for (size_t k = 0; k < npts; k++)
      agb[k] = b * ag[k];
    mhf_excitation exb = {agb, npts, 0.02};
    mhf_history *hb = run(m, &exb, NULL, 14.0, 0.0, NULL);
    char what[160];
    /* 1e-9: the discrete method is homogeneous (bounds scale with |b|,
     * peak locations do not move); only rounding differs */
    snprintf(what, sizeof what, "homogeneity b = %g: y", b);
    check_le(what, scaled_diff(hb->y, h->y, b, h->nt * 6), 1e-9);
    snprintf(what, sizeof what, "homogeneity b = %g: absolute acceleration", b);
    check_le(what, scaled_diff(hb->a, h->a, b, h->nt * 6), 1e-9);
    snprintf(what, sizeof what, "homogeneity b = %g: damper deformation", b);
    check_le(what, scaled_diff(hb->d, h->d, b, h->nt * 12), 1e-9);
    snprintf(what, sizeof what, "homogeneity b = %g: damper force", b);
    check_le(what, scaled_diff(hb->f, h->f, b, h->nt * 12), 1e-9);
    snprintf(what, sizeof what, "homogeneity b = %g: P", b);
    check_le(what, scaled_diff(hb->P, h->P, b, h->nt * 12), 1e-9);
    snprintf(what, sizeof what, "homogeneity b = %g: N scales with |b|", b);
    check_le(what, scaled_diff(hb->N, h->N, fabs(b), h->nt * 12), 1e-9);
    mhf_history_destroy(hb);
  }
  mhf_history_destroy(h);
  mhf_model_destroy(m);
  free(ag);
  free(agb);
}

static void test_modal(void) {
  /* 3-DOF shear building, storey stiffness k_i, MHF gains g_i = c k_i / mu:
   * D = mu sum g_i L_i^T L_i = c K is classical; E14 gives alpha_l = c. */
  const double ks[3] = {3000.0, 2400.0, 1500.0}, ms[3] = {2.0, 1.5, 1.0}, c = 0.12, mu = 0.2;
  mhf_error e;
  mhf_model *m = mhf_model_create(3, 3, &e);
  for (size_t i = 0; i < 3; i++) {
    m->M[i + i * 3] = ms[i];
    mhf_damper *d = &m->dampers[i];
    snprintf(d->name, sizeof d->name, "st%zu", i + 1);
    d->law = MHF_LAW_MHF;
    d->mu = mu;
    d->gain = c * ks[i] / mu;
    d->count = 1;
    d->L[i] = 1.0;
    if (i > 0)
      d->L[i - 1] = -1.0;
    for (size_t a = 0; a < 3; a++)
      for (size_t b = 0; b < 3; b++)
        m->K[a + b * 3] += ks[i] * d->L[a] * d->L[b];
  }
  double w2[3], Phi[9];
  mhf__eig_sym(m->K, m->M, 3, w2, Phi);
  const size_t modes[2] = {0, 2};
  for (int im = 0; im < 2; im++) {
    size_t l = modes[im];
    double wl = sqrt(w2[l]), T = TPI / wl, *phi = Phi + l * 3;
    /* alpha_l by E14 from the matrices */
    double D[9] = {0}, num = 0, den = 0;
    for (size_t i = 0; i < 3; i++)
      for (size_t a = 0; a < 3; a++)
        for (size_t b = 0; b < 3; b++)
          D[a + b * 3] += mu * m->dampers[i].gain * m->dampers[i].L[a] * m->dampers[i].L[b];
    for (size_t a = 0; a < 3; a++)
      for (size_t b = 0; b < 3; b++) {
        num += phi[a] * D[a + b * 3] * phi[b];
        den += phi[a] * m->M[a + b * 3] * phi[b];
      }
    double al = num / (w2[l] * den), gam = (1 - 2 * al) * (1 - 2 * al);
    double dt = T / 2000;
    mhf_history *h = run(m, NULL, phi, 2.6 * T, dt, NULL);
    /* modal coordinate q = phi^T M y (phi M-orthonormal) and the residual */
    double res = 0, ymax = maxabs(h->y, h->nt * 3);
    double *q = malloc(h->nt * sizeof(double));
    for (size_t k = 0; k < h->nt; k++) {
      double qq = 0;
      for (size_t a = 0; a < 3; a++)
        qq += phi[a] * ms[a] * h->y[k * 3 + a];
      q[k] = qq;
      for (size_t a = 0; a < 3; a++)
        if (fabs(h->y[k * 3 + a] - qq * phi[a]) > res)
          res = fabs(h->y[k * 3 + a] - qq * phi[a]);
    }
    char what[160];
    snprintf(what, sizeof what, "mode %zu (alpha_l = %.4f by E14): stays on the mode", l + 1, al);
    check_le(what, res / ymax, 1e-9);
    /* peaks of q from P of damper 1 (P_1 = P_q L_1 phi) */
    double L1phi = phi[0], pq[8], last = h->P[0];
    size_t np = 0;
    for (size_t k = 1; k < h->nt && np < 8; k++)
      if (h->P[k * 3] != last) {
        last = h->P[k * 3];
        pq[np++] = last / L1phi;
      }
    snprintf(what, sizeof what, "mode %zu: decay per cycle (1 - 2 alpha_l)^2 (E14 + E11)", l + 1);
    check_rel(what, np >= 2 ? pq[1] : NAN, gam, 1e-5);
    /* period from the offset crossings (see test_stepper_sdof.c) */
    double tc[8];
    size_t nc = 0;
    for (size_t k = 1; k < h->nt && nc < 8; k++) {
      if (h->P[k * 3] != h->P[(k - 1) * 3])
        continue;
      double off = al * h->P[k * 3] / L1phi, f0 = q[k - 1] - off, f1 = q[k] - off;
      if (f0 == 0 || f0 * f1 < 0)
        tc[nc++] = ((double)k - 1 + f0 / (f0 - f1)) * h->dt;
    }
    snprintf(what, sizeof what, "mode %zu: period 2 pi / omega_l", l + 1);
    check_rel(what, nc >= 3 ? tc[2] - tc[0] : NAN, T, 1e-5);
    free(q);
    mhf_history_destroy(h);
  }
  mhf_model_destroy(m);
}

/* ---- stick: E2 at every step ---- */

typedef struct stick_obs {
  size_t nd, steps, stuck_steps;
  double rate_scale, max_stuck_rate, max_over;
} stick_obs;

static void observe(void *ctx, double t, const double *rate, const double *favg, const double *cap,
                    const signed char *stuck) {
  (void)t;
  stick_obs *o = ctx;
  o->steps++;
  for (size_t k = 0; k < o->nd; k++) {
    if (stuck[k]) {
      o->stuck_steps++;
      if (fabs(rate[k]) > o->max_stuck_rate)
        o->max_stuck_rate = fabs(rate[k]);
    }
    double over = fabs(favg[k]) - cap[k];
    if (cap[k] > 0 && over / cap[k] > o->max_over)
      o->max_over = over / cap[k];
  }
}

static void stick_case(const char *name, mhf_model *m, double amp) {
  size_t npts = 1001;
  double dtr = 0.01, *ag = malloc(npts * sizeof(double));
  for (size_t k = 0; k < npts; k++)
    ag[k] = amp * sin(TPI * 0.8 * (double)k * dtr);
  mhf_excitation ex = {ag, npts, dtr};
  mhf_error e;
  mhf_stepper_options o = {.dt = 0.001, .output_dt = 0.001};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  stick_obs ob = {m->nd, 0, 0, 0, 0, 0};
  mhf__stepper_set_observer(s, observe, &ob);
  mhf_history *h;
  double sf[16]; /* >= nd of every case below */
  mhf_stepper_stats st = {0};
  st.stick_fraction = sf;
  if (mhf_stepper_run(s, &ex, NULL, NULL, 10.0, &h, &st, &e))
    die_err("run", &e);
  /* rate scale: the largest deformation rate seen, from the deformations */
  double vmax = 0;
  for (size_t k = 1; k < h->nt; k++)
    for (size_t j = 0; j < m->nd; j++)
      vmax = fmax(vmax, fabs(h->d[k * m->nd + j] - h->d[(k - 1) * m->nd + j]) / h->dt);
  double fover = 0;
  for (size_t k = 0; k < h->nt; k++)
    for (size_t j = 0; j < m->nd; j++) {
      const mhf_damper *d = &m->dampers[j];
      double capn = d->count * d->mu * h->N[k * m->nd + j];
      fover = fmax(fover, fabs(h->f[k * m->nd + j]) - capn * (1 + 1e-12));
    }
  char what[200];
  snprintf(what, sizeof what, "%s: sticks part of the time (%zu stuck damper-steps of %zu)", name,
           ob.stuck_steps, ob.steps * m->nd);
  check_true(what, ob.stuck_steps > 0 && ob.stuck_steps < ob.steps * m->nd);
  snprintf(what, sizeof what, "%s: deformation rate while stuck / max rate", name);
  /* 1e-12: rounding of the relay solve (exactly zero in exact arithmetic) */
  check_le(what, ob.max_stuck_rate / vmax, 1e-12);
  snprintf(what, sizeof what, "%s: |average force| <= mu N count at every step (excess)", name);
  check_le(what, ob.max_over, 1e-12);
  snprintf(what, sizeof what, "%s: |output force| <= mu N count at every output", name);
  check_le(what, fover, 0.0);
  snprintf(what, sizeof what, "%s: stick fraction of damper 1 in (0, 1)", name);
  check_true(what, sf[0] > 0 && sf[0] < 1);
  mhf_history_destroy(h);
  mhf_stepper_destroy(s);
  free(ag);
}

static void test_stick(void) {
  {
    /* SDOF Coulomb: slip force 2 (N = 10, mu = 0.2) against a load of 3 */
    mhf_model *m = sdof_model(MHF_LAW_COULOMB, 0.2, 10.0);
    stick_case("SDOF Coulomb", m, 3.0);
    mhf_model_destroy(m);
  }
  {
    /* 2 DOF, three dampers whose rows are dependent but not parallel
     * (L3 = L1 + L2): the Delassus matrix is singular, the active set falls
     * back to projected Gauss-Seidel. */
    mhf_error e;
    mhf_model *m = mhf_model_create(2, 3, &e);
    m->M[0] = 1.0;
    m->M[3] = 0.8;
    m->K[0] = 300;
    m->K[1] = m->K[2] = -120;
    m->K[3] = 120;
    m->C[0] = 0.3;
    m->C[3] = 0.3;
    const double L[3][2] = {{1, 0}, {-1, 1}, {0, 1}};
    for (int k = 0; k < 3; k++) {
      mhf_damper *d = &m->dampers[k];
      snprintf(d->name, sizeof d->name, "dep%d", k + 1);
      d->law = k == 1 ? MHF_LAW_COULOMB : MHF_LAW_MHF;
      d->mu = 0.2;
      d->gain = k == 1 ? 4.0 : 60.0;
      d->n_min = 2.0;
      d->count = 1;
      d->L[0] = L[k][0];
      d->L[1] = L[k][1];
    }
    stick_case("2-DOF dependent rows (singular W, PGS)", m, 4.0);
    mhf_model_destroy(m);
  }
  {
    /* frame Case III, 12 dampers (pairs merged), moderate motion */
    mhf_model *m = frame_model(490.5, 1, 0.005);
    stick_case("frame Case III", m, 150.0);
    mhf_model_destroy(m);
  }
}

/* The copies of the step compiled per size (n = nu = ng <= 8), with each
 * run of twins in a group stepped once and the quick steps, against the
 * generic body with every member on its own and every step in full: every
 * output of every sample and the
 * statistics, bit for bit, for models that take the copies (the frame with
 * pairs of twins and with one damper a storey, Reid, Coulomb with a floor,
 * lag, a viscous damper beside the friction ones, free vibration from a
 * displaced start) and some that do not (pairs that are not twins, a run of
 * three twins beside another damper, braces). */
static int same_bits(const double *a, const double *b, size_t len) {
  return memcmp(a, b, len * sizeof(double)) == 0;
}

static void specialised_case(const char *name, mhf_model *m, const mhf_excitation *ex,
                             const double *y0) {
  mhf_error e;
  mhf_history *h[2];
  mhf_stepper_stats st[2];
  double ed[2][16], sf[2][16];
  for (int g = 0; g < 2; g++) {
    mhf_stepper_options o = {.dt = 0.001};
    mhf_stepper *s = mhf_stepper_create(m, &o, &e);
    if (!s)
      die_err("create", &e);
    mhf__stepper_set_generic(s, g);
    memset(&st[g], 0, sizeof st[g]);
    st[g].energy_dissipated = ed[g];
    st[g].stick_fraction = sf[g];
    if (mhf_stepper_run(s, ex, y0, NULL, 8.0, &h[g], &st[g], &e))
      die_err("run", &e);
    mhf_stepper_destroy(s);
  }
  size_t n = m->n, nd = m->nd, nt = h[0]->nt;
  int same =
      h[1]->nt == nt && same_bits(h[0]->y, h[1]->y, nt * n) &&
      same_bits(h[0]->a, h[1]->a, nt * n) && same_bits(h[0]->d, h[1]->d, nt * nd) &&
      same_bits(h[0]->f, h[1]->f, nt * nd) && same_bits(h[0]->N, h[1]->N, nt * nd) &&
      same_bits(h[0]->P, h[1]->P, nt * nd) && same_bits(ed[0], ed[1], nd) &&
      same_bits(sf[0], sf[1], nd) && st[0].energy_balance_error == st[1].energy_balance_error &&
      st[0].energy_input == st[1].energy_input && st[0].energy_inherent == st[1].energy_inherent;
  char what[160];
  snprintf(what, sizeof what, "%s: per-size step = generic step, bit for bit (%zu samples)", name,
           nt);
  check_true(what, same);
  mhf_history_destroy(h[0]);
  mhf_history_destroy(h[1]);
  mhf_model_destroy(m);
}

/* the frame with pairs, Reid dampers and lagged MHF ones alternating by
 * storey (each pair twins) or within each pair */
static mhf_model *reid_and_lag(int by_storey) {
  mhf_model *m = frame_model(490.5, 1, 0.005);
  for (size_t k = 0; k < m->nd; k++)
    if ((by_storey ? k / 2 : k) % 2) {
      m->dampers[k].law = MHF_LAW_REID;
      m->dampers[k].gain = 2000.0;
    } else {
      m->dampers[k].tau = 0.03;
    }
  return m;
}

static void test_specialised(void) {
  size_t npts = 500;
  double *ag = synthetic_motion(npts, 0.02, 400.0);
  mhf_excitation ex = {ag, npts, 0.02};
  specialised_case("frame, pairs", frame_model(490.5, 1, 0.005), &ex, NULL);
  specialised_case("frame, one a storey", frame_model(98.1, 0, 0.005), &ex, NULL);
  /* the laws alternate by storey: each storey's pair are twins */
  specialised_case("frame, Reid and lag by storey", reid_and_lag(1), &ex, NULL);
  mhf_model *m = frame_model(490.5, 1, 0.005);
  for (size_t k = 0; k < m->nd; k++) {
    m->dampers[k].law = k / 2 % 2 ? MHF_LAW_COULOMB : MHF_LAW_MHF;
    m->dampers[k].gain = k / 2 % 2 ? 100.0 : 490.5;
    m->dampers[k].n_min = 20.0;
  }
  specialised_case("frame, Coulomb and n_min by storey", m, &ex, NULL);
  /* the laws alternate in each pair: no twins (generic either way) */
  specialised_case("frame, Reid and lag in each pair", reid_and_lag(0), &ex, NULL);
  /* storey 1: a damper, another unlike it, then two twins of the first
   * (a run of two that is not next to its like); storey 2 without dampers */
  m = frame_model(490.5, 1, 0.005);
  m->dampers[1].mu = 0.1;
  for (size_t k = 2; k < 4; k++) {
    m->dampers[k].L[0] = m->dampers[0].L[0];
    m->dampers[k].L[1] = 0.0;
  }
  specialised_case("frame, storey 1 with four dampers, two of them twins", m, &ex, NULL);
  m = frame_model(490.5, 1, 0.005);
  m->dampers[3].law = MHF_LAW_VISCOUS; /* storey 2 keeps its other damper */
  m->dampers[3].gain = 5.0;
  specialised_case("frame, a viscous damper", m, &ex, NULL);
  m = frame_model(490.5, 0, 0.005);
  double y0[6] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  mhf_excitation none = {NULL, 0, 0.0};
  specialised_case("frame, free vibration", m, &none, y0);
  specialised_case("SDOF", sdof_model(MHF_LAW_MHF, 0.2, 5.0), &ex, NULL);
  m = frame_model(490.5, 1, 0.005);
  for (size_t k = 0; k < m->nd; k++)
    m->dampers[k].brace_stiffness = 3000.0;
  specialised_case("frame, braces (generic either way)", m, &ex, NULL);
  free(ag);
}

static void test_cost(void) {
  /* Not a pass/fail benchmark (bench/ does that): report the cost per step
   * of the frame, 12 dampers, 60 s at dt = 0.001. */
  size_t npts = 3000;
  double *ag = synthetic_motion(npts, 0.02, 300.0);
  mhf_model *m = frame_model(490.5, 1, 0.005);
  mhf_excitation ex = {ag, npts, 0.02};
  mhf_error e;
  mhf_stepper_options o = {.dt = 0.001};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  mhf_history *h;
  mhf_stepper_stats st = {0};
  double best = 1e30;
  for (int r = 0; r < 3; r++) {
    clock_t c0 = clock();
    if (mhf_stepper_run(s, &ex, NULL, NULL, 60.0, &h, &st, &e))
      die_err("run", &e);
    double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    best = fmin(best, cpu);
    mhf_history_destroy(h);
  }
  printf("  cost: frame Case III, 12 dampers, %zu steps: %.1f ms CPU (%.0f ns per step)\n",
         st.steps, best * 1e3, best * 1e9 / (double)st.steps);
  check_true("cost measured", best > 0);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
  free(ag);
}

int main(void) {
  test_frame_energy();
  test_homogeneity();
  test_modal();
  test_stick();
  test_specialised();
  test_cost();
  return mhf_test_summary();
}
