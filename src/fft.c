/* fft.c - FFTW3 wrappers (see fft.h). */
#include "fft.h"

#include <fftw3.h>
#include <string.h>

int mhf__fft_init(mhf__fft *f, size_t n) {
  memset(f, 0, sizeof *f);
  f->n = n;
  f->x = fftw_malloc(n * sizeof(double));
  f->X = fftw_malloc((n / 2 + 1) * sizeof(fftw_complex));
  if (!f->x || !f->X) {
    mhf__fft_free(f);
    return -1;
  }
  f->fwd = fftw_plan_dft_r2c_1d((int)n, f->x, (fftw_complex *)f->X, FFTW_ESTIMATE);
  f->inv = fftw_plan_dft_c2r_1d((int)n, (fftw_complex *)f->X, f->x, FFTW_ESTIMATE);
  if (!f->fwd || !f->inv) {
    mhf__fft_free(f);
    return -1;
  }
  return 0;
}

void mhf__fft_free(mhf__fft *f) {
  if (f->fwd)
    fftw_destroy_plan(f->fwd);
  if (f->inv)
    fftw_destroy_plan(f->inv);
  fftw_free(f->x);
  fftw_free(f->X);
  memset(f, 0, sizeof *f);
}

void mhf__fft_forward(mhf__fft *f) {
  fftw_execute(f->fwd);
}

void mhf__fft_inverse(mhf__fft *f) {
  fftw_execute(f->inv);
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
