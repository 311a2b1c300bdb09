/* test_stepper_util.h - models and helpers shared by the stepper tests
 * (built from the numbers in MODEL.md, independently of the case parser). */
#ifndef MHF_TEST_STEPPER_UTIL_H
#define MHF_TEST_STEPPER_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "base/la.h"
#include "mhf/model.h"
#include "mhf/stepper.h"

#define TPI 6.283185307179586476925

static inline void die_err(const char *what, const mhf_error *e) {
  printf("FAIL: %s: %s\n", what, e->message);
  exit(1);
}

/* SDOF m = 1, omega = 2 pi, one damper of law `law` with L = 1 (MODEL.md 4). */
static inline mhf_model *sdof_model(mhf_law law, double mu, double gain) {
  mhf_error e;
  mhf_model *m = mhf_model_create(1, 1, &e);
  if (!m)
    die_err("model", &e);
  m->M[0] = 1.0;
  m->K[0] = TPI * TPI;
  mhf_damper *d = &m->dampers[0];
  snprintf(d->name, sizeof d->name, "d1");
  d->law = law;
  d->mu = mu;
  d->gain = gain;
  d->L[0] = 1.0;
  d->count = 1;
  return m;
}

/* Six-storey frame of MODEL.md 6.2: two identical MHF dampers per storey
 * (pairs = 1) or one damper of count 2 per storey (pairs = 0); modal
 * damping zeta in every mode. */
static inline mhf_model *frame_model(double g, int pairs, double zeta) {
  static const double Ku[6][6] = {{3.223, -2.334, 0.3078, -0.0316, 0.0030, 0.0017},
                                  {0, 3.655, -1.777, 0.2628, -0.0254, 0.0027},
                                  {0, 0, 2.892, -1.605, 0.2226, -0.0209},
                                  {0, 0, 0, 2.454, -1.263, 0.1798},
                                  {0, 0, 0, 0, 2.045, -0.9818},
                                  {0, 0, 0, 0, 0, 0.8178}};
  size_t n = 6, nd = pairs ? 12 : 6;
  mhf_error e;
  mhf_model *m = mhf_model_create(n, nd, &e);
  if (!m)
    die_err("model", &e);
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 2.527;
    for (size_t j = i; j < n; j++) {
      m->K[i + j * n] = 1e3 * Ku[i][j];
      m->K[j + i * n] = 1e3 * Ku[i][j];
    }
  }
  /* C = M Phi diag(2 zeta w) Phi^T M */
  double w2[6], Phi[36];
  if (mhf__eig_sym(m->K, m->M, n, w2, Phi)) {
    printf("FAIL: eig\n");
    exit(1);
  }
  double MP[36];
  for (size_t i = 0; i < n; i++)
    for (size_t r = 0; r < n; r++) {
      double s = 0;
      for (size_t k = 0; k < n; k++)
        s += m->M[i + k * n] * Phi[k + r * n];
      MP[i + r * n] = s;
    }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double s = 0;
      for (size_t r = 0; r < n; r++)
        s += MP[i + r * n] * 2 * zeta * sqrt(w2[r]) * MP[j + r * n];
      m->C[i + j * n] = s;
    }
  for (size_t k = 0; k < nd; k++) {
    size_t st = pairs ? k / 2 : k; /* storey 0..5 */
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "s%zu%s", st + 1, pairs ? (k % 2 ? "b" : "a") : "");
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = g;
    d->count = pairs ? 1 : 2;
    double c = st == 0 ? 0.734718 : 0.794406;
    d->L[st] = c;
    if (st > 0)
      d->L[st - 1] = -c;
  }
  return m;
}

/* A synthetic ground motion: a decaying sum of sines (cm/s^2 with amp ~ 300). */
static inline double *synthetic_motion(size_t npts, double dt, double amp) {
  double *a = malloc(npts * sizeof(double));
  for (size_t k = 0; k < npts; k++) {
    double t = (double)k * dt;
    double env = (1 - exp(-t / 0.5)) * exp(-t / 6.0);
    a[k] = amp * env *
           (0.6 * sin(TPI * 1.3 * t) + 0.5 * sin(TPI * 2.9 * t + 0.7) +
            0.4 * sin(TPI * 4.7 * t + 1.9) + 0.3 * sin(TPI * 7.9 * t + 0.3));
  }
  return a;
}

/* Read a single-column record; NULL if missing. */
static inline double *read_column(const char *path, size_t *npts) {
  FILE *f = fopen(path, "r");
  if (!f)
    return NULL;
  size_t cap = 1024, nn = 0;
  double *a = malloc(cap * sizeof(double)), v;
  while (fscanf(f, "%lf", &v) == 1) {
    if (nn == cap)
      a = realloc(a, (cap *= 2) * sizeof(double));
    a[nn++] = v;
  }
  fclose(f);
  *npts = nn;
  return a;
}

#endif
