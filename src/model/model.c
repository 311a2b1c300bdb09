/* model.c - the structure and its dampers (MODEL.md E1-E7; see mhf/model.h). */
#include "mhf/model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"

const char *mhf_law_name(mhf_law law) {
  switch (law) {
  case MHF_LAW_MHF:
    return "mhf";
  case MHF_LAW_REID:
    return "reid";
  case MHF_LAW_COULOMB:
    return "coulomb";
  case MHF_LAW_VISCOUS:
    return "viscous";
  case MHF_LAW_OFF:
    return "off";
  }
  return "unknown";
}

mhf_model *mhf_model_create(size_t n, size_t nd, mhf_error *err) {
  if (n == 0) {
    mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "a model needs at least one degree of freedom");
    return NULL;
  }
  if (n > MHF__MAX_DOF) {
    mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                  "%zu degrees of freedom is more than the %d supported", n, MHF__MAX_DOF);
    return NULL;
  }
  mhf_model *m = calloc(1, sizeof *m);
  if (!m)
    goto nomem;
  m->n = n;
  m->nd = nd;
  m->M = calloc(n * n, sizeof(double));
  m->K = calloc(n * n, sizeof(double));
  m->C = calloc(n * n, sizeof(double));
  m->r = malloc(n * sizeof(double));
  m->dampers = nd ? calloc(nd, sizeof(mhf_damper)) : NULL;
  if (!m->M || !m->K || !m->C || !m->r || (nd && !m->dampers))
    goto nomem;
  for (size_t i = 0; i < n; i++)
    m->r[i] = 1.0;
  for (size_t j = 0; j < nd; j++) {
    m->dampers[j].law = MHF_LAW_OFF;
    m->dampers[j].count = 1.0;
    m->dampers[j].L = calloc(n, sizeof(double));
    if (!m->dampers[j].L)
      goto nomem;
  }
  return m;
nomem:
  mhf_model_destroy(m);
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory allocating a model of %zu DOFs", n);
  return NULL;
}

void mhf_model_destroy(mhf_model *m) {
  if (!m)
    return;
  if (m->dampers)
    for (size_t j = 0; j < m->nd; j++)
      free(m->dampers[j].L);
  free(m->dampers);
  free(m->M);
  free(m->K);
  free(m->C);
  free(m->r);
  free(m);
}

mhf_model *mhf_model_copy(const mhf_model *src, mhf_error *err) {
  mhf_model *m = mhf_model_create(src->n, src->nd, err);
  if (!m)
    return NULL;
  size_t n = src->n;
  memcpy(m->M, src->M, n * n * sizeof(double));
  memcpy(m->K, src->K, n * n * sizeof(double));
  memcpy(m->C, src->C, n * n * sizeof(double));
  memcpy(m->r, src->r, n * sizeof(double));
  for (size_t j = 0; j < src->nd; j++) {
    double *L = m->dampers[j].L;
    m->dampers[j] = src->dampers[j];
    m->dampers[j].L = L;
    memcpy(L, src->dampers[j].L, n * sizeof(double));
  }
  return m;
}

static int check_matrix(const double *A, size_t n, const char *what, int need_sym, mhf_error *err) {
  double amax = 0.0;
  for (size_t k = 0; k < n * n; k++) {
    if (!isfinite(A[k]))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "%s has a non-finite entry at (%zu, %zu)",
                           what, k % n + 1, k / n + 1);
    if (fabs(A[k]) > amax)
      amax = fabs(A[k]);
  }
  if (!need_sym)
    return MHF_OK;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + 1; i < n; i++) {
      double a = A[i + j * n], b = A[j + i * n];
      /* symmetric to rounding of the printed numbers */
      if (fabs(a - b) > 1e-9 * amax)
        return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                             "%s is not symmetric: (%zu, %zu) = %.17g but (%zu, %zu) = %.17g", what,
                             i + 1, j + 1, a, j + 1, i + 1, b);
    }
  return MHF_OK;
}

int mhf_model_validate(const mhf_model *m, mhf_error *err) {
  size_t n = m->n;
  int rc;
  if ((rc = check_matrix(m->M, n, "the mass matrix", 1, err)) ||
      (rc = check_matrix(m->K, n, "the stiffness matrix", 1, err)) ||
      (rc = check_matrix(m->C, n, "the damping matrix", 1, err)))
    return rc;
  for (size_t i = 0; i < n; i++)
    if (!isfinite(m->r[i]))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                           "the influence vector has a non-finite entry");
  int pd = mhf__is_positive_definite(m->M, n);
  if (pd < 0)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory checking the mass matrix");
  if (!pd)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the mass matrix is not positive definite");
  for (size_t j = 0; j < m->nd; j++) {
    const mhf_damper *d = &m->dampers[j];
    const char *nm = d->name;
    if (!isfinite(d->mu) || d->mu < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: mu must be finite and >= 0",
                           nm);
    if (!isfinite(d->gain) || d->gain < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: gain must be finite and >= 0",
                           nm);
    if (!isfinite(d->count) || d->count < 1 || d->count != floor(d->count))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                           "damper %s: count must be a whole number >= 1", nm);
    if (!isfinite(d->tau) || d->tau < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: tau must be finite and >= 0",
                           nm);
    if (!isfinite(d->brace_stiffness) || d->brace_stiffness < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                           "damper %s: brace_stiffness must be finite and > 0", nm);
    if (!isfinite(d->n_min) || d->n_min < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: n_min must be finite and >= 0",
                           nm);
    double l2 = 0;
    for (size_t i = 0; i < n; i++) {
      if (!isfinite(d->L[i]))
        return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: L has a non-finite entry",
                             nm);
      l2 += d->L[i] * d->L[i];
    }
    if (l2 == 0 && d->law != MHF_LAW_OFF)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "damper %s: L is all zero", nm);
  }
  return MHF_OK;
}

void mhf_model_damping_total(const mhf_model *m, double *out) {
  size_t n = m->n;
  memcpy(out, m->C, n * n * sizeof(double));
  for (size_t k = 0; k < m->nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (d->law != MHF_LAW_VISCOUS)
      continue;
    double c = d->count * d->gain;
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        out[i + j * n] += c * d->L[i] * d->L[j];
  }
}
