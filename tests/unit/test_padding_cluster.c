/* test_padding_cluster.c - the automatic zero padding of the linear time
 * response with repeated undamped frequencies (src/response/response.c,
 * cluster_sigma). A ring of four masses with dampers on two opposite ones
 * has a repeated pair whose combination with nodes at both dampers is
 * undamped; which basis the eigensolver gives inside the pair is its
 * choice. Rotated inside the pair, every member is damped, and a padding
 * taken from the members' own rates would be finite and silent while the
 * undamped combination wraps around. The least damped combination must be
 * found whatever the basis: the warning is given and the padding stays of
 * the record's order, in the eigensolver's basis and in rotated ones. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/linear.h"
#include "mhf/model.h"
#include "mhf/response.h"

static mhf_model *ring4(void) {
  mhf_error e;
  mhf_model *m = mhf_model_create(4, 2, &e);
  if (!m)
    return NULL;
  for (size_t i = 0; i < 4; i++) {
    m->M[i + i * 4] = 1.0;
    m->K[i + i * 4] = 1050.0;
    size_t j = (i + 1) % 4;
    m->K[i + j * 4] = m->K[j + i * 4] = -500.0;
    m->r[i] = 1.0 / (double)(i + 1); /* excites the undamped combination */
  }
  for (size_t k = 0; k < 2; k++) {
    mhf_damper *d = &m->dampers[k];
    snprintf(d->name, sizeof d->name, "d%zu", k);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = 90.0;
    d->count = 1;
    d->L[2 * k] = 1.0; /* masses 1 and 3 */
  }
  return m;
}

static int warned(const mhf_warnings *w) {
  for (size_t i = 0; i < w->n; i++)
    if (strstr(w->text[i], "least damped mode (5.157") || strstr(w->text[i], "the mode at 5.157"))
      return 1;
  return 0;
}

int main(void) {
  size_t npts = 1000;
  double *ag = malloc(npts * sizeof(double));
  for (size_t k = 0; k < npts; k++)
    ag[k] = 100.0 * sin(0.07 * (double)k) * exp(-0.002 * (double)k);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = npts;
  rec.dt = 0.01;
  rec.a = ag;
  double angles[] = {0.0, 0.3, 0.785398163397448, 1.2};
  for (size_t t = 0; t < sizeof angles / sizeof angles[0]; t++) {
    mhf_model *m = ring4();
    mhf_error e;
    mhf_linear *L = m ? mhf_linear_create(m, NULL, &e) : NULL;
    if (!L) {
      check_true("ring of four: plan", 0);
      return mhf_test_summary();
    }
    /* the repeated pair: omega^2 = 1050 (modes 2 and 3, ascending) */
    int pair =
        fabs(L->modes->omega2[1] - 1050.0) < 1e-9 && fabs(L->modes->omega2[2] - 1050.0) < 1e-9;
    double c = cos(angles[t]), s = sin(angles[t]);
    double *p1 = L->modes->Phi + 4, *p2 = L->modes->Phi + 8;
    for (size_t i = 0; i < 4; i++) { /* rotate inside the pair (still M-orthonormal) */
      double a = p1[i], b = p2[i];
      p1[i] = c * a + s * b;
      p2[i] = -s * a + c * b;
    }
    int rc = mhf_linear_assemble(L, &e); /* the modal ratios in the rotated basis */
    mhf_response_options o = {.duration = 0.0, .pad = -1.0, .dt = 0.0};
    mhf_history *h = NULL;
    mhf_response_info info;
    rc = rc ? rc : mhf_linear_response(L, &rec, NULL, NULL, &o, &h, &info, &e);
    char what[240];
    snprintf(what, sizeof what,
             "ring of four, basis rotated by %.3g rad inside the repeated pair: the undamped "
             "combination warned of, padding of the record's order (%.4g s)",
             angles[t], rc ? -1.0 : info.pad_s);
    check_true(what, pair && rc == 0 && warned(&info.warnings) && info.pad_s < 1000.0);
    mhf_history_destroy(h);
    mhf_linear_destroy(L);
    mhf_model_destroy(m);
  }
  free(ag);
  return mhf_test_summary();
}
