/* modal.c - undamped modes and classical damping (MODEL.md 1; mhf/modal.h). */
#include "mhf/modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"

mhf_modes *mhf_modes_create(const double *K, const double *M, size_t n, mhf_error *err) {
  mhf_modes *m = calloc(1, sizeof *m);
  if (!m)
    goto nomem;
  m->n = n;
  m->omega2 = malloc(n * sizeof(double));
  m->omega = malloc(n * sizeof(double));
  m->Phi = malloc(n * n * sizeof(double));
  if (!m->omega2 || !m->omega || !m->Phi)
    goto nomem;
  int rc = mhf__eig_sym(K, M, n, m->omega2, m->Phi);
  if (rc == MHF__LA_NOMEM)
    goto nomem;
  if (rc == MHF__LA_NAN) {
    mhf_modes_destroy(m);
    mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                  "the eigenproblem K phi = omega^2 M phi: K or M is not finite");
    return NULL;
  }
  if (rc > 0) {
    mhf_modes_destroy(m);
    mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                  "the eigenproblem K phi = omega^2 M phi failed (LAPACK info %d): is M positive "
                  "definite?",
                  rc);
    return NULL;
  }
  for (size_t r = 0; r < n; r++)
    m->omega[r] = m->omega2[r] > 0 ? sqrt(m->omega2[r]) : 0.0;
  return m;
nomem:
  mhf_modes_destroy(m);
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory computing %zu modes", n);
  return NULL;
}

void mhf_modes_destroy(mhf_modes *m) {
  if (!m)
    return;
  free(m->omega2);
  free(m->omega);
  free(m->Phi);
  free(m);
}

int mhf_modes_damping(const mhf_modes *modes, const double *M, const double *zeta, double *out,
                      mhf_error *err) {
  size_t n = modes->n;
  /* B = M Phi (n x n); C = B diag(c) B^T */
  double *B = malloc(n * n * sizeof(double));
  if (!B)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory building modal damping");
  for (size_t r = 0; r < n; r++)
    mhf__dgemv(n, n, M, modes->Phi + r * n, B + r * n);
  memset(out, 0, n * n * sizeof(double));
  for (size_t r = 0; r < n; r++) {
    double c = 2.0 * zeta[r] * modes->omega[r];
    if (c == 0.0)
      continue;
    const double *b = B + r * n;
    for (size_t j = 0; j < n; j++) {
      double cb = c * b[j];
      for (size_t i = 0; i < n; i++)
        out[i + j * n] += b[i] * cb;
    }
  }
  /* exact symmetry */
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n; i++) {
      double s = 0.5 * (out[i + j * n] + out[j + i * n]);
      out[i + j * n] = out[j + i * n] = s;
    }
  free(B);
  return MHF_OK;
}

double mhf_quad(const double *A, const double *x, const double *y, size_t n) {
  double s = 0.0;
  for (size_t j = 0; j < n; j++) {
    if (y[j] == 0.0)
      continue;
    double t = 0.0;
    const double *col = A + j * n;
    for (size_t i = 0; i < n; i++)
      t += x[i] * col[i];
    s += t * y[j];
  }
  return s;
}

/* mhf_modes_quads' workspace: at most this many doubles (16 MB), but at
 * least QUAD_BLOCK_MIN columns. A block is one DGEMM that packs all of A
 * again: at n = 1000 blocks of 64 columns took 1.5x one block of 1000 */
#define QUAD_WORK ((size_t)1 << 21)
#define QUAD_BLOCK_MIN ((size_t)64)

int mhf_modes_quads(const double *A, const double *Phi, size_t n, double *out, mhf_error *err) {
  size_t nz = 0; /* A = 0 (no inherent damping, say): out = 0 */
  while (nz < n * n && A[nz] == 0.0)
    nz++;
  if (nz == n * n) {
    for (size_t r = 0; r < n; r++)
      out[r] = 0.0;
    return MHF_OK;
  }
  size_t nb = QUAD_WORK / n;
  nb = nb < QUAD_BLOCK_MIN ? QUAD_BLOCK_MIN : nb;
  nb = nb > n ? n : nb;
  double *W = malloc(n * nb * sizeof(double));
  if (!W)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory for the modal ratios (%zu DOFs)", n);
  for (size_t j0 = 0; j0 < n; j0 += nb) {
    size_t k = n - j0 < nb ? n - j0 : nb;
    mhf__dgemm('N', 'N', n, k, n, 1.0, A, n, Phi + j0 * n, n, 0.0, W, n);
    for (size_t c = 0; c < k; c++) {
      const double *p = Phi + (j0 + c) * n, *wc = W + c * n;
      double s = 0.0;
      for (size_t i = 0; i < n; i++)
        s += p[i] * wc[i];
      out[j0 + c] = s;
    }
  }
  free(W);
  return MHF_OK;
}

int mhf_modes_ratios(const mhf_modes *modes, const double *C, double *out, mhf_error *err) {
  size_t n = modes->n;
  int rc = mhf_modes_quads(C, modes->Phi, n, out, err);
  if (rc)
    return rc;
  for (size_t r = 0; r < n; r++) {
    double w = modes->omega[r];
    out[r] = w > 0 ? out[r] / (2.0 * w) : 0.0;
  }
  return MHF_OK;
}
