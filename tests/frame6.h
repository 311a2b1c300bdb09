/* frame6.h - the six-storey frame of MODEL.md 6.2 for the tests: masses,
 * stiffness, twelve MHF dampers (two per storey) of gain g, and classical
 * damping of ratio zeta in every undamped mode (zeta = 0: none). */
#ifndef MHF_TEST_FRAME6_H
#define MHF_TEST_FRAME6_H

#include <stdio.h>

#include "mhf/modal.h"
#include "mhf/model.h"

static mhf_model *test_frame6(double g, double zeta) {
  static const double K[6][6] = {{3.223, -2.334, 0.3078, -0.0316, 0.0030, 0.0017},
                                 {-2.334, 3.655, -1.777, 0.2628, -0.0254, 0.0027},
                                 {0.3078, -1.777, 2.892, -1.605, 0.2226, -0.0209},
                                 {-0.0316, 0.2628, -1.605, 2.454, -1.263, 0.1798},
                                 {0.0030, -0.0254, 0.2226, -1.263, 2.045, -0.9818},
                                 {0.0017, 0.0027, -0.0209, 0.1798, -0.9818, 0.8178}};
  mhf_model *m = mhf_model_create(6, 12, NULL);
  if (!m)
    return NULL;
  for (size_t i = 0; i < 6; i++) {
    m->M[i + i * 6] = 2.527;
    for (size_t j = 0; j < 6; j++)
      m->K[i + j * 6] = 1e3 * K[i][j];
  }
  for (size_t s = 0; s < 6; s++)
    for (size_t k = 0; k < 2; k++) {
      mhf_damper *d = &m->dampers[2 * s + k];
      snprintf(d->name, sizeof d->name, "s%zu%c", s + 1, k ? 'b' : 'a');
      d->law = MHF_LAW_MHF;
      d->mu = 0.2;
      d->gain = g;
      double c = s == 0 ? 0.734718 : 0.794406;
      d->L[s] = c;
      if (s > 0)
        d->L[s - 1] = -c;
    }
  if (zeta > 0) {
    mhf_modes *md = mhf_modes_create(m->K, m->M, 6, NULL);
    double z[6] = {zeta, zeta, zeta, zeta, zeta, zeta};
    mhf_modes_damping(md, m->M, z, m->C, NULL);
    mhf_modes_destroy(md);
  }
  return m;
}

#endif
