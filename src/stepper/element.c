/* element.c - one damper under a prescribed deformation (MODEL.md E2-E7;
 * see mhf/element.h). All the law code is in stepper_law.c, shared with
 * the time-stepper. */
#include "mhf/element.h"

#include <math.h>
#include <stdlib.h>

#include "stepper_law.h"

struct mhf_element {
  mhf_damper d; /* copy; d.L unused */
  double kbt;   /* count * k_b; 0 = rigid */
  mhf_element_state s;
  int dir; /* direction of motion in the last sliding segment, 0 stuck / at rest */
};

static double sgnd(double x) {
  return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
}

mhf_element *mhf_element_create(const mhf_damper *d, mhf_error *err) {
  if (!d) {
    mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_element_create: no damper");
    return NULL;
  }
  const char *nm = d->name;
  if (!isfinite(d->mu) || d->mu < 0 || !isfinite(d->gain) || d->gain < 0 || !isfinite(d->tau) ||
      d->tau < 0 || !isfinite(d->brace_stiffness) || d->brace_stiffness < 0 ||
      !isfinite(d->n_min) || d->n_min < 0 || !isfinite(d->count) || d->count < 1) {
    mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                  "damper %s: mu, gain, tau, brace_stiffness, n_min must be finite and >= 0 and "
                  "count >= 1",
                  nm);
    return NULL;
  }
  if (d->law == MHF_LAW_VISCOUS && d->brace_stiffness > 0) {
    mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                  "damper %s: a viscous damper with a connector is not supported", nm);
    return NULL;
  }
  mhf_element *e = calloc(1, sizeof *e);
  if (!e) {
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory creating an element");
    return NULL;
  }
  e->d = *d;
  e->d.L = NULL;
  e->kbt = mhf__law_is_friction(d->law) ? d->count * d->brace_stiffness : 0.0;
  mhf_element_reset(e, 0.0, 0.0);
  return e;
}

void mhf_element_destroy(mhf_element *e) {
  free(e);
}

void mhf_element_get(const mhf_element *e, mhf_element_state *out) {
  if (out)
    *out = e->s;
}

static double cap(const mhf_element *e, double N) {
  return e->d.count * e->d.mu * N;
}

int mhf_element_reset(mhf_element *e, double delta0, double rate0) {
  if (!isfinite(delta0) || !isfinite(rate0))
    return MHF_EINPUT;
  mhf_element_state *s = &e->s;
  s->t = 0.0;
  s->delta = delta0;
  s->rate = rate0;
  s->P = rate0 == 0.0 ? delta0 : 0.0;
  s->N = mhf__law_command(&e->d, s->P, delta0);
  s->energy = 0.0;
  s->stuck = rate0 == 0.0;
  e->dir = (int)sgnd(rate0);
  if (e->d.law == MHF_LAW_VISCOUS) {
    s->f = e->d.count * e->d.gain * rate0;
    s->z = delta0;
  } else if (!mhf__law_is_friction(e->d.law)) {
    s->f = 0.0;
    s->z = delta0;
  } else if (e->kbt > 0) {
    s->z = 0.0;
    s->f = mhf__brace_return(e->kbt, cap(e, s->N), delta0, &s->z, NULL);
  } else {
    s->z = delta0;
    s->f = e->dir * cap(e, s->N);
  }
  return MHF_OK;
}

/* A monotone segment of duration h from delta0 to delta1 in direction dir
 * (0: no motion) at constant P. Updates N, the force, z and the energy. */
static void segment(mhf_element *e, double h, double d0, double d1, int dir) {
  mhf_element_state *s = &e->s;
  double navg;
  double Nend = mhf__law_interval(&e->d, s->P, s->N, d0, d1, h, &navg);
  if (e->kbt > 0) {
    double diss;
    s->f = mhf__brace_return(e->kbt, cap(e, Nend), d1, &s->z, &diss);
    s->energy += diss;
    if (diss > 0)
      s->stuck = 0;
  } else if (dir != 0) {
    s->energy += cap(e, navg) * fabs(d1 - d0); /* force c(t) sgn(delta'), exact work */
    s->f = dir * cap(e, Nend);
    s->z = d1;
    s->stuck = 0;
  } else {
    double c = cap(e, Nend); /* stuck: keep the force, within the capacity */
    s->f = s->f > c ? c : s->f < -c ? -c : s->f;
  }
  s->N = Nend;
}

/* At a peak of value pv: P jumps (E4); without lag N follows the command
 * at once, and a connector above the new capacity slips back to it. */
static void peak(mhf_element *e, double pv) {
  mhf_element_state *s = &e->s;
  s->P = pv;
  if (e->d.tau <= 0)
    s->N = mhf__law_command(&e->d, s->P, pv);
  if (e->kbt > 0) {
    double rel;
    s->f = mhf__brace_clip(e->kbt, cap(e, s->N), pv, &s->z, &rel);
    s->energy += rel;
    if (rel > 0)
      s->stuck = 0;
  } else {
    double c = cap(e, s->N);
    s->f = s->f > c ? c : s->f < -c ? -c : s->f;
  }
}

static int check_args(const mhf_element *e, double t, double delta, double rate) {
  return !isfinite(t) || !isfinite(delta) || !isfinite(rate) || !(t > e->s.t);
}

int mhf_element_step(mhf_element *e, double t, double delta, mhf_element_state *out) {
  if (check_args(e, t, delta, 0.0))
    return MHF_EINPUT;
  mhf_element_state *s = &e->s;
  double h = t - s->t, d0 = s->delta, slope = (delta - d0) / h;
  int dnew = (int)sgnd(slope);
  s->stuck = 1;
  if (e->d.law == MHF_LAW_VISCOUS) {
    double c = e->d.count * e->d.gain;
    s->energy += c * slope * slope * h; /* exact for a linear path */
    s->f = c * slope;
    s->z = delta;
    s->stuck = 0;
  } else if (mhf__law_is_friction(e->d.law)) {
    /* with a linear path the rate changes sign only at the samples: a
     * reversal makes the current sample a peak; a stop makes it a stuck
     * point, where P = delta (E4) */
    if (e->dir != 0 && dnew != e->dir)
      peak(e, d0);
    segment(e, h, d0, delta, dnew);
    if (dnew == 0)
      s->P = delta;
    e->dir = dnew;
  } else {
    s->z = delta;
  }
  s->t = t;
  s->delta = delta;
  s->rate = slope;
  mhf_element_get(e, out);
  return MHF_OK;
}

int mhf_element_step_cubic(mhf_element *e, double t, double delta, double rate,
                           mhf_element_state *out) {
  if (check_args(e, t, delta, rate))
    return MHF_EINPUT;
  mhf_element_state *s = &e->s;
  double h = t - s->t;
  double p0 = s->delta, m0 = s->rate * h, p1 = delta, m1 = rate * h;
  s->stuck = 1;
  if (e->d.law == MHF_LAW_VISCOUS) {
    /* integral of c (H'/h)^2 dt, 3-point Gauss (exact for degree 5) */
    static const double xg[3] = {0.1127016653792583, 0.5, 0.8872983346207417};
    static const double wg[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
    double dp = p0 - p1, a = 6 * dp + 3 * m0 + 3 * m1, b = -6 * dp - 4 * m0 - 2 * m1, w = 0;
    for (int k = 0; k < 3; k++) {
      double r = ((a * xg[k] + b) * xg[k] + m0) / h;
      w += wg[k] * r * r;
    }
    double c = e->d.count * e->d.gain;
    s->energy += c * w * h;
    s->f = c * rate;
    s->z = delta;
    s->stuck = 0;
  } else if (mhf__law_is_friction(e->d.law)) {
    /* Split the interval at every located peak. The remaining piece
     * [th0, 1] of the cubic is itself a Hermite cubic on its own unit
     * interval, with end data (q0, r0) and (p1, m1 * length). */
    double th0 = 0.0, q0 = p0, r0 = m0;
    int dir = e->dir;
    if (dir == 0) {
      /* leaving rest: the direction the cubic takes first */
      double dp = p0 - p1, a = 6 * dp + 3 * m0 + 3 * m1, b = -6 * dp - 4 * m0 - 2 * m1;
      dir = (int)(m0 != 0 ? sgnd(m0) : b != 0 ? sgnd(b) : sgnd(a));
    }
    if (dir == 0)
      segment(e, h, p0, p1, 0); /* no motion: the lag still runs */
    for (int it = 0; it < 8 && dir != 0; it++) {
      double len = 1.0 - th0, th, pv;
      if (!mhf__hermite_peak(q0, r0, p1, m1 * len, dir, &th, &pv)) {
        segment(e, len * h, q0, p1, dir);
        break;
      }
      segment(e, th * len * h, q0, pv, dir);
      peak(e, pv);
      th0 += th * len;
      q0 = pv;
      r0 = 0.0;
      dir = -dir;
      if (1.0 - th0 <= 1e-14)
        break;
    }
    if (rate == 0.0)
      s->P = delta; /* stopped at the end: a peak or a stuck point */
    e->dir = (int)sgnd(rate);
  } else {
    s->z = delta;
  }
  s->t = t;
  s->delta = delta;
  s->rate = rate;
  mhf_element_get(e, out);
  return MHF_OK;
}
