/* mhf/stepper.h - the nonlinear time-stepper (MODEL.md sections 1-2).
 *
 * Integrates E1 with the damper laws E2-E7 (set-valued stick-slip friction,
 * MHF / Reid / Coulomb / viscous / off, actuator lag, connector
 * flexibility), under piecewise-linear ground acceleration or in free
 * vibration from an initial state. Plan/execute: mhf_stepper_create does
 * every allocation and factorisation; mhf_stepper_run allocates only the
 * output history, before its loop, and nothing inside it.
 */
#ifndef MHF_STEPPER_H
#define MHF_STEPPER_H

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mhf_stepper mhf_stepper;

typedef struct mhf_stepper_options {
  double dt;        /* integration step; 0 = automatic (record step, highest mode, braces) */
  double output_dt; /* output spacing; 0 = the record step, or the integration step without one */
} mhf_stepper_options;

/* Ground acceleration samples a_g(k dt), piecewise linear, zero after the
 * last sample. npts == 0 (or ag == NULL) means free vibration. */
typedef struct mhf_excitation {
  const double *ag;
  size_t npts;
  double dt;
} mhf_excitation;

typedef struct mhf_stepper_stats {
  double dt_step;               /* integration step used                     */
  size_t steps;                 /* steps taken                               */
  double *energy_dissipated;    /* nd, caller-allocated or NULL: per damper  */
  double *stick_fraction;       /* nd, caller-allocated or NULL: fraction of time stuck */
  double energy_input;          /* work of the ground load (plus initial energy) */
  double energy_kinetic;        /* at the end                                */
  double energy_strain;         /* at the end (structure and braces)         */
  double energy_inherent;       /* dissipated by C                           */
  double energy_dampers;        /* dissipated by all dampers                 */
  double energy_balance_error;  /* |input - (kin + strain + inherent + dampers)| / input */
} mhf_stepper_stats;

/* Plan a stepper for model m (borrowed; must outlive the stepper).
 * opt may be NULL for defaults. NULL on failure, err filled. */
mhf_stepper *mhf_stepper_create(const mhf_model *m, const mhf_stepper_options *opt,
                                mhf_error *err);

/* NULL is harmless. */
void mhf_stepper_destroy(mhf_stepper *s);

/* Integration step the stepper will use with this excitation. */
double mhf_stepper_step(const mhf_stepper *s, const mhf_excitation *ex);

/* Run from initial displacement y0 and velocity v0 (length n each; NULL =
 * zero) for `duration` seconds. On success *out is a new history on the
 * output grid (destroy it) and stats (may be NULL) is filled.
 * Errors: MHF_ENUMERIC (friction solve did not converge: names time and
 * damper), MHF_ENOMEM. */
int mhf_stepper_run(mhf_stepper *s, const mhf_excitation *ex, const double *y0, const double *v0,
                    double duration, mhf_history **out, mhf_stepper_stats *stats, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
