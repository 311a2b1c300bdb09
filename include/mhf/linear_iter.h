/* mhf/linear_iter.h - running the equivalent linear analysis: the
 * amplitude iteration of amplitude-dependent dampers (passive Coulomb
 * friction, n_min floors) and the non-causal precursor of the hysteretic
 * model (MODEL.md 3; docs/linearization.md).
 *
 * A Coulomb damper's describing function is j 4 mu N / (pi d0) (rigid) or
 * the elastic-perfectly-plastic loop behind a brace (mhf/describe.h): it
 * depends on the amplitude d0. Under a transient there is no single d0, so
 * the usual engineering choice is an effective amplitude d_eff = ratio *
 * peak |delta| (ratio ~ 0.65: the "equivalent harmonic amplitude" of a
 * random response). The iteration:
 *   0. responses with the amplitude-dependent dampers absent give d_eff;
 *   1. equivalents at d_eff (mhf_linear_set_amplitudes), response, peaks;
 *   2. change = max_j |ratio * peak_j - d_eff_j| / d_eff_j; stop if <= tol;
 *   3. d_eff_j <- d_eff_j^(1 - relax) (ratio * peak_j)^relax  (relaxation
 *      in the logarithm, so a locking damper, d_eff -> 0, converges
 *      geometrically to the lock cap of mhf_linear_set_amplitudes);
 *   repeat up to max_iter times. Non-convergence is not an error: the last
 *   iterate is returned, ii->converged is 0 and a warning that says so
 *   is added to info->warnings.
 * The peaks are those of the continuous response (mhf_history_peaks).
 */
#ifndef MHF_LINEAR_ITER_H
#define MHF_LINEAR_ITER_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/record.h"
#include "mhf/response.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mhf_linear_iteration {
  double amplitude_ratio; /* d_eff / peak; 0 = 0.65 */
  double tol;             /* relative change of d_eff; 0 = 1e-4 */
  int max_iter;           /* 0 = 50 */
  double relax;           /* in (0, 1]; 0 = 0.5 */
} mhf_linear_iteration;

typedef struct mhf_linear_iteration_info {
  int iterations; /* responses after the start (0: nothing depended on the amplitude) */
  int converged;  /* 1 when the change fell to tol (or nothing to iterate) */
  double change;  /* last change */
  size_t locked;  /* dampers whose equivalent sits at the lock cap */
} mhf_linear_iteration_info;

/* The linear time response of plan L (mhf_linear_response's arguments),
 * iterating the amplitude-dependent dampers as above when L has any
 * (L->n_amplitude > 0); otherwise exactly one mhf_linear_response. While
 * iterating every damper's deformation is computed (the peaks are
 * needed), so *out may hold more damper columns than opt asked for. `it`,
 * `info` and `ii` may be NULL; info receives the last response's sizes
 * and solver report and the warnings of every response. On return L holds
 * the equivalents of the returned response (L is changed: not while other
 * threads use it). MHF_EUNSUPPORTED for the causal linearization without
 * a record (free vibration), MHF_EINPUT for options out of range; else the
 * errors of mhf_linear_response. Cost: (iterations + 1) responses. */
MHF_API int mhf_linear_iterate(mhf_linear *L, const mhf_record *rec, const double *y0,
                               const double *v0, const mhf_response_options *opt,
                               const mhf_linear_iteration *it, mhf_history **out,
                               mhf_response_info *info, mhf_linear_iteration_info *ii,
                               mhf_error *err);

/* The non-causal precursor under ground record rec: the record is delayed
 * by `lead` seconds (0 = ln(1e5) / sigma_min, the time the slowest mode
 * takes to decay to 1e-5, at most 100 s) and
 *   *fraction = max_{i, t < lead} |y_i(t)| / max_{i, t} |y_i(t)|,
 * the share of the peak displacement that arrives before the excitation
 * (0 for a causal model, up to the wrap-around of the FFT tail). The
 * equivalents of L are used as they are (iterate first for coulomb).
 * *lead_used (may be NULL) gets the delay. MHF_EUNSUPPORTED without a
 * record. Cost: one response of length record + lead. */
MHF_API int mhf_linear_precursor(const mhf_linear *L, const mhf_record *rec,
                                 const mhf_response_options *opt, double lead, double *fraction,
                                 double *lead_used, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
