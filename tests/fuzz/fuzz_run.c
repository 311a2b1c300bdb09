/* fuzz_run.c - libFuzzer target: the whole `mhf run` path inside the
 * process, on tiny cases: parse the case, plan and compute the equivalent
 * linear response, plan and run the nonlinear stepper. No file is written.
 *
 * To keep each input to milliseconds the target skips (returns early on)
 * cases above a size: more than 12 DOFs or 16 dampers, more than 20000
 * record samples, output or integration grids of more than 20000 points
 * over a response cut to 2 s, padding cut to 1 s. Everything else is as
 * `mhf run` does it. Every library call must return a status; on success
 * the histories must have the announced shape.
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "mhf/case.h"
#include "mhf/linear.h"
#include "mhf/response.h"
#include "mhf/stepper.h"

#define FUZZ_MAX_N 12
#define FUZZ_MAX_ND 16
#define FUZZ_MAX_POINTS 20000.0
#define FUZZ_MAX_DURATION 2.0
#define FUZZ_MAX_PAD 1.0

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_error(int rc, const mhf_error *err) {
  if (rc == MHF_OK || err->code != rc || err->message[0] == '\0')
    __builtin_trap();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size > 16384)
    return 0;
  mhf_case *cs = NULL;
  mhf_error err;
  int rc = mhf_case_parse("fuzz.yaml", "/nonexistent-mhf-fuzz", (const char *)data, size, NULL, &cs,
                          &err);
  if (rc != MHF_OK)
    return 0;
  const mhf_model *m = cs->model;
  mhf_linear *lin = NULL;
  mhf_stepper *st = NULL;
  mhf_history *h = NULL;
  if (m->n > FUZZ_MAX_N || m->nd > FUZZ_MAX_ND ||
      (cs->record && (double)cs->record->npts > FUZZ_MAX_POINTS))
    goto done;
  double D = cs->duration > 0 ? fmin(cs->duration, FUZZ_MAX_DURATION) : FUZZ_MAX_DURATION;
  const double *y0 = cs->has_initial ? cs->y0 : NULL, *v0 = cs->has_initial ? cs->v0 : NULL;

  /* linear (E10 through the FFT) */
  lin = mhf_linear_create(m, &(mhf_linear_options){.kind = cs->linearization}, &err);
  if (!lin) {
    if (err.code == MHF_OK || err.message[0] == '\0')
      __builtin_trap();
  } else {
    double dt = cs->record ? cs->record->dt
                           : (cs->output_dt > 0 ? cs->output_dt : mhf_default_free_dt(lin));
    double pad = cs->pad >= 0 ? fmin(cs->pad, FUZZ_MAX_PAD) : FUZZ_MAX_PAD;
    if (dt > 0 && D / dt <= FUZZ_MAX_POINTS && pad / dt <= FUZZ_MAX_POINTS) {
      mhf_response_options ro = {.duration = D, .pad = pad, .dt = cs->output_dt};
      mhf_response_info info;
      rc = mhf_linear_response(lin, cs->record, y0, v0, &ro, &h, &info, &err);
      if (rc != MHF_OK)
        check_error(rc, &err);
      else if (!h || h->n != m->n || h->nd != m->nd || h->nt == 0)
        __builtin_trap();
      mhf_history_destroy(h);
      h = NULL;
    }
  }

  /* nonlinear */
  mhf_stepper_options so;
  memset(&so, 0, sizeof so);
  so.dt = cs->dt;
  so.output_dt = cs->output_dt;
  st = mhf_stepper_create(m, &so, &err);
  if (!st) {
    if (err.code == MHF_OK || err.message[0] == '\0')
      __builtin_trap();
    goto done;
  }
  mhf_excitation ex = {cs->record ? cs->record->a : NULL, cs->record ? cs->record->npts : 0,
                       cs->record ? cs->record->dt : 0.0};
  double hstep = mhf_stepper_step(st, &ex);
  if (!(hstep > 0) || D / hstep > FUZZ_MAX_POINTS)
    goto done;
  mhf_stepper_stats stats;
  memset(&stats, 0, sizeof stats);
  rc = mhf_stepper_run(st, &ex, y0, v0, D, &h, &stats, &err);
  if (rc != MHF_OK)
    check_error(rc, &err);
  else if (!h || h->n != m->n || h->nd != m->nd || h->nt == 0)
    __builtin_trap();
done:
  mhf_history_destroy(h);
  mhf_stepper_destroy(st);
  mhf_linear_destroy(lin);
  mhf_case_destroy(cs);
  return 0;
}
