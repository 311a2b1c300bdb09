/* describe.c - describing functions of the damper elements (MODEL.md 2-3,
 * E2-E8; see mhf/describe.h). The numerical one drives mhf_element, which
 * runs the stepper's own law code; the closed forms are derived from the
 * steady-state loops. */
#include "mhf/describe.h"

#include <math.h>

#include "mhf/element.h"

#define DEFAULT_SAMPLES 32766
/* steps per cycle while settling: the located peaks are then exact to
 * (2 pi / 256)^4 / 384 ~ 1e-9 relative */
#define SETTLE_SAMPLES 256
#define SETTLE_MAX_CYCLES 100000.0

static int is_friction(mhf_law law) {
  return law == MHF_LAW_MHF || law == MHF_LAW_REID || law == MHF_LAW_COULOMB;
}

int mhf_describe_flags(const mhf_damper *d) {
  switch (d->law) {
  case MHF_LAW_OFF:
    return MHF_DESCRIBE_CLOSED;
  case MHF_LAW_VISCOUS:
    return MHF_DESCRIBE_CLOSED | MHF_DESCRIBE_RATE;
  case MHF_LAW_MHF:
    return MHF_DESCRIBE_CLOSED | (d->n_min > 0 ? MHF_DESCRIBE_AMPLITUDE : 0);
  case MHF_LAW_COULOMB:
    return MHF_DESCRIBE_CLOSED | MHF_DESCRIBE_AMPLITUDE;
  case MHF_LAW_REID: {
    int f = d->n_min > 0 ? MHF_DESCRIBE_AMPLITUDE : 0;
    if (d->tau > 0)
      f |= MHF_DESCRIBE_RATE;
    if (d->tau <= 0 && !(d->brace_stiffness > 0))
      f |= MHF_DESCRIBE_CLOSED;
    return f;
  }
  }
  return 0;
}

double complex mhf_describe_epp(double kb, double c, double d0) {
  if (!(c > 0))
    return kb > 0 ? kb : 0.0;
  if (!(kb > 0))
    return I * (4.0 * c / (M_PI * d0)); /* rigid: rectangle of half-height c */
  double rho = c / (kb * d0);
  if (rho >= 1.0)
    return kb; /* elastic shakedown: no slip in steady state */
  /* slip starts after the reversal once the force has changed by 2c,
   * i.e. at theta* past the peak with cos(theta*) = 1 - 2 rho */
  double th = acos(1.0 - 2.0 * rho);
  double kr = kb / M_PI * (th - sin(th) * cos(th));
  double ki = 4.0 / M_PI * kb * rho * (1.0 - rho);
  return kr + I * ki;
}

static int check_damper(const mhf_damper *d, mhf_error *err) {
  if (!d)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "describe: no damper");
  if (!isfinite(d->mu) || d->mu < 0 || !isfinite(d->gain) || d->gain < 0 || !isfinite(d->tau) ||
      d->tau < 0 || !isfinite(d->brace_stiffness) || d->brace_stiffness < 0 ||
      !isfinite(d->n_min) || d->n_min < 0 || !isfinite(d->count) || d->count < 1)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "damper %s: mu, gain, tau, brace_stiffness, n_min must be finite and "
                         ">= 0 and count >= 1",
                         d->name);
  return MHF_OK;
}

static int check_drive(double freq_hz, double amplitude, mhf_error *err) {
  if (!(freq_hz > 0) || !isfinite(freq_hz))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "describe: the frequency must be a finite number > 0, not %g", freq_hz);
  if (!(amplitude > 0) || !isfinite(amplitude))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "describe: the amplitude must be a finite number > 0, not %g", amplitude);
  return MHF_OK;
}

int mhf_describe_closed(const mhf_damper *d, double freq_hz, double amplitude, double complex *k,
                        mhf_error *err) {
  int rc = check_damper(d, err);
  if (rc)
    return rc;
  if ((rc = check_drive(freq_hz, amplitude, err)))
    return rc;
  double A = amplitude, cnt = d->count, W = 2 * M_PI * freq_hz;
  double kb = is_friction(d->law) ? cnt * d->brace_stiffness : 0.0;
  switch (d->law) {
  case MHF_LAW_OFF:
    *k = 0.0;
    return MHF_OK;
  case MHF_LAW_VISCOUS:
    if (d->brace_stiffness > 0)
      return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                           "damper %s: a viscous damper with a connector is not supported",
                           d->name);
    *k = I * W * d->gain * cnt;
    return MHF_OK;
  case MHF_LAW_MHF:
    /* steady state: |P| = d0, N = max(g d0, n_min) whatever tau (E6) */
    *k = mhf_describe_epp(kb, cnt * d->mu * fmax(d->gain * A, d->n_min), A);
    return MHF_OK;
  case MHF_LAW_COULOMB:
    *k = mhf_describe_epp(kb, cnt * d->mu * fmax(d->gain, d->n_min), A);
    return MHF_OK;
  case MHF_LAW_REID: {
    if (d->tau > 0 || d->brace_stiffness > 0)
      return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                           "damper %s: no closed-form describing function for a Reid damper "
                           "with %s",
                           d->name, d->tau > 0 ? "an actuator lag" : "a brace");
    /* (4 mu / (pi d0)) int_0^1 max(e d0 x, n_min) dx */
    double e = d->gain, nm = d->n_min;
    double u = e * A > nm ? nm / (e * A) : 1.0;
    double integral = nm * u + 0.5 * e * A * (1.0 - u * u);
    *k = I * (4.0 * cnt * d->mu / (M_PI * A) * integral);
    return MHF_OK;
  }
  }
  return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: unknown law", d->name);
}

/* Drive one cycle [c T, (c + 1) T] with ns steps; delta from the phase index
 * so that no rounding accumulates in the phase. */
static int drive_cycle(mhf_element *e, double c, double T, double A, double W, size_t ns,
                       double *ksin, double *kcos) {
  mhf_element_state s;
  double acc = 0.0, acc2 = 0.0;
  for (size_t k = 1; k <= ns; k++) {
    double th = 2.0 * M_PI * (double)k / (double)ns;
    double t = (c + (double)k / (double)ns) * T;
    double sn = k == ns ? 0.0 : sin(th), cs = k == ns ? 1.0 : cos(th);
    if (mhf_element_step_cubic(e, t, A * sn, A * W * cs, &s) != MHF_OK)
      return -1;
    /* periodic trapezoid: sample k == ns is sample 0 of the cycle */
    acc += s.f * sn;
    acc2 += s.f * cs;
  }
  if (ksin)
    *ksin = acc * (2.0 * M_PI / (double)ns);
  if (kcos)
    *kcos = acc2 * (2.0 * M_PI / (double)ns);
  return 0;
}

int mhf_describe_n(const mhf_damper *d, double freq_hz, double amplitude, size_t samples,
                   double complex *k, mhf_error *err) {
  int rc = check_damper(d, err);
  if (rc)
    return rc;
  if ((rc = check_drive(freq_hz, amplitude, err)))
    return rc;
  if (samples == 0)
    samples = DEFAULT_SAMPLES;
  if (samples < 6)
    samples = 6;
  while (samples % 4 != 2)
    samples++;
  double T = 1.0 / freq_hz, W = 2 * M_PI * freq_hz, A = amplitude;
  double settle = 3.0 + ceil(40.0 * d->tau / T);
  if (settle > SETTLE_MAX_CYCLES)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "describe: damper %s: tau = %g s is %.3g periods at %g Hz; reaching the "
                         "steady state would take more than %.0f cycles",
                         d->name, d->tau, d->tau / T, freq_hz, SETTLE_MAX_CYCLES);
  mhf_error e2;
  mhf_element *e = mhf_element_create(d, &e2);
  if (!e)
    return mhf_error_set(err, e2.code, NULL, 0, 0, "%s", e2.message);
  if (mhf_element_reset(e, 0.0, A * W) != MHF_OK) {
    mhf_element_destroy(e);
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "describe: cannot start the element");
  }
  double c = 0.0;
  int bad = 0;
  for (; c < settle && !bad; c += 1.0)
    bad = drive_cycle(e, c, T, A, W, SETTLE_SAMPLES, NULL, NULL);
  /* one cycle on the fine grid, then the measured one */
  double ks = 0.0, kc = 0.0;
  if (!bad)
    bad = drive_cycle(e, c, T, A, W, samples, NULL, NULL);
  if (!bad)
    bad = drive_cycle(e, c + 1.0, T, A, W, samples, &ks, &kc);
  mhf_element_destroy(e);
  if (bad)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "describe: damper %s: the element rejected a step", d->name);
  /* Both parts by the trapezoid: the element's dissipated work
   * (= pi d0^2 k'') is exact for rigid devices but only first order
   * behind a brace whose yield varies within a step (Reid). */
  *k = (ks + I * kc) / (M_PI * A);
  return MHF_OK;
}

int mhf_describe(const mhf_damper *d, double freq_hz, double amplitude, double complex *k,
                 mhf_error *err) {
  return mhf_describe_n(d, freq_hz, amplitude, 0, k, err);
}
