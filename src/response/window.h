/* window.h - the inverse FFT of a ground response's spectra onto its output
 * window, in groups of bins (src/response/window.c; docs/linear.md, "Time
 * response by FFT").
 *
 * The response is wanted at t < nout of an FFT length N that the zero
 * padding makes many times longer. Holding every output channel's N / 2 + 1
 * bins before transforming them costs (channels) x N; instead N = N1 N2 and
 * the bins are taken in the N1 groups k = k1 + N1 k2 (decimation in
 * frequency):
 *
 *   x(t) = (1/N) sum_k1 w^(k1 t) Z_k1(t mod N2),  w = e^(2 pi j / N),
 *   Z_k1(t) = sum_k2 X(k1 + N1 k2) e^(2 pi j k2 t / N2),
 *
 * an inverse FFT of length N2 per group, its share added to the window.
 * A real signal's bins above N / 2 are the conjugates of those below, which
 * lie in the partner group N1 - k1: the groups go in pairs {k1, N1 - k1},
 * and one pair's bins (at most N2 + 1 of them, all k <= N / 2) are what a
 * pass of the frequency solver computes. Two channels share one complex
 * transform (X1 + j X2, as mhf__fft_inverse_pair). Each channel's samples
 * then carry the rounding of N1 partial sums (about 1e-16 of its peak)
 * instead of one transform's.
 *
 * Internal: not part of the public API. */
#ifndef MHF_RESPONSE_WINDOW_H
#define MHF_RESPONSE_WINDOW_H

#include <complex.h>
#include <stddef.h>

#include "base/fft.h"

typedef struct mhf__window {
  size_t N, N1, N2;        /* FFT length, groups, group length (N = N1 N2) */
  size_t nout;             /* samples of the window */
  size_t npairs;           /* group pairs: N1 / 2 + 1 */
  size_t bmax;             /* most bins of a pair */
  size_t g1, g2, c1, c2;   /* the pair of the last mhf__window_bins and its groups' bin counts */
  double complex *ta, *tb; /* e^(2 pi j a / N), a < N2; e^(2 pi j b / N1), b < N1 */
  double complex *tw;      /* 2 nout: w^(g1 t), w^(g2 t) of the current pair */
  mhf__fft f;              /* length N2: its z is the transform's array */
} mhf__window;

/* Plan the window of nout samples of length N in N1 groups (N1 divides N,
 * N / N1 >= 2). 0, or -1 when out of memory (w then freed). */
int mhf__window_init(mhf__window *w, size_t N, size_t N1, size_t nout);
void mhf__window_free(mhf__window *w);

/* The bins (0 <= k <= N / 2) of pair p < w->npairs in the order their
 * spectra are to be given: group g1 = p ascending, then group g2 = N1 - p
 * ascending when it is another group. Writes them to kb (at most w->bmax)
 * and returns their count; prepares the pair's twiddles. */
size_t mhf__window_bins(mhf__window *w, size_t p, size_t *kb);

/* The current pair's share of the window of one channel (X2 NULL) or two:
 * X1, X2 hold the spectra at the pair's bins (as mhf__window_bins listed
 * them; bins 0 and N / 2 read as real), and y1, y2 (nout each) receive the
 * unnormalised samples N x(t): assigned for pair 0, added for the others. */
void mhf__window_pair(mhf__window *w, const double complex *X1, const double complex *X2, int first,
                      double *y1, double *y2);

/* The group count for a response of nch channels of nout samples with FFT
 * length N whose spectra would take more than `budget` bytes: 1 (the whole
 * transform at once) when they fit, else N / N2 with N2 the largest
 * divisor of N that keeps a pair's spectra within max(budget, the window's
 * own nch x nout samples) (and at least WINDOW_N2_MIN). */
size_t mhf__window_groups(size_t N, size_t nout, size_t nch, size_t budget);

/* The default budget: spectra of up to this many bytes are transformed at
 * once (the small models keep the single transform of each channel pair). */
#define MHF__WINDOW_BUDGET ((size_t)64 << 20)

/* The budget used (MHF__WINDOW_BUDGET unless a test lowered it to force
 * the groups on a small model). Not thread-safe to change. */
extern size_t mhf__window_budget;

#endif
