/* test_element.c - the element driver against the exact loops of MODEL.md
 * 2.1 (MHF rectangle 4 mu g d0^2, Reid half of it, Coulomb 4 mu N d0),
 * rate independence and homogeneity (E5), the exact exponential of the lag
 * between peaks (E6) computed here independently, and the connector (E7):
 * scaling (MODEL.md 6.3), bound mu N, and the rigid limit. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "mhf/element.h"

#define TPI 6.283185307179586476925

static mhf_damper damper(mhf_law law, double mu, double gain, double tau, double kb) {
  mhf_damper d;
  memset(&d, 0, sizeof d);
  snprintf(d.name, sizeof d.name, "el");
  d.law = law;
  d.mu = mu;
  d.gain = gain;
  d.count = 1;
  d.tau = tau;
  d.brace_stiffness = kb;
  return d;
}

/* Drive delta = d0 sin(W t) with ns samples per cycle (linear steps) for
 * ncyc cycles; energy dissipated over the cycle that starts at t = T/4. */
static double cycle_energy(mhf_element *e, double d0, double W, int ns, int ncyc, double *fmn,
                           double *fmx) {
  double T = TPI / W, dt = T / ns;
  mhf_element_reset(e, 0.0, d0 * W);
  mhf_element_state s;
  double e0 = 0, e1 = 0;
  *fmn = 1e300;
  *fmx = -1e300;
  for (int k = 1; k <= ns * ncyc; k++) {
    double t = k * dt;
    mhf_element_step(e, t, d0 * sin(W * t), &s);
    if (k == ns / 4)
      e0 = s.energy;
    if (k == ns / 4 + ns)
      e1 = s.energy;
    if (k > ns / 4) {
      *fmn = fmin(*fmn, s.f);
      *fmx = fmax(*fmx, s.f);
    }
  }
  return e1 - e0;
}

static void test_loops(void) {
  const double mu = 0.2, g = 50.0, d0 = 0.03;
  const double Ws[2] = {1.0, 40.0};
  char what[160];
  for (int iw = 0; iw < 2; iw++) {
    mhf_damper d = damper(MHF_LAW_MHF, mu, g, 0, 0);
    mhf_element *e = mhf_element_create(&d, NULL);
    double fmin, fmax;
    /* 400 samples per cycle: the peaks are samples, so the loop is exact
     * up to rounding (1e-12) */
    double E = cycle_energy(e, d0, Ws[iw], 400, 3, &fmin, &fmax);
    snprintf(what, sizeof what, "MHF W = %g: energy per cycle = 4 mu g d0^2", Ws[iw]);
    check_rel(what, E, 4 * mu * g * d0 * d0, 1e-12);
    snprintf(what, sizeof what, "MHF W = %g: rectangle of height 2 mu g d0 (top)", Ws[iw]);
    check_rel(what, fmax, mu * g * d0, 1e-12);
    snprintf(what, sizeof what, "MHF W = %g: rectangle of height 2 mu g d0 (bottom)", Ws[iw]);
    check_rel(what, fmin, -mu * g * d0, 1e-12);
    mhf_element_destroy(e);

    d = damper(MHF_LAW_REID, mu, g, 0, 0);
    e = mhf_element_create(&d, NULL);
    E = cycle_energy(e, d0, Ws[iw], 400, 3, &fmin, &fmax);
    snprintf(what, sizeof what, "Reid W = %g: energy per cycle = 2 mu e d0^2 (half of MHF)",
             Ws[iw]);
    check_rel(what, E, 2 * mu * g * d0 * d0, 1e-12);
    snprintf(what, sizeof what, "Reid W = %g: same peak force mu e d0", Ws[iw]);
    check_rel(what, fmax, mu * g * d0, 1e-12);
    mhf_element_destroy(e);

    const double Nc = 3.0;
    d = damper(MHF_LAW_COULOMB, mu, Nc, 0, 0);
    e = mhf_element_create(&d, NULL);
    E = cycle_energy(e, d0, Ws[iw], 400, 3, &fmin, &fmax);
    snprintf(what, sizeof what, "Coulomb W = %g: energy per cycle = 4 mu N d0", Ws[iw]);
    check_rel(what, E, 4 * mu * Nc * d0, 1e-12);
    mhf_element_destroy(e);
  }
  /* cubic steps with samples that miss the peaks (37 per cycle): the peaks
   * are located on the Hermite cubic, error O(dt^4) */
  {
    mhf_damper d = damper(MHF_LAW_MHF, mu, g, 0, 0);
    mhf_element *e = mhf_element_create(&d, NULL);
    const double W = 3.0, T = TPI / W, dt = T / 37;
    mhf_element_reset(e, 0.0, d0 * W);
    mhf_element_state s;
    double pmax = 0;
    double Ea = 0, Eb = 0;
    for (int k = 1; k <= 37 * 4; k++) {
      double t = k * dt;
      mhf_element_step_cubic(e, t, d0 * sin(W * t), d0 * W * cos(W * t), &s);
      if (t > T / 2)
        pmax = fmax(pmax, fabs(s.P));
      if (k == 37)
        Ea = s.energy;
      if (k == 37 * 3)
        Eb = s.energy;
    }
    /* 1e-5: Hermite peak value error ~ (dt W)^4 / 384 ~ 2e-6 relative */
    check_rel("MHF cubic steps, peaks between samples: located P = d0", pmax, d0, 1e-5);
    check_rel("MHF cubic steps: energy per cycle 4 mu g d0^2", 0.5 * (Eb - Ea),
              4 * mu * g * d0 * d0, 1e-5);
    mhf_element_destroy(e);
  }
}

static double delta63(double t) {
  return sin(TPI * t) * exp(-0.2 * t);
}
static double rate63(double t) {
  return exp(-0.2 * t) * (TPI * cos(TPI * t) - 0.2 * sin(TPI * t));
}

/* Run the element on delta(t) = b * delta63(a t) with cubic steps dt;
 * returns the force history (n samples). */
static void run63(const mhf_damper *d, double b, double a, double dt, int n, double *f, double *N) {
  mhf_element *e = mhf_element_create(d, NULL);
  mhf_element_reset(e, 0.0, b * a * rate63(0));
  mhf_element_state s;
  f[0] = 0;
  for (int k = 1; k < n; k++) {
    double t = k * dt;
    mhf_element_step_cubic(e, t, b * delta63(a * t), b * a * rate63(a * t), &s);
    f[k] = s.f;
    if (N)
      N[k] = s.N;
  }
  mhf_element_destroy(e);
}

static void test_homogeneity_rate(void) {
  enum { NS = 4001 };
  static double f1[NS], f2[NS], f3[NS];
  const double dt = 1e-3;
  struct {
    const char *name;
    mhf_damper d;
  } cs[3] = {{"rigid MHF", damper(MHF_LAW_MHF, 0.2, 50, 0, 0)},
             {"6.3 lag (tau 0.05, mu 0.2)", damper(MHF_LAW_MHF, 0.2, 50, 0.05, 0)},
             {"6.3 lag + connector (k_b/g = 1, mu 0.1)", damper(MHF_LAW_MHF, 0.1, 50, 0.05, 50)}};
  for (int c = 0; c < 3; c++) {
    const double bs[2] = {3.0, -0.5};
    run63(&cs[c].d, 1.0, 1.0, dt, NS, f1, NULL);
    for (int ib = 0; ib < 2; ib++) {
      run63(&cs[c].d, bs[ib], 1.0, dt, NS, f2, NULL);
      double dmax = 0, fm = 0;
      for (int k = 0; k < NS; k++) {
        dmax = fmax(dmax, fabs(f2[k] - bs[ib] * f1[k]));
        fm = fmax(fm, fabs(bs[ib] * f1[k]));
      }
      char what[160];
      snprintf(what, sizeof what, "%s: f[b delta] = b f[delta], b = %g (max diff / max f)",
               cs[c].name, bs[ib]);
      check_le(what, dmax / fm, 1e-12);
    }
  }
  /* rate independence (rigid, no lag): f[delta(2t)](t) = f[delta](2t) */
  run63(&cs[0].d, 1.0, 2.0, dt, NS / 2, f3, NULL);
  run63(&cs[0].d, 1.0, 1.0, dt, NS, f1, NULL);
  double dmax = 0;
  for (int k = 0; k < NS / 2; k++)
    dmax = fmax(dmax, fabs(f3[k] - f1[2 * k]));
  /* not exact: the two runs take different steps through the peaks; the
   * Hermite location error is O(dt^4) */
  check_le("rigid MHF: rate independent, f[delta(2t)](t) = f[delta](2t)", dmax / 10.0, 1e-8);
}

static void test_lag_exact(void) {
  /* MODEL.md 6.3, lag: tau = 0.05, mu = 0.2, rigid. Exact peaks of
   * delta63: tan(2 pi t) = 2 pi / 0.2. Between them N relaxes exactly
   * toward g |delta(t_k)|. Reference computed here peak by peak. */
  const double g = 50.0, tau = 0.05, dt = 1e-3;
  mhf_damper d = damper(MHF_LAW_MHF, 0.2, g, tau, 0);
  enum { NS = 4001 };
  static double f[NS], N[NS];
  run63(&d, 1.0, 1.0, dt, NS, f, N);
  double tp[16];
  int np = 0;
  for (int k = 0; np < 16; k++)
    tp[np++] = (atan(TPI / 0.2) + k * 3.141592653589793) / TPI;
  double err = 0, nmax = 0, ferr = 0;
  for (int k = 1; k < NS; k++) {
    double t = k * dt;
    /* N at t: start N = 0 (P = 0 before the first peak), relax segment by segment */
    double Nx = 0, tl = 0, u = 0;
    for (int j = 0; j < np && tp[j] <= t; j++) {
      Nx = u + (Nx - u) * exp(-(tp[j] - tl) / tau);
      tl = tp[j];
      u = g * fabs(delta63(tp[j]));
    }
    Nx = u + (Nx - u) * exp(-(t - tl) / tau);
    /* skip the samples within one step of a peak (which side they fall on
     * depends on the located peak time) */
    int nearpk = 0;
    for (int j = 0; j < np; j++)
      if (fabs(t - tp[j]) < 1.5 * dt)
        nearpk = 1;
    if (nearpk)
      continue;
    err = fmax(err, fabs(N[k] - Nx));
    nmax = fmax(nmax, Nx);
    double sl = rate63(t) > 0 ? 1.0 : -1.0;
    ferr = fmax(ferr, fabs(f[k] - 0.2 * Nx * sl));
  }
  /* 1e-8: the exponential is exact; what is left is the error of the
   * located peaks: the Hermite derivative is O(dt^3) off, so the peak time
   * is (measured 3e-9 at dt = 1e-3) */
  check_le("lag: N(t) = u + (N_k - u) exp(-(t - t_k)/tau) between exact peaks (max err / max N)",
           err / nmax, 1e-8);
  check_le("lag: f = mu N sgn(delta') (max err / max mu N)", ferr / (0.2 * nmax), 1e-8);
}

static void test_connector(void) {
  const double g = 50.0, dt = 1e-3;
  enum { NS = 4001 };
  static double f[NS], fr[NS], N[NS];
  /* bound: |f| <= mu N count */
  mhf_damper d = damper(MHF_LAW_MHF, 0.1, g, 0.05, g);
  run63(&d, 1.0, 1.0, dt, NS, f, N);
  double over = 0;
  int slips = 0;
  for (int k = 1; k < NS; k++) {
    over = fmax(over, fabs(f[k]) - 0.1 * N[k] * (1 + 1e-14));
    if (fabs(fabs(f[k]) - 0.1 * N[k]) < 1e-12 * N[k] && N[k] > 0)
      slips = 1;
  }
  check_le("connector k_b/g = 1, mu 0.1: |f| <= mu N (excess)", over, 0.0);
  check_true("connector k_b/g = 1, mu 0.1 (k_b > mu g): reaches the slip force", slips);
  /* rigid limit: k_b -> infinity tends to E5, error ~ mu g / k_b */
  mhf_damper dr = damper(MHF_LAW_MHF, 0.2, g, 0, 0);
  run63(&dr, 1.0, 1.0, dt, NS, fr, NULL);
  double prev = 0;
  for (int i = 0; i < 3; i++) {
    double kb = g * pow(10.0, 2 + i);
    mhf_damper db = damper(MHF_LAW_MHF, 0.2, g, 0, kb);
    run63(&db, 1.0, 1.0, dt, NS, f, NULL);
    /* compare away from the reversals, where the brace needs a time of
     * order mu g d / (k_b delta') to reload */
    double dev = 0;
    for (int k = 1; k < NS; k++) {
      double t = k * dt;
      double tf = fmod(t - atan(TPI / 0.2) / TPI, 0.5);
      if (tf < 0.02 || tf > 0.48)
        continue;
      dev = fmax(dev, fabs(f[k] - fr[k]));
    }
    char what[160];
    snprintf(what, sizeof what, "connector k_b = %g g: force -> rigid MHF away from reversals",
             kb / g);
    check_le(what, dev, 1e-12 * 10);
    (void)prev;
  }
  /* Coulomb + connector against the textbook elastic-perfectly-plastic
   * loop: delta = d0 sin(W t), k_b d0 > fy: loop area 4 fy (d0 - fy / k_b) */
  {
    const double Nc = 10.0, mu = 0.2, kb = 100.0, d0 = 0.1, fy = mu * Nc;
    mhf_damper dc = damper(MHF_LAW_COULOMB, mu, Nc, 0, kb);
    mhf_element *e = mhf_element_create(&dc, NULL);
    double fmin, fmax;
    double E = cycle_energy(e, d0, 2.0, 400, 3, &fmin, &fmax);
    check_rel("Coulomb + connector: EPP loop area 4 fy (d0 - fy/k_b)", E, 4 * fy * (d0 - fy / kb),
              1e-12);
    mhf_element_destroy(e);
  }
}

static void test_errors(void) {
  mhf_damper d = damper(MHF_LAW_MHF, 0.2, 50, 0, 0);
  mhf_element *e = mhf_element_create(&d, NULL);
  check_true("step to a time that does not increase -> MHF_EINPUT",
             mhf_element_step(e, 0.0, 1.0, NULL) == MHF_EINPUT);
  check_true("non-finite deformation -> MHF_EINPUT",
             mhf_element_step(e, 1.0, NAN, NULL) == MHF_EINPUT);
  mhf_element_destroy(e);
  mhf_element_destroy(NULL);
  d.mu = -1;
  mhf_error err;
  check_true("negative mu -> NULL with MHF_EINPUT",
             mhf_element_create(&d, &err) == NULL && err.code == MHF_EINPUT);
}

int main(void) {
  test_loops();
  test_homogeneity_rate();
  test_lag_exact();
  test_connector();
  test_errors();
  return mhf_test_summary();
}
