/* steady.c - nonlinear harmonic steady states (MODEL.md 4; see mhf/steady.h). */
#include "mhf/steady.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/stepper.h"

/* ---- MODEL.md 4: sliding half cycle from the positive peak ----
 *
 * From y(0) = Y, y'(0) = 0 and P = Y, the half cycle is
 *   y(t) = alpha Y + (1 - alpha) Y cos(w t) + G(t),
 * G the zero-start response to Wa sin(W t + phi). MODEL.md writes G with
 * 1/(w^2 - W^2); the same function in the regular form
 *   G = Wa [sin(phi) Gs(t) + cos(phi) Gc(t)],
 *   Gs = sin(u t) s_v(t) / (w + W),  Gc = (sin(w t)/w - cos(u t) s_v(t)) / (w + W),
 *   u = (W + w)/2, v = (W - w)/2, s_v(t) = sin(v t)/v (-> t as v -> 0)
 * has no singularity at resonance. The half-period conditions
 * y(pi/W) = -Y, y'(pi/W) = 0 are then linear in (Y, Wa sin phi, Wa cos phi):
 * solved in closed form for Y and phi, no iteration. */

typedef struct half {
  double w, W, a, Wa;
} half;

static double sv(double v, double t) {
  double x = v * t;
  return fabs(x) < 1e-8 ? t * (1 - x * x / 6) : sin(x) / v;
}

/* Gs, Gc and their derivatives at t */
static void gfun(const half *p, double t, double *gs, double *gc, double *dgs, double *dgc) {
  double w = p->w, W = p->W, u = 0.5 * (W + w), v = 0.5 * (W - w), q = 1.0 / (w + W);
  double s = sv(v, t), cu = cos(u * t), su = sin(u * t), cv = cos(v * t);
  *gs = su * s * q;
  *gc = (sin(w * t) / w - cu * s) * q;
  *dgs = (u * cu * s + su * cv) * q;
  *dgc = (u * su * s - cu * cv + cos(w * t)) * q;
}

static void half_eval(const half *p, double Y, double phi, double t, double *y, double *yd) {
  double gs, gc, dgs, dgc;
  gfun(p, t, &gs, &gc, &dgs, &dgc);
  double X = p->Wa * sin(phi), Z = p->Wa * cos(phi);
  *y = p->a * Y + (1 - p->a) * Y * cos(p->w * t) + X * gs + Z * gc;
  *yd = -(1 - p->a) * Y * p->w * sin(p->w * t) + X * dgs + Z * dgc;
}

int mhf_sdof_exact_steady(double alpha, double omega, double W, double Wa, double *Y, double *phi,
                          int *valid, mhf_error *err) {
  if (!(alpha >= 0 && alpha < 0.5) || !(omega > 0) || !(W > 0) || !isfinite(Wa) || Wa == 0)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "exact steady state needs 0 <= alpha < 1/2, omega > 0, W > 0, Wa != 0");
  half p = {omega, W, alpha, fabs(Wa)};
  double T2 = M_PI / W;
  double gs, gc, dgs, dgc;
  gfun(&p, T2, &gs, &gc, &dgs, &dgc);
  double a1 = 1 + alpha + (1 - alpha) * cos(omega * T2);
  double a2 = -(1 - alpha) * omega * sin(omega * T2);
  /* [gs gc; dgs dgc] [X; Z] = -Y [a1; a2] */
  double det = gs * dgc - gc * dgs;
  double nx = -(a1 * dgc - a2 * gc), nz = -(gs * a2 - dgs * a1);
  double nrm = hypot(nx, nz);
  if (!(nrm > 0) || !isfinite(det) || !(fabs(det) > 1e-14 * nrm * (fabs(T2) + 1)))
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the exact steady state (MODEL.md 4) is degenerate at W = %.9g "
                         "(omega / W = %.9g)",
                         W, omega / W);
  /* X = Y nx / det, Z = Y nz / det, X^2 + Z^2 = Wa^2 */
  double y = p.Wa * fabs(det) / nrm;
  double ph = atan2(nx / det, nz / det);
  int v = 1;
  for (int k = 1; k < 4000 && v; k++) {
    double yy, yd;
    half_eval(&p, y, ph, T2 * k / 4000.0, &yy, &yd);
    if (yd > 1e-12 * y * omega)
      v = 0;
  }
  *Y = y;
  *phi = ph;
  if (valid)
    *valid = v;
  return MHF_OK;
}

/* ---- stepper-driven steady state ---- */

/* peak of |x| over samples [k0, k1) refined by a parabola through the
 * largest sample and its neighbours */
static double cycle_peak(const double *y, size_t stride, size_t off, size_t k0, size_t k1,
                         size_t nt) {
  size_t kb = k0;
  double vb = -1;
  for (size_t k = k0; k < k1 && k < nt; k++) {
    double v = fabs(y[k * stride + off]);
    if (v > vb) {
      vb = v;
      kb = k;
    }
  }
  if (kb == 0 || kb + 1 >= nt)
    return vb;
  double ym = fabs(y[(kb - 1) * stride + off]), y0 = vb, yp = fabs(y[(kb + 1) * stride + off]);
  double d = ym - 2 * y0 + yp;
  if (d >= 0)
    return vb;
  double s = 0.5 * (ym - yp) / d;
  return y0 - 0.25 * (ym - yp) * s;
}

int mhf_steady_harmonic(const mhf_model *m, double f_hz, double A, const mhf_steady_options *opt,
                        double *amp, mhf_steady_info *info, mhf_error *err) {
  mhf_steady_options o = {1e-4, 3000, 400, 0.0};
  if (opt) {
    if (opt->tol > 0)
      o.tol = opt->tol;
    if (opt->cycles_max > 0)
      o.cycles_max = opt->cycles_max;
    if (opt->samples >= 16)
      o.samples = opt->samples;
    o.dt = opt->dt;
  }
  if (!(f_hz > 0) || !isfinite(A) || A == 0)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "a harmonic steady state needs a frequency > 0 and an amplitude != 0");
  size_t n = m->n;
  double T = 1.0 / f_hz, dtr = T / (double)o.samples, W = 2 * M_PI * f_hz;
  /* run in blocks of cycles; a longer block restarts from rest (the stepper
   * has no continuation), so blocks grow geometrically: the total work is
   * at most twice the last block */
  size_t cycles = 40;
  if (cycles > o.cycles_max)
    cycles = o.cycles_max;
  /* default step T/2000: five steps per output sample, second-order error
   * ~1e-6 of the amplitude, cheap for the small models FRFs are made of */
  mhf_stepper_options so = {.dt = o.dt > 0 ? o.dt : T / 2000.0, .output_dt = dtr};
  mhf_stepper *st = mhf_stepper_create(m, &so, err);
  if (!st)
    return err ? err->code : MHF_ENOMEM;
  double *ag = NULL, *pk = malloc(4 * n * sizeof(double));
  int rc = MHF_OK;
  if (!pk) {
    rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    goto done;
  }
  for (;;) {
    size_t npts = cycles * o.samples + 1;
    double *nag = realloc(ag, npts * sizeof(double));
    if (!nag) {
      rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for %zu cycles", cycles);
      goto done;
    }
    ag = nag;
    for (size_t k = 0; k < npts; k++)
      ag[k] = A * sin(W * (double)k * dtr);
    mhf_excitation ex = {ag, npts, dtr};
    mhf_history *h = NULL;
    rc = mhf_stepper_run(st, &ex, NULL, NULL, (double)cycles * T * (1 - 1e-12), &h, NULL, err);
    if (rc)
      goto done;
    /* peaks of the last 4 cycles; change over each of the last 3 */
    size_t spc = (size_t)llround(T / h->dt);
    double change = 0;
    for (size_t i = 0; i < n; i++) {
      for (size_t c = 0; c < 4; c++) {
        size_t k1 = h->nt - c * spc, k0 = k1 >= spc ? k1 - spc : 0;
        pk[c * n + i] = cycle_peak(h->y, n, i, k0, k1, h->nt);
      }
      double ref = pk[i];
      for (size_t c = 0; c < 3; c++) {
        double d = ref > 0 ? fabs(pk[c * n + i] - pk[(c + 1) * n + i]) / ref : 0.0;
        if (d > change)
          change = d;
      }
      amp[i] = pk[i];
    }
    mhf_history_destroy(h);
    int conv = change < o.tol;
    if (info) {
      info->cycles = cycles;
      info->converged = conv;
      info->change = change;
    }
    if (conv || cycles >= o.cycles_max)
      break;
    cycles *= 2;
    if (cycles > o.cycles_max)
      cycles = o.cycles_max;
  }
done:
  free(ag);
  free(pk);
  mhf_stepper_destroy(st);
  return rc;
}
