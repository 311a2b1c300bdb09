/* test_linearization.c - the equivalent linear system beyond the ideal
 * device (mhf/linear.h, mhf/linear_iter.h):
 *  - braces: the plan's k', s equal the elastic-perfectly-plastic first
 *    harmonic computed here by an independent return map; K_eq = K + k'
 *    L^T L; the SDOF frequency response equals -m / (k + k' - m W^2 + j s)
 *    written out here; the linear damper force is the brace force
 *    k' Delta + s H[Delta] (checked on a harmonic steady state);
 *  - lag: the plan does not depend on tau;
 *  - passive friction: the amplitude iteration on a harmonic ground motion
 *    reaches Den Hartog's equivalent-linear steady state
 *    X^2 (k - m W^2)^2 + (4 mu N / pi)^2 = (m A)^2 (amplitude_ratio 1);
 *    the fixed point is self-consistent; non-convergence is reported;
 *  - causal (Biot) linearization: kappa(W_r) = j, the precursor of the
 *    hysteretic model is measurable while the causal one has none.
 * Tolerances are given with their reasons where they are used. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "harness.h"
#include "mhf/describe.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"
#include "mhf/response.h"

#define PI 3.14159265358979323846

/* independent EPP first harmonic (midpoint rule, 2e5 samples per cycle) */
static double complex epp_reference(double kb, double c, double d0) {
  const long ns = 200000;
  double z = 0.0, ks = 0.0, kc = 0.0;
  for (int cyc = 0; cyc < 4; cyc++)
    for (long k = 0; k < ns; k++) {
      double th = 2 * PI * ((double)k + 0.5) / (double)ns;
      double dl = d0 * sin(th);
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

static mhf_model *sdof(double m, double k, mhf_law law, double mu, double gain, double kb,
                       double tau) {
  mhf_model *md = mhf_model_create(1, 1, NULL);
  md->M[0] = m;
  md->K[0] = k;
  mhf_damper *d = &md->dampers[0];
  snprintf(d->name, sizeof d->name, "d1");
  d->law = law;
  d->mu = mu;
  d->gain = gain;
  d->brace_stiffness = kb;
  d->tau = tau;
  d->L[0] = 1.0;
  return md;
}

static void test_brace_plan(void) {
  const double mu = 0.2, g = 50.0;
  const double ratios[] = {0.5, 1.0, 2.0, 5.0, 50.0};
  char what[200];
  for (size_t i = 0; i < sizeof ratios / sizeof *ratios; i++) {
    double kb = ratios[i] * mu * g;
    mhf_model *m = sdof(1.0, 400.0, MHF_LAW_MHF, mu, g, kb, 0.0);
    m->dampers[0].count = 2;
    mhf_linear *L = mhf_linear_create(m, NULL, NULL);
    /* per device: yield mu g d0 with d0 = 1 */
    double complex ref = 2.0 * epp_reference(kb, mu * g, 1.0);
    snprintf(what, sizeof what, "brace k_b / mu g = %g: plan k' = EPP first harmonic (x count)",
             ratios[i]);
    /* 1e-8: the reference's midpoint rule with 2e5 samples */
    check_abs(what, L->k_damper[0] / cabs(ref), creal(ref) / cabs(ref), 1e-8);
    snprintf(what, sizeof what, "brace k_b / mu g = %g: plan s = EPP first harmonic (x count)",
             ratios[i]);
    check_abs(what, L->s_damper[0] / cabs(ref), cimag(ref) / cabs(ref), 1e-8);
    snprintf(what, sizeof what, "brace k_b / mu g = %g: K_eq = K + k'", ratios[i]);
    check_rel(what, L->K[0], 400.0 + L->k_damper[0], 1e-15);
    int warned = 0;
    for (size_t w = 0; w < L->warnings.n; w++)
      warned |= strstr(L->warnings.text[w], "brace") != NULL;
    snprintf(what, sizeof what, "brace k_b / mu g = %g: no 'brace not linearized' warning",
             ratios[i]);
    check_true(what, !warned);
    /* frequency response against the formula with the reference k */
    double ws[3] = {5.0, 20.0, 31.0};
    for (int q = 0; q < 3; q++) {
      double complex Y;
      mhf_linear_ground(L, NULL, ws[q], &Y, NULL);
      double complex want = -1.0 / (400.0 + ref - ws[q] * ws[q]);
      snprintf(what, sizeof what, "brace k_b / mu g = %g: SDOF response at W = %g", ratios[i],
               ws[q]);
      check_rel(what, cabs(Y - want) / cabs(want) + 1.0, 1.0, 1e-7);
    }
    mhf_linear_destroy(L);
    mhf_model_destroy(m);
  }
  /* the non-slipping case is pure stiffness */
  mhf_model *m = sdof(1.0, 400.0, MHF_LAW_MHF, mu, g, 0.7 * mu * g, 0.0);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  check_rel("brace k_b <= mu g: k' = k_b", L->k_damper[0], 0.7 * mu * g, 1e-15);
  check_abs("brace k_b <= mu g: s = 0", L->s_damper[0], 0.0, 0.0);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

static void test_lag_plan(void) {
  mhf_model *m0 = sdof(1.0, 400.0, MHF_LAW_MHF, 0.2, 50.0, 30.0, 0.0);
  mhf_model *m1 = sdof(1.0, 400.0, MHF_LAW_MHF, 0.2, 50.0, 30.0, 0.08);
  mhf_linear *L0 = mhf_linear_create(m0, NULL, NULL);
  mhf_linear *L1 = mhf_linear_create(m1, NULL, NULL);
  check_rel("lag: the plan's k' does not depend on tau", L1->k_damper[0], L0->k_damper[0], 0.0);
  check_rel("lag: the plan's s does not depend on tau", L1->s_damper[0], L0->s_damper[0], 0.0);
  int said = 0;
  for (size_t w = 0; w < L1->warnings.n; w++)
    said |= strstr(L1->warnings.text[w], "transients") != NULL;
  check_true("lag: a warning says the transients are not represented", said);
  mhf_linear_destroy(L0);
  mhf_linear_destroy(L1);
  mhf_model_destroy(m0);
  mhf_model_destroy(m1);
}

/* harmonic ground acceleration A sin(W t), cos^2 ramps of tr at both ends */
static mhf_record *harmonic(double A, double W, double dur, double tr, double dt) {
  size_t n = (size_t)(dur / dt) + 1;
  mhf_record *r = mhf_record_create(n, dt, NULL);
  for (size_t k = 0; k < n; k++) {
    double t = (double)k * dt, e = 1.0;
    if (t < tr)
      e = pow(sin(0.5 * PI * t / tr), 2);
    else if (t > dur - tr)
      e = pow(sin(0.5 * PI * (dur - t) / tr), 2);
    r->a[k] = A * e * sin(W * t);
  }
  return r;
}

static double peak_window(const mhf_history *h, size_t j, double t0, double t1) {
  double p = 0;
  for (size_t k = 0; k < h->nt; k++) {
    double t = (double)k * h->dt;
    if (t >= t0 && t <= t1)
      p = fmax(p, fabs(h->d[k * h->nd + j]));
  }
  return p;
}

/* the continuous peak of damper j's deformation (what the iteration uses) */
static double peak_cont(const mhf_history *h, size_t j) {
  double *pk = malloc(h->nd * sizeof(double)), p;
  mhf_history_peaks(h, NULL, NULL, pk, NULL);
  p = pk[j];
  free(pk);
  return p;
}

static void test_brace_force(void) {
  /* brace force = k' Delta + s H[Delta]: in a harmonic steady state the
   * force amplitude is |k| X and it leads the deformation by arg k */
  const double mu = 0.2, g = 50.0, kb = 3 * mu * g, w = 2 * PI / 0.4; /* 80 samples a period */
  mhf_model *m = sdof(1.0, 400.0, MHF_LAW_MHF, mu, g, kb, 0.0);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  mhf_record *r = harmonic(100.0, w, 60.0, 10.0, 0.005);
  mhf_response_options ro = {.duration = 60.0, .pad = -1, .dt = 0};
  mhf_history *h = NULL;
  mhf_linear_response(L, r, NULL, NULL, &ro, &h, NULL, NULL);
  double sk = 0, ck = 0, sd = 0, cd = 0;
  for (size_t k = 0; k < h->nt; k++) {
    double t = (double)k * h->dt;
    if (k < 4000 || k >= 4000 + 40 * 80)
      continue;
    sk += h->f[k] * sin(w * t);
    ck += h->f[k] * cos(w * t);
    sd += h->d[k] * sin(w * t);
    cd += h->d[k] * cos(w * t);
  }
  double complex F = sk + I * ck, D = sd + I * cd; /* phasors of sin, cos */
  double complex kk = F / D, ref = epp_reference(kb, mu * g, 1.0);
  /* 1e-6: 40 whole periods of 80 samples (no leakage); what is left is
   * the decay of the ramp's transient and the reference's 1e-8 */
  check_rel("brace: linear damper force / deformation = k' + j s (real)", creal(kk), creal(ref),
            1e-6);
  check_rel("brace: linear damper force / deformation = k' + j s (imaginary)", cimag(kk),
            cimag(ref), 1e-6);
  mhf_history_destroy(h);
  mhf_record_destroy(r);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

static void test_coulomb_iteration(void) {
  const double mass = 1.0, om = 2 * PI, k = om * om, W = 0.7 * om, A = 100.0;
  const double Ff = 0.3 * mass * A; /* mu N */
  mhf_model *m = sdof(mass, k, MHF_LAW_COULOMB, 0.2, Ff / 0.2, 0.0, 0.0);
  check_true("plain mhf_linear_create still refuses coulomb",
             mhf_linear_create(m, NULL, NULL) == NULL);
  mhf_linear_options lo = {MHF_LINEARIZATION_HYSTERETIC, 1, 0, 0};
  mhf_linear *L = mhf_linear_create(m, &lo, NULL);
  check_true("create with amplitude_dependent plans the coulomb damper", L && L->n_amplitude == 1);
  mhf_record *r = harmonic(A, W, 80.0, 15.0, 0.01);
  mhf_response_options ro = {.duration = 80.0, .pad = -1, .dt = 0};
  mhf_linear_iteration it = {1.0, 1e-7, 100, 0.7};
  mhf_linear_iteration_info ii;
  mhf_history *h = NULL;
  mhf_error err;
  int rc = mhf_linear_iterate(L, r, NULL, NULL, &ro, &it, &h, NULL, &ii, &err);
  check_true("iteration runs and converges", rc == 0 && ii.converged);
  printf("  (%d iterations, change %.3g)\n", ii.iterations, ii.change);
  double X = sqrt(mass * A * mass * A - pow(4 * Ff / PI, 2)) / (k - mass * W * W);
  double Xl = peak_window(h, 0, 20.0, 60.0);
  /* 2e-3: the slow ramps leave a small transient, and the peak of the
   * sampled history is within (W dt)^2 / 8 = 1e-3 of the amplitude */
  check_rel("coulomb SDOF, harmonic: steady amplitude = Den Hartog's equivalent linear", Xl, X,
            2e-3);
  double pk = peak_cont(h, 0);
  check_rel("fixed point: s = 4 mu N / (pi ratio peak)", L->s_damper[0], 4 * Ff / (PI * pk), 1e-6);
  mhf_history_destroy(h);
  /* with outputs selected (direct solver, no damper asked for) it iterates the same */
  mhf_response_options rq = ro;
  const size_t none = 0;
  rq.solver = MHF_SOLVER_DIRECT;
  rq.dampers = &none;
  rc = mhf_linear_iterate(L, r, NULL, NULL, &ro, &it, &h, NULL, &ii, &err);
  check_true("iterate runs", rc == 0 && ii.converged);
  mhf_history_destroy(h);
  rc = mhf_linear_iterate(L, r, NULL, NULL, &rq, &it, &h, NULL, &ii, &err);
  check_true("iterate with no damper requested still converges", rc == 0 && ii.converged);
  check_rel("... to the same peak", peak_cont(h, 0), pk, 1e-6);
  mhf_history_destroy(h);
  /* non-convergence is reported */
  mhf_linear_iteration it1 = {0.65, 1e-12, 2, 0.1};
  mhf_response_info info;
  rc = mhf_linear_iterate(L, r, NULL, NULL, &ro, &it1, &h, &info, &ii, &err);
  int said = 0;
  for (size_t w = 0; w < info.warnings.n; w++)
    said |= strstr(info.warnings.text[w], "did NOT converge") != NULL;
  check_true("2 iterations at tol 1e-12: converged = 0 and a warning",
             rc == 0 && !ii.converged && ii.iterations == 2 && said);
  mhf_history_destroy(h);
  mhf_linear_iteration bad = {0.65, 1e-4, 50, 1.5};
  check_true("relax 1.5 is MHF_EINPUT",
             mhf_linear_iterate(L, r, NULL, NULL, &ro, &bad, &h, NULL, &ii, &err) == MHF_EINPUT);
  mhf_linear_destroy(L);
  mhf_record_destroy(r);
  mhf_model_destroy(m);
}

static void test_nmin_iteration(void) {
  /* MHF with a floor: the fixed point uses N = max(g d_eff, n_min) */
  const double om = 2 * PI, W = 0.9 * om;
  mhf_model *m = sdof(1.0, om * om, MHF_LAW_MHF, 0.2, 10.0, 0.0, 0.0);
  m->dampers[0].n_min = 100.0;
  mhf_linear_options lo = {MHF_LINEARIZATION_HYSTERETIC, 1, 0, 0};
  mhf_linear *L = mhf_linear_create(m, &lo, NULL);
  mhf_record *r = harmonic(50.0, W, 60.0, 10.0, 0.01);
  mhf_response_options ro = {.duration = 60.0, .pad = -1, .dt = 0};
  mhf_linear_iteration it = {0.65, 1e-8, 200, 0.5};
  mhf_linear_iteration_info ii;
  mhf_history *h = NULL;
  int rc = mhf_linear_iterate(L, r, NULL, NULL, &ro, &it, &h, NULL, &ii, NULL);
  check_true("n_min: iteration converges", rc == 0 && ii.converged);
  double a = 0.65 * peak_cont(h, 0);
  printf("  (d_eff %.4g: g d_eff = %.4g against n_min %.4g)\n", a, 10.0 * a, 100.0);
  check_true("n_min: the floor is what acts (g d_eff < n_min)", 10.0 * a < 100.0);
  double want = 4 * 0.2 * fmax(10.0 * a, 100.0) / (PI * a);
  check_rel("n_min: s = 4 mu max(g d_eff, n_min) / (pi d_eff) at the fixed point", L->s_damper[0],
            want, 1e-6);
  mhf_history_destroy(h);
  mhf_record_destroy(r);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

static void test_causal(void) {
  const double om = 2 * PI, alpha = 0.15, g = alpha * om * om / 0.2;
  mhf_model *m = sdof(1.0, om * om, MHF_LAW_MHF, 0.2, g, 0.0, 0.0);
  mhf_linear_options lo = {MHF_LINEARIZATION_CAUSAL, 0, 0, 0};
  mhf_linear *Lc = mhf_linear_create(m, &lo, NULL);
  mhf_linear *Lh = mhf_linear_create(m, NULL, NULL);
  check_rel("causal: reference frequency = the natural frequency", Lc->causal_wr, om, 1e-12);
  check_rel("causal: eps = 0.1 W_r by default", Lc->causal_eps, 0.1 * om, 1e-12);
  double complex Yc, Yh;
  mhf_linear_ground(Lc, NULL, om, &Yc, NULL);
  mhf_linear_ground(Lh, NULL, om, &Yh, NULL);
  check_rel("causal = hysteretic at W_r (kappa(W_r) = j)", cabs(Yc - Yh) / cabs(Yh) + 1, 1, 1e-12);
  /* the causal damper force is s kappa(W) Delta: harmonic steady state at
   * W = 2 pi / 0.8 (80 samples a period, 40 periods from t = 30 s, when
   * the ramp's transient has decayed to ~1e-5) */
  {
    double w = 2 * PI / 0.8;
    mhf_record *rh = harmonic(100.0, w, 80.0, 10.0, 0.01);
    mhf_response_options rop = {.duration = 80.0, .pad = -1, .dt = 0};
    mhf_history *hh = NULL;
    mhf_linear_iterate(Lc, rh, NULL, NULL, &rop, NULL, &hh, NULL, NULL, NULL);
    double sk = 0, ck = 0, sd = 0, cd = 0;
    for (size_t k = 3000; k < 3000 + 40 * 80; k++) {
      double t = (double)k * hh->dt;
      sk += hh->f[k] * sin(w * t);
      ck += hh->f[k] * cos(w * t);
      sd += hh->d[k] * sin(w * t);
      cd += hh->d[k] * cos(w * t);
    }
    double complex kk = (sk + I * ck) / (sd + I * cd);
    double eps = Lc->causal_eps, wr = Lc->causal_wr;
    double complex kap = (clog(1.0 + I * w / eps) - log(hypot(1.0, wr / eps))) / atan(wr / eps);
    double complex want = Lc->s_damper[0] * kap;
    /* 1e-6: what is left of the ramp's transient (measured 5e-8) */
    check_rel("causal: damper force / deformation = s kappa(W) (real part)", creal(kk), creal(want),
              1e-6);
    check_rel("causal: damper force / deformation = s kappa(W) (imaginary part)", cimag(kk),
              cimag(want), 1e-6);
    mhf_history_destroy(hh);
    mhf_record_destroy(rh);
  }
  /* causality on the structure: the response before a delayed record */
  mhf_record *r = harmonic(100.0, 0.8 * om, 20.0, 0.5, 0.01);
  double fh = 0, fc = 0, lead = 0;
  mhf_response_options ro = {.duration = 0, .pad = -1, .dt = 0};
  mhf_linear_precursor(Lh, r, &ro, 0, &fh, &lead, NULL);
  mhf_linear_precursor(Lc, r, &ro, 0, &fc, NULL, NULL);
  printf("  (precursor over %.3g s: hysteretic %.3g, causal %.3g of the peak)\n", lead, fh, fc);
  check_le("hysteretic model: a precursor above 1e-3 of the peak (not causal)", 1e-3, fh);
  /* 1e-6: what wraps round from the tail of the FFT buffer (padding
   * decays to 1e-5 of the slowest mode) times the share of the tail */
  check_le("causal model: no precursor (below 1e-6 of the peak)", fc, 1e-6);
  /* the static stiffness stays positive: with alpha = 0.5, S / K = 2 / pi
   * and beta(0.1) = 1.57 would cancel K; eps is raised */
  mhf_model *m5 = sdof(1.0, om * om, MHF_LAW_MHF, 0.2, 0.5 * om * om / 0.2, 0.0, 0.0);
  mhf_linear *L5 = mhf_linear_create(m5, &lo, NULL);
  double lam = L5->S[0] / L5->K[0];
  check_rel("causal alpha 0.5: eps raised so that K - beta S = K / 2", L5->causal_beta * lam, 0.5,
            1e-9);
  int said = 0;
  for (size_t w = 0; w < L5->warnings.n; w++)
    said |= strstr(L5->warnings.text[w], "raised") != NULL;
  check_true("... and a warning says so", said);
  mhf_linear_iteration_info ii;
  mhf_history *h = NULL;
  double y0 = 1.0;
  check_true(
      "causal free vibration is MHF_EUNSUPPORTED",
      mhf_linear_iterate(Lc, NULL, &y0, NULL, &ro, NULL, &h, NULL, &ii, NULL) == MHF_EUNSUPPORTED);
  mhf_linear_destroy(L5);
  mhf_model_destroy(m5);
  mhf_record_destroy(r);
  mhf_linear_destroy(Lc);
  mhf_linear_destroy(Lh);
  mhf_model_destroy(m);
}

/* coulomb_off: the structure without its coulomb dampers, in a copy the
 * plan owns; a free-floating structure is a detail of the error at W = 0 */
static void test_plan_options(void) {
  const double om = 2 * PI;
  mhf_model *m = sdof(1.0, om * om, MHF_LAW_COULOMB, 0.2, 50.0, 0.0, 0.0);
  mhf_model *off = sdof(1.0, om * om, MHF_LAW_OFF, 0.2, 50.0, 0.0, 0.0);
  mhf_linear_options lo = {.coulomb_off = 1};
  mhf_linear *L = mhf_linear_create(m, &lo, NULL), *Lo = mhf_linear_create(off, NULL, NULL);
  check_true("coulomb_off: the plan is made, on its own copy with the damper off",
             L && L->model != m && L->model->dampers[0].law == MHF_LAW_OFF &&
                 m->dampers[0].law == MHF_LAW_COULOMB && L->s_damper[0] == 0 &&
                 L->k_damper[0] == 0);
  if (L && Lo) {
    double complex y1, y2;
    int rc = mhf_linear_ground(L, NULL, 0.9 * om, &y1, NULL);
    rc |= mhf_linear_ground(Lo, NULL, 0.9 * om, &y2, NULL);
    check_true("coulomb_off: the same response as the model with law off", rc == 0 && y1 == y2);
  }
  mhf_linear_destroy(L);
  mhf_linear_destroy(Lo);
  mhf_model_destroy(m);
  mhf_model_destroy(off);
  /* two masses on a spring, not fixed: K singular */
  mhf_model *ff = mhf_model_create(2, 0, NULL);
  ff->M[0] = ff->M[3] = 1.0;
  ff->K[0] = ff->K[3] = 100.0;
  ff->K[1] = ff->K[2] = -100.0;
  ff->r[0] = ff->r[1] = 1.0;
  mhf_linear *Lf = mhf_linear_create(ff, NULL, NULL);
  mhf_error err;
  double complex y[2];
  int rc0 = Lf ? mhf_linear_ground(Lf, NULL, 0.0, y, &err) : -99;
  check_true("free-floating: W = 0 is MHF_ESINGULAR with detail MHF_DETAIL_FREE_FLOATING",
             rc0 == MHF_ESINGULAR && err.detail == MHF_DETAIL_FREE_FLOATING);
  int rc1 = Lf ? mhf_linear_ground(Lf, NULL, sqrt(200.0), y, &err) : -99;
  check_true("... an undamped mode on the frequency is singular without that detail",
             rc1 == MHF_ESINGULAR && err.detail == MHF_DETAIL_NONE);
  mhf_linear_destroy(Lf);
  mhf_model_destroy(ff);
}

int main(void) {
  test_plan_options();
  test_brace_plan();
  test_lag_plan();
  test_brace_force();
  test_coulomb_iteration();
  test_nmin_iteration();
  test_causal();
  return mhf_test_summary();
}
