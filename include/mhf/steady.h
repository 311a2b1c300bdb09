/* mhf/steady.h - nonlinear harmonic steady states.
 *
 *  - mhf_sdof_exact_steady: the exact steady state of the MHF SDOF under a
 *    harmonic base acceleration (MODEL.md 4): Y and phi from the two
 *    half-period symmetry conditions, by Newton from the equivalent linear
 *    estimate (E13).
 *  - mhf_steady_harmonic: the stepper driven by a_g = A sin(W t) until the
 *    response settles: the peak of every DOF changes by less than `tol`
 *    (relative) over each of the last 3 forcing cycles.
 */
#ifndef MHF_STEADY_H
#define MHF_STEADY_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* SDOF m y'' + m omega^2 y + mu g |P[y]| sgn(y') = -m a_g, a_g of amplitude
 * Wa at frequency W, alpha = mu g / (m omega^2). On MHF_OK, *Y is the
 * steady amplitude (displacement) and *phi the phase of the forcing at the
 * positive peak. *valid is 1 when the assumed motion holds (y' keeps its
 * sign over each half period), 0 when the device would stick inside a half
 * cycle (the formula then does not describe the motion). MHF_ENUMERIC if
 * Newton does not converge; MHF_EINPUT for alpha outside [0, 1/2) etc. */
MHF_API int mhf_sdof_exact_steady(double alpha, double omega, double W, double Wa, double *Y,
                                  double *phi, int *valid, mhf_error *err);

typedef struct mhf_steady_options {
  double tol;        /* relative peak change per cycle (default 1e-4)       */
  size_t cycles_max; /* give up after this many forcing cycles (default 3000) */
  size_t samples;    /* excitation samples per forcing cycle (default 400)   */
  double dt;         /* stepper step; 0 = T_forcing / 2000 */
} mhf_steady_options;

typedef struct mhf_steady_info {
  size_t cycles; /* forcing cycles simulated        */
  int converged; /* 1 if the criterion was met      */
  double change; /* last relative peak change       */
} mhf_steady_info;

/* Steady amplitude of each DOF (amp[n], relative displacement, absolute
 * value; divide by A for "per unit excitation") under a_g = A sin(2 pi f t)
 * along the model's r. opt may be NULL. Not converged is not an error:
 * info->converged says so (the caller reports it). */
MHF_API int mhf_steady_harmonic(const mhf_model *m, double f_hz, double A,
                                const mhf_steady_options *opt, double *amp, mhf_steady_info *info,
                                mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
