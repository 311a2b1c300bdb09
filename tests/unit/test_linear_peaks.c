/* test_linear_peaks.c - the linear method's peaks are the maxima of its
 * continuous response (mhf_peaks), not of its samples.
 *
 * Reference, written here independently of the library's time stepping:
 * the closed-form response of a linear oscillator to a record that is
 * piecewise linear between its samples (homogeneous solution plus the
 * linear particular solution of each segment, the state carried from one
 * segment to the next), evaluated at 1000 points a segment. The models have
 * no hysteretic term (S = 0), so the linear method solves them exactly:
 *  - a unit-mass oscillator at T = 0.05, 0.1, 0.2, 1 s, damped (2 %) and
 *    undamped: displacement, absolute acceleration, base shear;
 *  - the six-storey frame of MODEL.md 6.2 without friction (2 % in every
 *    mode): modal superposition of the same closed form, every DOF's
 *    absolute acceleration and displacement and the storey drifts.
 * Each peak must be within 1e-4 relative of the dense maximum; the
 * maxima over the output rows are not (at T = 0.05 s the record's dt =
 * 0.02 s gives 2.5 samples a period).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../frame6.h"
#include "../harness.h"
#include "mhf/linear.h"
#include "mhf/modal.h"
#include "mhf/response.h"

/* reference points a segment: the maximum over them is at most
 * (omega dt / DENSE)^2 / 8 < 1e-6 low for omega dt <= 2.5 */
#define DENSE 1000
#define TOL 1e-4

/* a short record (1.5 s at dt = 0.02): deterministic noise in a smooth
 * window, with content up to the Nyquist frequency; a[0] = 0 */
static mhf_record *short_record(void) {
  size_t npts = 76;
  mhf_record *r = mhf_record_create(npts, 0.02, NULL);
  unsigned long s = 12345;
  for (size_t k = 0; k < npts; k++) {
    s = s * 6364136223846793005UL + 1442695040888963407UL;
    double u = (double)(s >> 11) / 9007199254740992.0 - 0.5;
    double t = (double)k * 0.02, win = sin(M_PI * t / 1.5);
    r->a[k] = k == 0 ? 0.0 : 300.0 * win * win * u + 80.0 * sin(2 * M_PI * 3.1 * t);
  }
  return r;
}

/* max |q| and |2 z w q' + w^2 q| (the oscillator's relative displacement
 * and absolute acceleration; per unit participation) over t in [0, D] of
 * q'' + 2 z w q' + w^2 q = -a_g(t), zero initial state. If qs is not NULL
 * it receives q and its pseudo-acceleration at the dense points, for modal
 * superposition (nseg * DENSE + 1 of each). */
static void sdof_dense(const mhf_record *rec, double w, double z, double D, double *qmax,
                       double *amax, double *qs, double *as) {
  double dt = rec->dt, wd = w * sqrt(1 - z * z), zw = z * w;
  size_t nseg = (size_t)floor(D / dt + 1e-9);
  double y = 0, v = 0;
  *qmax = *amax = 0;
  for (size_t k = 0; k < nseg; k++) {
    double a0 = k < rec->npts ? rec->a[k] : 0.0, a1 = k + 1 < rec->npts ? rec->a[k + 1] : 0.0;
    double b = (a1 - a0) / dt;
    double B = -b / (w * w), A = (-a0 - 2 * zw * B) / (w * w);
    double c1 = y - A, c2 = (v - B + zw * c1) / wd;
    for (size_t p = 0; p <= DENSE; p++) {
      if (p == DENSE && k + 1 < nseg)
        break; /* the next segment's first point */
      double tau = dt * (double)p / DENSE, e = exp(-zw * tau);
      double cs = cos(wd * tau), sn = sin(wd * tau);
      double q = e * (c1 * cs + c2 * sn) + A + B * tau;
      double qd = e * ((-zw * c1 + wd * c2) * cs + (-zw * c2 - wd * c1) * sn) + B;
      double aa = -(2 * zw * qd + w * w * q);
      if (fabs(q) > *qmax)
        *qmax = fabs(q);
      if (fabs(aa) > *amax)
        *amax = fabs(aa);
      if (qs) {
        qs[k * DENSE + p] = q;
        as[k * DENSE + p] = aa;
      }
    }
    double e = exp(-zw * dt), cs = cos(wd * dt), sn = sin(wd * dt);
    double yn = e * (c1 * cs + c2 * sn) + A + B * dt;
    double vn = e * ((-zw * c1 + wd * c2) * cs + (-zw * c2 - wd * c1) * sn) + B;
    y = yn;
    v = vn;
  }
}

static mhf_history *linear_run(const mhf_model *m, const mhf_record *rec, double D) {
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  if (!L) {
    printf("plan: %s\n", err.message);
    return NULL;
  }
  mhf_response_options o = {.duration = D, .pad = -1, .dt = 0};
  mhf_history *h = NULL;
  if (mhf_linear_response(L, rec, NULL, NULL, &o, &h, NULL, &err))
    printf("response: %s\n", err.message);
  mhf_linear_destroy(L);
  return h;
}

static double row_max(const double *x, size_t nt, size_t stride) {
  double m = 0;
  for (size_t k = 0; k < nt; k++)
    m = fmax(m, fabs(x[k * stride]));
  return m;
}

static void test_sdof(const mhf_record *rec, double T, double zeta) {
  double w = 2 * M_PI / T, D = 2.5;
  mhf_model *m = mhf_model_create(1, 0, NULL);
  m->M[0] = 1.0;
  m->K[0] = w * w;
  m->C[0] = 2 * zeta * w;
  m->r[0] = 1.0;
  double qmax, amax;
  sdof_dense(rec, w, zeta, D, &qmax, &amax, NULL, NULL);
  mhf_history *h = linear_run(m, rec, D);
  char what[160];
  if (check_true("linear response", h != NULL)) {
    double py, pa;
    mhf_history_peaks(h, &py, &pa, NULL, NULL);
    snprintf(what, sizeof what, "T = %g s, zeta = %g: peak displacement", T, zeta);
    check_rel(what, py, qmax, TOL);
    snprintf(what, sizeof what, "T = %g s, zeta = %g: peak absolute acceleration", T, zeta);
    check_rel(what, pa, amax, TOL);
    snprintf(what, sizeof what, "T = %g s, zeta = %g: peak base shear (unit mass)", T, zeta);
    check_rel(what, h->peaks.base_shear, amax, TOL);
    check_true("peaks are continuous", h->peaks.continuous == 1);
    /* the rows' maxima: what the peaks used to be */
    printf("  rows: displacement %.6g (%.2e low), acceleration %.6g (%.2e low)\n",
           row_max(h->y, h->nt, 1), 1 - row_max(h->y, h->nt, 1) / qmax, row_max(h->a, h->nt, 1),
           1 - row_max(h->a, h->nt, 1) / amax);
    /* the time of the peak: the reference response there is the peak */
    snprintf(what, sizeof what, "T = %g s, zeta = %g: peak time within the response", T, zeta);
    check_true(what, h->peaks.t_y[0] >= 0 && h->peaks.t_y[0] <= D);
  }
  mhf_history_destroy(h);
  mhf_model_destroy(m);
}

/* the frame without friction: modal superposition of the closed form */
static void test_frame(const mhf_record *rec) {
  double zeta = 0.02, D = 2.5;
  mhf_model *m = test_frame6(0.0, zeta);
  size_t n = 6, nseg = (size_t)floor(D / rec->dt + 1e-9), np = nseg * DENSE + 1;
  mhf_modes *md = mhf_modes_create(m->K, m->M, n, NULL);
  double *qs = malloc(np * sizeof(double)), *as = malloc(np * sizeof(double));
  double *Y = calloc(n * np, sizeof(double)), *A = calloc(n * np, sizeof(double));
  for (size_t r = 0; r < n; r++) {
    const double *phi = md->Phi + r * n;
    double gam = 0; /* phi^T M r, M-normalised phi */
    for (size_t i = 0; i < n; i++)
      gam += phi[i] * m->M[i + i * n] * m->r[i];
    double qmax, amax;
    sdof_dense(rec, md->omega[r], zeta, D, &qmax, &amax, qs, as);
    for (size_t i = 0; i < n; i++)
      for (size_t p = 0; p < np; p++) {
        Y[i + p * n] += phi[i] * gam * qs[p];
        A[i + p * n] += phi[i] * gam * as[p];
      }
  }
  mhf_history *h = linear_run(m, rec, D);
  if (check_true("frame: linear response", h != NULL)) {
    double py[6], pa[6], pd[12];
    mhf_history_peaks(h, py, pa, pd, NULL);
    double worst_rows = 0;
    for (size_t i = 0; i < n; i++) {
      char what[96];
      double ym = 0, am = 0, dm = 0;
      const double *Lj = m->dampers[2 * i].L;
      for (size_t p = 0; p < np; p++) {
        ym = fmax(ym, fabs(Y[i + p * n]));
        am = fmax(am, fabs(A[i + p * n]));
        double d = 0;
        for (size_t l = 0; l < n; l++)
          d += Lj[l] * Y[l + p * n];
        dm = fmax(dm, fabs(d));
      }
      snprintf(what, sizeof what, "frame: peak absolute acceleration of DOF %zu", i + 1);
      check_rel(what, pa[i], am, TOL);
      snprintf(what, sizeof what, "frame: peak displacement of DOF %zu", i + 1);
      check_rel(what, py[i], ym, TOL);
      snprintf(what, sizeof what, "frame: peak deformation of damper %zu", 2 * i + 1);
      check_rel(what, pd[2 * i], dm, TOL);
      worst_rows = fmax(worst_rows, 1 - row_max(h->a + i, h->nt, n) / am);
    }
    printf("  rows: the worst absolute acceleration is %.2e low\n", worst_rows);
  }
  mhf_history_destroy(h);
  free(qs);
  free(as);
  free(Y);
  free(A);
  mhf_modes_destroy(md);
  mhf_model_destroy(m);
}

/* free vibration from y0 = 0, v0 = 1 on a coarse output grid (dt = 0.02 s,
 * 2.5 samples a period): y = e^{-zwt} sin(wd t) / wd */
static void test_free(void) {
  double T = 0.05, zeta = 0.02, w = 2 * M_PI / T, wd = w * sqrt(1 - zeta * zeta), D = 1.0;
  mhf_model *m = mhf_model_create(1, 0, NULL);
  m->M[0] = 1.0;
  m->K[0] = w * w;
  m->C[0] = 2 * zeta * w;
  m->r[0] = 1.0;
  double ym = 0, am = 0;
  for (size_t p = 0; p <= 50 * DENSE; p++) {
    double t = D * (double)p / (50 * DENSE), e = exp(-zeta * w * t);
    double y = e * sin(wd * t) / wd, v = e * (cos(wd * t) - zeta * w / wd * sin(wd * t));
    ym = fmax(ym, fabs(y));
    am = fmax(am, fabs(2 * zeta * w * v + w * w * y));
  }
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  mhf_response_options o = {.duration = D, .pad = -1, .dt = 0.02};
  double v0 = 1.0;
  mhf_history *h = NULL;
  if (check_true("free vibration",
                 L && mhf_linear_response(L, NULL, NULL, &v0, &o, &h, NULL, &err) == MHF_OK)) {
    double py, pa;
    mhf_history_peaks(h, &py, &pa, NULL, NULL);
    check_rel("free vibration, T = 0.05 s, dt = 0.02 s: peak displacement", py, ym, TOL);
    check_rel("free vibration, T = 0.05 s, dt = 0.02 s: peak absolute acceleration", pa, am, TOL);
    printf("  rows: displacement %.2e low\n", 1 - row_max(h->y, h->nt, 1) / ym);
  }
  mhf_history_destroy(h);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

int main(void) {
  test_free();
  mhf_record *rec = short_record();
  const double T[4] = {0.05, 0.1, 0.2, 1.0};
  for (int z = 0; z < 2; z++)
    for (int i = 0; i < 4; i++)
      test_sdof(rec, T[i], z ? 0.02 : 0.0);
  test_frame(rec);
  mhf_record_destroy(rec);
  return mhf_test_summary();
}
