/* test_stepper_sdof.c - the SDOF MHF oscillator against the exact results
 * of MODEL.md section 4 (E11 decay, exact period, alpha >= 1/2), the exact
 * harmonic steady state (solved here by Newton, independent code), and the
 * measured order of convergence. */
#include "test_stepper_util.h"

static mhf_history *run_free(double alpha, double dt, double dur, mhf_stepper_stats *st) {
  mhf_model *m = sdof_model(MHF_LAW_MHF, 0.2, alpha * TPI * TPI / 0.2);
  mhf_error e;
  mhf_stepper_options o = {.dt = dt};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  double y0 = 1.0;
  mhf_history *h;
  if (mhf_stepper_run(s, NULL, &y0, NULL, dur, &h, st, &e))
    die_err("run", &e);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
  return h;
}

/* Successive values taken by P (the located peaks). */
static size_t peaks_from_P(const mhf_history *h, double *pk, size_t maxp) {
  size_t np = 0;
  double last = h->P[0];
  for (size_t k = 1; k < h->nt && np < maxp; k++)
    if (h->P[k] != last) {
      last = h->P[k];
      pk[np++] = last;
    }
  return np;
}

static void test_decay_and_period(void) {
  const double alphas[] = {0.05, 0.15, 0.30, 0.40};
  /* dt = T/2000: the trapezoidal period error (w dt)^2/12 = 8e-7 and the
   * located peaks are accurate to ~1e-9 (third order, measured), so 1e-5
   * leaves a wide margin while a first-order peak treatment would fail. */
  const double dt = 1.0 / 2000, tol = 1e-5;
  for (size_t ia = 0; ia < 4; ia++) {
    double a = alphas[ia], gam = (1 - 2 * a) * (1 - 2 * a);
    mhf_stepper_stats st = {0};
    mhf_history *h = run_free(a, dt, 3.2, &st);
    double pk[16];
    size_t np = peaks_from_P(h, pk, 16);
    char what[128];
    snprintf(what, sizeof what, "alpha %.2f: peaks found", a);
    check_true(what, np >= 5);
    snprintf(what, sizeof what, "alpha %.2f: first-cycle decay P2/Y0 = (1-2a)^2 (E11)", a);
    check_rel(what, pk[1], gam, tol);
    snprintf(what, sizeof what, "alpha %.2f: second-cycle decay P4/P2 (E11)", a);
    check_rel(what, pk[3] / pk[1], gam, tol);
    /* Period: each half cycle is a cosine about alpha P, crossing its offset
     * a quarter period after the peak with maximal slope and zero curvature;
     * linear interpolation of those crossings is accurate to O(dt^3). */
    double tc[16];
    size_t nc = 0;
    for (size_t k = 1; k < h->nt && nc < 16; k++) {
      double c = a * h->P[k];
      if (h->P[k] != h->P[k - 1])
        continue; /* sample straddles a peak */
      double f0 = h->y[k - 1] - c, f1 = h->y[k] - c;
      if (f0 == 0 || f0 * f1 < 0)
        tc[nc++] = ((double)k - 1 + f0 / (f0 - f1)) * h->dt;
    }
    snprintf(what, sizeof what, "alpha %.2f: offset crossings found", a);
    check_true(what, nc >= 5);
    snprintf(what, sizeof what, "alpha %.2f: period 2 pi / omega (crossings 1 -> 3)", a);
    check_rel(what, tc[2] - tc[0], 1.0, tol);
    snprintf(what, sizeof what, "alpha %.2f: period 2 pi / omega (crossings 2 -> 4)", a);
    check_rel(what, tc[3] - tc[1], 1.0, tol);
    mhf_history_destroy(h);
  }
}

static void test_alpha_half_and_above(void) {
  const double dt = 1.0 / 2000;
  /* alpha = 1/2: stops at y = (2 alpha - 1) Y0 = 0 after half a period, where
   * P = 0 removes the friction and the spring force vanishes: rest. */
  {
    mhf_stepper_stats st = {0};
    mhf_history *h = run_free(0.5, dt, 3.0, &st);
    double ymax = 0;
    for (size_t k = (size_t)(0.5 / dt) + 1; k < h->nt; k++)
      if (fabs(h->y[k]) > ymax)
        ymax = fabs(h->y[k]);
    /* 1e-6: the stop is located to ~1e-9; what is left oscillates freely
     * with that amplitude. */
    check_le("alpha 0.50: rest at y = 0 after the first peak (max |y| for t > T/2)", ymax, 1e-6);
    check_rel("alpha 0.50: y(T/2) = 0", h->y[(size_t)(0.5 / dt)] + 1.0, 1.0, 1e-6);
    mhf_history_destroy(h);
  }
  /* 1/2 < alpha < 1: by E2-E4 the mass stops every half period at
   * (2 alpha - 1)^k Y0 without crossing zero (the capacity alpha k |y| is
   * below the spring force k |y|, so it cannot stay stuck, and it moves on
   * in the same direction): monotone geometric creep, not rest. */
  {
    double a = 0.75, r = 2 * a - 1;
    mhf_stepper_stats st = {0};
    mhf_history *h = run_free(a, dt, 3.0, &st);
    double pk[16];
    size_t np = peaks_from_P(h, pk, 16);
    check_true("alpha 0.75: stops found", np >= 4);
    check_rel("alpha 0.75: first stop at (2a-1) Y0", pk[0], r, 1e-6);
    check_rel("alpha 0.75: second stop at (2a-1)^2 Y0", pk[1], r * r, 1e-6);
    check_rel("alpha 0.75: third stop at (2a-1)^3 Y0", pk[2], r * r * r, 1e-6);
    check_rel("alpha 0.75: y(T/2) = (2a-1) Y0", h->y[(size_t)(0.5 / dt)], r, 1e-6);
    check_rel("alpha 0.75: y(T) = (2a-1)^2 Y0", h->y[(size_t)(1.0 / dt)], r * r, 1e-6);
    int mono = 1, pos = 1;
    for (size_t k = 1; k < h->nt; k++) {
      if (h->y[k] > h->y[k - 1] * (1 + 1e-12) + 1e-15)
        mono = 0;
      if (h->y[k] < 0)
        pos = 0;
    }
    check_true("alpha 0.75: y never increases", mono);
    check_true("alpha 0.75: y never crosses zero", pos);
    mhf_history_destroy(h);
  }
  /* alpha >= 1: capacity mu g Y0 >= k Y0, stuck at y0 for ever. */
  const double big[] = {1.0, 1.5};
  for (int i = 0; i < 2; i++) {
    mhf_stepper_stats st = {0};
    double sf;
    st.stick_fraction = &sf;
    mhf_history *h = run_free(big[i], dt, 2.0, &st);
    double dev = 0, fdev = 0;
    for (size_t k = 0; k < h->nt; k++) {
      if (fabs(h->y[k] - 1.0) > dev)
        dev = fabs(h->y[k] - 1.0);
      /* static equilibrium: k y + f = 0 */
      if (fabs(h->f[k] + TPI * TPI * h->y[k]) > fdev)
        fdev = fabs(h->f[k] + TPI * TPI * h->y[k]);
    }
    char what[128];
    snprintf(what, sizeof what, "alpha %.1f: stays at y0 (max |y - y0|)", big[i]);
    check_le(what, dev, 1e-12);
    snprintf(what, sizeof what, "alpha %.1f: reaction balances the spring (max |f + k y|)", big[i]);
    check_le(what, fdev, 1e-9);
    snprintf(what, sizeof what, "alpha %.1f: stick fraction", big[i]);
    check_rel(what, sf, 1.0, 1e-12);
    mhf_history_destroy(h);
  }
}

/* ---- exact harmonic steady state, MODEL.md 4 ---- */

typedef struct ss {
  double w, W, a, Wa;
} ss;

/* y(t) and y'(t) of the sliding half cycle for amplitude Y, phase phi */
static void ss_eval(const ss *p, double Y, double phi, double t, double *y, double *yd) {
  double w = p->w, W = p->W, D = w * w - W * W;
  double B = -p->Wa * W * cos(phi) / (w * D);
  double C = Y * (1 - p->a) - p->Wa * sin(phi) / D;
  *y = p->a * Y + p->Wa / D * sin(W * t + phi) + B * sin(w * t) + C * cos(w * t);
  *yd = p->Wa * W / D * cos(W * t + phi) + B * w * cos(w * t) - C * w * sin(w * t);
}

static int ss_solve(const ss *p, double *Y, double *phi) {
  /* start from the equivalent linear oscillator (E13) */
  double w = p->w, W = p->W;
  double eta = 4 * p->a / 3.141592653589793;
  double den = sqrt((w * w - W * W) * (w * w - W * W) + eta * eta * w * w * w * w);
  double y = p->Wa / den, ph = atan2(eta * w * w, w * w - W * W) + 1.5707963267948966;
  double T2 = 3.141592653589793 / W;
  for (int it = 0; it < 100; it++) {
    double f1, f2, e = 1e-7;
    ss_eval(p, y, ph, T2, &f1, &f2);
    f1 += y;
    double a1, a2, b1, b2;
    ss_eval(p, y + e * y, ph, T2, &a1, &a2);
    a1 += y + e * y;
    ss_eval(p, y, ph + e, T2, &b1, &b2);
    b1 += y;
    double J11 = (a1 - f1) / (e * y), J21 = (a2 - f2) / (e * y);
    double J12 = (b1 - f1) / e, J22 = (b2 - f2) / e;
    double det = J11 * J22 - J12 * J21;
    double dy = (f1 * J22 - f2 * J12) / det, dp = (J11 * f2 - J21 * f1) / det;
    y -= dy;
    ph -= dp;
    if (fabs(dy) < 1e-14 * fabs(y) && fabs(dp) < 1e-13)
      break;
  }
  *Y = y;
  *phi = ph;
  /* the assumption: y' < 0 over the whole half period */
  for (int k = 1; k < 1000; k++) {
    double yy, yd;
    ss_eval(p, y, ph, T2 * k / 1000.0, &yy, &yd);
    if (yd >= 0)
      return 1;
  }
  return 0;
}

static void test_steady_state(void) {
  const double pairs[][2] = {{0.30, 0.95}, {0.15, 1.3}, {0.10, 0.8}, {0.25, 0.7}};
  for (int ip = 0; ip < 4; ip++) {
    ss p = {TPI, pairs[ip][1] * TPI, pairs[ip][0], 10.0};
    double Y, phi;
    int bad = ss_solve(&p, &Y, &phi);
    char what[160];
    snprintf(what, sizeof what, "steady state alpha %.2f W/w %.2f: exact solution slides", p.a,
             pairs[ip][1]);
    check_true(what, !bad);
    /* drive with a_g = -Wa sin(W t) (so the load is +Wa sin W t), sampled
     * finely: piecewise-linear interpolation error (W dt)^2/8 ~ 1e-8 */
    double dtr = 1.0 / 4000, dur = 60.0;
    size_t npts = (size_t)(dur / dtr) + 1;
    double *ag = malloc(npts * sizeof(double));
    for (size_t k = 0; k < npts; k++)
      ag[k] = -p.Wa * sin(p.W * (double)k * dtr);
    mhf_model *m = sdof_model(MHF_LAW_MHF, 0.2, p.a * TPI * TPI / 0.2);
    mhf_error e;
    mhf_stepper *s = mhf_stepper_create(m, NULL, &e);
    if (!s)
      die_err("create", &e);
    mhf_excitation ex = {ag, npts, dtr};
    mhf_history *h;
    if (mhf_stepper_run(s, &ex, NULL, NULL, dur - 1e-9, &h, NULL, &e))
      die_err("run", &e);
    /* amplitude over the last 10 forcing periods */
    double Tf = TPI / p.W, ymax = 0;
    for (size_t k = (size_t)((dur - 10 * Tf) / h->dt); k < h->nt; k++)
      if (fabs(h->y[k]) > ymax)
        ymax = fabs(h->y[k]);
    snprintf(what, sizeof what, "steady state alpha %.2f W/w %.2f: amplitude vs exact Y", p.a,
             pairs[ip][1]);
    /* 1e-3: the brief's tolerance; output sampling at dt = T/4000 limits the
     * read-off peak to ~(pi/4000)^2/2 = 3e-7 */
    check_rel(what, ymax, Y, 1e-3);
    free(ag);
    mhf_history_destroy(h);
    mhf_stepper_destroy(s);
    mhf_model_destroy(m);
  }
}

/* ---- order of convergence ---- */

static double *ord_ag = NULL;
static size_t ord_npts = 0;
static const double ord_dtr = 0.01 / 256;

/* y(tend) of a damped SDOF under a smooth two-harmonic load given on a fine
 * grid (each record step is a multiple of every step used, so the load is
 * the same in every run). */
static double forced_response_at(mhf_law law, double dt, double tend) {
  if (!ord_ag) {
    ord_npts = (size_t)(4.0 / ord_dtr) + 2;
    ord_ag = malloc(ord_npts * sizeof(double));
    for (size_t k = 0; k < ord_npts; k++) {
      double t = (double)k * ord_dtr;
      ord_ag[k] = -8.0 * sin(TPI * 0.7 * t) - 3.0 * sin(TPI * 1.9 * t);
    }
  }
  double gain = law == MHF_LAW_VISCOUS ? 0.3 : law == MHF_LAW_COULOMB ? 2.0 : 0.2 * TPI * TPI / 0.2;
  mhf_model *m = sdof_model(law, 0.2, gain);
  m->C[0] = 0.2;
  mhf_error e;
  mhf_stepper_options o = {.dt = dt, .output_dt = 0.01};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  mhf_excitation ex = {ord_ag, ord_npts, ord_dtr};
  mhf_history *h;
  if (mhf_stepper_run(s, &ex, NULL, NULL, tend, &h, NULL, &e))
    die_err("run", &e);
  double y = h->y[h->nt - 1];
  mhf_history_destroy(h);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
  return y;
}

static void test_order(void) {
  const mhf_law laws[] = {MHF_LAW_VISCOUS, MHF_LAW_COULOMB, MHF_LAW_MHF};
  const char *names[] = {"viscous (no events)", "Coulomb (reversals located, impulse split)",
                         "MHF (peaks located, P jumps)"};
  const double tend = 3.0;
  for (int il = 0; il < 3; il++) {
    double ref = forced_response_at(laws[il], 0.01 / 2048, tend);
    double err[5], lx[5], ly[5];
    for (int k = 0; k < 5; k++) {
      double dt = 0.01 / (8 << k);
      err[k] = fabs(forced_response_at(laws[il], dt, tend) - ref);
      lx[k] = log(dt);
      ly[k] = log(err[k]);
    }
    printf("  order %s: errors at T/800..T/12800: %.3e %.3e %.3e %.3e %.3e\n", names[il], err[0],
           err[1], err[2], err[3], err[4]);
    char what[200];
    if (il < 2) {
      /* [3.5, 4.6]: a clean second-order ratio (measured 4.00-4.05) */
      for (int k = 0; k < 2; k++) {
        snprintf(what, sizeof what, "%s: error ratio halving dt T/%d -> T/%d is ~4", names[il],
                 800 << k, 1600 << k);
        check_true(what, err[k] / err[k + 1] > 3.5 && err[k] / err[k + 1] < 4.6);
      }
    } else {
      /* MHF: the smooth O(dt^2) part of the error is small, so the placement
       * of the peaks inside the steps scatters single ratios (1.2 .. 18
       * measured); the least-squares order over 5 halvings is ~2 or more.
       * A first-order treatment of the peaks would give 1. */
      double mx = 0, my = 0, sxx = 0, sxy = 0;
      for (int k = 0; k < 5; k++) {
        mx += lx[k] / 5;
        my += ly[k] / 5;
      }
      for (int k = 0; k < 5; k++) {
        sxx += (lx[k] - mx) * (lx[k] - mx);
        sxy += (lx[k] - mx) * (ly[k] - my);
      }
      snprintf(what, sizeof what, "%s: least-squares order over dt = T/800 .. T/12800", names[il]);
      check_true(what, sxy / sxx > 1.8);
      printf("  measured order %.2f\n", sxy / sxx);
    }
  }
}

int main(void) {
  test_decay_and_period();
  test_alpha_half_and_above();
  test_steady_state();
  test_order();
  return mhf_test_summary();
}
