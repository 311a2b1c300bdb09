/* test_stepper_peaks.c - the stepper's peaks are the maxima of the
 * continuous response (issue 19), not of the output rows.
 *
 *  1. A linear oscillator (no damper, and one damper with law off) under a
 *     piecewise-linear record, T = 0.05, 0.1, 0.2, 1 s, undamped and 2 %:
 *     its exact response, closed form per record segment (written here,
 *     independently of the library), sampled densely with a parabolic
 *     refinement of the largest sample, against the stepper's peaks of y,
 *     a, d (and f = 0) to 1e-4, the output rows on the record's 0.02 s grid.
 *     The step is T / 2000 so that the trapezoidal rule's own error
 *     (relative period error (w h)^2 / 12) is far below the tolerance: the
 *     test measures the peaks, not the integrator. The rows alone miss the
 *     peak by up to 15 % at T = 0.05 s.
 *  2. The friction-on-brace oscillator of issue 19 (m = 1, k = 1000,
 *     coulomb, mu = 1, gain 20, brace 2000): the peaks of a run with the
 *     outputs on the record's grid against the row maxima of the same
 *     stepper at a tenth of the step with a row at every step.
 *  3. The six-storey frame (MODEL.md 6.2, Case III, two MHF dampers a
 *     storey): absolute accelerations, displacements, damper forces and the
 *     base shear of a run with rows on the record grid against the rows of
 *     the same run (the same step) with a row at every step, in the modal
 *     form and in the model's own coordinates; the times of the peaks.
 *  4. The peaks do not change with output_dt (a multiple of the step).
 * Each part fails on the code before issue 19 (peaks = row maxima). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "stepper/stepper_impl.h"
#include "test_stepper_util.h"

/* the record of the tests: the util's synthetic motion plus a kink every
 * few samples (a rough piecewise-linear signal) */
static double *test_record(size_t npts, double dt) {
  double *a = synthetic_motion(npts, dt, 300.0);
  unsigned long long x = 88172645463325252ULL;
  for (size_t k = 0; k < npts; k++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    double u = (double)(x >> 11) / 9007199254740992.0 - 0.5;
    a[k] += 120.0 * u * (k > 10 && k + 10 < npts ? 1.0 : 0.0);
  }
  return a;
}

/* Exact response of y'' + 2 z w y' + w^2 y = -a_g(t), a_g piecewise linear
 * (zero after the last sample), from rest, over [0, dur]: the maxima of
 * |y| and of |a_abs| = |2 z w y' + w^2 y|, from sub samples a segment and
 * a parabola through the largest sample and its neighbours. */
typedef struct {
  double ymax, amax, ty, ta;
} exact_peaks;

static void parabola(double fm, double f0, double fp, double step, double t0, double *pk,
                     double *tp) {
  double den = fm - 2 * f0 + fp;
  double off = den != 0 ? 0.5 * (fm - fp) / den : 0.0;
  if (fabs(off) > 1)
    off = 0;
  *pk = f0 - 0.25 * (fm - fp) * off;
  *tp = t0 + off * step;
}

static exact_peaks exact_sdof(const double *ag, size_t npts, double dt, double w, double z,
                              double dur, size_t sub) {
  double wd = w * sqrt(1 - z * z), y = 0, v = 0;
  size_t nseg = (size_t)floor(dur / dt + 1e-9), ns = nseg * sub + 1;
  double *ys = malloc(ns * sizeof(double)), *as = malloc(ns * sizeof(double));
  ys[0] = 0, as[0] = 0;
  double hs = dt / (double)sub;
  for (size_t i = 0; i < nseg; i++) {
    double a0 = i < npts ? ag[i] : 0, a1 = i + 1 < npts ? ag[i + 1] : 0;
    if (i + 1 >= npts)
      a0 = a1 = 0; /* zero after the last sample */
    double sl = (a1 - a0) / dt, B = -sl / (w * w), A = (-a0 - 2 * z * w * B) / (w * w);
    double c1 = y - A, c2 = (v - B + z * w * c1) / wd;
    for (size_t k = 1; k <= sub; k++) {
      double t = (double)k * hs, e = exp(-z * w * t), cs = cos(wd * t), sn = sin(wd * t);
      double yy = A + B * t + e * (c1 * cs + c2 * sn);
      double vv = B + e * (-z * w * (c1 * cs + c2 * sn) + wd * (-c1 * sn + c2 * cs));
      ys[i * sub + k] = yy;
      as[i * sub + k] = -(2 * z * w * vv + w * w * yy);
      if (k == sub)
        y = yy, v = vv;
    }
  }
  exact_peaks r = {0, 0, 0, 0};
  size_t iy = 0, ia = 0;
  for (size_t k = 0; k < ns; k++) {
    if (fabs(ys[k]) > fabs(ys[iy]))
      iy = k;
    if (fabs(as[k]) > fabs(as[ia]))
      ia = k;
  }
  r.ymax = fabs(ys[iy]), r.ty = (double)iy * hs;
  r.amax = fabs(as[ia]), r.ta = (double)ia * hs;
  if (iy > 0 && iy + 1 < ns)
    parabola(fabs(ys[iy - 1]), fabs(ys[iy]), fabs(ys[iy + 1]), hs, (double)iy * hs, &r.ymax, &r.ty);
  if (ia > 0 && ia + 1 < ns)
    parabola(fabs(as[ia - 1]), fabs(as[ia]), fabs(as[ia + 1]), hs, (double)ia * hs, &r.amax, &r.ta);
  free(ys);
  free(as);
  return r;
}

static mhf_history *run_ex(const mhf_model *m, const mhf_excitation *ex, double dt, double out_dt,
                           double dur, int original, int generic) {
  mhf_error e;
  mhf_stepper_options o = {0};
  o.dt = dt;
  o.output_dt = out_dt;
  mhf_stepper *s =
      original ? mhf__stepper_create_original(m, &o, &e) : mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("stepper", &e);
  mhf__stepper_set_generic(s, generic);
  mhf_history *h = NULL;
  if (mhf_stepper_run(s, ex, NULL, NULL, dur, &h, NULL, &e))
    die_err("run", &e);
  mhf_stepper_destroy(s);
  return h;
}

static mhf_history *run(const mhf_model *m, const mhf_excitation *ex, double dt, double out_dt,
                        double dur, int original) {
  return run_ex(m, ex, dt, out_dt, dur, original, 0);
}

static double row_max(const double *x, size_t nt, size_t stride, size_t i) {
  double m = 0;
  for (size_t k = 0; k < nt; k++)
    m = fmax(m, fabs(x[k * stride + i]));
  return m;
}

static void test_linear_sdof(void) {
  size_t npts = 1000;
  double dt = 0.02, dur = 25.0;
  double *ag = test_record(npts, dt);
  mhf_excitation ex = {ag, npts, dt};
  const double Ts[] = {0.05, 0.1, 0.2, 1.0}, zs[] = {0.0, 0.02};
  for (size_t it = 0; it < 4; it++)
    for (size_t iz = 0; iz < 2; iz++)
      for (int off = 0; off < 2; off++) {
        double T = Ts[it], z = zs[iz], w = TPI / T;
        mhf_error e;
        mhf_model *m = mhf_model_create(1, off ? 1 : 0, &e);
        if (!m)
          die_err("model", &e);
        m->M[0] = 1.0;
        m->K[0] = w * w;
        m->C[0] = 2 * z * w;
        if (off) {
          snprintf(m->dampers[0].name, sizeof m->dampers[0].name, "d1");
          m->dampers[0].law = MHF_LAW_OFF;
          m->dampers[0].L[0] = 1.0;
        }
        exact_peaks x = exact_sdof(ag, npts, dt, w, z, dur, 2000);
        mhf_history *h = run(m, &ex, T / 2000.0, 0.0, dur, 0);
        char what[160];
        snprintf(what, sizeof what, "T = %g, zeta = %g%s: peak |y| (rows %.6g)", T, z,
                 off ? ", law off" : "", row_max(h->y, h->nt, 1, 0));
        check_true("peaks filled by the solver", h->peaks.continuous == 1);
        check_rel(what, h->peaks.y[0], x.ymax, 1e-4);
        snprintf(what, sizeof what, "T = %g, zeta = %g%s: time of peak |y|", T, z,
                 off ? ", law off" : "");
        check_abs(what, h->peaks.t_y[0], x.ty, 1e-3 * T);
        snprintf(what, sizeof what, "T = %g, zeta = %g%s: peak |a_abs| (rows %.6g)", T, z,
                 off ? ", law off" : "", row_max(h->a, h->nt, 1, 0));
        check_rel(what, h->peaks.a[0], x.amax, 1e-4);
        snprintf(what, sizeof what, "T = %g, zeta = %g%s: base shear = m |a| peak", T, z,
                 off ? ", law off" : "");
        check_rel(what, h->peaks.base_shear, x.amax, 1e-4);
        if (off) {
          check_rel("law off: peak deformation = peak |y|", h->peaks.d[0], x.ymax, 1e-4);
          check_abs("law off: no force", h->peaks.f[0], 0.0, 0.0);
        }
        mhf_history_destroy(h);
        mhf_model_destroy(m);
      }
  free(ag);
}

/* the maxima over the rows of a run with a row at every step, and its base
 * shear (M r)^T a */
static void fine_rows(const mhf_history *h, const mhf_model *m, double *y, double *a, double *d,
                      double *f, double *vb) {
  size_t n = h->n, nd = h->nd;
  for (size_t i = 0; i < n; i++) {
    y[i] = row_max(h->y, h->nt, n, i);
    a[i] = row_max(h->a, h->nt, n, i);
  }
  for (size_t k = 0; k < nd; k++) {
    d[k] = row_max(h->d, h->nt, nd, k);
    f[k] = row_max(h->f, h->nt, nd, k);
  }
  *vb = 0;
  for (size_t t = 0; t < h->nt; t++) {
    double v = 0;
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        v += m->r[i] * m->M[i + j * n] * h->a[t * n + j];
    *vb = fmax(*vb, fabs(v));
  }
}

static void test_brace(void) {
  size_t npts = 1000;
  double dt = 0.02, dur = 22.0;
  double *ag = test_record(npts, dt);
  mhf_excitation ex = {ag, npts, dt};
  mhf_error e;
  mhf_model *m = mhf_model_create(1, 1, &e);
  if (!m)
    die_err("model", &e);
  m->M[0] = 1.0;
  m->K[0] = 1000.0;
  mhf_damper *d = &m->dampers[0];
  snprintf(d->name, sizeof d->name, "b");
  d->law = MHF_LAW_COULOMB;
  d->mu = 1.0;
  d->gain = 20.0;
  d->brace_stiffness = 2000.0;
  d->L[0] = 1.0;
  double h0 = 2e-4; /* T_min / 100 of the braced system is 1.15e-3 s */
  mhf_history *h = run(m, &ex, h0, 0.0, dur, 0);
  mhf_history *r = run(m, &ex, h0 / 10, h0 / 10, dur, 0);
  double y, a, dd, f, vb;
  fine_rows(r, m, &y, &a, &dd, &f, &vb);
  char what[128];
  snprintf(what, sizeof what, "brace: peak |y| (rows %.6g)", row_max(h->y, h->nt, 1, 0));
  check_rel(what, h->peaks.y[0], y, 1e-4);
  snprintf(what, sizeof what, "brace: peak |a_abs| (rows %.6g)", row_max(h->a, h->nt, 1, 0));
  check_rel(what, h->peaks.a[0], a, 1e-4);
  check_rel("brace: peak deformation", h->peaks.d[0], dd, 1e-4);
  check_rel("brace: peak force", h->peaks.f[0], f, 1e-4);
  check_rel("brace: base shear", h->peaks.base_shear, vb, 1e-4);
  mhf_history_destroy(h);
  mhf_history_destroy(r);
  mhf_model_destroy(m);
  free(ag);
}

static void test_frame(int original) {
  size_t npts = 1000;
  double dt = 0.02, dur = 20.0;
  double *ag = test_record(npts, dt);
  mhf_excitation ex = {ag, npts, dt};
  mhf_model *m = frame_model(490.5, 1, 0.005);
  mhf_history *h = run(m, &ex, 0.0, 0.0, dur, original);
  /* the same step, a row at every step: the same trajectory. Its rows
   * come within 1e-4 of the continuous maxima of the displacements,
   * deformations and forces (slow: the first modes carry them); the
   * accelerations carry the highest mode too, sampled 100 times a period
   * by the rows, which may then miss a peak by 1 - cos(pi / 100) = 4.9e-4:
   * the continuous peak lies between the rows' maximum and that bound. */
  double step = dt;
  {
    mhf_error e;
    mhf_stepper_options o = {0};
    mhf_stepper *s = mhf_stepper_create(m, &o, &e);
    step = mhf_stepper_step(s, &ex);
    mhf_stepper_destroy(s);
  }
  mhf_history *r = run(m, &ex, 0.0, step, dur, original);
  double y[6], a[6], d[12], f[12], vb;
  fine_rows(r, m, y, a, d, f, &vb);
  char what[128];
  const char *form = original ? "own coordinates" : "modal form";
  for (size_t i = 0; i < 6; i++) {
    snprintf(what, sizeof what,
             "frame (%s): peak |a%zu| >= every row of every step (rows on "
             "the record grid %.6g)",
             form, i + 1, row_max(h->a, h->nt, 6, i));
    check_le(what, a[i] * (1 - 1e-12), h->peaks.a[i]);
    snprintf(what, sizeof what, "frame (%s): peak |a%zu| within 1 - cos(pi/100) of them", form,
             i + 1);
    check_le(what, h->peaks.a[i], a[i] * (1 + (1 - cos(TPI / 200))));
    snprintf(what, sizeof what, "frame (%s): peak |y%zu|", form, i + 1);
    check_rel(what, h->peaks.y[i], y[i], 1e-4);
  }
  for (size_t k = 0; k < 12; k++) {
    snprintf(what, sizeof what, "frame (%s): peak force %s", form, m->dampers[k].name);
    check_rel(what, h->peaks.f[k], f[k], 1e-4);
    snprintf(what, sizeof what, "frame (%s): peak deformation %s", form, m->dampers[k].name);
    check_rel(what, h->peaks.d[k], d[k], 1e-4);
  }
  snprintf(what, sizeof what, "frame (%s): base shear >= every row of every step", form);
  check_le(what, vb * (1 - 1e-12), h->peaks.base_shear);
  snprintf(what, sizeof what, "frame (%s): base shear within 1 - cos(pi/100) of them", form);
  check_le(what, h->peaks.base_shear, vb * (1 + (1 - cos(TPI / 200))));
  /* the time of the roof's peak acceleration: a row of the fine run there */
  size_t kt = (size_t)floor(h->peaks.t_a[5] / step + 0.5);
  snprintf(what, sizeof what, "frame (%s): |a6| at its peak time", form);
  check_rel(what, fabs(r->a[kt * 6 + 5]), h->peaks.a[5], 2e-3);
  /* output_dt a multiple of the step: the same peaks */
  mhf_history *h2 = run(m, &ex, 0.0, 5 * step, dur, original);
  snprintf(what, sizeof what, "frame (%s): peaks independent of output_dt", form);
  int same = 1;
  for (size_t i = 0; i < 6; i++)
    same &= h2->peaks.a[i] == h->peaks.a[i] && h2->peaks.y[i] == h->peaks.y[i];
  check_true(what, same);
  mhf_history_destroy(h2);
  /* the gate that skips the steps where no maximum can grow (off in the
   * test hook's generic stepper, which tracks every step): the same peaks */
  h2 = run_ex(m, &ex, 0.0, 0.0, dur, original, 1);
  same = 1;
  for (size_t i = 0; i < 6; i++)
    same &= h2->peaks.a[i] == h->peaks.a[i] && h2->peaks.y[i] == h->peaks.y[i] &&
            h2->peaks.t_a[i] == h->peaks.t_a[i];
  for (size_t k = 0; k < 12; k++)
    same &= h2->peaks.d[k] == h->peaks.d[k] && h2->peaks.f[k] == h->peaks.f[k];
  same &= h2->peaks.base_shear == h->peaks.base_shear;
  snprintf(what, sizeof what, "frame (%s): the gated peaks are those of every step", form);
  check_true(what, same);
  mhf_history_destroy(h2);
  mhf_history_destroy(h);
  mhf_history_destroy(r);
  mhf_model_destroy(m);
  free(ag);
}

/* The gate (steps where no maximum can grow are not tracked) against the
 * generic stepper, which tracks every step: the same peaks, for a 2-DOF
 * model with a braced coulomb damper, a viscous one and a rigid MHF one
 * with actuator lag. */
static void test_gate(void) {
  size_t npts = 1000;
  double dt = 0.02;
  double *ag = test_record(npts, dt);
  mhf_excitation ex = {ag, npts, dt};
  mhf_error e;
  mhf_model *m = mhf_model_create(2, 3, &e);
  if (!m)
    die_err("model", &e);
  m->M[0] = m->M[3] = 1.0;
  m->K[0] = 1800.0, m->K[1] = m->K[2] = -900.0, m->K[3] = 900.0;
  m->C[0] = 0.4, m->C[3] = 0.2, m->C[1] = m->C[2] = -0.1;
  const mhf_law law[3] = {MHF_LAW_COULOMB, MHF_LAW_VISCOUS, MHF_LAW_MHF};
  for (size_t k = 0; k < 3; k++) {
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "d%zu", k + 1);
    d->law = law[k];
    d->mu = k == 1 ? 0.0 : 0.5;
    d->gain = k == 0 ? 20.0 : k == 1 ? 0.5 : 60.0;
    d->brace_stiffness = k == 0 ? 2000.0 : 0.0;
    d->tau = k == 2 ? 0.02 : 0.0;
    d->L[k == 2 ? 0 : 1] = 1.0;
    if (k != 2)
      d->L[0] = -1.0;
  }
  mhf_history *a = run_ex(m, &ex, 0.0, 0.0, 22.0, 0, 0);
  mhf_history *b = run_ex(m, &ex, 0.0, 0.0, 22.0, 0, 1);
  int same = a->peaks.base_shear == b->peaks.base_shear;
  for (size_t i = 0; i < 2; i++)
    same &= a->peaks.y[i] == b->peaks.y[i] && a->peaks.a[i] == b->peaks.a[i];
  for (size_t k = 0; k < 3; k++) {
    same &= a->peaks.d[k] == b->peaks.d[k] && a->peaks.f[k] == b->peaks.f[k];
    check_le("gate: peak force >= every row", row_max(a->f, a->nt, 3, k) * (1 - 1e-12),
             a->peaks.f[k]);
  }
  check_true("gate: the gated peaks are those of every step (braced, viscous, lagged MHF)", same);
  mhf_history_destroy(a);
  mhf_history_destroy(b);
  mhf_model_destroy(m);
  free(ag);
}

/* The gate of a reduced stepper (the ground's share of the accelerations
 * outside the basis, r - Psi r_r, bounded too): a 12-storey shear building
 * with MHF dampers in two storeys, three modes plus the static vectors;
 * gated against every step tracked (the test hook's generic stepper, the
 * same inner stepper run again). */
static void test_gate_reduced(void) {
  size_t n = 12, npts = 1000;
  double dt = 0.02;
  double *ag = test_record(npts, dt);
  mhf_excitation ex = {ag, npts, dt};
  mhf_error e;
  mhf_model *m = mhf_model_create(n, 2, &e);
  if (!m)
    die_err("model", &e);
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 1.0;
    m->K[i + i * n] = i + 1 < n ? 2000.0 : 1000.0;
    if (i + 1 < n)
      m->K[i + (i + 1) * n] = m->K[i + 1 + i * n] = -1000.0;
    m->C[i + i * n] = 0.5;
  }
  for (size_t k = 0; k < 2; k++) {
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "d%zu", k + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = 300.0;
    size_t st = k ? 5 : 0;
    d->L[st] = 1.0;
    if (st)
      d->L[st - 1] = -1.0;
  }
  mhf_stepper_options o = {0};
  o.reduced = 1;
  o.modes = 3;
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("stepper", &e);
  mhf_history *a = NULL, *b = NULL;
  if (mhf_stepper_run(s, &ex, NULL, NULL, 20.0, &a, NULL, &e))
    die_err("run", &e);
  mhf__stepper_set_generic(s, 1);
  if (mhf_stepper_run(s, &ex, NULL, NULL, 20.0, &b, NULL, &e))
    die_err("run", &e);
  int same = a->peaks.base_shear == b->peaks.base_shear;
  for (size_t i = 0; i < n; i++)
    same &= a->peaks.y[i] == b->peaks.y[i] && a->peaks.a[i] == b->peaks.a[i];
  for (size_t k = 0; k < 2; k++)
    same &= a->peaks.d[k] == b->peaks.d[k] && a->peaks.f[k] == b->peaks.f[k];
  check_true("reduced stepper: the gated peaks are those of every step", same);
  for (size_t i = 0; i < n; i++)
    check_le("reduced stepper: peak |a| >= every row", row_max(a->a, a->nt, n, i) * (1 - 1e-12),
             a->peaks.a[i]);
  mhf_history_destroy(a);
  mhf_history_destroy(b);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
  free(ag);
}

int main(void) {
  test_gate();
  test_gate_reduced();
  test_linear_sdof();
  test_brace();
  test_frame(0);
  test_frame(1);
  return mhf_test_summary();
}
