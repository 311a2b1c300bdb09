/* test_numerical_faults.c - numerical faults give clear errors
 * (docs/robustness.md):
 *  - an undamped natural frequency on a frequency bin: MHF_ESINGULAR naming
 *    the mode and its frequency (direct solver, mhf_linear_solve);
 *  - a friction (relay) solve that does not converge: MHF_ENUMERIC naming
 *    the time and the damper, provoked through the stepper's test hook
 *    (stepper_impl.h) that lowers the iteration limits; with the limits
 *    left alone the same runs succeed. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "mhf/linear.h"
#include "mhf/model.h"
#include "mhf/stepper.h"
#include "stepper/stepper_impl.h"

/* M = I, modes at f1 = 0.55 Hz and f2 = 2 Hz, phi = (1, +-1) / sqrt 2 */
static mhf_model *two_modes(size_t nd) {
  mhf_error err;
  mhf_model *m = mhf_model_create(2, nd, &err);
  double w1 = 2 * M_PI * 0.55, w2 = 2 * M_PI * 2.0;
  double a = 0.5 * (w1 * w1 + w2 * w2), b = 0.5 * (w1 * w1 - w2 * w2);
  m->M[0] = m->M[3] = 1.0;
  m->K[0] = m->K[3] = a;
  m->K[1] = m->K[2] = b;
  return m;
}

static void test_mode_on_bin(void) {
  mhf_model *m = two_modes(0);
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  check_true("plan of an undamped 2-DOF structure", L != NULL);
  if (!L) {
    mhf_model_destroy(m);
    return;
  }
  double complex B[2];
  int rc = mhf_linear_ground(L, NULL, 2 * M_PI * 2.0, B, &err);
  check_true("W on mode 2: MHF_ESINGULAR", rc == MHF_ESINGULAR);
  printf("  message: %s\n", err.message);
  check_true("the message names undamped mode 2", strstr(err.message, "undamped mode 2 ") != NULL);
  check_true("the message gives its frequency, 2 Hz", strstr(err.message, "(f = 2 Hz)") != NULL);
  check_true("the message gives the bin, f = 2 Hz", strstr(err.message, "at f = 2 Hz") != NULL);
  rc = mhf_linear_ground(L, NULL, 2 * M_PI * 0.55, B, &err);
  check_true("W on mode 1: the message names mode 1 at 0.55 Hz",
             rc == MHF_ESINGULAR && strstr(err.message, "undamped mode 1 (f = 0.55 Hz)") != NULL);
  rc = mhf_linear_ground(L, NULL, 2 * M_PI * 1.0, B, &err);
  check_true("W between the modes solves", rc == MHF_OK && isfinite(creal(B[0])));
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

/* two coulomb dampers with independent rows: both in the relay problem
 * whenever they are stuck */
static mhf_model *two_coulomb(void) {
  mhf_model *m = two_modes(2);
  const char *names[2] = {"c1", "c2"};
  for (int j = 0; j < 2; j++) {
    mhf_damper *d = &m->dampers[j];
    snprintf(d->name, sizeof d->name, "%s", names[j]);
    d->law = MHF_LAW_COULOMB;
    d->mu = 0.3;
    d->gain = 20.0;
  }
  m->dampers[0].L[0] = 1.0;
  m->dampers[1].L[0] = -1.0;
  m->dampers[1].L[1] = 1.0;
  return m;
}

/* run with the relay limits (0, 0 = defaults); status and message */
static int run(const mhf_model *m, const mhf_excitation *ex, const double *y0, size_t maxit,
               size_t maxsweep, mhf_error *err) {
  mhf_stepper_options so;
  memset(&so, 0, sizeof so);
  so.dt = 0.001;
  mhf_stepper *st = mhf_stepper_create(m, &so, err);
  if (!st)
    return err->code;
  mhf__stepper_set_relay_limits(st, maxit, maxsweep);
  mhf_history *h = NULL;
  int rc = mhf_stepper_run(st, ex, y0, NULL, 0.5, &h, NULL, err);
  if (rc == MHF_OK && (!h || h->nt < 2))
    rc = MHF_EINTERNAL;
  mhf_history_destroy(h);
  mhf_stepper_destroy(st);
  return rc;
}

static void test_relay_not_converging(void) {
  mhf_model *m = two_coulomb();
  mhf_error err;
  mhf_excitation none = {NULL, 0, 0.0};
  double y0[2] = {0.01, -0.01}; /* both stuck at rest: the reaction solve at t = 0 */

  int rc = run(m, &none, y0, 0, 0, &err);
  if (!check_true("free vibration with two coulomb dampers runs", rc == MHF_OK))
    printf("  status %d: %s\n", rc, err.message);
  rc = run(m, &none, y0, 1, 1, &err);
  check_true("relay limits 1, 1: MHF_ENUMERIC", rc == MHF_ENUMERIC);
  printf("  message: %s\n", err.message);
  check_true("it names the time, t = 0 s", strstr(err.message, "at t = 0 s") != NULL);
  check_true("it names a damper",
             strstr(err.message, "damper c1") != NULL || strstr(err.message, "damper c2") != NULL);
  check_true("it says the solve did not converge", strstr(err.message, "did not converge") != NULL);

  /* from rest under a ground pulse: the reaction at t = 0 is zero (it
   * converges at once); the first step's relay problem does not */
  double ag[5] = {0.0, 400.0, -300.0, 100.0, 0.0};
  mhf_excitation ex = {ag, 5, 0.01};
  rc = run(m, &ex, NULL, 0, 0, &err);
  if (!check_true("ground excitation with two coulomb dampers runs", rc == MHF_OK))
    printf("  status %d: %s\n", rc, err.message);
  rc = run(m, &ex, NULL, 1, 1, &err);
  check_true("relay limits 1, 1 under ground motion: MHF_ENUMERIC", rc == MHF_ENUMERIC);
  printf("  message: %s\n", err.message);
  check_true("it is the step's friction solve, at t = 0.001 s",
             strstr(err.message, "friction solve did not converge at t = 0.001 s") != NULL);
  check_true("it names a damper and the size of the problem",
             (strstr(err.message, "damper c1") || strstr(err.message, "damper c2")) &&
                 strstr(err.message, "2 dampers in the relay problem"));
  mhf_model_destroy(m);
}

int main(void) {
  test_mode_on_bin();
  test_relay_not_converging();
  return mhf_test_summary();
}
