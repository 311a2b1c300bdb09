/* design_impl.h - what the spectrum and the design share (src/design/).
 *
 * mhf__run: a model run exactly as `mhf run` runs a case (cli/run.c): the
 * duration (given, else mhf_default_duration of the plan without coulomb
 * dampers), the equivalent linear plan with amplitude-dependent dampers
 * and the amplitude iteration, the stepper with the case's step options.
 * The only place the design tools call the linear plan and response
 * functions (mhf_linear_create, mhf_linear_iterate, the stepper's), so
 * that a change of those interfaces touches run.c alone. */
#ifndef MHF_DESIGN_IMPL_H
#define MHF_DESIGN_IMPL_H

#include "mhf/case.h"
#include "mhf/design.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"

/* The analysis settings of a run (zero-initialised + pad = -1: defaults). */
typedef struct mhf__run_settings {
  double duration;         /* > 0: as given; else the default rule */
  mhf_linear_options lo;   /* kind, causal options (amplitude_dependent is set by mhf__run) */
  mhf_linear_iteration it; /* the coulomb iteration */
  double pad;              /* < 0: automatic */
  mhf_solver solver;
  double dt;             /* stepper step; 0 = automatic */
  int reduced;           /* reduced stepper */
  int path;              /* the full model's stepper path (mhf_stepper_options.path) */
  const double *y0, *v0; /* initial state (n each; NULL = at rest) */
  mhf_warnings *warn;    /* the runs' warnings are added here, once each (NULL: dropped) */
} mhf__run_settings;

/* The settings of a case's `analysis` section. */
void mhf__run_settings_from_case(const mhf_case *cs, mhf__run_settings *s);

/* The response duration of m under rec with settings s (the given one, or
 * mhf run's default: the plan without coulomb dampers). */
int mhf__run_duration(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s,
                      double *duration, mhf_error *err);

/* Run m under rec for `duration` by `method` (MHF_DESIGN_LINEAR or
 * MHF_DESIGN_NONLINEAR); *h a new history whose peaks are filled
 * (h->peaks: the solver's, else the rows', base shear included). */
int mhf__run(const mhf_model *m, const mhf_record *rec, const mhf__run_settings *s, double duration,
             int method, mhf_history **h, mhf_error *err);

/* zeta_equivalent[r] of m as `mhf show` reports it: the hysteretic plan
 * with the coulomb dampers of m switched off (m is changed). */
int mhf__run_zeta(mhf_model *m, size_t r, double *zeta, mhf_error *err);

#endif
