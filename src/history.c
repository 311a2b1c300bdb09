/* history.c - response histories (see mhf/history.h). */
#include "mhf/history.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>

mhf_history *mhf_history_create(size_t n, size_t nd, size_t nt, double dt, mhf_error *err) {
  mhf_history *h = calloc(1, sizeof *h);
  if (!h)
    goto nomem;
  h->n = n;
  h->nd = nd;
  h->nt = nt;
  h->dt = dt;
  if (nt && (n > SIZE_MAX / nt || nd > SIZE_MAX / nt))
    goto nomem;
  size_t nn = nt * n > 0 ? nt * n : 1, nnd = nt * nd > 0 ? nt * nd : 1;
  h->y = calloc(nn, sizeof(double));
  h->a = calloc(nn, sizeof(double));
  h->d = calloc(nnd, sizeof(double));
  h->f = calloc(nnd, sizeof(double));
  h->N = calloc(nnd, sizeof(double));
  h->P = calloc(nnd, sizeof(double));
  if (!h->y || !h->a || !h->d || !h->f || !h->N || !h->P)
    goto nomem;
  return h;
nomem:
  mhf_history_destroy(h);
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for a history of %zu samples", nt);
  return NULL;
}

void mhf_history_destroy(mhf_history *h) {
  if (!h)
    return;
  free(h->y);
  free(h->a);
  free(h->d);
  free(h->f);
  free(h->N);
  free(h->P);
  free(h);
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
