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
  if (nn > (SIZE_MAX / 8 - HUGE * 4) / 8 || nnd > (SIZE_MAX / 8 - HUGE * 4) / 8 ||
      n > SIZE_MAX / 64 || nd > SIZE_MAX / 64)
    goto nomem;
  size_t npk = 4 * (n + nd) + 1; /* the peaks and their times */
  bytes = (2 * nn + 4 * nnd + npk) * sizeof(double);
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
  memset(&h->peaks, 0, sizeof h->peaks);
  h->peaks.y = h->P + nnd;
  h->peaks.a = h->peaks.y + n;
  h->peaks.d = h->peaks.a + n;
  h->peaks.f = h->peaks.d + nd;
  h->peaks.t_y = h->peaks.f + nd;
  h->peaks.t_a = h->peaks.t_y + n;
  h->peaks.t_d = h->peaks.t_a + n;
  h->peaks.t_f = h->peaks.t_d + nd;
  h->peaks.continuous = -1; /* not filled yet */
  return h;
nomem:
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for a history of %zu samples", nt);
  return NULL;
}

void mhf_history_destroy(mhf_history *h) {
  free(h); /* the arrays are in the same block */
}

/* out[i] = max_k |x[k m + i]| (NaN wins), at[i] = k dt of the first maximum */
static void row_peaks(const double *x, size_t nt, size_t m, double dt, double *out, double *at) {
  if (!out)
    return;
  for (size_t i = 0; i < m; i++) {
    out[i] = 0.0;
    if (at)
      at[i] = 0.0;
  }
  for (size_t k = 0; k < nt; k++)
    for (size_t i = 0; i < m; i++) {
      double v = fabs(x[k * m + i]);
      if (v > out[i] || (isnan(v) && !isnan(out[i]))) {
        out[i] = v;
        if (at)
          at[i] = (double)k * dt;
      }
    }
}

static void copy_or_rows(const double *pk, const double *x, size_t nt, size_t m, double dt,
                         double *out) {
  if (!out)
    return;
  if (pk)
    memcpy(out, pk, m * sizeof(double));
  else
    row_peaks(x, nt, m, dt, out, NULL);
}

void mhf_history_peaks(const mhf_history *h, double *disp, double *acc, double *def,
                       double *force) {
  int filled = h->peaks.continuous >= 0;
  copy_or_rows(filled ? h->peaks.y : NULL, h->y, h->nt, h->n, h->dt, disp);
  copy_or_rows(filled ? h->peaks.a : NULL, h->a, h->nt, h->n, h->dt, acc);
  copy_or_rows(filled ? h->peaks.d : NULL, h->d, h->nt, h->nd, h->dt, def);
  copy_or_rows(filled ? h->peaks.f : NULL, h->f, h->nt, h->nd, h->dt, force);
}

void mhf_history_sample_peaks(mhf_history *h, const double *mr) {
  mhf_peaks *p = &h->peaks;
  row_peaks(h->y, h->nt, h->n, h->dt, p->y, p->t_y);
  row_peaks(h->a, h->nt, h->n, h->dt, p->a, p->t_a);
  row_peaks(h->d, h->nt, h->nd, h->dt, p->d, p->t_d);
  row_peaks(h->f, h->nt, h->nd, h->dt, p->f, p->t_f);
  p->base_shear = 0.0;
  p->t_base_shear = 0.0;
  for (size_t k = 0; mr && k < h->nt; k++) {
    double v = 0.0;
    for (size_t i = 0; i < h->n; i++)
      v += mr[i] * h->a[k * h->n + i];
    v = fabs(v);
    if (v > p->base_shear || (isnan(v) && !isnan(p->base_shear))) {
      p->base_shear = v;
      p->t_base_shear = (double)k * h->dt;
    }
  }
  p->continuous = 0;
}
