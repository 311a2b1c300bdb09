/* fft.c - FFTW3 wrappers (see fft.h).
 *
 * One complex plan pair of length n serves both real directions: a real
 * transform costs twice the arithmetic of FFTW's r2c/c2r, but those take
 * about 3x longer to plan (5 ms against 1.7 ms at n = 5000, most of a
 * six-storey run), and a plan is made for every response while the
 * transforms of a run are few (one per output channel, ~20 us each). */
#include "fft.h"

#include <fftw3.h>
#include <pthread.h>
#include <string.h>

#include "cmplx.h"

/* FFTW's planner is not thread-safe (only fftw_execute is): plans are made
 * and destroyed under this lock, so that responses may run in parallel
 * threads. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

int mhf__fft_init(mhf__fft *f, size_t n) {
  memset(f, 0, sizeof *f);
  f->n = n;
  f->x = fftw_malloc(n * sizeof(double));
  f->X = fftw_malloc((n / 2 + 1) * sizeof(fftw_complex));
  f->z = fftw_malloc(n * sizeof(fftw_complex));
  if (!f->x || !f->X || !f->z) {
    mhf__fft_free(f);
    return -1;
  }
  pthread_mutex_lock(&planner_lock);
  f->fwd = fftw_plan_dft_1d((int)n, (fftw_complex *)f->z, (fftw_complex *)f->z, FFTW_FORWARD,
                            FFTW_ESTIMATE);
  f->inv = fftw_plan_dft_1d((int)n, (fftw_complex *)f->z, (fftw_complex *)f->z, FFTW_BACKWARD,
                            FFTW_ESTIMATE);
  pthread_mutex_unlock(&planner_lock);
  if (!f->fwd || !f->inv) {
    mhf__fft_free(f);
    return -1;
  }
  return 0;
}

void mhf__fft_free(mhf__fft *f) {
  pthread_mutex_lock(&planner_lock);
  if (f->fwd)
    fftw_destroy_plan(f->fwd);
  if (f->inv)
    fftw_destroy_plan(f->inv);
  pthread_mutex_unlock(&planner_lock);
  fftw_free(f->x);
  fftw_free(f->X);
  fftw_free(f->z);
  memset(f, 0, sizeof *f);
}

void mhf__fft_forward(mhf__fft *f) {
  size_t n = f->n;
  for (size_t i = 0; i < n; i++)
    f->z[i] = f->x[i];
  fftw_execute(f->fwd);
  memcpy(f->X, f->z, (n / 2 + 1) * sizeof(double complex));
}

/* as FFTW's c2r: the spectrum is taken as Hermitian, so the imaginary
 * parts of X[0] and X[n/2] do not reach x */
void mhf__fft_inverse(mhf__fft *f) {
  size_t n = f->n, h = n / 2;
  memcpy(f->z, f->X, (h + 1) * sizeof(double complex));
  for (size_t k = 1; k < n - h; k++)
    f->z[n - k] = conj(f->X[k]);
  fftw_execute(f->inv);
  for (size_t i = 0; i < n; i++)
    f->x[i] = creal(f->z[i]);
}

void mhf__fft_inverse_pair(mhf__fft *f, const double complex *X1, const double complex *X2,
                           double *x1, double *x2) {
  size_t n = f->n, h = n / 2; /* n even */
  double complex *z = f->z;
  z[0] = CMPLX(creal(X1[0]), creal(X2[0]));
  for (size_t k = 1; k < h; k++) {
    double ar = creal(X1[k]), ai = cimag(X1[k]), br = creal(X2[k]), bi = cimag(X2[k]);
    z[k] = CMPLX(ar - bi, ai + br);         /* X1 + j X2 */
    z[n - k] = CMPLX(ar + bi, br - ai);     /* conj(X1) + j conj(X2) */
  }
  z[h] = CMPLX(creal(X1[h]), creal(X2[h]));
  fftw_execute(f->inv);
  for (size_t i = 0; i < n; i++) {
    x1[i] = creal(z[i]);
    x2[i] = cimag(z[i]);
  }
}

size_t mhf__fft_good_size(size_t n) {
  if (n < 2)
    n = 2;
  for (size_t m = n + (n & 1);; m += 2) {
    size_t r = m;
    while (r % 2 == 0)
      r /= 2;
    while (r % 3 == 0)
      r /= 3;
    while (r % 5 == 0)
      r /= 5;
    while (r % 7 == 0)
      r /= 7;
    if (r == 1)
      return m;
  }
}
