/* mhf/element.h - one damper driven by a prescribed deformation history
 * (MODEL.md section 2: E2-E7; the `mhf element` command and describing
 * functions).
 *
 * The element evaluates exactly the same law code as the time-stepper
 * (src/stepper/stepper_law.c: each law's contact force, the n_min floor, the
 * actuator lag E6, the prior-peak operator E4 and the connector return map
 * E7), so the two cannot disagree.
 *
 * Between two calls the deformation is taken either linear in time
 * (mhf_element_step: the rate is the secant slope, so local peaks can only
 * be at the given samples) or cubic Hermite from the values and rates at
 * both ends (mhf_element_step_cubic: peaks inside the interval are located
 * on the cubic, E4). Forces are totals over `count` devices and follow the
 * sign convention of E1 (f has the sign of delta' while sliding).
 *
 * While a rigid friction device is stuck (zero rate) its force is
 * set-valued (E2); with a prescribed deformation nothing selects a value,
 * so the element keeps the last force, clipped to the current capacity.
 */
#ifndef MHF_ELEMENT_H
#define MHF_ELEMENT_H

#include "mhf/export.h"

#include "mhf/error.h"
#include "mhf/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mhf_element mhf_element;

typedef struct mhf_element_state {
  double t;      /* time of the state                                       */
  double delta;  /* deformation (total: brace + device)                     */
  double rate;   /* deformation rate at t (the secant slope for linear steps) */
  double f;      /* force of all `count` devices                            */
  double N;      /* contact force of one device                             */
  double P;      /* prior local peak P[delta] (E4)                          */
  double z;      /* slip of the device (connector only; delta for rigid)    */
  double energy; /* energy dissipated since the reset (all devices)         */
  int stuck;     /* 1 if the device did not slip during the last step       */
} mhf_element_state;

/* Create an element for damper d (copied; d->L is not used). Any law.
 * NULL on failure (err filled: MHF_EINPUT for invalid parameters,
 * MHF_EUNSUPPORTED for a viscous damper with a connector). The element
 * starts as after mhf_element_reset(e, 0, 0). Cost O(1). */
MHF_API mhf_element *mhf_element_create(const mhf_damper *d, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_element_destroy(mhf_element *e);

/* Restart at t = 0 with deformation delta0 and rate rate0. Same rule as
 * the stepper: a zero initial rate makes t = 0 a local extremum, so
 * P = delta0; otherwise P = 0 (the device was at rest before). N starts at
 * its command (the actuator is settled); a connector starts as if delta
 * had grown monotonically from 0 to delta0. Returns MHF_OK or MHF_EINPUT
 * (non-finite values). */
MHF_API int mhf_element_reset(mhf_element *e, double delta0, double rate0);

/* Advance to time t > current time with deformation delta, linear in
 * between. out (may be NULL) receives the new state. MHF_OK, or MHF_EINPUT
 * when t does not increase or a value is not finite (state unchanged). */
MHF_API int mhf_element_step(mhf_element *e, double t, double delta, mhf_element_state *out);

/* As mhf_element_step with the deformation a cubic Hermite between the
 * current (delta, rate) and (delta, rate) given here: peaks inside the
 * interval are located on the cubic and P takes the located value. */
MHF_API int mhf_element_step_cubic(mhf_element *e, double t, double delta, double rate,
                                   mhf_element_state *out);

/* The current state. */
MHF_API void mhf_element_get(const mhf_element *e, mhf_element_state *out);

#ifdef __cplusplus
}
#endif
#endif
