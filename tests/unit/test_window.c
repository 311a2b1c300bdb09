/* test_window.c - the output window of a ground response from its spectra
 * in groups of bins (src/response/window.c), so that no channel's whole
 * spectrum is held at once:
 *  - mhf__window against the whole inverse transform (mhf__fft_inverse_pair,
 *    mhf__fft_inverse) on random spectra, FFT lengths 2^12 and 2^3 3^3 5 7,
 *    windows shorter and longer than a group, every group count that
 *    divides the length: 1e-13 of the signal's largest sample (rounding of
 *    the N1 partial sums, about 1e-16 each); every bin up to N / 2 in
 *    exactly one pair;
 *  - mhf_linear_response with the window's groups forced (the budget
 *    lowered) against the single transform of each channel pair, on a
 *    chain with braces, twin dampers and a viscous damper, direct and
 *    modal solvers, every output and the dampers alone: the histories to
 *    1e-13 of each channel's peak, the peaks to 1e-12, the padding energy
 * (Parseval less the window, against the samples beyond it) to 1e-14
 *    absolute of the fraction. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/fft.h"
#include "harness.h"
#include "mhf/linear.h"
#include "mhf/response.h"
#include "response/window.h"

/* the window's samples against the whole transform's: the rounding of N1
 * partial sums of about 1e-16 of the peak each (measured: up to 9e-15
 * with N1 = N / 2) */
#define WINDOW_TOL 1e-13
/* the continuous peaks interpolate those samples */
#define PEAKS_TOL 1e-12
/* the padding's share of the energy: Parseval's sum less the window's,
 * both with rounding of eps times the whole energy (measured 1e-16) */
#define ENERGY_TOL 1e-14

static unsigned long long rs = 99;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0 - 0.5;
}

static void check_lengths(size_t N, size_t nout) {
  size_t nb = N / 2 + 1;
  double complex *X1 = malloc(nb * sizeof *X1), *X2 = malloc(nb * sizeof *X2);
  for (size_t k = 0; k < nb; k++) /* a decaying spectrum, as a response's */
    X1[k] = (rnd() + I * rnd()) / (1.0 + 1e-2 * (double)k), X2[k] = rnd() + I * rnd();
  mhf__fft f;
  mhf__fft_init(&f, N);
  double *r1 = malloc(N * sizeof(double)), *r2 = malloc(N * sizeof(double)),
         *r3 = malloc(N * sizeof(double));
  mhf__fft_inverse_pair(&f, X1, X2, r1, r2);
  memcpy(f.X, X1, nb * sizeof *X1);
  mhf__fft_inverse(&f);
  memcpy(r3, f.x, N * sizeof(double));
  double s1 = 0, s2 = 0;
  for (size_t t = 0; t < nout; t++)
    s1 = fmax(s1, fabs(r1[t])), s2 = fmax(s2, fabs(r2[t]));
  for (size_t N1 = 2; N1 <= N / 2; N1++) {
    if (N % N1 || (N1 > 64 && N1 != N / 2 && N1 != N / 4))
      continue;
    mhf__window w;
    if (mhf__window_init(&w, N, N1, nout))
      continue;
    size_t *kb = malloc(w.bmax * sizeof(size_t));
    char *seen = calloc(nb, 1);
    double complex *P1 = malloc(w.bmax * sizeof *P1), *P2 = malloc(w.bmax * sizeof *P2);
    double *y1 = malloc(nout * sizeof(double)), *y2 = malloc(nout * sizeof(double)),
           *y3 = malloc(nout * sizeof(double));
    int once = 1;
    for (size_t p = 0; p < w.npairs; p++) {
      size_t nq = mhf__window_bins(&w, p, kb);
      for (size_t q = 0; q < nq; q++) {
        once &= kb[q] < nb && !seen[kb[q]];
        if (kb[q] < nb)
          seen[kb[q]] = 1;
        P1[q] = X1[kb[q] < nb ? kb[q] : 0];
        P2[q] = X2[kb[q] < nb ? kb[q] : 0];
      }
      mhf__window_pair(&w, P1, P2, p == 0, y1, y2);
      mhf__window_pair(&w, P1, NULL, p == 0, y3, NULL);
    }
    for (size_t k = 0; k < nb; k++)
      once &= seen[k];
    double e = 0;
    for (size_t t = 0; t < nout; t++)
      e = fmax(e, fmax(fabs(y1[t] - r1[t]) / s1, fabs(y2[t] - r2[t]) / s2));
    double e1 = 0;
    for (size_t t = 0; t < nout; t++)
      e1 = fmax(e1, fabs(y3[t] - r3[t]) / s1);
    char what[160];
    snprintf(what, sizeof what, "N = %zu in %zu groups, %zu samples: every bin in one pair", N, N1,
             nout);
    check_true(what, once);
    snprintf(what, sizeof what, "N = %zu in %zu groups, %zu samples: two channels vs whole", N, N1,
             nout);
    check_le(what, e, WINDOW_TOL);
    snprintf(what, sizeof what, "N = %zu in %zu groups, %zu samples: one channel vs whole", N, N1,
             nout);
    check_le(what, e1, WINDOW_TOL);
    free(kb);
    free(seen);
    free(P1);
    free(P2);
    free(y1);
    free(y2);
    free(y3);
    mhf__window_free(&w);
  }
  mhf__fft_free(&f);
  free(X1);
  free(X2);
  free(r1);
  free(r2);
  free(r3);
}

/* a chain of n storeys, braces, Rayleigh damping; dampers 0 and 1 twins
 * (the same row and law), the last one viscous */
static mhf_model *chain(size_t n) {
  mhf_model *m = mhf_model_create(n, n + 1, NULL);
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 1.0;
    m->K[i + i * n] = i + 1 < n ? 2000.0 : 1000.0;
    if (i + 1 < n)
      m->K[i + (i + 1) * n] = m->K[i + 1 + i * n] = -1000.0;
  }
  for (size_t k = 0; k < n * n; k++)
    m->C[k] = 0.02 * m->M[k] + 1e-4 * m->K[k];
  for (size_t k = 0; k <= n; k++) {
    mhf_damper *d = &m->dampers[k];
    size_t s = k == 0 ? 0 : k - 1; /* dampers 0 and 1 in storey 1 */
    snprintf(d->name, sizeof d->name, "d%zu", k);
    d->law = k == n ? MHF_LAW_VISCOUS : MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = k == n ? 5.0 : 150.0 + 10.0 * (double)(s % 3);
    d->brace_stiffness = k == n ? 0.0 : 3000.0;
    d->L[s] = 1.0;
    if (s > 0)
      d->L[s - 1] = -1.0;
  }
  return m;
}

static double hist_rel(const double *a, const double *b, size_t nt, size_t m) {
  double worst = 0;
  for (size_t c = 0; c < m; c++) {
    double pk = 0, d = 0;
    for (size_t t = 0; t < nt; t++) {
      if (isnan(a[t * m + c]) && isnan(b[t * m + c]))
        continue; /* a column not asked for */
      pk = fmax(pk, fabs(a[t * m + c]));
      d = fmax(d, fabs(a[t * m + c] - b[t * m + c]));
    }
    worst = fmax(worst, pk > 0 ? d / pk : d);
  }
  return worst;
}

static double peaks_rel(const mhf_history *a, const mhf_history *b) {
  double pa[4 * 64], pb[4 * 64], worst = 0;
  size_t n = a->n, nd = a->nd;
  mhf_history_peaks(a, pa, pa + n, pa + 2 * n, pa + 2 * n + nd);
  mhf_history_peaks(b, pb, pb + n, pb + 2 * n, pb + 2 * n + nd);
  for (size_t k = 0; k < 2 * n + 2 * nd; k++)
    if (!isnan(pa[k]))
      worst = fmax(worst, fabs(pa[k] - pb[k]) / fmax(fabs(pa[k]), 1e-300));
  return worst;
}

static void check_response(mhf_solver solver, int dampers_only) {
  size_t n = 24, npts = 1500;
  double dt = 0.02;
  mhf_model *m = chain(n);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  mhf_record *rec = mhf_record_create(npts, dt, NULL);
  for (size_t k = 0; k < npts; k++) {
    double t = (double)k * dt;
    rec->a[k] = 250.0 * sin(2 * M_PI * 0.9 * t) * exp(-0.1 * t) + 60.0 * rnd();
  }
  size_t none = 0;
  mhf_response_options o = {0, -1, 0, solver, NULL, 0, NULL, 0};
  if (dampers_only) {
    o.dofs = &none;
    o.ndofs = 0;
  }
  mhf_history *h1 = NULL, *h2 = NULL;
  mhf_response_info i1, i2;
  int r1 = mhf_linear_response(L, rec, NULL, NULL, &o, &h1, &i1, NULL);
  size_t saved = mhf__window_budget;
  mhf__window_budget = 1; /* every response in groups */
  int r2 = mhf_linear_response(L, rec, NULL, NULL, &o, &h2, &i2, NULL);
  mhf__window_budget = saved;
  char what[200];
  const char *sv = solver == MHF_SOLVER_MODAL ? "modal" : "direct";
  const char *out = dampers_only ? "the dampers alone" : "every output";
  snprintf(what, sizeof what, "response, %s solver, %s: both ran (N = %zu, %s)", sv, out, i1.nfft,
           i1.solver.used == solver ? "as asked" : "NOT the solver asked");
  if (check_true(what, r1 == MHF_OK && r2 == MHF_OK && i1.solver.used == solver &&
                           i1.nfft == i2.nfft && i1.nfft >= 4 * 1024)) {
    double e = fmax(hist_rel(h1->y, h2->y, h1->nt, n), hist_rel(h1->a, h2->a, h1->nt, n));
    e = fmax(e, fmax(hist_rel(h1->d, h2->d, h1->nt, n + 1), hist_rel(h1->f, h2->f, h1->nt, n + 1)));
    snprintf(what, sizeof what, "response, %s solver, %s: groups vs one transform, of each peak",
             sv, out);
    check_le(what, e, WINDOW_TOL);
    snprintf(what, sizeof what, "response, %s solver, %s: peaks, relative", sv, out);
    check_le(what, peaks_rel(h1, h2), PEAKS_TOL);
    snprintf(what, sizeof what, "response, %s solver, %s: padding energy fraction (%.3g)", sv, out,
             i1.padding_energy_fraction);
    check_abs(what, i2.padding_energy_fraction, i1.padding_energy_fraction, ENERGY_TOL);
    snprintf(what, sizeof what, "response, %s solver, %s: the twins' columns equal", sv, out);
    int tw = 1;
    for (size_t t = 0; t < h2->nt; t++)
      tw &= h2->d[t * (n + 1)] == h2->d[t * (n + 1) + 1] &&
            h2->f[t * (n + 1)] == h2->f[t * (n + 1) + 1];
    check_true(what, tw);
  }
  mhf_history_destroy(h1);
  mhf_history_destroy(h2);
  mhf_record_destroy(rec);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

int main(void) {
  check_lengths(4096, 300);
  check_lengths(4096, 1700);
  check_lengths(7560, 1000);
  check_lengths(7560, 7000);
  /* the groups a budget gives */
  check_true("groups: spectra within the budget are one transform",
             mhf__window_groups(72576, 2688, 800, (size_t)1 << 30) == 1);
  size_t g = mhf__window_groups(72576, 2688, 800, MHF__WINDOW_BUDGET);
  check_true("groups: chain_200's spectra (464 MB) in groups of a divisor of N, >= 1024 long",
             g > 1 && 72576 % g == 0 && 72576 / g >= 1024);
  check_response(MHF_SOLVER_DIRECT, 0);
  check_response(MHF_SOLVER_MODAL, 0);
  check_response(MHF_SOLVER_DIRECT, 1);
  check_response(MHF_SOLVER_MODAL, 1);
  return mhf_test_summary();
}
