/* test_rvt.c - the random vibration module against closed forms and
 * independent computations:
 *  - white noise on a viscous SDOF: sigma_y^2 = pi S0 / (2 zeta w^3),
 *    sigma_v^2 = pi S0 / (2 zeta w) (lambda_2), lambda_1 by partial
 *    fractions, the absolute acceleration from equilibrium
 *    (w^4 lambda_0 + 4 zeta^2 w^2 lambda_2), a viscous damper's force
 *    (c^2 lambda_2 of its deformation);
 *  - white noise on a hysteretic SDOF (loss factor eta = s / k): the
 *    integrals of 1 / ((W^2 - w^2)^2 + (eta w^2)^2) by partial fractions
 *    over the complex poles (docs/stochastic.md derives them); the same
 *    SDOF under the viscous linearization (zeta_e = 2 alpha / pi);
 *  - the Kanai-Tajimi variance pi S0 w_g (1 + 4 z_g^2) / (2 z_g) and the
 *    Clough-Penzien one against a dense trapezoid written here;
 *  - the peak factors against the formulas coded again here (Vanmarcke's
 *    mean by a trapezoid of 2e5 panels instead of Simpson's rule);
 *  - a table PSD and its variance (exact for a piecewise-linear Phi);
 *  - bad PSDs are refused.
 * The white band is cut at 1e7 w: the truncation of sigma_y^2 is below
 * 1e-20 and that of the acceleration's lambda_0 about 1e-8 relative. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/linear.h"
#include "mhf/psd.h"
#include "mhf/stochastic.h"

/* quadrature tolerance asked of mhf_rvt_compute and the one checked: the
 * estimate is conservative, so the moments are checked at 1e-7 */
#define TOL_ASK 1e-9
#define TOL_CHECK 1e-7

static mhf_model *sdof(double w, double zeta, int law, double gain, double mu) {
  mhf_error err;
  mhf_model *m = mhf_model_create(1, law >= 0 ? 1 : 0, &err);
  m->M[0] = 1.0;
  m->K[0] = w * w;
  m->C[0] = 2.0 * zeta * w;
  if (law >= 0) {
    mhf_damper *d = &m->dampers[0];
    snprintf(d->name, sizeof d->name, "d1");
    d->law = (mhf_law)law;
    d->gain = gain;
    d->mu = mu;
    d->L[0] = 1.0;
  }
  return m;
}

static mhf_rvt *run(mhf_model *m, const mhf_psd *p, mhf_linearization kind) {
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, &(mhf_linear_options){.kind = kind}, &err);
  if (!L) {
    printf("FAIL: plan: %s\n", err.message);
    exit(1);
  }
  mhf_rvt_options o = {MHF_PEAK_DER_KIUREGHIAN, TOL_ASK, 0, 0};
  mhf_rvt *r = NULL;
  if (mhf_rvt_compute(L, p, &o, &r, &err)) {
    printf("FAIL: rvt: %s\n", err.message);
    exit(1);
  }
  mhf_linear_destroy(L);
  return r;
}

static mhf_psd white(double S0, double cutoff) {
  mhf_psd p;
  memset(&p, 0, sizeof p);
  p.model = MHF_PSD_WHITE;
  p.S0 = S0;
  p.cutoff = cutoff;
  p.duration = 20.0;
  return p;
}

static void test_viscous_sdof(void) {
  double w = 2.0 * M_PI, z = 0.05, S0 = 3.0;
  mhf_model *m = sdof(w, z, -1, 0, 0);
  mhf_psd p = white(S0, 1e7 * w);
  mhf_rvt *r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  double l0 = M_PI * S0 / (2 * z * w * w * w), l2 = M_PI * S0 / (2 * z * w);
  double a = w * w * (1 - 2 * z * z), b = 2 * z * w * w * sqrt(1 - z * z);
  double l1 = S0 / b * (M_PI / 2 + atan(a / b));
  check_rel("viscous SDOF lambda_0 = pi S0 / (2 zeta w^3)", r->lambda[0], l0, TOL_CHECK);
  check_rel("viscous SDOF lambda_1 (partial fractions)", r->lambda[1], l1, TOL_CHECK);
  check_rel("viscous SDOF lambda_2 = pi S0 / (2 zeta w)", r->lambda[2], l2, TOL_CHECK);
  size_t ia = mhf_rvt_index(r, 1, 0);
  check_rel("viscous SDOF acceleration lambda_0 = w^4 l0 + 4 z^2 w^2 l2", r->lambda[3 * ia],
            w * w * w * w * l0 + 4 * z * z * w * w * l2, 1e-6);
  check_rel("viscous SDOF base shear = m a", r->lambda[3 * (r->nout - 1)], r->lambda[3 * ia],
            1e-12);
  check_rel("rms = sqrt(lambda_0)", r->rms[0], sqrt(l0), TOL_CHECK);
  check_rel("nu = sqrt(l2 / l0) / pi", r->nu[0], sqrt(l2 / l0) / M_PI, TOL_CHECK);
  check_rel("delta", r->delta[0], sqrt(1 - l1 * l1 / (l0 * l2)), 1e-6);
  check_rel("ground variance = 2 S0 cutoff", r->ground_lambda[0], 2 * S0 * 1e7 * w, 1e-9);
  mhf_rvt_destroy(r);
  mhf_model_destroy(m);

  /* the same damping as a viscous damper: its force is j W c d */
  double c = 2 * z * w;
  m = sdof(w, 0.0, MHF_LAW_VISCOUS, c, 0);
  p = white(S0, 1e7 * w);
  r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  check_rel("viscous damper: lambda_0 of y", r->lambda[0], l0, TOL_CHECK);
  size_t id = mhf_rvt_index(r, 2, 0), ifo = mhf_rvt_index(r, 3, 0);
  check_rel("viscous damper: deformation = y", r->lambda[3 * id], l0, TOL_CHECK);
  check_rel("viscous damper: force lambda_0 = c^2 lambda_2(d)", r->lambda[3 * ifo], c * c * l2,
            1e-6);
  mhf_rvt_destroy(r);
  mhf_model_destroy(m);
}

/* integral_0^inf W^(2k) dW / ((W^2 - w^2)^2 + c^2), k = 0 or 1, by the
 * poles p = w^2 + j c: 1/((W^2-p)(W^2-conj p)) = [1/(W^2-p) - 1/(W^2-conj p)]/(p - conj p)
 * and integral_0^inf dW / (W^2 + q^2) = pi / (2 q), Re q > 0 */
static double pole_integral(double w, double c, int k) {
  double complex p = w * w + I * c, pc = conj(p);
  double complex qa = csqrt(-p), qb = csqrt(-pc);
  double complex num = k == 0 ? 1.0 / qa - 1.0 / qb : p / qa - pc / qb;
  return creal(M_PI / 2 * num / (p - pc));
}

static void test_hysteretic_sdof(void) {
  double w = 2.0 * M_PI, S0 = 2.0, mu = 0.2, alpha = 0.15;
  double g = alpha * w * w / mu; /* alpha = mu g / (m w^2) */
  mhf_model *m = sdof(w, 0.0, MHF_LAW_MHF, g, mu);
  mhf_psd p = white(S0, 1e7 * w);
  mhf_rvt *r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  double c = 4 * mu * g / M_PI; /* eta w^2, E8 */
  double l0 = 2 * S0 * pole_integral(w, c, 0), l2 = 2 * S0 * pole_integral(w, c, 1);
  double l1 = S0 / c * (M_PI / 2 + atan(w * w / c));
  check_rel("hysteretic SDOF lambda_0 (poles of E13)", r->lambda[0], l0, TOL_CHECK);
  check_rel("hysteretic SDOF lambda_1", r->lambda[1], l1, TOL_CHECK);
  check_rel("hysteretic SDOF lambda_2", r->lambda[2], l2, TOL_CHECK);
  /* the damper force j s d: |f|^2 = s^2 |y|^2 */
  size_t ifo = mhf_rvt_index(r, 3, 0), ia = mhf_rvt_index(r, 1, 0);
  check_rel("hysteretic damper force lambda_0 = s^2 lambda_0", r->lambda[3 * ifo], c * c * l0,
            TOL_CHECK);
  /* a = -(k + j s) y: |a|^2 = (w^4 + s^2) |y|^2 */
  check_rel("hysteretic acceleration lambda_0 = (w^4 + s^2) lambda_0", r->lambda[3 * ia],
            (w * w * w * w + c * c) * l0, TOL_CHECK);
  check_true("quadrature converged", r->converged && r->rel_error <= TOL_ASK);
  mhf_rvt_destroy(r);
  /* the viscous linearization: zeta_e = 2 alpha / pi (MODEL.md 3), so the
   * white-noise closed form of the viscous oscillator */
  r = run(m, &p, MHF_LINEARIZATION_VISCOUS);
  double ze = 2 * alpha / M_PI;
  check_rel("viscous linearization: lambda_0 = pi S0 / (2 zeta_e w^3)", r->lambda[0],
            M_PI * S0 / (2 * ze * w * w * w), TOL_CHECK);
  check_rel("viscous linearization: lambda_2 = pi S0 / (2 zeta_e w)", r->lambda[2],
            M_PI * S0 / (2 * ze * w), 1e-6);
  mhf_rvt_destroy(r);
  mhf_model_destroy(m);
}

static void test_filters(void) {
  mhf_psd p;
  memset(&p, 0, sizeof p);
  p.model = MHF_PSD_KANAI_TAJIMI;
  p.S0 = 1.5;
  p.omega_g = 15.6;
  p.zeta_g = 0.6;
  p.duration = 10;
  mhf_model *m = sdof(2 * M_PI, 0.05, -1, 0, 0);
  mhf_rvt *r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  double want = M_PI * p.S0 * p.omega_g * (1 + 4 * p.zeta_g * p.zeta_g) / (2 * p.zeta_g);
  check_rel("Kanai-Tajimi variance pi S0 wg (1 + 4 zg^2) / (2 zg)", r->ground_lambda[0], want,
            TOL_CHECK);
  check_true("Kanai-Tajimi lambda_2 of the ground is infinite", isinf(r->ground_lambda[2]));
  mhf_rvt_destroy(r);
  /* Clough-Penzien: a trapezoid on a log grid written here */
  p.model = MHF_PSD_CLOUGH_PENZIEN;
  p.omega_f = 1.6;
  p.zeta_f = 0.6;
  r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  double s = 0, w0 = 1e-4, prev = mhf_psd_eval(&p, w0);
  size_t nstep = 2000000;
  double q = pow(1e10, 1.0 / (double)nstep);
  for (size_t k = 1; k <= nstep; k++) {
    double w1 = w0 * q, v = mhf_psd_eval(&p, w1);
    s += 0.5 * (v + prev) * (w1 - w0);
    w0 = w1;
    prev = v;
  }
  s = 2 * (s + prev * w0); /* the W^-2 tail beyond 1e6 */
  check_rel("Clough-Penzien variance vs log-grid trapezoid", r->ground_lambda[0], s, 1e-6);
  check_rel("Clough-Penzien Phi(W) = KT x filter", mhf_psd_eval(&p, 3.0),
            1.5 * (pow(15.6, 4) + 4 * 0.36 * 15.6 * 15.6 * 9) /
                (pow(15.6 * 15.6 - 9, 2) + 4 * 0.36 * 15.6 * 15.6 * 9) * 81 /
                (pow(1.6 * 1.6 - 9, 2) + 4 * 0.36 * 1.6 * 1.6 * 9),
            1e-14);
  mhf_rvt_destroy(r);
  mhf_model_destroy(m);
}

/* the formulas again, written from docs/stochastic.md */
static double asym(double n) {
  double s = sqrt(2 * log(n < 1.33 ? 1.33 : n));
  return s + 0.5772156649015329 / s;
}

static double vanmarcke_ref(double nz, double d) {
  double de = pow(d, 1.2), rmax = sqrt(2 * log(nz > 1 ? nz : 1)) + 12, s = 0;
  size_t np = 200000;
  double h = rmax / (double)np;
  for (size_t k = 0; k <= np; k++) {
    double r = (double)k * h, F = 0;
    if (k > 0)
      F = (1 - exp(-r * r / 2)) *
          exp(-nz * (1 - exp(-sqrt(M_PI / 2) * de * r)) / (exp(r * r / 2) - 1));
    s += (k == 0 || k == np ? 0.5 : 1.0) * (1 - F);
  }
  return s * h;
}

static void test_peak_factors(void) {
  const double nus[] = {0.3, 1.7, 5.0}, dels[] = {0.05, 0.3, 0.8}, T = 20;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double nu = nus[i], d = dels[j], N = nu * T, ne;
      ne = d <= 0.1 ? fmax(2.1, 2 * d * N) : d <= 0.69 ? (1.63 * pow(d, 0.45) - 0.38) * N : N;
      char w[128];
      snprintf(w, sizeof w, "Der Kiureghian nu %g delta %g", nu, d);
      check_rel(w, mhf_peak_factor(MHF_PEAK_DER_KIUREGHIAN, nu, d, T, NULL), asym(ne), 1e-14);
      snprintf(w, sizeof w, "Davenport nu %g", nu);
      check_rel(w, mhf_peak_factor(MHF_PEAK_DAVENPORT, nu, d, T, NULL), asym(N), 1e-14);
      snprintf(w, sizeof w, "Vanmarcke nu %g delta %g (trapezoid 2e5)", nu, d);
      check_rel(w, mhf_peak_factor(MHF_PEAK_VANMARCKE, nu, d, T, NULL), vanmarcke_ref(N, d), 1e-8);
    }
  /* a value by hand: N = 100: sqrt(2 ln 100) = 3.034854, + 0.577216 / 3.034854 */
  check_rel("Davenport at 100 crossings", mhf_peak_factor(MHF_PEAK_DAVENPORT, 5, 0.5, 20, NULL),
            3.0348542587702925 + 0.5772156649015329 / 3.0348542587702925, 1e-15);
  int cl = 0;
  mhf_peak_factor(MHF_PEAK_DAVENPORT, 0.01, 0.5, 20, &cl);
  check_true("fewer than 1.33 crossings is flagged", cl == 1);
  check_true("no crossings: NaN", isnan(mhf_peak_factor(MHF_PEAK_DAVENPORT, 0, 0.5, 20, NULL)));
  check_true("names round-trip", mhf_peak_method_parse("vanmarcke") == MHF_PEAK_VANMARCKE &&
                                     mhf_peak_method_parse("x") == -1);
}

static void test_table(void) {
  const char *csv = "# a trapezoid of G\nf_hz,G\n0.5,0\n1,4\n3,4\n4,0\n";
  mhf_psd p;
  memset(&p, 0, sizeof p);
  p.model = MHF_PSD_TABLE;
  p.duration = 10;
  mhf_error err;
  check_true("table parses", mhf_psd_table_parse("t.csv", csv, strlen(csv), &p, &err) == MHF_OK);
  /* variance = integral_0^inf G(f) df = 4 (0.25 + 2 + 0.5) */
  mhf_model *m = sdof(2 * M_PI, 0.05, -1, 0, 0);
  mhf_rvt *r = run(m, &p, MHF_LINEARIZATION_HYSTERETIC);
  check_rel("table variance = integral G df", r->ground_lambda[0], 4 * 2.75, 1e-12);
  check_rel("table G(2 Hz) = 4 pi Phi", 4 * M_PI * mhf_psd_eval(&p, 4 * M_PI), 4.0, 1e-14);
  mhf_rvt_destroy(r);
  mhf_model_destroy(m);
  mhf_psd_clear(&p);
  const char *bad[] = {"f_hz,G\n1,2\n0.5,1\n", "f,G\n1,2\n2,3\n", "f_hz,G\n1,-2\n2,3\n",
                       "f_hz,G\n1,2\n2,x\n", "f_hz,G\n1,2\n"};
  const long line[] = {3, 1, 2, 3, 2};
  for (int k = 0; k < 5; k++) {
    mhf_error_clear(&err);
    int rc = mhf_psd_table_parse("t.csv", bad[k], strlen(bad[k]), &p, &err);
    char w[160];
    snprintf(w, sizeof w, "bad table %d refused at line %ld (%s)", k, line[k], err.message);
    check_true(w, rc == MHF_EINPUT && err.line == line[k]);
  }
  mhf_psd_clear(&p);
}

static void test_bad(void) {
  mhf_psd p = white(1.0, 0.0);
  mhf_error err;
  check_true("white without cutoff refused", mhf_psd_validate(&p, &err) == MHF_EINPUT);
  p = white(-1.0, 10);
  check_true("negative S0 refused", mhf_psd_validate(&p, &err) == MHF_EINPUT);
  p = white(1.0, 10);
  p.duration = 0;
  check_true("zero duration refused", mhf_psd_validate(&p, &err) == MHF_EINPUT);
  /* an undamped mode: infinite variance */
  mhf_model *mu = sdof(2 * M_PI, 0.0, -1, 0, 0);
  mhf_linear *Lu = mhf_linear_create(mu, NULL, &err);
  mhf_rvt *ru = NULL;
  p = white(1.0, 100);
  check_true("an undamped mode is refused",
             Lu && mhf_rvt_compute(Lu, &p, NULL, &ru, &err) == MHF_EINPUT && !ru);
  mhf_linear_destroy(Lu);
  mhf_model_destroy(mu);
  /* coulomb dampers need an amplitude */
  mhf_model *m = sdof(2 * M_PI, 0.05, MHF_LAW_COULOMB, 1.0, 0.2);
  mhf_linear_options lo;
  memset(&lo, 0, sizeof lo);
  lo.amplitude_dependent = 1;
  mhf_linear *L = mhf_linear_create(m, &lo, &err);
  p = white(1.0, 100);
  mhf_rvt *r = NULL;
  check_true("amplitude-dependent dampers refused",
             L && mhf_rvt_compute(L, &p, NULL, &r, &err) == MHF_EUNSUPPORTED && !r);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

int main(void) {
  test_viscous_sdof();
  test_hysteretic_sdof();
  test_filters();
  test_peak_factors();
  test_table();
  test_bad();
  return mhf_test_summary();
}
