/* mhf/describe.h - describing functions of the damper elements (MODEL.md
 * 2-3: E2-E8), the bridge between the nonlinear laws and the equivalent
 * linear system.
 *
 * Drive one damper with delta(t) = d0 sin(W t) until its response is
 * periodic and take the first harmonic of its force:
 *
 *   f(t) ~ d0 (k' sin(W t) + k'' cos(W t)),   k = k' + j k''
 *   k'  = (1 / (pi d0)) int_0^{2 pi} f sin(theta) dtheta
 *   k'' = (1 / (pi d0)) int_0^{2 pi} f cos(theta) dtheta = E_cycle / (pi d0^2)
 *
 * so that in the frequency domain the damper is F = k Delta (for W > 0;
 * conj(k) for W < 0). Forces are totals over `count` devices.
 *
 * Closed forms of the steady state (mhf_describe_closed):
 *  - ideal MHF (rigid, any tau): j 4 mu g / pi (E8). The lag has no effect
 *    in steady harmonic motion (|P| = d0 is constant, E6 settles).
 *  - Reid, rigid, no lag: j 2 mu e / pi; with n_min, j (4 mu / (pi d0))
 *    (n_min u + e d0 (1 - u^2) / 2), u = min(1, n_min / (e d0)).
 *  - Coulomb, rigid: j 4 mu N / (pi d0).
 *  - viscous: j W c.
 *  - MHF or Coulomb behind a brace (E7, any tau): the elastic-perfectly-
 *    plastic loop of stiffness k_b and yield c = mu N (MHF: N = g d0, so
 *    the ratio rho = c / (k_b d0) = mu g / k_b does not depend on d0):
 *      rho >= 1 (k_b <= mu g for MHF): k = k_b (the brace never slips in
 *               steady state; no dissipation),
 *      rho <  1: k' = (k_b / pi) (t - sin(t) cos(t)), cos(t) = 1 - 2 rho,
 *                k'' = (4 / pi) k_b rho (1 - rho) = E_cycle / (pi d0^2).
 *    It tends to j 4 c / (pi d0) as k_b -> infinity.
 *  - n_min: N = max(law's N, n_min) in the formulas above.
 * There is none for Reid behind a brace or with a lag (the lag then acts
 * within each cycle, and the describing function depends on W tau).
 */
#ifndef MHF_DESCRIBE_H
#define MHF_DESCRIBE_H

#include "mhf/export.h"

#include <complex.h>
#include <stddef.h>

#include "mhf/error.h"
#include "mhf/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Properties of a damper's steady-state describing function (bit flags). */
enum {
  MHF_DESCRIBE_CLOSED = 1,    /* mhf_describe_closed knows it                   */
  MHF_DESCRIBE_AMPLITUDE = 2, /* it depends on d0 (coulomb, n_min > 0)           */
  MHF_DESCRIBE_RATE = 4       /* it depends on W (viscous; Reid with a lag)      */
};

/* The flags above for damper d. */
MHF_API int mhf_describe_flags(const mhf_damper *d);

/* Numerical describing function: drives the element (mhf/element.h, the
 * law code of the stepper) with delta = amplitude sin(2 pi freq_hz t),
 * the rate given analytically and peaks located on the cubic
 * (mhf_element_step_cubic), settles for 3 cycles plus 40 tau, then
 * integrates one cycle by the trapezoidal rule on a grid that puts every
 * reversal in the middle of a step (so the jumps of a rigid friction force
 * cost O(h^2)). `samples` is the number of steps of the measured cycle
 * (0 = 32766; rounded up to 2 mod 4). Accuracy with the default: about
 * h^2 |jump of df/dtheta| / (8 pi d0), h = 2 pi / samples, per kink of the
 * loop (the start of slip behind a brace): below 1e-8 of |k| for rigid
 * devices, up to 1e-7 of |k| for k_b = 1000 mu g.
 * Errors: MHF_EINPUT (freq or amplitude not finite and > 0, damper
 * parameters invalid, or tau so long against the period that settling
 * would take more than 1e5 cycles), MHF_EUNSUPPORTED (viscous with a
 * brace). Cost O(samples + 256 (3 + 40 tau freq)) element steps. */
MHF_API int mhf_describe(const mhf_damper *d, double freq_hz, double amplitude, double complex *k,
                         mhf_error *err);
MHF_API int mhf_describe_n(const mhf_damper *d, double freq_hz, double amplitude, size_t samples,
                           double complex *k, mhf_error *err);

/* Closed-form steady-state describing function (the list above).
 * MHF_EUNSUPPORTED when there is none (see mhf_describe_flags), MHF_EINPUT
 * for a non-positive amplitude or frequency (the frequency matters only
 * for viscous dampers). Cost O(1). */
MHF_API int mhf_describe_closed(const mhf_damper *d, double freq_hz, double amplitude,
                                double complex *k, mhf_error *err);

/* The elastic-perfectly-plastic element under delta = d0 sin(W t) in
 * steady state: stiffness kb (0 = rigid), yield force c >= 0, d0 > 0. */
MHF_API double complex mhf_describe_epp(double kb, double c, double d0);

#ifdef __cplusplus
}
#endif
#endif
