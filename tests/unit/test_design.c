/* test_design.c - the design tools' library pieces (mhf/design.h):
 * target parsing, the oscillator, homogeneity of spectrum points (MODEL.md
 * 2.1: scaling the record scales every MHF response, and a coulomb
 * oscillator whose slip force follows the PGA likewise), the lock factor
 * (alpha = 1 for an SDOF), the stiffness distribution (g_i / L_i K L_i^T
 * the same), and the designed case text (gains spliced, the rest kept). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/case.h"
#include "mhf/design.h"
#include "mhf/model.h"
#include "mhf/record.h"

static void targets(void) {
  mhf_design_target t;
  mhf_error err;
  check_true("drift=0.004 parses", mhf_design_target_parse("drift=0.004", 6, &t, &err) == MHF_OK &&
                                       t.key == MHF_TARGET_DRIFT && t.value == 0.004);
  check_true("y6=1.5 parses to DOF index 5",
             mhf_design_target_parse("y6=1.5", 6, &t, &err) == MHF_OK && t.key == MHF_TARGET_Y &&
                 t.index == 5 && t.value == 1.5);
  check_true("a2=150 parses", mhf_design_target_parse("a2=150", 6, &t, &err) == MHF_OK &&
                                  t.key == MHF_TARGET_A && t.index == 1);
  check_true("zeta2=0.1 parses", mhf_design_target_parse("zeta2=0.1", 6, &t, &err) == MHF_OK &&
                                     t.key == MHF_TARGET_ZETA && t.index == 1);
  check_true("base_shear=2500 parses",
             mhf_design_target_parse("base_shear=2500", 6, &t, &err) == MHF_OK &&
                 t.key == MHF_TARGET_BASE_SHEAR);
  const char *bad[] = {"y0=1", "y7=1",    "x=1",      "a3=abc", "zeta1=1.5",   "drift",
                       "=3",   "drift=0", "drift=-1", "y=2",    "drift=1e999", "drift=0.1x"};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    int rc = mhf_design_target_parse(bad[k], 6, &t, &err);
    mhf_test_report_(rc == MHF_EUSAGE, "'%s' refused: %s", bad[k], err.message);
  }
}

static mhf_record *pulse(double scale) {
  mhf_error err;
  mhf_record *r = mhf_record_create(600, 0.01, &err);
  for (size_t k = 0; k < r->npts; k++) {
    double t = (double)k * 0.01;
    r->a[k] = t < 3.0 ? scale * 200.0 * sin(2 * M_PI * 1.3 * t) * sin(M_PI * t / 3.0) : 0.0;
  }
  return r;
}

static void homogeneity(void) {
  mhf_record *r1 = pulse(1.0), *r2 = pulse(2.5);
  double pga1 = 0, pga2 = 0;
  for (size_t k = 0; k < r1->npts; k++)
    pga1 = fmax(pga1, fabs(r1->a[k])), pga2 = fmax(pga2, fabs(r2->a[k]));
  for (int law = 0; law < 2; law++) {
    mhf_oscillator o = {0.7, 0.03, law ? MHF_SPECTRUM_COULOMB : MHF_SPECTRUM_MHF, 0.3, 0, 0, pga1};
    mhf_spectrum_value l1, n1, l2, n2;
    mhf_error err;
    int rc = mhf_spectrum_point(&o, r1, 0, MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR, &l1, &n1, NULL,
                                &err);
    o.pga = pga2;
    rc |= mhf_spectrum_point(&o, r2, 0, MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR, &l2, &n2, NULL,
                             &err);
    check_true("spectrum points computed", rc == MHF_OK);
    const char *ln = law ? "coulomb" : "mhf";
    char w[96];
    /* 1e-9: rounding through an FFT and a stepper run (the amplitude
     * iteration of coulomb converges to 1e-4 in its own right, but scales
     * exactly: the same iterates times 2.5) */
    snprintf(w, sizeof w, "%s linear sd homogeneous (x2.5)", ln);
    check_rel(w, l2.sd, 2.5 * l1.sd, 1e-9);
    snprintf(w, sizeof w, "%s linear sa homogeneous", ln);
    check_rel(w, l2.sa, 2.5 * l1.sa, 1e-9);
    snprintf(w, sizeof w, "%s nonlinear sd homogeneous", ln);
    check_rel(w, n2.sd, 2.5 * n1.sd, 1e-9);
    snprintf(w, sizeof w, "%s nonlinear force homogeneous", ln);
    check_rel(w, n2.force, 2.5 * n1.force, 1e-9);
    if (law == 1)
      check_rel("coulomb nonlinear force = slip ratio x PGA", n1.force, 0.3 * pga1, 1e-12);
    check_rel("psa = omega^2 sd", l1.psa, pow(2 * M_PI / 0.7, 2) * l1.sd, 1e-15);
  }
  /* an undamped elastic oscillator: the warning mhf run prints arrives */
  mhf_oscillator o = {0.7, 0.0, MHF_SPECTRUM_MHF, 0.0, 0, 0, pga1};
  mhf_spectrum_value l, n;
  mhf_warnings w;
  w.n = 0;
  mhf_error err;
  int rc =
      mhf_spectrum_point(&o, r1, 0, MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR, &l, &n, &w, &err);
  check_true("an undamped oscillator's point warns that the padding cannot absorb it",
             rc == MHF_OK && w.n >= 1 && strstr(w.text[0], "undamped"));
  mhf_record_destroy(r1);
  mhf_record_destroy(r2);
}

static void oscillator(void) {
  mhf_error err;
  mhf_oscillator o = {0.5, 0.05, MHF_SPECTRUM_MHF, 0.2, 1.5, 0.03, 0};
  mhf_model *m = mhf_oscillator_model(&o, &err);
  double w = 4 * M_PI;
  check_rel("oscillator k = (2 pi / T)^2", m->K[0], w * w, 1e-15);
  check_rel("oscillator c = 2 zeta omega", m->C[0], 2 * 0.05 * w, 1e-15);
  check_rel("mu g = alpha m omega^2", m->dampers[0].mu * m->dampers[0].gain, 0.2 * w * w, 1e-15);
  check_rel("k_b = brace_ratio k", m->dampers[0].brace_stiffness, 1.5 * w * w, 1e-15);
  double shape = 1.0;
  double lock = mhf_design_lock_scale(m, &shape);
  check_rel("SDOF lock: alpha = mu lock / k = 1", m->dampers[0].mu * lock / m->K[0], 1.0, 1e-15);
  mhf_model_destroy(m);
  o.period = -1;
  check_true("a negative period is refused",
             mhf_oscillator_model(&o, &err) == NULL && err.code == MHF_EINPUT);
}

static const char *case_text =
    "# a 2-storey chain\n"
    "name: two\n"
    "structure:\n"
    "  mass: [1, 1]\n"
    "  stiffness: [[300, -100], [-100, 100]]   # kN/cm\n"
    "dampers:\n"
    "  - {name: a, law: mhf, mu: 0.2, gain: 10, L: {1: 1}}   # storey 1\n"
    "  - name: b\n"
    "    mu: 0.2\n"
    "    gain: 10  # storey 2\n"
    "    L: {1: -1, 2: 1}\n"
    "  - {name: v, law: viscous, gain: 3, L: {2: 1}}\n"
    "initial: {displacement: [1, 2]}\n";

static void shapes_and_text(void) {
  mhf_case *cs = NULL;
  mhf_error err;
  int rc = mhf_case_parse("two.yaml", NULL, case_text, strlen(case_text), NULL, &cs, &err);
  if (!check_true("the test case parses", rc == MHF_OK)) {
    printf("  %s\n", err.message);
    return;
  }
  double shape[3];
  rc = mhf_design_shape(cs->model, MHF_DISTRIBUTION_STIFFNESS, shape, &err);
  /* L K L^T: storey 1 K11 = 300; storey 2 K11 + K22 - 2 K12 = 600 */
  check_rel("stiffness shape: g_1 / 300 = g_2 / 600", shape[0] / 300.0, shape[1] / 600.0, 1e-15);
  check_rel("stiffness shape keeps the mean gain", 0.5 * (shape[0] + shape[1]), 10.0, 1e-15);
  check_true("the viscous damper has no shape", shape[2] == 0.0);
  rc |= mhf_design_shape(cs->model, MHF_DISTRIBUTION_UNIFORM, shape, &err);
  check_true("uniform shape: one gain", rc == MHF_OK && shape[0] == 10.0 && shape[1] == 10.0);
  double gains[3] = {12.5, 0.1 + 0.2, 3};
  char *out = NULL;
  size_t len = 0;
  rc = mhf_design_case_text("two.yaml", case_text, strlen(case_text), cs->model, shape, gains, NULL,
                            &out, &len, &err);
  mhf_case *c2 = NULL;
  if (check_true("the designed text is made", rc == MHF_OK) &&
      check_true("the designed text parses",
                 mhf_case_parse("d.yaml", NULL, out, len, NULL, &c2, &err) == MHF_OK)) {
    check_true("designed gains read back exactly",
               c2->model->dampers[0].gain == 12.5 && c2->model->dampers[1].gain == 0.1 + 0.2);
    check_true("the viscous damper's gain is kept", c2->model->dampers[2].gain == 3);
    check_true("comments kept", strstr(out, "# storey 1") && strstr(out, "# storey 2") &&
                                    strstr(out, "# a 2-storey chain"));
    check_true("only the gains changed",
               len == strlen(case_text) + strlen("12.5") - 2 + strlen("0.30000000000000004") - 2);
  }
  mhf_case_destroy(c2);
  free(out);
  mhf_case_destroy(cs);
}

int main(void) {
  targets();
  oscillator();
  homogeneity();
  shapes_and_text();
  return mhf_test_summary();
}
