/* history.c - response histories (see mhf/history.h). */
#include "mhf/history.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/util.h"

/* One block holds the struct and the six arrays. From 1 MB of arrays, the
 * arrays start on a 2 MB boundary with room to the next one and are
 * offered to transparent huge pages: a history is written sample by
 * sample, and its fresh pages would otherwise fault in one by one (~350
 * faults for a six-storey minute at the record step, a fifth of the
 * run's time on a virtual machine). */
#define HUGE MHF__HUGE_PAGE
mhf_history *mhf_history_create(size_t n, size_t nd, size_t nt, double dt, mhf_error *err) {
  size_t nn = nt * n > 0 ? nt * n : 1, nnd = nt * nd > 0 ? nt * nd : 1;
  size_t head = (sizeof(mhf_history) + 63) & ~(size_t)63, bytes = 0, room = 0;
  int big = 0;
  if (nt && (n > SIZE_MAX / nt || nd > SIZE_MAX / nt))
    goto nomem;
  if (nn > (SIZE_MAX / 8 - HUGE * 4) / 6 || nnd > (SIZE_MAX / 8 - HUGE * 4) / 6)
    goto nomem;
  bytes = (2 * nn + 4 * nnd) * sizeof(double);
  big = bytes >= HUGE / 2;
  room = big ? HUGE + ((bytes + HUGE - 1) & ~(HUGE - 1)) : bytes;
  char *blk = malloc(head + room);
  if (!blk)
    goto nomem;
  mhf_history *h = (mhf_history *)(void *)blk;
  char *arr = blk + head;
  if (big) {
    arr = (char *)(((uintptr_t)arr + HUGE - 1) & ~(uintptr_t)(HUGE - 1));
    mhf__advise_huge(arr, (bytes + HUGE - 1) & ~(HUGE - 1));
  }
  memset(arr, 0, bytes);
  double *x = (double *)(void *)arr;
  h->n = n;
  h->nd = nd;
  h->nt = nt;
  h->dt = dt;
  h->y = x;
  h->a = h->y + nn;
  h->d = h->a + nn;
  h->f = h->d + nnd;
  h->N = h->f + nnd;
  h->P = h->N + nnd;
  return h;
nomem:
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for a history of %zu samples", nt);
  return NULL;
}

void mhf_history_destroy(mhf_history *h) {
  free(h); /* the arrays are in the same block */
}

static void peaks(const double *x, size_t nt, size_t m, double *out) {
  if (!out)
    return;
  for (size_t i = 0; i < m; i++)
    out[i] = 0.0;
  for (size_t k = 0; k < nt; k++)
    for (size_t i = 0; i < m; i++) {
      double v = fabs(x[k * m + i]);
      if (v > out[i] || isnan(v))
        out[i] = v;
    }
}

void mhf_history_peaks(const mhf_history *h, double *disp, double *acc, double *def,
                       double *force) {
  peaks(h->y, h->nt, h->n, disp);
  peaks(h->a, h->nt, h->n, acc);
  peaks(h->d, h->nt, h->nd, def);
  peaks(h->f, h->nt, h->nd, force);
}
