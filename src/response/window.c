/* window.c - the output window of a ground response from its spectra in
 * groups of bins (see window.h). */
#include "response/window.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/cmplx.h"

/* The shortest group transform: shorter ones would make the per-group
 * costs (the twiddles of the window, a transform call per channel pair)
 * outweigh the transforms. */
#define WINDOW_N2_MIN 1024

size_t mhf__window_budget = MHF__WINDOW_BUDGET;

void mhf__window_free(mhf__window *w) {
  free(w->ta);
  free(w->tw);
  mhf__fft_free(&w->f);
  memset(w, 0, sizeof *w);
}

int mhf__window_init(mhf__window *w, size_t N, size_t N1, size_t nout) {
  memset(w, 0, sizeof *w);
  w->N = N;
  w->N1 = N1;
  w->N2 = N / N1;
  w->nout = nout;
  w->npairs = N1 / 2 + 1;
  w->bmax = 2 * (w->N2 / 2 + 1);
  w->ta = malloc((w->N2 + N1) * sizeof(double complex));
  w->tw = malloc(2 * (nout ? nout : 1) * sizeof(double complex));
  if (!w->ta || !w->tw || mhf__fft_init(&w->f, w->N2) != 0) {
    mhf__window_free(w);
    return -1;
  }
  w->tb = w->ta + w->N2;
  for (size_t a = 0; a < w->N2; a++) {
    double ph = 2 * M_PI * ((double)a / (double)N);
    w->ta[a] = CMPLX(cos(ph), sin(ph));
  }
  for (size_t b = 0; b < N1; b++) {
    double ph = 2 * M_PI * ((double)b / (double)N1);
    w->tb[b] = CMPLX(cos(ph), sin(ph));
  }
  return 0;
}

/* bins k = g + N1 k2 <= N / 2 of group g */
static size_t group_count(const mhf__window *w, size_t g) {
  return (w->N / 2 - g) / w->N1 + 1;
}

/* tw[t] = w^(g t) for t < nout: j = g t mod N as a + N2 b, so that
 * w^j = e^(2 pi j a / N) e^(2 pi j b / N1) (two table entries; 1 exactly
 * for g = 0) */
static void twiddles(const mhf__window *w, size_t g, double complex *tw) {
  size_t N1 = w->N1, N2 = w->N2, ga = g % N2, gb = g / N2, a = 0, b = 0;
  for (size_t t = 0; t < w->nout; t++) {
    double complex x = w->ta[a], y = w->tb[b];
    tw[t] =
        CMPLX(creal(x) * creal(y) - cimag(x) * cimag(y), creal(x) * cimag(y) + cimag(x) * creal(y));
    a += ga;
    b += gb;
    if (a >= N2)
      a -= N2, b++;
    if (b >= N1)
      b -= N1;
  }
}

size_t mhf__window_bins(mhf__window *w, size_t p, size_t *kb) {
  size_t N1 = w->N1;
  w->g1 = p;
  w->g2 = (N1 - p) % N1;
  w->c1 = group_count(w, w->g1);
  w->c2 = w->g2 != w->g1 ? group_count(w, w->g2) : 0;
  size_t q = 0;
  for (size_t k2 = 0; k2 < w->c1; k2++)
    kb[q++] = w->g1 + N1 * k2;
  for (size_t k2 = 0; k2 < w->c2; k2++)
    kb[q++] = w->g2 + N1 * k2;
  twiddles(w, w->g1, w->tw);
  if (w->c2)
    twiddles(w, w->g2, w->tw + w->nout);
  return q;
}

/* group g's transform (its bins from offset og of the pair's spectra, its
 * partner's from op), its share added to y1, y2 with the twiddles tw */
static void group_pass(mhf__window *w, size_t g, size_t og, size_t gp, size_t op,
                       const double complex *X1, const double complex *X2, const double complex *tw,
                       int first, double *y1, double *y2) {
  size_t N = w->N, N1 = w->N1, N2 = w->N2, h = N / 2;
  double complex *z = w->f.z;
  for (size_t k2 = 0; k2 < N2; k2++) {
    size_t k = g + N1 * k2;
    if (k <= h) { /* X1 + j X2 (bins 0 and N / 2 real) */
      size_t q = og + k2;
      double ar = creal(X1[q]), ai = cimag(X1[q]);
      double br = X2 ? creal(X2[q]) : 0.0, bi = X2 ? cimag(X2[q]) : 0.0;
      if (k == 0 || k == h)
        z[k2] = CMPLX(ar, br);
      else
        z[k2] = CMPLX(ar - bi, ai + br);
    } else { /* conj(X1) + j conj(X2) at N - k, in the partner group */
      size_t q = op + (N - k - gp) / N1;
      double ar = creal(X1[q]), ai = cimag(X1[q]);
      double br = X2 ? creal(X2[q]) : 0.0, bi = X2 ? cimag(X2[q]) : 0.0;
      z[k2] = CMPLX(ar + bi, br - ai);
    }
  }
  mhf__fft_inverse_z(&w->f);
  size_t nout = w->nout;
  for (size_t t0 = 0; t0 < nout; t0 += N2) { /* t = t0 + t2: z is periodic in N2 */
    size_t len = nout - t0 < N2 ? nout - t0 : N2;
    const double complex *tt = tw + t0;
    for (size_t t2 = 0; t2 < len; t2++) {
      double zr = creal(z[t2]), zi = cimag(z[t2]), cr = creal(tt[t2]), ci = cimag(tt[t2]);
      double vr = cr * zr - ci * zi, vi = cr * zi + ci * zr;
      size_t t = t0 + t2;
      if (first) {
        y1[t] = vr;
        if (y2)
          y2[t] = vi;
      } else {
        y1[t] += vr;
        if (y2)
          y2[t] += vi;
      }
    }
  }
}

void mhf__window_pair(mhf__window *w, const double complex *X1, const double complex *X2, int first,
                      double *y1, double *y2) {
  if (w->c2) {
    group_pass(w, w->g1, 0, w->g2, w->c1, X1, X2, w->tw, first, y1, y2);
    group_pass(w, w->g2, w->c1, w->g1, 0, X1, X2, w->tw + w->nout, 0, y1, y2);
  } else
    group_pass(w, w->g1, 0, w->g1, 0, X1, X2, w->tw, first, y1, y2);
}

size_t mhf__window_groups(size_t N, size_t nout, size_t nch, size_t budget) {
  double full = (double)nch * (double)(N / 2 + 1) * (double)sizeof(double complex);
  if (nch == 0 || full <= (double)budget)
    return 1;
  double win = (double)nch * (double)nout * (double)sizeof(double);
  double b = fmax((double)budget, win);
  double target = b / ((double)nch * (double)sizeof(double complex)); /* a pair's bins */
  size_t n2 = target >= (double)N ? N : (size_t)target;
  if (n2 < WINDOW_N2_MIN)
    n2 = WINDOW_N2_MIN;
  if (n2 >= N / 2)
    return 1;
  size_t d = n2;
  while (d >= 2 && N % d != 0) /* the largest divisor of N within the budget */
    d--;
  if (d < WINDOW_N2_MIN) /* none that long: the smallest one above */
    for (d = n2 + 1; d < N && N % d != 0; d++)
      ;
  return d >= N / 2 ? 1 : N / d;
}
