/* run.c - a model run as `mhf run` runs a case, for the spectrum and the
 * design (design_impl.h). The wrappers of the linear plan and response
 * calls live here alone. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design/design_impl.h"
#include "mhf/response.h"
#include "mhf/stepper.h"

void mhf__run_settings_from_case(const mhf_case *cs, mhf__run_settings *s) {
  memset(s, 0, sizeof *s);
  s->duration = cs->duration;
  mhf_linear_options_from_case(cs, &s->lo);
  mhf_linear_iteration_from_case(cs, &s->it);
  s->pad = cs->pad;
  s->solver = cs->solver;
  s->dt = cs->dt;
  s->reduced = cs->stepper_reduced;
  s->path = cs->stepper_path;
  s->y0 = cs->has_initial ? cs->y0 : NULL;
  s->v0 = cs->has_initial ? cs->v0 : NULL;
}

int mhf__run_duration(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s,
                      double *duration, mhf_error *err) {
  if (s->duration > 0) {
    *duration = s->duration;
    return MHF_OK;
  }
  /* the plan used for the default duration: coulomb dampers do not count */
  mhf_linear_options lo = {.kind = s->lo.kind, .coulomb_off = 1};
  mhf_linear *L = mhf_linear_create(m, &lo, err);
  if (!L)
    return err->code;
  *duration = mhf_default_duration(L, rec);
  mhf_linear_destroy(L);
  return MHF_OK;
}

/* the peaks of a history: the solver's when it found them, else the rows' */
static void fill_peaks(mhf_history *h, const mhf_model *m) {
  if (h->peaks.continuous >= 0)
    return;
  size_t n = m->n;
  double mr_small[16], *mr = n <= 16 ? mr_small : malloc(n * sizeof(double));
  if (mr)
    for (size_t i = 0; i < n; i++) {
      double v = 0.0;
      for (size_t k = 0; k < n; k++)
        v += m->M[i + k * n] * m->r[k];
      mr[i] = v;
    }
  mhf_history_sample_peaks(h, mr);
  if (mr != mr_small)
    free(mr);
}

/* w gets the text once */
static void add_unique(mhf_warnings *w, const char *text) {
  if (!w)
    return;
  for (size_t k = 0; k < w->n; k++)
    if (strcmp(w->text[k], text) == 0)
      return;
  mhf_warnings_add(w, "%s", text);
}

static int run_linear(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s,
                      double duration, mhf_history **h, mhf_error *err) {
  mhf_linear_options lo = s->lo;
  lo.amplitude_dependent = 1;
  mhf_linear *L = mhf_linear_create(m, &lo, err);
  if (!L)
    return err->code;
  mhf_response_options ro = {
      .duration = duration, .pad = s->pad, .dt = rec ? rec->dt : 0.0, .solver = s->solver};
  mhf_response_info info;
  memset(&info, 0, sizeof info);
  int rc = mhf_linear_iterate(L, rec, s->y0, s->v0, &ro, &s->it, h, &info, NULL, err);
  for (size_t k = 0; !rc && k < info.warnings.n; k++)
    add_unique(s->warn, info.warnings.text[k]);
  mhf_linear_destroy(L);
  return rc;
}

static int run_nonlinear(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s,
                         double duration, mhf_history **h, mhf_error *err) {
  mhf_stepper_options so;
  memset(&so, 0, sizeof so);
  so.dt = s->dt;
  so.reduced = s->reduced;
  so.path = s->path;
  mhf_stepper *st = mhf_stepper_create(m, &so, err);
  if (!st)
    return err->code;
  mhf_excitation ex = {rec ? rec->a : NULL, rec ? rec->npts : 0, rec ? rec->dt : 0.0};
  mhf_stepper_stats stats;
  memset(&stats, 0, sizeof stats);
  int rc = mhf_stepper_run(st, &ex, s->y0, s->v0, duration, h, &stats, err);
  mhf_stepper_destroy(st);
  if (!rc && stats.energy_balance_error > 1e-3) { /* as mhf run says it */
    char w[MHF_WARN_LEN];
    snprintf(w, sizeof w,
             "the nonlinear energy balance error is %.3g (above 1e-3): try a smaller analysis.dt",
             stats.energy_balance_error);
    add_unique(s->warn, w);
  }
  return rc;
}

int mhf__run(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s, double duration,
             int method, mhf_history **h, mhf_error *err) {
  *h = NULL;
  int rc = method == MHF_DESIGN_NONLINEAR ? run_nonlinear(m, rec, s, duration, h, err)
                                          : run_linear(m, rec, s, duration, h, err);
  if (rc)
    return rc;
  fill_peaks(*h, m);
  return MHF_OK;
}

int mhf__run_zeta(mhf_model *m, size_t r, double *zeta, mhf_error *err) {
  mhf_linear_options lo = {.kind = MHF_LINEARIZATION_HYSTERETIC, .coulomb_off = 1};
  mhf_linear *L = mhf_linear_create(m, &lo, err);
  if (!L)
    return err->code;
  *zeta = L->zeta_equivalent[r];
  mhf_linear_destroy(L);
  return MHF_OK;
}
