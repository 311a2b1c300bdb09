/* test_steady.c - harmonic steady states:
 *  - the closed-form MHF SDOF steady state (MODEL.md 4, src/steady/steady.c) against
 *    the equivalent linear E13 when alpha -> 0 and against the stepper
 *    driven to steady state (1e-3, the tolerance; measured ~1e-5);
 *  - its assumption check (y' keeps its sign) flags the sticking cases;
 *  - homogeneity: MHF amplitudes per unit excitation do not depend on the
 *    amplitude (1e-9), Coulomb ones do.
 */
#include <math.h>
#include <string.h>

#include "harness.h"
#include "mhf/steady.h"

static mhf_model *sdof(mhf_law law, double mu, double gain) {
  mhf_model *m = mhf_model_create(1, 1, NULL);
  m->M[0] = 1.0;
  m->K[0] = 4 * M_PI * M_PI;
  m->dampers[0].law = law;
  m->dampers[0].mu = mu;
  m->dampers[0].gain = gain;
  m->dampers[0].L[0] = 1.0;
  snprintf(m->dampers[0].name, sizeof m->dampers[0].name, "d1");
  return m;
}

int main(void) {
  double w = 2 * M_PI;
  /* alpha -> 0: the undamped forced response Wa / |w^2 - W^2| */
  {
    double Y, ph;
    int v;
    int rc = mhf_sdof_exact_steady(1e-9, w, 0.7 * w, 2.0, &Y, &ph, &v, NULL);
    check_true("exact steady state, alpha 1e-9, runs", rc == 0 && v);
    check_rel("alpha -> 0 gives Wa / (w^2 - W^2)", Y, 2.0 / (w * w * (1 - 0.49)), 1e-7);
  }
  /* against the stepper, a grid of (alpha, W/w) including resonance */
  const double al[] = {0.05, 0.15, 0.30, 0.40};
  const double rr[] = {0.6, 0.8, 0.95, 1.0, 1.05, 1.3, 2.0};
  for (size_t a = 0; a < 4; a++)
    for (size_t k = 0; k < 7; k++) {
      double Y, ph;
      int v;
      char what[128];
      int rc = mhf_sdof_exact_steady(al[a], w, rr[k] * w, 1.0, &Y, &ph, &v, NULL);
      check_true("exact steady state computed", rc == 0);
      if (!v) {
        /* the device sticks inside a half cycle: expected only for large
         * alpha well below resonance */
        snprintf(what, sizeof what, "alpha %.2f W/w %.2f: not sliding throughout (expected here)",
                 al[a], rr[k]);
        check_true(what, al[a] >= 0.3 && rr[k] <= 0.6);
        continue;
      }
      mhf_model *m = sdof(MHF_LAW_MHF, 0.2, al[a] * w * w / 0.2);
      double amp;
      mhf_steady_info inf;
      rc = mhf_steady_harmonic(m, rr[k], 1.0, NULL, &amp, &inf, NULL);
      snprintf(what, sizeof what, "alpha %.2f W/w %.2f: stepped steady amplitude vs MODEL.md 4",
               al[a], rr[k]);
      check_true("stepper settles", rc == 0 && inf.converged);
      check_rel(what, amp, Y, 1e-3);
      mhf_model_destroy(m);
    }
  /* the assumption fails (the device sticks inside a half cycle) at low
   * frequency and high alpha: the check must say so */
  {
    double Y, ph;
    int v = 1;
    mhf_sdof_exact_steady(0.40, w, 0.5 * w * 0.98, 1.0, &Y, &ph, &v, NULL);
    check_true("alpha 0.40, W/w 0.49: flagged as not sliding throughout", v == 0);
  }
  /* homogeneity of MHF, amplitude dependence of Coulomb */
  {
    mhf_model *m = sdof(MHF_LAW_MHF, 0.2, 0.2 * w * w / 0.2);
    double a1, a2;
    mhf_steady_info i1, i2;
    mhf_steady_harmonic(m, 0.9, 1.0, NULL, &a1, &i1, NULL);
    mhf_steady_harmonic(m, 0.9, 37.0, NULL, &a2, &i2, NULL);
    check_rel("MHF: amplitude per unit A is the same for A = 1 and 37", a2 / 37.0, a1, 1e-9);
    mhf_model_destroy(m);
    m = sdof(MHF_LAW_COULOMB, 0.2, 0.05);
    mhf_steady_harmonic(m, 0.9, 1.0, NULL, &a1, &i1, NULL);
    mhf_steady_harmonic(m, 0.9, 37.0, NULL, &a2, &i2, NULL);
    check_true("Coulomb: amplitude per unit A depends on A", fabs(a2 / 37.0 - a1) > 1e-3 * a1);
    mhf_model_destroy(m);
  }
  return mhf_test_summary();
}
