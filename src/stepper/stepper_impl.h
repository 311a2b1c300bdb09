/* stepper_impl.h - internal hooks of the time-stepper, for the unit tests.
 * Not part of the public API. */
#ifndef MHF_STEPPER_IMPL_H
#define MHF_STEPPER_IMPL_H

#include <stddef.h>

#include "mhf/stepper.h"

/* Called after every step with the state at its end: time t, per damper
 * the deformation rate, the average force over the step (all devices),
 * the capacity mu N count over the step (its bound for rigid friction)
 * and whether the damper was stuck at the end. Arrays of length nd. */
typedef void (*mhf__stepper_observer)(void *ctx, double t, const double *rate, const double *favg,
                                      const double *cap, const signed char *stuck);

/* Install (fn != NULL) or remove an observer. Costs O(nd) per step while set. */
void mhf__stepper_set_observer(mhf_stepper *s, mhf__stepper_observer fn, void *ctx);

/* Lower the iteration limits of the friction (relay) solves, so that a test
 * can provoke the "did not converge" error: at most max_iterations - 1
 * active-set iterations (then projected Gauss-Seidel) and max_sweeps sweeps
 * of it; 0 keeps a limit at its default. */
void mhf__stepper_set_relay_limits(mhf_stepper *s, size_t max_iterations, size_t max_sweeps);

/* Run every step through the generic body (generic != 0) instead of the
 * copies compiled per size, every member of a group on its own instead of
 * each run of twins once, never the quick step nor the reuse of a full
 * step's bounds, and the dense products where the step matrices are
 * diagonal, so that a test can check the two give the same bits. */
void mhf__stepper_set_generic(mhf_stepper *s, int generic);

/* A reduced stepper whose basis spans the whole model runs the full
 * model's stepper (the same answer); keep != 0 runs the reduced
 * coordinates even then, so that a test can check they give the full
 * model's answer. No effect on a full-model stepper. */
void mhf__stepper_set_keep_reduced(mhf_stepper *s, int keep);

/* A full model's stepper in the model's own coordinates, never the modal
 * form (mhf_stepper_create's choice otherwise), so that a test can compare
 * the two; and whether a stepper runs the modal form. */
mhf_stepper *mhf__stepper_create_original(const mhf_model *m, const mhf_stepper_options *opt,
                                          mhf_error *err);
int mhf__stepper_modal_form(const mhf_stepper *s);

#endif
