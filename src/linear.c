/* linear.c - the equivalent linear system (MODEL.md 3, E8-E10; see mhf/linear.h). */
#include "mhf/linear.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "la.h"

typedef struct impl {
  mhf__zsym zs;
  double complex *rhs; /* n: -M r */
} impl;

void mhf_warnings_add(mhf_warnings *w, const char *fmt, ...) {
  if (w->n >= MHF_WARN_MAX)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->text[w->n], MHF_WARN_LEN, fmt, ap);
  va_end(ap);
  w->n++;
}

double mhf_damper_s(const mhf_damper *d) {
  /* first harmonic of f under delta = d0 sin(W t): MHF's rectangle gives
   * 4 mu g d0 / pi (E8); Reid's |sin| sgn(cos) gives 2 mu e d0 / pi */
  switch (d->law) {
  case MHF_LAW_MHF:
    return 4.0 / M_PI * d->mu * d->gain * d->count;
  case MHF_LAW_REID:
    return 2.0 / M_PI * d->mu * d->gain * d->count;
  default:
    return 0.0;
  }
}

static void add_outer(double *A, size_t n, double s, const double *L) {
  if (s == 0.0)
    return;
  for (size_t j = 0; j < n; j++) {
    double sl = s * L[j];
    if (sl == 0.0)
      continue;
    for (size_t i = 0; i < n; i++)
      A[i + j * n] += sl * L[i];
  }
}

void mhf_linear_S(const mhf_model *m, double *out) {
  memset(out, 0, m->n * m->n * sizeof(double));
  for (size_t k = 0; k < m->nd; k++)
    add_outer(out, m->n, mhf_damper_s(&m->dampers[k]), m->dampers[k].L);
}

mhf_linear *mhf_linear_create(const mhf_model *m, mhf_linearization kind, mhf_error *err) {
  size_t n = m->n, nd = m->nd;
  for (size_t k = 0; k < nd; k++)
    if (m->dampers[k].law == MHF_LAW_COULOMB) {
      mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                    "damper %s is a coulomb (passive friction) damper: its equivalent depends on "
                    "the amplitude and is not linearized yet; use --method nonlinear",
                    m->dampers[k].name);
      return NULL;
    }
  mhf_linear *L = calloc(1, sizeof *L);
  impl *im = calloc(1, sizeof *im);
  if (!L || !im) {
    free(L);
    free(im);
    goto nomem;
  }
  L->impl = im;
  L->model = m;
  L->n = n;
  L->nd = nd;
  L->kind = kind;
  L->K = calloc(n * n, sizeof(double));
  L->S = calloc(n * n, sizeof(double));
  L->S_full = calloc(n * n, sizeof(double));
  L->C = calloc(n * n, sizeof(double));
  L->s_damper = calloc(nd ? nd : 1, sizeof(double));
  L->c_damper = calloc(nd ? nd : 1, sizeof(double));
  L->k_damper = calloc(nd ? nd : 1, sizeof(double));
  L->zeta_inherent = calloc(n, sizeof(double));
  L->zeta_equivalent = calloc(n, sizeof(double));
  L->alpha_modal = calloc(n, sizeof(double));
  im->rhs = malloc(n * sizeof(double complex));
  if (!L->K || !L->k_damper || !L->S || !L->S_full || !L->C || !L->s_damper || !L->c_damper || !L->zeta_inherent ||
      !L->zeta_equivalent || !L->alpha_modal || !im->rhs || mhf__zsym_init(&im->zs, n) != 0)
    goto nomem_destroy;
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    L->s_damper[k] = mhf_damper_s(d);
    if (d->law == MHF_LAW_VISCOUS)
      L->c_damper[k] = d->gain * d->count;
    if ((d->law == MHF_LAW_MHF || d->law == MHF_LAW_REID) && d->brace_stiffness > 0)
      mhf_warnings_add(&L->warnings,
                       "damper %s: brace_stiffness is not part of the linearization yet; the "
                       "linear estimate uses a rigid connector",
                       d->name);
    if ((d->law == MHF_LAW_MHF || d->law == MHF_LAW_REID) && d->tau > 0)
      mhf_warnings_add(&L->warnings,
                       "damper %s: the actuator lag tau is not part of the linearization (it has "
                       "no effect in steady harmonic motion, only in transients)",
                       d->name);
    if (d->n_min > 0 && d->law != MHF_LAW_OFF && d->law != MHF_LAW_VISCOUS)
      mhf_warnings_add(&L->warnings,
                       "damper %s: n_min is not part of the linearization; the linear estimate "
                       "ignores the floor of the contact force",
                       d->name);
  }
  {
    mhf_error e2;
    L->modes = mhf_modes_create(m->K, m->M, n, &e2);
    if (!L->modes) {
      mhf_linear_destroy(L);
      mhf_error_set(err, e2.code, NULL, 0, 0, "%s", e2.message);
      return NULL;
    }
  }
  if (mhf_linear_assemble(L, err) != MHF_OK) {
    mhf_linear_destroy(L);
    return NULL;
  }
  /* F = -M r */
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t j = 0; j < n; j++)
      s += m->M[i + j * n] * m->r[j];
    im->rhs[i] = -s;
  }
  return L;
nomem_destroy:
  mhf_linear_destroy(L);
nomem:
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory planning the linear system (n = %zu)",
                n);
  return NULL;
}

int mhf_linear_assemble(mhf_linear *L, mhf_error *err) {
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd;
  memcpy(L->K, m->K, n * n * sizeof(double));
  memcpy(L->C, m->C, n * n * sizeof(double));
  memset(L->S_full, 0, n * n * sizeof(double));
  for (size_t k = 0; k < nd; k++) {
    const double *Lk = m->dampers[k].L;
    add_outer(L->K, n, L->k_damper[k], Lk);
    add_outer(L->S_full, n, L->s_damper[k], Lk);
    add_outer(L->C, n, L->c_damper[k], Lk);
  }
  /* ratios against the undamped modes of the structure's own (K, M) */
  mhf_modes_ratios(L->modes, L->C, L->zeta_inherent);
  for (size_t r = 0; r < n; r++) {
    const double *p = L->modes->Phi + r * n;
    double w2 = L->modes->omega2[r];
    double q = mhf_quad(L->S_full, p, p, n);
    L->zeta_equivalent[r] = w2 > 0 ? q / (2.0 * w2) : 0.0;
    L->alpha_modal[r] = w2 > 0 ? (M_PI / 4.0) * q / w2 : 0.0;
  }
  if (L->kind == MHF_LINEARIZATION_VISCOUS) {
    double *Cx = malloc(n * n * sizeof(double));
    if (!Cx)
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory assembling C");
    int rc = mhf_modes_damping(L->modes, m->M, L->zeta_equivalent, Cx, err);
    if (rc == MHF_OK)
      for (size_t k = 0; k < n * n; k++)
        L->C[k] += Cx[k];
    free(Cx);
    memset(L->S, 0, n * n * sizeof(double));
    return rc;
  }
  memcpy(L->S, L->S_full, n * n * sizeof(double));
  return MHF_OK;
}

void mhf_linear_destroy(mhf_linear *L) {
  if (!L)
    return;
  impl *im = L->impl;
  if (im) {
    mhf__zsym_free(&im->zs);
    free(im->rhs);
    free(im);
  }
  mhf_modes_destroy(L->modes);
  free(L->K);
  free(L->k_damper);
  free(L->S);
  free(L->S_full);
  free(L->C);
  free(L->s_damper);
  free(L->c_damper);
  free(L->zeta_inherent);
  free(L->zeta_equivalent);
  free(L->alpha_modal);
  free(L);
}

int mhf_linear_solve(mhf_linear *L, double w, double complex *B, size_t nrhs, mhf_error *err) {
  impl *im = L->impl;
  size_t n = L->n;
  const mhf_model *m = L->model;
  double sg = w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0;
  double w2 = w * w;
  double complex *A = im->zs.A;
  /* upper triangle of -W^2 M + j W C + K + j sgn(W) S */
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i <= j; i++) {
      size_t k = i + j * n;
      A[k] = (L->K[k] - w2 * m->M[k]) + I * (w * L->C[k] + sg * L->S[k]);
    }
  double rcond = 0;
  int info = mhf__zsym_factor(&im->zs, &rcond);
  double f = w / (2.0 * M_PI);
  if (info != 0 || !(rcond >= 1e-13)) {
    if (w == 0)
      return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                           "the system matrix is singular at W = 0 (the zero-frequency bin, where "
                           "it is K): the stiffness matrix is singular, so a ground-excited "
                           "structure has no static equilibrium (is it fixed to the ground?)");
    return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                         "the system matrix is %s at f = %.9g Hz (W = %.9g rad/s, reciprocal "
                         "condition %.3g): an undamped natural frequency falls on this frequency",
                         info != 0 ? "singular" : "ill-conditioned", f, w, rcond);
  }
  if (mhf__zsym_solve(&im->zs, B, nrhs) != 0)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0, "the solve failed at f = %.9g Hz", f);
  return MHF_OK;
}

int mhf_linear_ground(mhf_linear *L, double w, double complex *Y, mhf_error *err) {
  impl *im = L->impl;
  memcpy(Y, im->rhs, L->n * sizeof(double complex));
  return mhf_linear_solve(L, w, Y, 1, err);
}
