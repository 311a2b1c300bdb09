/* fft.h - the thin internal layer over FFTW3 (only fft.c includes fftw3.h).
 * A plan for one real length N (even): forward real-to-complex to N/2+1
 * bins and the unnormalised inverse, as FFTW's r2c and c2r (done with
 * complex transforms, which plan faster: fft.c). Plans are made once per
 * size (FFTW_ESTIMATE: deterministic and quick to plan) and executed many
 * times, from any thread, each mhf__fft on its own arrays. */
#ifndef MHF_FFT_H
#define MHF_FFT_H

#include <complex.h>
#include <stddef.h>

typedef struct mhf__fft {
  size_t n;
  double *x;         /* n real samples (fftw_malloc) */
  double complex *X; /* n/2 + 1 bins (fftw_malloc) */
  double complex *z; /* n: the complex transform's work array */
  void *fwd, *inv;   /* FFTW's plans of length n (shared by every mhf__fft of that length) */
  int owned;         /* 1: fwd, inv are this one's own (the table of lengths was full) */
} mhf__fft;

/* The buffers of length n (the caller's own) and the plans of that length
 * (made once per length under a lock, then shared: executing them on
 * different buffers from several threads at once is safe). 0, or -1 when
 * out of memory. */
int mhf__fft_init(mhf__fft *f, size_t n);
void mhf__fft_free(mhf__fft *f);
void mhf__fft_forward(mhf__fft *f); /* x -> X */
void mhf__fft_inverse(mhf__fft *f); /* X -> x, times n (unnormalised); X is kept */
/* Two inverses in one complex transform: the real x1 and x2 (n each,
 * unnormalised) of the spectra X1 and X2 (n/2 + 1 bins each, taken as
 * Hermitian: the imaginary parts of bins 0 and n/2 are dropped), as the
 * real and imaginary parts of the inverse of X1 + j X2. The same values as
 * two mhf__fft_inverse calls to rounding (each gains rounding of the
 * order of the other's size); f->X and f->x are left alone. */
void mhf__fft_inverse_pair(mhf__fft *f, const double complex *X1, const double complex *X2,
                           double *x1, double *x2);

/* The unnormalised inverse complex transform of f->z in place (length n). */
void mhf__fft_inverse_z(mhf__fft *f);

/* Smallest m >= n of the form 2^a 3^b 5^c 7^d, even. */
size_t mhf__fft_good_size(size_t n);

#endif
