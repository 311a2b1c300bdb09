/* test_stepper_laws.c - the stepper with the other damper laws, the
 * actuator lag and the connector, each against a closed form derived and
 * evaluated here (independent of src/stepper/stepper_law.c):
 *  - Reid (N = e|y|): a bilinear-elastic oscillator, peak ratio
 *    sqrt((k - mu e)/(k + mu e)), half period pi/(2 w1) + pi/(2 w2);
 *  - Coulomb: peaks decrease by 2 fs/k per half cycle, period 2 pi/omega;
 *  - viscous: the damped linear oscillator;
 *  - lag (E6): the second half cycle of a free vibration, solved exactly
 *    (the friction force relaxes exponentially);
 *  - connector (E7) with Coulomb friction: the elastic-perfectly-plastic
 *    oscillator, solved phase by phase;
 *  - connector with MHF: k_b -> infinity tends to the rigid damper. */
#include "test_stepper_util.h"

static mhf_history *run_sdof(mhf_model *m, double y0, double dur, double dt,
                             const mhf_excitation *ex) {
  mhf_error e;
  mhf_stepper_options o = {.dt = dt};
  mhf_stepper *s = mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  mhf_history *h;
  if (mhf_stepper_run(s, ex, &y0, NULL, dur, &h, NULL, &e))
    die_err("run", &e);
  mhf_stepper_destroy(s);
  return h;
}

/* extrema of y: value by Hermite-free parabola (used only where y'' is
 * continuous at the extremum) */
static size_t extrema(const mhf_history *h, double *tv, double *yv, size_t maxn) {
  size_t ne = 0;
  for (size_t k = 1; k + 1 < h->nt && ne < maxn; k++) {
    double a = h->y[k - 1], b = h->y[k], c = h->y[k + 1];
    if ((b - a) * (c - b) < 0 || (b != a && c == b)) {
      double den = a - 2 * b + c, x = den != 0 ? 0.5 * (a - c) / den : 0;
      tv[ne] = ((double)k + x) * h->dt;
      yv[ne] = b - 0.25 * (a - c) * x;
      ne++;
    }
  }
  return ne;
}

static void test_reid(void) {
  const double mu = 0.2, e = 10.0, k = TPI * TPI, dt = 1.0 / 4000;
  mhf_model *m = sdof_model(MHF_LAW_REID, mu, e);
  mhf_history *h = run_sdof(m, 1.0, 2.0, dt, NULL);
  double w1 = sqrt(k - mu * e), w2 = sqrt(k + mu * e);
  double ratio = sqrt((k - mu * e) / (k + mu * e));
  double tv[8], yv[8];
  size_t ne = extrema(h, tv, yv, 8);
  /* the Reid force mu e |y| sgn(y') is continuous at the extrema (|y| is
   * largest there but the force is proportional to y on both sides): the
   * parabola is accurate to O(dt^2) ~ 1e-7 */
  check_true("Reid: extrema found", ne >= 3);
  check_rel("Reid: first peak ratio sqrt((k - mu e)/(k + mu e))", -yv[0], ratio, 1e-6);
  check_rel("Reid: second peak ratio", yv[1] / -yv[0], ratio, 1e-6);
  check_rel("Reid: half period pi/(2 w1) + pi/(2 w2)", tv[1] - tv[0],
            0.5 * 3.141592653589793 * (1 / w1 + 1 / w2), 1e-5);
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

static void test_coulomb(void) {
  const double mu = 0.2, Nc = 2.0, k = TPI * TPI, fs = mu * Nc, dt = 1.0 / 4000;
  mhf_model *m = sdof_model(MHF_LAW_COULOMB, mu, Nc);
  mhf_history *h = run_sdof(m, 1.0, 3.0, dt, NULL);
  /* peaks from P (located): 1 - 2 fs/k, 1 - 4 fs/k, ... */
  double pk[8], last = h->P[0];
  size_t np = 0;
  for (size_t i = 1; i < h->nt && np < 8; i++)
    if (h->P[i] != last) {
      last = h->P[i];
      pk[np++] = last;
    }
  check_true("Coulomb: peaks found", np >= 4);
  check_rel("Coulomb: first peak -(1 - 2 fs/k)", -pk[0], 1 - 2 * fs / k, 1e-7);
  check_rel("Coulomb: second peak 1 - 4 fs/k", pk[1], 1 - 4 * fs / k, 1e-7);
  check_rel("Coulomb: fourth peak 1 - 8 fs/k", pk[3], 1 - 8 * fs / k, 1e-7);
  /* the mass stops for good once k |y| <= fs: after peak n with
   * 1 - 2 n fs/k <= fs/k */
  size_t nstop = (size_t)ceil((k / fs - 1) / 2);
  double yrest = 1 - 2 * (double)nstop * fs / k;
  mhf_history_destroy(h);
  h = run_sdof(m, 1.0, (double)nstop * 0.5 + 2.0, dt, NULL);
  double yend = h->y[h->nt - 1] * (nstop % 2 ? -1 : 1);
  /* 1e-7 of Y0: the stop is located to O(dt^3) */
  check_abs("Coulomb: comes to rest at 1 - 2 n fs/k (n = first peak inside +-fs/k)", yend, yrest,
            1e-7);
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

static void test_viscous(void) {
  const double c = 0.6, k = TPI * TPI, dt = 1.0 / 2000;
  mhf_model *m = sdof_model(MHF_LAW_VISCOUS, 0.0, c);
  mhf_history *h = run_sdof(m, 1.0, 2.0, dt, NULL);
  double zeta = c / (2 * sqrt(k)), w = sqrt(k), wd = w * sqrt(1 - zeta * zeta), err = 0;
  for (size_t i = 0; i < h->nt; i++) {
    double t = (double)i * h->dt;
    double ye = exp(-zeta * w * t) * (cos(wd * t) + zeta * w / wd * sin(wd * t));
    err = fmax(err, fabs(h->y[i] - ye));
  }
  /* trapezoidal phase error (w dt)^2/12 * w t ~ 1e-5 over 2 periods */
  check_le("viscous: damped linear oscillator (max |y - exact|)", err, 3e-5);
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

/* Lag, free vibration from Y0: first half cycle N = g Y0 constant (the
 * actuator starts at its command); from the first peak y1 = -(1-2a) Y0 the
 * command drops to g|y1| and N relaxes: y'' + w^2 y = -mu N(s), N(s) = u +
 * (N0 - u) e^{-s/tau}. Closed form; the next peak is where y' = 0. */
static void test_lag(void) {
  const double alpha = 0.2, mu = 0.2, w = TPI, g = alpha * w * w / mu, tau = 0.05;
  const double dt = 1.0 / 4000;
  mhf_model *m = sdof_model(MHF_LAW_MHF, mu, g);
  m->dampers[0].tau = tau;
  mhf_history *h = run_sdof(m, 1.0, 1.2, dt, NULL);
  double y1 = -(1 - 2 * alpha), N0 = g, u = g * fabs(y1);
  double A = -mu * (N0 - u) / (w * w + 1 / (tau * tau));
  double yc = -mu * u / (w * w);
  double B = y1 - yc - A, C = A / (tau * w);
  /* y(s) = yc + A e^{-s/tau} + B cos ws + C sin ws; find y'(s) = 0 near pi/w */
  double s = 3.141592653589793 / w;
  for (int it = 0; it < 50; it++) {
    double yd = -A / tau * exp(-s / tau) - B * w * sin(w * s) + C * w * cos(w * s);
    double ydd = A / (tau * tau) * exp(-s / tau) - B * w * w * cos(w * s) - C * w * w * sin(w * s);
    s -= yd / ydd;
  }
  double y2 = yc + A * exp(-s / tau) + B * cos(w * s) + C * sin(w * s);
  double pk[4], last = h->P[0];
  size_t np = 0;
  for (size_t i = 1; i < h->nt && np < 4; i++)
    if (h->P[i] != last) {
      last = h->P[i];
      pk[np++] = last;
    }
  check_true("lag: two peaks found", np >= 2);
  check_rel("lag: first peak -(1 - 2 alpha) (N = g Y0 constant before it)", pk[0], y1, 1e-8);
  /* 1e-6: second order through the exponential relaxation at T/4000 */
  check_rel("lag: second peak from the exact relaxation (E6)", pk[1], y2, 1e-6);
  /* N at the end of the run relaxes toward g |P| */
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

/* Coulomb friction behind a brace k_b: the elastic-perfectly-plastic SDOF,
 * free vibration from y0 with the brace at its slip force (the stepper's
 * initial rule: the brace was loaded monotonically to y0). Phases:
 * elastic (stiffness k + k_b about kb z/(k+kb)) and sliding (stiffness k,
 * force fy sgn), solved in closed form from event to event. */
/* first s in (0, smax] where fn(s) changes sign (scan + bisection) */
static double first_root(double (*fn)(const double *, double), const double *p, double ds,
                         double smax) {
  /* start a little inside: the phase may begin on its own boundary */
  double s0 = 1e-3 * ds, f0 = fn(p, s0);
  for (double s1 = ds; s1 <= smax; s1 += ds) {
    double f1 = fn(p, s1);
    if (f0 * f1 <= 0) {
      for (int it = 0; it < 200; it++) {
        double sm = 0.5 * (s0 + s1), fm = fn(p, sm);
        if (f0 * fm <= 0)
          s1 = sm;
        else {
          s0 = sm;
          f0 = fm;
        }
      }
      return s1;
    }
    s0 = s1;
    f0 = f1;
  }
  return INFINITY;
}

/* p = {yc, om, a, b, target}: y(s) - target, y = yc + a cos(om s) + b sin(om s) */
static double f_pos(const double *p, double s) {
  return p[0] + p[2] * cos(p[1] * s) + p[3] * sin(p[1] * s) - p[4];
}
static double f_vel(const double *p, double s) {
  return -p[2] * sin(p[1] * s) + p[3] * cos(p[1] * s);
}

static double epp_exact(double k, double kb, double fy, double y0, double tq, int *ok) {
  double z = y0 - fy / kb; /* loaded monotonically to y0: f = fy */
  double t = 0, y = y0, v = 0;
  int sig = 0; /* 0 elastic, +-1 sliding with f = sig fy */
  *ok = 1;
  for (int ph = 0; ph < 200; ph++) {
    double K = sig ? k : k + kb, yc = sig ? -sig * fy / k : kb * z / (k + kb), om = sqrt(K);
    double p[5] = {yc, om, y - yc, v / om, 0};
    double ds = 0.01 / om, smax = 20 / om, tend;
    if (sig) {
      tend = first_root(f_vel, p, ds, smax); /* sliding ends when v = 0 */
    } else {
      p[4] = z + fy / kb;
      double s1 = first_root(f_pos, p, ds, smax);
      p[4] = z - fy / kb;
      double s2 = first_root(f_pos, p, ds, smax);
      tend = fmin(s1, s2);
    }
    if (!isfinite(tend) || t + tend >= tq) {
      double s = tq - t;
      return yc + p[2] * cos(om * s) + p[3] * sin(om * s);
    }
    y = yc + p[2] * cos(om * tend) + p[3] * sin(om * tend);
    v = om * (-p[2] * sin(om * tend) + p[3] * cos(om * tend));
    t += tend;
    if (sig) {
      z = y - sig * fy / kb; /* stops with f = sig fy, then elastic */
      v = 0;
      sig = 0;
    } else {
      sig = v > 0 ? 1 : -1; /* slides the way it moves */
    }
  }
  *ok = 0;
  return NAN;
}

static void test_brace_coulomb(void) {
  const double k = TPI * TPI, kb = 4 * TPI * TPI, mu = 0.2, Nc = 20.0, fy = mu * Nc;
  mhf_model *m = sdof_model(MHF_LAW_COULOMB, mu, Nc);
  m->dampers[0].brace_stiffness = kb;
  double dt = 1.0 / 8000;
  mhf_history *h = run_sdof(m, 1.0, 2.0, dt, NULL);
  double err = 0;
  int ok = 1;
  for (size_t i = 0; i < h->nt; i += 10) {
    int o;
    double ye = epp_exact(k, kb, fy, 1.0, (double)i * h->dt, &o);
    ok &= o;
    err = fmax(err, fabs(h->y[i] - ye));
  }
  check_true("brace + Coulomb: exact EPP solution evaluated", ok);
  /* 2e-6: second order at T/8000 (measured 2.5e-7), with kinks in the
   * force at the slip / stick transitions */
  check_le("brace + Coulomb: y vs the exact elastic-plastic oscillator", err, 2e-6);
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

static void test_brace_limit(void) {
  /* forced SDOF with MHF behind a brace: the response tends to the rigid
   * one as k_b grows (MODEL.md 2.3), the difference ~ 1/k_b */
  size_t npts = 401;
  double dtr = 0.01, *ag = malloc(npts * sizeof(double));
  for (size_t i = 0; i < npts; i++)
    ag[i] = -8.0 * sin(TPI * 0.9 * (double)i * dtr);
  mhf_excitation ex = {ag, npts, dtr};
  mhf_model *m = sdof_model(MHF_LAW_MHF, 0.2, 0.2 * TPI * TPI / 0.2);
  mhf_history *hr = run_sdof(m, 0.0, 4.0, 1e-4, &ex);
  double ymax = 0;
  for (size_t i = 0; i < hr->nt; i++)
    ymax = fmax(ymax, fabs(hr->y[i]));
  /* The difference falls as k_b^(-1/2), not 1/k_b: at a reversal the rate
   * passes through zero linearly, so reloading the brace by 2 mu N / k_b
   * takes a time ~ k_b^(-1/2), and the impulse missed meanwhile scales
   * alike. Per decade of k_b: a factor sqrt(10) = 3.16. */
  double dev[3];
  for (int i = 0; i < 3; i++) {
    double kb = TPI * TPI * pow(10.0, 2 + i);
    m->dampers[0].brace_stiffness = kb;
    mhf_history *h = run_sdof(m, 0.0, 4.0, 1e-4, &ex);
    double d = 0;
    for (size_t j = 0; j < h->nt; j++)
      d = fmax(d, fabs(h->y[j] - hr->y[j]));
    dev[i] = d / ymax;
    printf("  brace k_b = %g k: max |y - y_rigid| / max |y| = %.4g\n", kb / (TPI * TPI), dev[i]);
    mhf_history_destroy(h);
  }
  for (int i = 0; i < 2; i++) {
    char what[160];
    snprintf(what, sizeof what,
             "brace -> rigid: difference ratio per decade of k_b (%.0f k -> %.0f k) ~ sqrt(10)",
             pow(10.0, 2 + i), pow(10.0, 3 + i));
    check_true(what, dev[i] / dev[i + 1] > 2.6 && dev[i] / dev[i + 1] < 3.8);
  }
  check_le("brace 10^4 k: within 1 % of the rigid damper", dev[2], 0.01);
  m->dampers[0].brace_stiffness = 0;
  mhf_history_destroy(hr);
  mhf_model_destroy(m);
  free(ag);
}

int main(void) {
  test_reid();
  test_coulomb();
  test_viscous();
  test_lag();
  test_brace_coulomb();
  test_brace_limit();
  return mhf_test_summary();
}
