/* test_fft.c - the FFTW layer (src/base/fft.c): the real inverse of a Hermitian
 * spectrum against a direct sum, and two inverses in one complex transform
 * (mhf__fft_inverse_pair) against one at a time, for even lengths of every
 * factor kind FFTW plans differently. The imaginary parts of bins 0 and
 * n/2 are set on purpose: a real inverse drops them, and the pair must not
 * leak them into the other channel. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/cmplx.h"
#include "base/fft.h"
#include "harness.h"

static unsigned long rng = 12345;
static double rnd(void) { /* in (-1, 1) */
  rng = rng * 6364136223846793005ul + 1442695040888963407ul;
  return (double)(rng >> 11) / 4503599627370496.0 - 1.0;
}

/* x_t = X_0 + 2 sum_{0<k<n/2} Re(X_k e^{2 pi j k t / n}) + X_{n/2} (-1)^t,
 * real parts of X_0 and X_{n/2} only (long double sums) */
static double direct(const double complex *X, size_t n, size_t t) {
  long double s = creal(X[0]) + ((t % 2) ? -1.0L : 1.0L) * creal(X[n / 2]);
  for (size_t k = 1; k < n / 2; k++) {
    long double ph =
        2.0L * 3.14159265358979323846264338327950288L * (long double)((k * t) % n) / (long double)n;
    s += 2.0L * ((long double)creal(X[k]) * cosl(ph) - (long double)cimag(X[k]) * sinl(ph));
  }
  return (double)s;
}

static void check_length(size_t n, double scale2) {
  mhf__fft f;
  char w[160];
  snprintf(w, sizeof w, "n = %zu: plans made", n);
  if (!check_true(w, mhf__fft_init(&f, n) == 0))
    return;
  size_t nb = n / 2 + 1;
  double complex *X1 = malloc(nb * sizeof *X1), *X2 = malloc(nb * sizeof *X2);
  double *a1 = malloc(n * sizeof(double)), *a2 = malloc(n * sizeof(double));
  double *p1 = malloc(n * sizeof(double)), *p2 = malloc(n * sizeof(double));
  for (size_t k = 0; k < nb; k++) {
    X1[k] = CMPLX(rnd(), rnd()); /* (imaginary parts at 0 and n/2 too) */
    X2[k] = scale2 * CMPLX(rnd(), rnd());
  }
  /* one at a time */
  memcpy(f.X, X1, nb * sizeof *X1);
  mhf__fft_inverse(&f);
  memcpy(a1, f.x, n * sizeof(double));
  memcpy(f.X, X2, nb * sizeof *X2);
  mhf__fft_inverse(&f);
  memcpy(a2, f.x, n * sizeof(double));
  mhf__fft_inverse_pair(&f, X1, X2, p1, p2);
  double e1 = 0, e2 = 0, m1 = 0, m2 = 0, ed = 0;
  for (size_t t = 0; t < n; t++) {
    e1 = fmax(e1, fabs(p1[t] - a1[t]));
    e2 = fmax(e2, fabs(p2[t] - a2[t]));
    m1 = fmax(m1, fabs(a1[t]));
    m2 = fmax(m2, fabs(a2[t]));
  }
  size_t step = n > 64 ? n / 61 : 1; /* the direct sums on a sample of t */
  for (size_t t = 0; t < n; t += step)
    ed = fmax(ed, fabs(a1[t] - direct(X1, n, t)));
  snprintf(w, sizeof w, "n = %zu: the real inverse = the direct sum (of the peak)", n);
  check_le(w, ed / m1, 1e-13);
  /* each channel's extra rounding is of the order of the larger of the two */
  double big = fmax(m1, m2);
  snprintf(w, sizeof w, "n = %zu, sizes 1 : %g: pair, first channel = alone (of the larger peak)",
           n, scale2);
  check_le(w, e1 / big, 1e-14);
  snprintf(w, sizeof w, "n = %zu, sizes 1 : %g: pair, second channel = alone", n, scale2);
  check_le(w, e2 / big, 1e-14);
  free(X1);
  free(X2);
  free(a1);
  free(a2);
  free(p1);
  free(p2);
  mhf__fft_free(&f);
}

int main(void) {
  size_t sizes[] = {2, 4, 6, 10, 14, 64, 90, 5000, 5120, 7350};
  for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++)
    check_length(sizes[i], 1.0);
  check_length(5000, 300.0);
  check_length(5000, 1.0 / 300.0);
  return mhf_test_summary();
}
