/* spectrum.c - response spectra of the friction-damped oscillator
 * (mhf/design.h; docs/design.md): the oscillator's model and one
 * (period, parameter) point on one record by the equivalent linear system
 * and by the stepper, each run as `mhf run` runs the equivalent SDOF case
 * (design_impl.h). Statistics across records are a separate step: a point
 * depends on one record only. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design/design_impl.h"

mhf_model *mhf_oscillator_model(const mhf_oscillator *o, mhf_error *err) {
  if (!(o->period > 0) || !isfinite(o->period) || !(o->damping >= 0) || !isfinite(o->damping) ||
      !(o->parameter >= 0) || !isfinite(o->parameter) || !(o->brace_ratio >= 0) ||
      !isfinite(o->brace_ratio) || !(o->tau >= 0) || !isfinite(o->tau) ||
      (o->law == MHF_SPECTRUM_COULOMB && (!(o->pga >= 0) || !isfinite(o->pga)))) {
    mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                  "oscillator out of range: period %g, damping %g, parameter %g, brace ratio %g, "
                  "tau %g",
                  o->period, o->damping, o->parameter, o->brace_ratio, o->tau);
    return NULL;
  }
  mhf_model *m = mhf_model_create(1, 1, err);
  if (!m)
    return NULL;
  double w = 2.0 * M_PI / o->period, k = w * w;
  m->M[0] = 1.0;
  m->K[0] = k;
  m->C[0] = 2.0 * o->damping * w;
  mhf_damper *d = &m->dampers[0];
  snprintf(d->name, sizeof d->name, "d1");
  d->L[0] = 1.0;
  d->count = 1.0;
  d->mu = 1.0;
  if (o->law == MHF_SPECTRUM_COULOMB) {
    d->law = MHF_LAW_COULOMB;
    d->gain = o->parameter * o->pga;
  } else {
    d->law = MHF_LAW_MHF;
    d->gain = o->parameter * k;
  }
  d->tau = o->tau;
  d->brace_stiffness = o->brace_ratio * k;
  return m;
}

double mhf_spectrum_duration(double period, const mhf_record *rec) {
  return (rec ? (double)rec->npts * rec->dt : 0.0) + 5.0 * period;
}

static void value_of(const mhf_history *h, double w, mhf_spectrum_value *v) {
  double y, a, d, f;
  mhf_history_peaks(h, &y, &a, &d, &f);
  v->sd = y;
  v->psv = w * y;
  v->psa = w * w * y;
  v->sa = a;
  v->force = f; /* unit mass */
}

int mhf_spectrum_point(const mhf_oscillator *o, const mhf_record *rec, double duration, int methods,
                       mhf_spectrum_value *lin, mhf_spectrum_value *nl, mhf_warnings *warn,
                       mhf_error *err) {
  mhf_error_clear(err);
  mhf_model *m = mhf_oscillator_model(o, err);
  if (!m)
    return err->code;
  mhf__run_settings s;
  memset(&s, 0, sizeof s);
  s.pad = -1.0;
  s.warn = warn;
  s.duration = duration > 0 ? duration : mhf_spectrum_duration(o->period, rec);
  double w = 2.0 * M_PI / o->period;
  int rc = MHF_OK;
  for (int method = MHF_DESIGN_LINEAR; method <= MHF_DESIGN_NONLINEAR && !rc; method <<= 1) {
    mhf_spectrum_value *v = method == MHF_DESIGN_LINEAR ? lin : nl;
    if (!(methods & method) || !v)
      continue;
    mhf_history *h = NULL;
    rc = mhf__run(m, rec, &s, s.duration, method, &h, err);
    if (!rc)
      value_of(h, w, v);
    mhf_history_destroy(h);
  }
  mhf_model_destroy(m);
  return rc;
}

void mhf_spectrum_oscillator(const mhf_spectrum_spec *s, size_t k, size_t q, mhf_oscillator *o) {
  mhf_spectrum_run_oscillator(s, 0, k, q, o);
}

void mhf_spectrum_run_oscillator(const mhf_spectrum_spec *s, size_t j, size_t k, size_t q,
                                 mhf_oscillator *o) {
  memset(o, 0, sizeof *o);
  o->period = s->periods[k];
  o->damping = s->damping;
  o->law = s->law;
  o->parameter = s->params[q];
  o->brace_ratio = s->brace_ratio;
  o->tau = s->tau;
  o->pga = j < s->nruns ? s->runs[j].pga : s->pga;
}
