/* peaks.h - the continuous peaks of a linear time response (mhf_peaks of
 * mhf/history.h), found between the output samples.
 *
 * When the model the linear method solves has a state-space form (no
 * hysteretic term: S = 0, so E10 is M y'' + C y' + K y = -M r a_g), the
 * response between samples is exact: the record read piecewise linear as
 * the FFT response reads it, the state [y; y'] is advanced segment by
 * segment with the exact transition of that input (a matrix exponential of
 * the augmented system), at sub-steps short enough (omega_max h <= 0.2)
 * that the cubic Hermite of each output's value and exact derivative finds
 * the maximum to about 1e-6 relative. Damper forces with a hysteretic part
 * (s_j > 0) and models with S != 0 have no state-space form: their peaks
 * are refined by the cubic through four samples around each sampled
 * extremum (error O((omega dt)^4)).
 */
#ifndef MHF_RESPONSE_PEAKS_H
#define MHF_RESPONSE_PEAKS_H

#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/record.h"

/* Fill h->peaks (continuous = 1) for the response h of plan L to the
 * ground record rec (NULL: free vibration from y0, v0, either NULL =
 * zero). Columns of h that are NaN (not requested) keep NaN peaks. Cost:
 * O(nt (n + nd)) for the interpolation; for the exact refinement
 * O(nt q n (n + nd)) with q sub-steps per sample. MHF_OK or MHF_ENOMEM. */
int mhf__linear_peaks(const mhf_linear *L, const mhf_record *rec, const double *y0,
                      const double *v0, mhf_history *h, mhf_error *err);

#endif
