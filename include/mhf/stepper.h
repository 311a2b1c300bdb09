/* mhf/stepper.h - the nonlinear time-stepper (MODEL.md sections 1-2).
 *
 * Integrates E1 with the damper laws E2-E7 (set-valued stick-slip friction,
 * MHF / Reid / Coulomb / viscous / off, actuator lag, connector
 * flexibility), under piecewise-linear ground acceleration or in free
 * vibration from an initial state. Plan/execute: mhf_stepper_create does
 * every allocation and factorisation; mhf_stepper_run allocates only the
 * output history, before its loop, and nothing inside it.
 *
 * Method (docs/stepper.md): trapezoidal rule (average acceleration) for
 * the linear part, damper forces as average forces over the step solving a
 * relay problem (set-valued friction, no regularisation), peaks located by
 * cubic Hermite interpolation with the impulse split there, exact lag and
 * return map. Second order; cost per step O(n^2 + n nu + nu^2), nu = number
 * of friction units (dampers with parallel rows L are merged into one).
 *
 * Conventions of a run:
 *  - a_g is piecewise linear between samples and zero after the last one
 *    (a jump there if the last sample is not zero).
 *  - Initial prior peak (E4): a damper whose initial rate L v0 is zero has
 *    P = L y0 (t = 0 is then the latest zero of its rate); otherwise P = 0
 *    (it was at rest before). N starts at its command (actuator settled).
 *    A connector starts as if delta had grown monotonically from 0 to L y0.
 *  - History: y, a = y'' + r a_g from equilibrium (stuck dampers carry the
 *    reaction that keeps their acceleration zero), d = L y, f = force of
 *    all `count` devices (+L^T f on the left of E1; opposes the motion),
 *    N per device, P. Dampers with parallel rows share a stuck reaction in
 *    proportion to their capacities (only the total is determined).
 *  - Energies use the trapezoidal rule on the instantaneous powers (input,
 *    inherent damping, viscous dampers) and the work of the average step
 *    forces (friction) or of the return map (connectors), so the balance
 *    error measures the integration error, not a tautology.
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

/* Plan a stepper for model m (borrowed; must outlive the stepper and not
 * change meanwhile). opt may be NULL for defaults. Validates the model
 * (mhf_model_validate). NULL on failure, err filled; MHF_EUNSUPPORTED for a
 * viscous damper with a connector (a Maxwell element). Cost O(n^3 + nd n). */
mhf_stepper *mhf_stepper_create(const mhf_model *m, const mhf_stepper_options *opt,
                                mhf_error *err);

/* NULL is harmless. */
void mhf_stepper_destroy(mhf_stepper *s);

/* Integration step the stepper will use with this excitation: opt->dt if
 * given (reduced to divide the output spacing), otherwise the largest
 * sub-multiple of the record step (or of output_dt) not above T_min / 20,
 * T_min the shortest period of (K + sum count k_b L^T L, M). The output
 * spacing is output_dt, else the record step, else the step. Returns 0 if
 * no step can be chosen (no stiffness, no record, no dt). */
double mhf_stepper_step(const mhf_stepper *s, const mhf_excitation *ex);

/* Run from initial displacement y0 and velocity v0 (length n each; NULL =
 * zero) for `duration` seconds. On success *out is a new history on the
 * output grid (destroy it) and stats (may be NULL) is filled; outputs are
 * at k * spacing for k = 0 .. floor(duration / spacing).
 * Errors: MHF_EINPUT (non-finite state or record, record dt <= 0, no step
 * can be chosen), MHF_ESINGULAR (step matrix), MHF_ENUMERIC (friction solve
 * did not converge: names time and damper), MHF_ENOMEM. On error *out is
 * NULL. Not thread-safe on one stepper (it holds the run state); use one
 * stepper per thread. */
int mhf_stepper_run(mhf_stepper *s, const mhf_excitation *ex, const double *y0, const double *v0,
                    double duration, mhf_history **out, mhf_stepper_stats *stats, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
