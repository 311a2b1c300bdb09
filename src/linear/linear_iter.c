/* linear_iter.c - the amplitude iteration of amplitude-dependent dampers
 * and the precursor of the non-causal hysteretic model (MODEL.md 3; see
 * mhf/linear_iter.h). */
#include "mhf/linear_iter.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/describe.h"
#include "mhf/response.h"

/* the continuous peaks of every damper's deformation */
static void deformation_peaks(const mhf_history *h, double *pk) {
  mhf_history_peaks(h, NULL, NULL, pk, NULL);
}

/* one response of the iteration; its warnings appended to acc */
static int respond(const mhf_linear *L, const mhf_record *rec, const double *y0, const double *v0,
                   const mhf_response_options *opt, mhf_history **out, mhf_response_info *info,
                   mhf_warnings *acc, mhf_error *err) {
  int rc = mhf_linear_response(L, rec, y0, v0, opt, out, info, err);
  for (size_t k = 0; k < info->warnings.n; k++)
    mhf_warnings_add(acc, "%s", info->warnings.text[k]);
  return rc;
}

int mhf_linear_iterate(mhf_linear *L, const mhf_record *rec, const double *y0, const double *v0,
                       const mhf_response_options *opt, const mhf_linear_iteration *it,
                       mhf_history **out, mhf_response_info *info, mhf_linear_iteration_info *ii,
                       mhf_error *err) {
  *out = NULL;
  mhf_linear_iteration o = {0.65, 1e-4, 50, 0.5};
  if (it) {
    if (it->amplitude_ratio != 0)
      o.amplitude_ratio = it->amplitude_ratio;
    if (it->tol != 0)
      o.tol = it->tol;
    if (it->max_iter != 0)
      o.max_iter = it->max_iter;
    if (it->relax != 0)
      o.relax = it->relax;
  }
  if (!(o.amplitude_ratio > 0) || !isfinite(o.amplitude_ratio) || !(o.tol > 0) ||
      !isfinite(o.tol) || o.max_iter < 1 || !(o.relax > 0 && o.relax <= 1))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "amplitude iteration: amplitude_ratio and tol must be > 0, max_iter >= 1 "
                         "and relax in (0, 1]");
  mhf_linear_iteration_info loc = {0, 1, 0.0, 0};
  if (!ii)
    ii = &loc;
  *ii = loc;
  if (L->kind == MHF_LINEARIZATION_CAUSAL && !(rec && rec->npts > 0))
    return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                         "the causal linearization is implemented for ground excitation only, not "
                         "for free vibration from an initial state (use hysteretic or viscous)");
  if (L->n_amplitude == 0)
    return mhf_linear_response(L, rec, y0, v0, opt, out, info, err);
  /* the iteration needs every damper's deformation: the caller's options
   * with all dampers (more columns than asked for, not fewer) */
  mhf_response_options rq = {0, -1, 0, MHF_SOLVER_AUTO, NULL, 0, NULL, 0};
  if (opt) {
    rq = *opt;
    rq.dampers = NULL;
    rq.ndampers = 0;
  }
  mhf_response_info iloc;
  mhf_response_info *inf = info ? info : &iloc;
  mhf_warnings acc;
  acc.n = 0;

  size_t nd = L->nd;
  const mhf_model *m = L->model;
  double *a = calloc(3 * nd, sizeof(double));
  if (!a)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the amplitude iteration");
  double *pk = a + nd, *tg = a + 2 * nd;
  mhf_history *h = NULL;
  /* step 0: the amplitude-dependent dampers absent */
  for (size_t j = 0; j < nd; j++)
    if (L->amplitude_dependent[j]) {
      L->k_damper[j] = 0.0;
      L->s_damper[j] = 0.0;
      L->amplitude[j] = 0.0;
    }
  int rc = mhf_linear_assemble(L, err);
  if (!rc)
    rc = respond(L, rec, y0, v0, &rq, &h, inf, &acc, err);
  if (rc)
    goto done;
  deformation_peaks(h, pk);
  for (size_t j = 0; j < nd; j++)
    a[j] = o.amplitude_ratio * pk[j];
  ii->converged = 0;
  for (int k = 1; k <= o.max_iter; k++) {
    mhf_history_destroy(h);
    h = NULL;
    if ((rc = mhf_linear_set_amplitudes(L, a, err)))
      goto done;
    if ((rc = respond(L, rec, y0, v0, &rq, &h, inf, &acc, err)))
      goto done;
    ii->iterations = k;
    deformation_peaks(h, pk);
    double change = 0.0, amax = 0.0;
    for (size_t j = 0; j < nd; j++)
      if (L->amplitude_dependent[j])
        amax = fmax(amax, a[j]);
    for (size_t j = 0; j < nd; j++) {
      if (!L->amplitude_dependent[j])
        continue;
      tg[j] = o.amplitude_ratio * pk[j];
      /* relative to the damper's own amplitude; a damper that stopped
       * (locked, a -> 0) is measured against the largest one instead */
      double ref = fmax(a[j], 1e-9 * amax);
      change = fmax(change, ref > 0 ? fabs(tg[j] - a[j]) / ref : 0.0);
    }
    ii->change = change;
    if (change <= o.tol) {
      ii->converged = 1;
      break;
    }
    for (size_t j = 0; j < nd; j++) {
      if (!L->amplitude_dependent[j])
        continue;
      if (a[j] > 0 && tg[j] > 0)
        a[j] = exp((1 - o.relax) * log(a[j]) + o.relax * log(tg[j]));
      else
        a[j] = (1 - o.relax) * a[j] + o.relax * tg[j];
    }
  }
  for (size_t j = 0; j < nd; j++)
    if (L->amplitude_dependent[j] && L->locked[j]) {
      ii->locked++;
      mhf_warnings_add(&acc,
                       "damper %s: its linear equivalent locks (effective amplitude %.3g): the "
                       "device barely slips, and the linear model holds it with the cap of "
                       "1e6 times the structure's stiffness along it",
                       m->dampers[j].name, L->amplitude[j]);
    }
  if (!ii->converged)
    mhf_warnings_add(&acc,
                     "the amplitude iteration of the amplitude-dependent dampers did NOT converge "
                     "in %d iterations (last relative change %.3g, tol %.3g): the linear result "
                     "is the last iterate and may be off; raise analysis.coulomb.max_iter or "
                     "lower relax",
                     ii->iterations, ii->change, o.tol);
  *out = h;
  h = NULL;
done:
  inf->warnings = acc; /* every response's, then the iteration's */
  mhf_history_destroy(h);
  free(a);
  return rc;
}

int mhf_linear_precursor(const mhf_linear *L, const mhf_record *rec,
                         const mhf_response_options *opt, double lead, double *fraction,
                         double *lead_used, mhf_error *err) {
  if (!rec || rec->npts == 0)
    return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                         "the precursor is measured under a ground record (there is none)");
  if (!(lead >= 0) || !isfinite(lead))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "precursor: the lead must be >= 0");
  if (lead == 0) {
    double s = mhf_linear_decay_min(L, NULL); /* (repeated frequencies included) */
    lead = isfinite(s) && s > 0 ? fmin(log(1e5) / s, 100.0) : 100.0;
  }
  /* clamped before the conversion (a tiny dt); the record then refuses it */
  double nlead_d = ceil(lead / rec->dt);
  size_t nlead = nlead_d > MHF_RECORD_NPTS_MAX ? (size_t)MHF_RECORD_NPTS_MAX + 1 : (size_t)nlead_d;
  mhf_record *r2 = mhf_record_create(rec->npts + nlead, rec->dt, err);
  if (!r2)
    return err ? err->code : MHF_ENOMEM;
  memcpy(r2->a + nlead, rec->a, rec->npts * sizeof(double));
  mhf_response_options o = {0, -1, 0, MHF_SOLVER_AUTO, NULL, 0, NULL, 0};
  if (opt)
    o = *opt;
  o.duration =
      (o.duration > 0 ? o.duration : mhf_default_duration(L, rec)) + (double)nlead * rec->dt;
  mhf_history *h = NULL;
  int rc = mhf_linear_response(L, r2, NULL, NULL, &o, &h, NULL, err);
  mhf_record_destroy(r2);
  if (rc)
    return rc;
  double pre = 0.0, all = 0.0;
  for (size_t k = 0; k < h->nt; k++)
    for (size_t i = 0; i < h->n; i++) {
      double v = fabs(h->y[k * h->n + i]);
      all = fmax(all, v);
      if (k < nlead)
        pre = fmax(pre, v);
    }
  mhf_history_destroy(h);
  *fraction = all > 0 ? pre / all : 0.0;
  if (lead_used)
    *lead_used = (double)nlead * rec->dt;
  return MHF_OK;
}
