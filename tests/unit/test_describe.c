/* test_describe.c - describing functions (mhf/describe.h) against closed
 * forms and an independent computation:
 *  - the numerical describing function (element driver, the stepper's law
 *    code) against the closed forms of MODEL.md 2.1 / E8: ideal MHF
 *    j 4 mu g / pi, Reid j 2 mu e / pi, Coulomb j 4 mu N / (pi d0),
 *    viscous j W c;
 *  - the brace (E7) closed form against (a) the numerical describing
 *    function and (b) an elastic-perfectly-plastic return map written
 *    here, sampled 2e5 times per cycle with the midpoint rule (independent
 *    of both the element and the closed form);
 *  - the lag (E6): the steady-state describing function does not depend
 *    on tau;
 *  - homogeneity (MHF independent of d0, Coulomb ~ 1/d0) and rate
 *    independence (independent of W).
 * Tolerances: the numerical describing function with 8190 steps per cycle
 * has k'' from the exact work (rounding, 1e-10) and k' from a trapezoid
 * whose kinks cost O(h^2) ~ 1e-7 of the loop's scale; the independent
 * midpoint EPP with 2e5 samples has error ~ (1/2e5)^2 * 10 ~ 1e-9, and
 * 1e-8 is used for it. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "mhf/describe.h"

#define PI 3.14159265358979323846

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

/* |got - want| <= tol * scale, both parts */
static void check_c(const char *what, double complex got, double complex want, double scale,
                    double tol) {
  char w[256];
  snprintf(w, sizeof w, "%s (real part)", what);
  check_abs(w, creal(got) / scale, creal(want) / scale, tol);
  snprintf(w, sizeof w, "%s (imaginary part)", what);
  check_abs(w, cimag(got) / scale, cimag(want) / scale, tol);
}

/* Independent EPP: delta = d0 sin(theta), yield c + cr |delta| (constant
 * c: MHF, Coulomb; cr = mu e: Reid), stiffness kb, started elastic from
 * zero with z = 0, 3 cycles to shake down; first harmonic of the last
 * cycle by the midpoint rule. */
static double complex epp_reference2(double kb, double c0, double cr, double d0) {
  const long ns = 200000;
  double z = 0.0, ks = 0.0, kc = 0.0;
  for (int cyc = 0; cyc < 4; cyc++)
    for (long k = 0; k < ns; k++) {
      double th = 2 * PI * ((double)k + 0.5) / (double)ns;
      double dl = d0 * sin(th);
      double c = c0 + cr * fabs(dl);
      double f = kb * (dl - z);
      if (f > c) {
        z = dl - c / kb;
        f = c;
      } else if (f < -c) {
        z = dl + c / kb;
        f = -c;
      }
      if (cyc == 3) {
        ks += f * sin(th);
        kc += f * cos(th);
      }
    }
  double h = 2 * PI / (double)ns;
  return (ks * h + I * kc * h) / (PI * d0);
}

static double complex epp_reference(double kb, double c, double d0) {
  return epp_reference2(kb, c, 0.0, d0);
}

static void test_ideal_laws(void) {
  const double mu = 0.2, g = 50.0;
  const double fs[2] = {0.5, 3.0}, As[2] = {0.01, 2.0};
  char what[200];
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) {
      double complex k;
      mhf_damper d = damper(MHF_LAW_MHF, mu, g, 0, 0);
      mhf_describe(&d, fs[i], As[j], &k, NULL);
      snprintf(what, sizeof what, "MHF f %g d0 %g: j 4 mu g / pi", fs[i], As[j]);
      check_c(what, k, I * 4 * mu * g / PI, mu * g, 1e-7);
      d = damper(MHF_LAW_REID, mu, g, 0, 0);
      mhf_describe(&d, fs[i], As[j], &k, NULL);
      snprintf(what, sizeof what, "Reid f %g d0 %g: j 2 mu e / pi", fs[i], As[j]);
      check_c(what, k, I * 2 * mu * g / PI, mu * g, 1e-7);
      d = damper(MHF_LAW_COULOMB, mu, 3.0, 0, 0);
      mhf_describe(&d, fs[i], As[j], &k, NULL);
      snprintf(what, sizeof what, "Coulomb f %g d0 %g: j 4 mu N / (pi d0)", fs[i], As[j]);
      check_c(what, k, I * 4 * mu * 3.0 / (PI * As[j]), mu * 3.0 / As[j], 1e-7);
      d = damper(MHF_LAW_VISCOUS, 0, 7.0, 0, 0);
      mhf_describe(&d, fs[i], As[j], &k, NULL);
      snprintf(what, sizeof what, "viscous f %g d0 %g: j W c", fs[i], As[j]);
      check_c(what, k, I * 2 * PI * fs[i] * 7.0, 2 * PI * fs[i] * 7.0, 1e-7);
    }
  /* count multiplies */
  mhf_damper d = damper(MHF_LAW_MHF, mu, g, 0, 0);
  d.count = 3;
  double complex k;
  mhf_describe(&d, 1.0, 1.0, &k, NULL);
  check_c("MHF count 3", k, I * 12 * mu * g / PI, mu * g, 1e-7);
}

static void test_closed_vs_numeric(void) {
  const double mu = 0.1, g = 40.0;
  char what[200];
  struct {
    const char *name;
    mhf_damper d;
    double A;
  } cases[] = {
      {"MHF rigid", damper(MHF_LAW_MHF, mu, g, 0, 0), 0.3},
      {"MHF tau 0.05", damper(MHF_LAW_MHF, mu, g, 0.05, 0), 0.3},
      {"MHF brace kb/mu g = 0.5", damper(MHF_LAW_MHF, mu, g, 0, 0.5 * mu * g), 0.3},
      {"MHF brace kb/mu g = 1", damper(MHF_LAW_MHF, mu, g, 0, mu * g), 0.3},
      {"MHF brace kb/mu g = 1.5", damper(MHF_LAW_MHF, mu, g, 0, 1.5 * mu * g), 0.3},
      {"MHF brace kb/mu g = 3", damper(MHF_LAW_MHF, mu, g, 0, 3 * mu * g), 0.3},
      {"MHF brace kb/mu g = 10, tau 0.05", damper(MHF_LAW_MHF, mu, g, 0.05, 10 * mu * g), 0.3},
      {"MHF brace kb/mu g = 1000", damper(MHF_LAW_MHF, mu, g, 0, 1000 * mu * g), 0.3},
      {"MHF n_min above g d0", damper(MHF_LAW_MHF, mu, g, 0, 0), 0.3},
      {"MHF n_min below g d0, brace", damper(MHF_LAW_MHF, mu, g, 0, 5 * mu * g), 0.3},
      {"Coulomb brace, slipping", damper(MHF_LAW_COULOMB, mu, 20, 0, 100), 0.3},
      {"Coulomb brace, elastic", damper(MHF_LAW_COULOMB, mu, 20, 0, 100), 0.015},
      {"Coulomb tau 0.1", damper(MHF_LAW_COULOMB, mu, 20, 0.1, 0), 0.3},
      {"Reid n_min", damper(MHF_LAW_REID, mu, g, 0, 0), 0.3},
  };
  cases[8].d.n_min = 2 * g * 0.3;
  cases[9].d.n_min = 0.5 * g * 0.3;
  cases[13].d.n_min = 0.6 * g * 0.3;
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    double complex kn, kc;
    int rn = mhf_describe(&cases[i].d, 1.3, cases[i].A, &kn, NULL);
    int rcl = mhf_describe_closed(&cases[i].d, 1.3, cases[i].A, &kc, NULL);
    double scale = cabs(kc) > 0 ? cabs(kc) : 1.0;
    snprintf(what, sizeof what, "%s: numerical describing function = closed form", cases[i].name);
    check_true(what, rn == MHF_OK && rcl == MHF_OK);
    /* 1e-7: the kink at the start of slip, h^2 |jump of f'| / (8 pi d0)
     * with 32766 steps, largest for the stiffest brace (k_b = 1000 mu g) */
    check_c(what, kn, kc, scale, 1e-7);
  }
}

static void test_epp_independent(void) {
  const double ratios[] = {0.3, 0.9, 1.0, 1.2, 2.0, 5.0, 30.0};
  char what[200];
  for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
    double kb = ratios[i], c = 1.0, d0 = 1.0; /* kb / (c / d0) = kb / (mu g) for MHF */
    double complex kc = mhf_describe_epp(kb, c, d0);
    double complex kr = epp_reference(kb, c, d0);
    snprintf(what, sizeof what, "EPP kb d0 / c = %g: closed form = independent return map",
             ratios[i]);
    check_c(what, kc, kr, cabs(kr), 1e-8);
  }
  /* the rigid limit and the non-slipping case */
  check_c("EPP kb -> infinity tends to j 4 c / (pi d0)", mhf_describe_epp(1e9, 1.0, 1.0),
          I * 4.0 / PI, 4.0 / PI, 1e-4);
  check_c("EPP kb d0 <= c: pure stiffness kb", mhf_describe_epp(0.8, 1.0, 1.0), 0.8, 1.0, 0.0);
}

static void test_lag_independence(void) {
  const double mu = 0.2, g = 30.0, taus[] = {0.01, 0.05, 0.3};
  char what[200];
  for (int kb = 0; kb < 2; kb++) {
    mhf_damper d0 = damper(MHF_LAW_MHF, mu, g, 0, kb ? 4 * mu * g : 0);
    double complex k0;
    mhf_describe(&d0, 2.0, 0.5, &k0, NULL);
    for (size_t i = 0; i < 3; i++) {
      mhf_damper d = damper(MHF_LAW_MHF, mu, g, taus[i], kb ? 4 * mu * g : 0);
      double complex k;
      mhf_describe(&d, 2.0, 0.5, &k, NULL);
      snprintf(what, sizeof what, "MHF%s: describing function with tau %g = without lag",
               kb ? " + brace" : "", taus[i]);
      check_c(what, k, k0, cabs(k0), 1e-8);
    }
  }
}

static void test_homogeneity_rate(void) {
  const double mu = 0.2, g = 30.0;
  mhf_damper d = damper(MHF_LAW_MHF, mu, g, 0.02, 2 * mu * g);
  double complex k1, k2, k3;
  mhf_describe(&d, 1.0, 1.0, &k1, NULL);
  mhf_describe(&d, 1.0, 37.0, &k2, NULL);
  check_c("MHF + brace: homogeneous (same k at d0 = 1 and 37)", k2, k1, cabs(k1), 1e-8);
  d.tau = 0;
  mhf_describe(&d, 1.0, 1.0, &k1, NULL);
  mhf_describe(&d, 9.0, 1.0, &k3, NULL);
  check_c("MHF + brace: rate independent (same k at 1 Hz and 9 Hz)", k3, k1, cabs(k1), 1e-8);
  mhf_damper c = damper(MHF_LAW_COULOMB, mu, 5.0, 0, 0);
  mhf_describe(&c, 1.0, 1.0, &k1, NULL);
  mhf_describe(&c, 1.0, 4.0, &k2, NULL);
  check_c("Coulomb: k(4 d0) = k(d0) / 4", 4.0 * k2, k1, cabs(k1), 1e-8);
  /* Reid behind a brace: no closed form; against the independent return
   * map with yield mu e |delta| (the kink at the start of slip limits the
   * numerical describing function to ~1e-7 of |k|, see test_closed_vs_numeric) */
  const double rr[3] = {2.0, 10.0, 1e3};
  char what[160];
  mhf_damper r;
  for (int i = 0; i < 3; i++) {
    r = damper(MHF_LAW_REID, mu, g, 0, rr[i] * mu * g);
    mhf_describe(&r, 1.0, 0.7, &k1, NULL);
    k2 = epp_reference2(rr[i] * mu * g, 0.0, mu * g, 0.7);
    snprintf(what, sizeof what, "Reid + brace kb / mu e = %g: numerical = independent return map",
             rr[i]);
    check_c(what, k1, k2, cabs(k2), 1e-7);
  }
  check_true("Reid + brace: no closed form (MHF_EUNSUPPORTED)",
             mhf_describe_closed(&r, 1.0, 1.0, &k1, NULL) == MHF_EUNSUPPORTED);
  check_true("flags: Reid + brace has no closed form",
             !(mhf_describe_flags(&r) & MHF_DESCRIBE_CLOSED));
  check_true("flags: Coulomb is amplitude dependent",
             (mhf_describe_flags(&c) & MHF_DESCRIBE_AMPLITUDE) != 0);
  check_true("flags: MHF is not", (mhf_describe_flags(&d) & MHF_DESCRIBE_AMPLITUDE) == 0);
}

static void test_errors(void) {
  mhf_damper d = damper(MHF_LAW_MHF, 0.2, 1.0, 0, 0);
  double complex k;
  mhf_error err;
  check_true("amplitude 0 is MHF_EINPUT", mhf_describe(&d, 1.0, 0.0, &k, &err) == MHF_EINPUT);
  check_true("frequency NaN is MHF_EINPUT", mhf_describe(&d, NAN, 1.0, &k, &err) == MHF_EINPUT);
  d.tau = 1e6;
  check_true("tau of 1e6 periods is refused", mhf_describe(&d, 1.0, 1.0, &k, &err) == MHF_EINPUT);
  mhf_damper v = damper(MHF_LAW_VISCOUS, 0, 1.0, 0, 10);
  check_true("viscous with a brace is MHF_EUNSUPPORTED",
             mhf_describe(&v, 1.0, 1.0, &k, &err) == MHF_EUNSUPPORTED);
}

int main(void) {
  test_ideal_laws();
  test_closed_vs_numeric();
  test_epp_independent();
  test_lag_independence();
  test_homogeneity_rate();
  test_errors();
  return mhf_test_summary();
}
