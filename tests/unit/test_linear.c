/* test_linear.c - the equivalent linear system and its FFT time response,
 * each against an independent reference:
 *  - S of MODEL.md 6.2 Case III (the printed matrix, 4 significant digits);
 *  - the SDOF frequency response against E13 (1e-10);
 *  - Reid's s = 2 mu e / pi against a numerical first harmonic of its loop;
 *  - classically damped responses (a 3-DOF, and the viscous linearization of
 *    an MHF SDOF) against an exact piecewise-linear-excitation integration
 *    written here (Nigam-Jennings per mode), within 1e-6 of the peak;
 *  - doubling the padding changes hysteretic peaks by < 1e-4.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frame6.h"
#include "harness.h"
#include "mhf/linear.h"
#include "mhf/modal.h"
#include "mhf/response.h"

static mhf_model *frame6(double g) {
  return test_frame6(g, 0.0);
}

static void test_S_case3(void) {
  mhf_model *m = frame6(490.5);
  double S[36];
  mhf_linear_S(m, S);
  /* MODEL.md 6.2, printed to 4-5 significant digits */
  const double want_diag[6] = {292.5, 315.3, 315.3, 315.3, 315.3, 157.65};
  for (size_t i = 0; i < 6; i++) {
    char w[64];
    snprintf(w, sizeof w, "Case III S(%zu,%zu)", i + 1, i + 1);
    check_rel(w, S[i + i * 6], want_diag[i], 5e-4);
    if (i + 1 < 6) {
      snprintf(w, sizeof w, "Case III S(%zu,%zu)", i + 1, i + 2);
      check_rel(w, S[i + (i + 1) * 6], -157.65, 5e-4);
      check_rel("S symmetric", S[(i + 1) + i * 6], S[i + (i + 1) * 6], 0);
    }
    for (size_t j = i + 2; j < 6; j++)
      check_abs("S banded", S[i + j * 6], 0.0, 0.0);
  }
  mhf_model_destroy(m);
}

static mhf_model *sdof(double m1, double k1, double alpha) {
  mhf_model *m = mhf_model_create(1, 1, NULL);
  m->M[0] = m1;
  m->K[0] = k1;
  mhf_damper *d = &m->dampers[0];
  snprintf(d->name, sizeof d->name, "d1");
  d->law = MHF_LAW_MHF;
  d->mu = 0.2;
  d->gain = alpha * k1 / d->mu; /* alpha = mu g / (m omega^2) = mu g / k */
  d->L[0] = 1.0;
  return m;
}

static void test_sdof_e13(void) {
  double alphas[] = {0.0, 0.05, 0.15, 0.30, 0.40, 0.50};
  double om = 2 * M_PI;
  for (size_t a = 0; a < 6; a++) {
    mhf_model *m = sdof(1.0, om * om, alphas[a]);
    mhf_linear *L = mhf_linear_create(m, NULL, NULL);
    double worst = 0;
    for (int k = 1; k <= 400; k++) {
      double W = om * 3.0 * k / 400.0;
      if (alphas[a] == 0 && fabs(W - om) < 1e-9)
        continue;
      double complex Y;
      if (mhf_linear_ground(L, NULL, W, &Y, NULL))
        continue;
      double got = cabs(Y) * om * om;
      double e13 = om * om / sqrt(pow(om * om - W * W, 2) + pow(4 * alphas[a] * om * om / M_PI, 2));
      worst = fmax(worst, fabs(got - e13) / e13);
    }
    char w[64];
    snprintf(w, sizeof w, "SDOF |Y w^2/Wa| vs E13, alpha %.2f, 400 frequencies", alphas[a]);
    check_le(w, worst, 1e-10);
    mhf_linear_destroy(L);
    mhf_model_destroy(m);
  }
}

static void test_reid_harmonic(void) {
  /* f = mu e |d0 sin t| sgn(cos t); first harmonic in quadrature by a fine
   * midpoint rule, independent of mhf_damper_s */
  double mu = 0.3, e = 7.0, d0 = 1.0;
  size_t N = 200000;
  double b1 = 0, a1 = 0;
  for (size_t k = 0; k < N; k++) {
    double t = 2 * M_PI * ((double)k + 0.5) / (double)N;
    double f = mu * e * fabs(d0 * sin(t)) * (cos(t) > 0 ? 1.0 : -1.0);
    b1 += f * cos(t);
    a1 += f * sin(t);
  }
  b1 *= 2.0 / (double)N;
  a1 *= 2.0 / (double)N;
  mhf_damper d;
  memset(&d, 0, sizeof d);
  d.law = MHF_LAW_REID;
  d.mu = mu;
  d.gain = e;
  d.count = 1;
  check_rel("Reid: s = first harmonic quadrature / d0", mhf_damper_s(&d), b1 / d0, 1e-8);
  check_abs("Reid: no in-phase component", a1, 0.0, 1e-9);
  d.law = MHF_LAW_MHF;
  check_rel("MHF: s = 4 mu g / pi (E8)", mhf_damper_s(&d), 4 * mu * e / M_PI, 1e-15);
  d.count = 3;
  check_rel("count multiplies s", mhf_damper_s(&d), 3 * 4 * mu * e / M_PI, 1e-15);
}

/* ---- independent exact integration (piecewise-linear load, one mode) ---- */
static void nj_mode(double w, double z, const double *p, size_t np, double h, size_t nt, double *q,
                    double *qdd) {
  double u = 0, v = 0;
  double wd = w * sqrt(1 - z * z);
  for (size_t k = 0; k < nt; k++) {
    double p0 = k < np ? p[k] : 0.0;
    q[k] = u;
    qdd[k] = p0 - 2 * z * w * v - w * w * u;
    double p1 = k + 1 < np ? p[k + 1] : 0.0;
    double s = (p1 - p0) / h;
    double up0 = p0 / (w * w) - 2 * z * s / (w * w * w);
    double A = u - up0;
    double B = (v - s / (w * w) + z * w * A) / wd;
    double e = exp(-z * w * h), c = cos(wd * h), sn = sin(wd * h);
    double un = e * (A * c + B * sn) + (p1 / (w * w) - 2 * z * s / (w * w * w));
    double vn = e * ((-z * w * A + wd * B) * c + (-z * w * B - wd * A) * sn) + s / (w * w);
    u = un;
    v = vn;
  }
}

static double *test_motion(size_t npts, double dt) {
  /* a deterministic broadband motion: a few decaying sines plus a pulse */
  double *a = malloc(npts * sizeof(double));
  for (size_t k = 0; k < npts; k++) {
    double t = (double)k * dt;
    a[k] = 100 * exp(-0.3 * t) * (sin(7.1 * t) + 0.6 * sin(19.3 * t + 0.4) + 0.3 * sin(41 * t)) *
           (t < 8 ? 1.0 : 0.0);
  }
  a[0] = 0;
  return a;
}

static void check_classical(const char *what, mhf_model *m, mhf_linearization kind, double dt,
                            size_t npts) {
  size_t n = m->n;
  mhf_linear *L = mhf_linear_create(m, &(mhf_linear_options){.kind = kind}, NULL);
  double *ag = test_motion(npts, dt);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = npts;
  rec.dt = dt;
  rec.a = ag;
  double duration = (double)npts * dt + 4.0;
  mhf_response_options ro = {.duration = duration, .pad = -1, .dt = 0};
  mhf_history *h = NULL;
  mhf_response_info info;
  mhf_error err;
  int rc = mhf_linear_response(L, &rec, NULL, NULL, &ro, &h, &info, &err);
  check_true("linear response runs", rc == 0);
  if (rc) {
    printf("  %s\n", err.message);
    return;
  }
  /* reference: modes of (K, M) with the total classical damping of the plan */
  size_t nt = h->nt;
  double *yref = calloc(nt * n, sizeof(double)), *aref = calloc(nt * n, sizeof(double));
  double *p = malloc(npts * sizeof(double)), *q = malloc(nt * sizeof(double)),
         *qdd = malloc(nt * sizeof(double));
  const mhf_modes *md = L->modes;
  for (size_t r = 0; r < n; r++) {
    const double *ph = md->Phi + r * n;
    double gam = 0; /* phi^T M r */
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        gam += ph[i] * m->M[i + j * n] * m->r[j];
    double z = mhf_quad(L->C, ph, ph, n) / (2 * md->omega[r]);
    for (size_t k = 0; k < npts; k++)
      p[k] = -gam * ag[k];
    nj_mode(md->omega[r], z, p, npts, dt, nt, q, qdd);
    for (size_t k = 0; k < nt; k++)
      for (size_t i = 0; i < n; i++) {
        yref[k * n + i] += ph[i] * q[k];
        aref[k * n + i] += ph[i] * qdd[k];
      }
  }
  for (size_t k = 0; k < nt; k++)
    for (size_t i = 0; i < n; i++)
      aref[k * n + i] += m->r[i] * (k < npts ? ag[k] : 0.0);
  double ypk = 0, apk = 0, ey = 0, ea = 0;
  for (size_t k = 0; k < nt * n; k++) {
    ypk = fmax(ypk, fabs(yref[k]));
    apk = fmax(apk, fabs(aref[k]));
    ey = fmax(ey, fabs(h->y[k] - yref[k]));
    ea = fmax(ea, fabs(h->a[k] - aref[k]));
  }
  char w[160];
  snprintf(w, sizeof w, "%s: FFT displacement vs exact PL integration, max error / peak", what);
  check_le(w, ey / ypk, 1e-6);
  snprintf(w, sizeof w, "%s: FFT absolute acceleration vs exact PL integration, max error / peak",
           what);
  check_le(w, ea / apk, 1e-6);
  free(yref);
  free(aref);
  free(p);
  free(q);
  free(qdd);
  free(ag);
  mhf_history_destroy(h);
  mhf_linear_destroy(L);
}

static void test_classical(void) {
  /* 3-DOF shear building, Rayleigh damping */
  mhf_model *m = mhf_model_create(3, 0, NULL);
  double k = 400, ms[3] = {1.0, 1.2, 0.8};
  double Kd[3][3] = {{2 * k, -k, 0}, {-k, 2 * k, -k}, {0, -k, k}};
  for (size_t i = 0; i < 3; i++) {
    m->M[i + i * 3] = ms[i];
    for (size_t j = 0; j < 3; j++)
      m->K[i + j * 3] = Kd[i][j];
  }
  for (size_t i = 0; i < 9; i++)
    m->C[i] = 0.05 * m->M[i] + 0.002 * m->K[i];
  check_classical("3-DOF Rayleigh, dt 0.02", m, MHF_LINEARIZATION_HYSTERETIC, 0.02, 600);
  check_classical("3-DOF Rayleigh, dt 0.005", m, MHF_LINEARIZATION_HYSTERETIC, 0.005, 2000);
  mhf_model_destroy(m);
  /* MHF SDOF in its viscous (modal strain energy) linearization */
  mhf_model *s = sdof(1.0, 4 * M_PI * M_PI, 0.15);
  check_classical("SDOF alpha 0.15 viscous linearization", s, MHF_LINEARIZATION_VISCOUS, 0.01,
                  1200);
  mhf_linear *L =
      mhf_linear_create(s, &(mhf_linear_options){.kind = MHF_LINEARIZATION_VISCOUS}, NULL);
  check_rel("SDOF viscous equivalent zeta_e = 2 alpha / pi", L->zeta_equivalent[0], 2 * 0.15 / M_PI,
            1e-12);
  mhf_linear_destroy(L);
  mhf_model_destroy(s);
}

static void test_padding(void) {
  mhf_model *m = test_frame6(98.1, 0.005); /* 0.5 % classical damping */
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  double dt = 0.02;
  size_t npts = 1000;
  double *ag = test_motion(npts, dt);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = npts;
  rec.dt = dt;
  rec.a = ag;
  mhf_response_options ro = {.duration = 0.0, .pad = -1, .dt = 0};
  mhf_history *h1 = NULL, *h2 = NULL;
  mhf_response_info i1, i2;
  int rc = mhf_linear_response(L, &rec, NULL, NULL, &ro, &h1, &i1, NULL);
  ro.pad = 2 * i1.pad_s;
  rc |= mhf_linear_response(L, &rec, NULL, NULL, &ro, &h2, &i2, NULL);
  check_true("hysteretic frame responses run", rc == 0 && h1 && h2);
  if (!rc) {
    double p1[6], p2[6], f1[12], f2[12];
    mhf_history_peaks(h1, p1, NULL, NULL, f1);
    mhf_history_peaks(h2, p2, NULL, NULL, f2);
    double worst = 0;
    for (int i = 0; i < 6; i++)
      worst = fmax(worst, fabs(p1[i] - p2[i]) / p1[i]);
    for (int j = 0; j < 12; j++)
      worst = fmax(worst, fabs(f1[j] - f2[j]) / f1[j]);
    check_le("doubling the padding: largest relative change of the peaks", worst, 1e-4);
    /* the default duration runs until the slowest mode is down to 1 %, so
     * what is left beyond it is of the order of 1e-4 of the energy */
    check_le("padding energy fraction small with the default duration", i1.padding_energy_fraction,
             1e-3);
    check_true("padding energy fraction is positive (the precursor is there)",
               i1.padding_energy_fraction > 0);
  }
  mhf_history_destroy(h1);
  mhf_history_destroy(h2);
  free(ag);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

static void test_singular(void) {
  /* undamped SDOF with its natural frequency on a bin: named in the error */
  mhf_model *m = mhf_model_create(1, 0, NULL);
  m->M[0] = 1;
  m->K[0] = 4 * M_PI * M_PI;
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  double complex Y;
  mhf_error err;
  int rc = mhf_linear_ground(L, NULL, 2 * M_PI, &Y, &err);
  check_true("undamped resonance on a bin is MHF_ESINGULAR", rc == MHF_ESINGULAR);
  check_true("... and names the frequency", strstr(err.message, "f = 1 Hz") != NULL);
  mhf_linear_destroy(L);
  m->K[0] = 0;
  L = mhf_linear_create(m, NULL, NULL);
  rc = mhf_linear_ground(L, NULL, 0.0, &Y, &err);
  check_true("singular K at W = 0 is MHF_ESINGULAR naming the zero-frequency bin",
             rc == MHF_ESINGULAR && strstr(err.message, "W = 0") != NULL);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

static void test_free_vibration(void) {
  /* viscous SDOF from y0 = 1: y = e^{-z w t} (cos wd t + z w / wd sin wd t) */
  double w = 2 * M_PI, z = 0.05, wd = w * sqrt(1 - z * z);
  mhf_model *m = mhf_model_create(1, 0, NULL);
  m->M[0] = 1;
  m->K[0] = w * w;
  m->C[0] = 2 * z * w;
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  double y0 = 1.0;
  mhf_response_options ro = {.duration = 6.0, .pad = -1, .dt = 0.005};
  mhf_history *h = NULL;
  int rc = mhf_linear_response(L, NULL, &y0, NULL, &ro, &h, NULL, NULL);
  check_true("free vibration response runs", rc == 0 && h);
  if (h) {
    double e = 0, ea = 0;
    for (size_t k = 0; k < h->nt; k++) {
      double t = (double)k * h->dt, ex = exp(-z * w * t);
      double y = ex * (cos(wd * t) + z * w / wd * sin(wd * t));
      double a = -(2 * z * w * (-ex * (w * w / wd) * sin(wd * t)) + w * w * y);
      e = fmax(e, fabs(h->y[k] - y));
      ea = fmax(ea, fabs(h->a[k] - a) / (w * w));
    }
    check_le("viscous free vibration: FFT (jumps removed) vs closed form, max error / y0", e, 1e-6);
    check_le("viscous free vibration: acceleration from equilibrium, max error / (w^2 y0)", ea,
             1e-5);
    check_rel("free vibration starts at y0", h->y[0], 1.0, 1e-6);
  }
  mhf_history_destroy(h);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

int main(void) {
  test_free_vibration();
  test_S_case3();
  test_sdof_e13();
  test_reid_harmonic();
  test_classical();
  test_padding();
  test_singular();
  return mhf_test_summary();
}
