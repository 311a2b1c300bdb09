/* stepper_law.h - the damper laws, shared by the time-stepper (stepper.c)
 * and the element driver (element.c), so the two cannot disagree.
 *
 * One implementation each of: the commanded contact force of every law
 * (E3 MHF, Reid, Coulomb, with the n_min floor), its average over a
 * linear deformation path, the actuator lag (E6, exact for a command that
 * is constant or linear in time over an interval), the location of a local
 * peak of the deformation inside an interval (cubic Hermite, E4) and the
 * connector return map (E7). Internal: not part of the public API.
 *
 * Forces returned here are per device unless the name says "total"; the
 * callers multiply by mhf_damper.count.
 */
#ifndef MHF_STEPPER_LAW_H
#define MHF_STEPPER_LAW_H

#include <math.h>

#include "mhf/model.h"

/* Locate the first local peak of the cubic Hermite interpolant of the
 * deformation on an interval (E4). p0, p1 are the deformations at both
 * ends, m0, m1 the rates times the interval length, dir (+1 or -1) the
 * direction of motion at the start. A peak is where the rate changes sign
 * from dir to -dir (or reaches zero at the end). Returns 1 and fills
 * *theta in (0, 1] (fraction of the interval) and *value (the deformation
 * there) when there is one, 0 otherwise. */
int mhf__hermite_peak(double p0, double m0, double p1, double m1, int dir, double *theta,
                      double *value);

/* Value of the cubic Hermite interpolant at theta in [0, 1]. */
double mhf__hermite_value(double p0, double m0, double p1, double m1, double theta);

/* Connector return map (E7, elastic-perfectly-plastic with yield fy):
 * trial force k (delta - z); if it exceeds fy in magnitude the device
 * slips, z moves so that |f| = fy. k and fy are totals (count devices).
 * Updates *z, returns the force; *dissipated (may be NULL) gets the
 * frictional work of the slip, fy |dz|. Exact for any deformation path
 * that is monotone over the interval at constant yield. */
double mhf__brace_return(double k, double fy, double delta, double *z, double *dissipated);

/* Apply an instantaneous drop of the yield to fy (the contact force
 * jumped at a peak): clips the force k (delta - z), moves z, and returns
 * the force; *released gets the elastic energy given up by the brace (it
 * is dissipated by the slip). */
double mhf__brace_clip(double k, double fy, double delta, double *z, double *released);

/* ---- the laws: inline, they run for every damper in every step ---- */

/* 1 for the laws whose force is a set-valued friction law (E2). */
static inline int mhf__law_is_friction(mhf_law law) {
  return law == MHF_LAW_MHF || law == MHF_LAW_REID || law == MHF_LAW_COULOMB;
}

/* Commanded contact force of one device, u = max(law's N, n_min):
 * MHF g |P|, Reid e |delta|, Coulomb the gain; 0 for viscous and off. */
static inline double mhf__law_command(const mhf_damper *d, double P, double delta) {
  double u;
  switch (d->law) {
  case MHF_LAW_MHF:
    u = d->gain * fabs(P); /* E3 */
    break;
  case MHF_LAW_REID:
    u = d->gain * fabs(delta);
    break;
  case MHF_LAW_COULOMB:
    u = d->gain;
    break;
  default:
    return 0.0;
  }
  return u > d->n_min ? u : d->n_min;
}

/* For a law whose contact force is, without lag, max(g |P|, c) - MHF
 * (g = gain, c = n_min) and Coulomb (g = 0, c = max(gain, n_min)) - return 1
 * with g and c (the stepper's fast path; the same numbers as
 * mhf__law_command). 0 for the other laws or with an actuator lag. */
static inline int mhf__law_peak_form(const mhf_damper *d, double *g, double *c) {
  if (d->tau > 0.0)
    return 0;
  if (d->law == MHF_LAW_MHF) {
    *g = d->gain;
    *c = d->n_min;
    return 1;
  }
  if (d->law == MHF_LAW_COULOMB) {
    *g = 0.0;
    *c = d->gain > d->n_min ? d->gain : d->n_min;
    return 1;
  }
  return 0;
}

/* Antiderivative of max(e |x|, n) (odd in x); a = n / e is the breakpoint. */
static inline double mhf__reid_primitive(double e, double n, double x) {
  double ax = fabs(x), s = x < 0 ? -1.0 : 1.0;
  if (e <= 0.0)
    return n * x;
  double a = n / e;
  if (ax <= a)
    return n * x;
  return s * (n * a + 0.5 * e * (ax * ax - a * a));
}

/* Average of the commanded force over a deformation path that is linear
 * from delta0 to delta1 (exact: the integral of max(e|x|, n_min) dx over
 * the path divided by its length). Equal to mhf__law_command for the
 * laws that do not depend on delta. */
static inline double mhf__law_command_avg(const mhf_damper *d, double P, double delta0,
                                          double delta1) {
  if (d->law != MHF_LAW_REID)
    return mhf__law_command(d, P, delta0);
  double e = d->gain, n = d->n_min;
  double a = e > 0 ? n / e : INFINITY;
  /* Closed forms where the path stays on one branch (no cancellation). */
  if (delta0 >= a && delta1 >= a)
    return 0.5 * e * (delta0 + delta1);
  if (delta0 <= -a && delta1 <= -a)
    return -0.5 * e * (delta0 + delta1);
  if (fabs(delta0) <= a && fabs(delta1) <= a)
    return n;
  double dd = delta1 - delta0;
  if (dd == 0.0)
    return mhf__law_command(d, P, delta0);
  return (mhf__reid_primitive(e, n, delta1) - mhf__reid_primitive(e, n, delta0)) / dd;
}

/* Contact force over an interval of length h during which the prior peak
 * P is constant and the deformation goes (linearly) from delta0 to delta1.
 * N0 is the contact force at the start. Without lag (tau == 0) N follows
 * the command; with lag it obeys tau N' = -N + u(t) (E6) integrated
 * exactly with u(t) linear in time between u(delta0) and u(delta1) (exact
 * for MHF and Coulomb, whose command is constant between peaks).
 * Returns N at the end; *navg gets the time average of N over the interval. */
static inline double mhf__law_interval(const mhf_damper *d, double P, double N0, double delta0,
                                       double delta1, double h, double *navg) {
  if (!mhf__law_is_friction(d->law)) {
    *navg = 0.0;
    return 0.0;
  }
  if (d->tau <= 0.0) {
    if (d->law != MHF_LAW_REID) /* the command does not depend on delta */
      return *navg = mhf__law_command(d, P, delta1);
    *navg = mhf__law_command_avg(d, P, delta0, delta1);
    return mhf__law_command(d, P, delta1);
  }
  if (h <= 0.0) {
    *navg = N0;
    return N0;
  }
  /* tau N' = -N + u0 + s t (E6), exact. */
  double u0 = mhf__law_command(d, P, delta0), u1 = mhf__law_command(d, P, delta1);
  double s = (u1 - u0) / h, tau = d->tau;
  double omE = -expm1(-h / tau); /* 1 - exp(-h / tau) without cancellation */
  double E = 1.0 - omE;
  double Nend = u1 + (N0 - u0) * E - s * tau * omE;
  *navg = u0 + 0.5 * s * h - s * tau + (N0 - u0 + s * tau) * (tau / h) * omE;
  return Nend;
}

#endif
