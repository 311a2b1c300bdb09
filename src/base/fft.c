/* fft.c - FFTW3 wrappers (see fft.h).
 *
 * One complex plan pair of length n serves both real directions: a real
 * transform costs twice the arithmetic of FFTW's r2c/c2r, but those take
 * longer to plan (bench/README.md), and the transforms of a run are few
 * (one per output channel). Plans are kept in a small table, one pair per
 * length, made under a lock the first time a length is asked for and
 * executed on each caller's own arrays (fftw_execute_dft, which is
 * thread-safe); they live until the process ends. */
#include "fft.h"

#include <fftw3.h>
#include <pthread.h>
#include <string.h>

#include "cmplx.h"

/* FFTW's planner is not thread-safe (only fftw_execute is): plans are made
 * and destroyed under this lock, so that responses may run in parallel
 * threads. */
static pthread_mutex_t planner_lock = PTHREAD_MUTEX_INITIALIZER;

/* The lengths planned so far (a run uses one or two; past the table's
 * size a plan is made for its caller and destroyed with it). */
#define PLAN_CACHE 32
static struct {
  size_t n;
  fftw_plan fwd, inv;
} plan_cache[PLAN_CACHE];
static size_t plan_cached;

/* the plans of length n into f (under the lock): cached ones, else new */
static void plans_get(mhf__fft *f, size_t n) {
  for (size_t k = 0; k < plan_cached; k++)
    if (plan_cache[k].n == n) {
      f->fwd = plan_cache[k].fwd;
      f->inv = plan_cache[k].inv;
      return;
    }
  /* FFTW_ESTIMATE does not touch the arrays: f->z's contents are kept */
  fftw_plan fwd = fftw_plan_dft_1d((int)n, (fftw_complex *)f->z, (fftw_complex *)f->z, FFTW_FORWARD,
                                   FFTW_ESTIMATE);
  fftw_plan inv = fftw_plan_dft_1d((int)n, (fftw_complex *)f->z, (fftw_complex *)f->z,
                                   FFTW_BACKWARD, FFTW_ESTIMATE);
  if (fwd && inv && plan_cached < PLAN_CACHE) {
    plan_cache[plan_cached].n = n;
    plan_cache[plan_cached].fwd = fwd;
    plan_cache[plan_cached].inv = inv;
    plan_cached++;
  } else
    f->owned = 1;
  f->fwd = fwd;
  f->inv = inv;
}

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
  plans_get(f, n);
  pthread_mutex_unlock(&planner_lock);
  if (!f->fwd || !f->inv) {
    mhf__fft_free(f);
    return -1;
  }
  return 0;
}

void mhf__fft_free(mhf__fft *f) {
  if (f->owned) {
    pthread_mutex_lock(&planner_lock);
    if (f->fwd)
      fftw_destroy_plan(f->fwd);
    if (f->inv)
      fftw_destroy_plan(f->inv);
    pthread_mutex_unlock(&planner_lock);
  }
  fftw_free(f->x);
  fftw_free(f->X);
  fftw_free(f->z);
  memset(f, 0, sizeof *f);
}

void mhf__fft_forward(mhf__fft *f) {
  size_t n = f->n;
  for (size_t i = 0; i < n; i++)
    f->z[i] = f->x[i];
  fftw_execute_dft(f->fwd, (fftw_complex *)f->z, (fftw_complex *)f->z);
  memcpy(f->X, f->z, (n / 2 + 1) * sizeof(double complex));
}

/* as FFTW's c2r: the spectrum is taken as Hermitian, so the imaginary
 * parts of X[0] and X[n/2] do not reach x */
void mhf__fft_inverse(mhf__fft *f) {
  size_t n = f->n, h = n / 2;
  memcpy(f->z, f->X, (h + 1) * sizeof(double complex));
  for (size_t k = 1; k < n - h; k++)
    f->z[n - k] = conj(f->X[k]);
  fftw_execute_dft(f->inv, (fftw_complex *)f->z, (fftw_complex *)f->z);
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
    z[k] = CMPLX(ar - bi, ai + br);     /* X1 + j X2 */
    z[n - k] = CMPLX(ar + bi, br - ai); /* conj(X1) + j conj(X2) */
  }
  z[h] = CMPLX(creal(X1[h]), creal(X2[h]));
  fftw_execute_dft(f->inv, (fftw_complex *)f->z, (fftw_complex *)f->z);
  for (size_t i = 0; i < n; i++) {
    x1[i] = creal(z[i]);
    x2[i] = cimag(z[i]);
  }
}

void mhf__fft_inverse_z(mhf__fft *f) {
  fftw_execute_dft(f->inv, (fftw_complex *)f->z, (fftw_complex *)f->z);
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
