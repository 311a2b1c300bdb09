/* mhf/stochastic.h - random vibration of the equivalent linear system under
 * a stationary ground acceleration given by its PSD (docs/stochastic.md).
 *
 * For every output x with transfer function H_x(W) per unit ground
 * acceleration (E10 through mhf_linear_ground: displacements y, absolute
 * accelerations a = r - W^2 Y, damper deformations d_j = L_j Y, damper
 * forces f_j = (mhf_linear_force_extra + j sgn(W) s_j + j W c_j) d_j, base
 * shear V = r^T M a), the spectral moments
 *
 *   lambda_i = integral_-inf^inf |W|^i |H_x(W)|^2 Phi(W) dW,  i = 0, 1, 2,
 *
 * by adaptive Gauss-Kronrod (7-15) quadrature over intervals split at the
 * modes' frequencies and half-power bandwidths and at the PSD's features,
 * bisected until the error estimate |K15 - G7| summed over the intervals
 * meets the relative tolerance for every moment of every output. Then
 * rms = sqrt(lambda_0), nu = sqrt(lambda_2 / lambda_0) / pi (zero crossings
 * per second), delta = sqrt(1 - lambda_1^2 / (lambda_0 lambda_2)), and the
 * expected peak over the PSD's duration = peak factor * rms.
 *
 * Outputs are numbered y_1..y_n, a_1..a_n, d_1..d_nd, f_1..f_nd, V:
 * mhf_rvt_index gives the position.
 */
#ifndef MHF_STOCHASTIC_H
#define MHF_STOCHASTIC_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/linear.h"
#include "mhf/psd.h"
#include "mhf/record.h"
#include "mhf/stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_peak_method {
  MHF_PEAK_DER_KIUREGHIAN = 0, /* Der Kiureghian (1980), with its bandwidth correction */
  MHF_PEAK_VANMARCKE,          /* Vanmarcke (1975): the mean of his peak distribution   */
  MHF_PEAK_DAVENPORT           /* Davenport (1964)                                      */
} mhf_peak_method;

/* "der-kiureghian", "vanmarcke", "davenport" -> the method; -1 if unknown. */
MHF_API int mhf_peak_method_parse(const char *s);
MHF_API const char *mhf_peak_method_name(mhf_peak_method m);

/* The expected largest |x(t)| over a duration T divided by the rms of a
 * stationary Gaussian process with zero-crossing rate nu (1/s) and
 * bandwidth delta (docs/stochastic.md gives the formulas and their range).
 * With N = nu T:
 *  - Davenport: sqrt(2 ln N) + 0.5772 / sqrt(2 ln N);
 *  - Der Kiureghian: the same with N_e = max(2.1, 2 delta N) for
 *    delta <= 0.1, (1.63 delta^0.45 - 0.38) N for 0.1 < delta <= 0.69, N
 *    above;
 *  - Vanmarcke: integral_0^inf (1 - F(r)) dr with
 *    F(r) = (1 - e^{-r^2/2}) exp(-N (1 - e^{-sqrt(pi/2) delta^1.2 r}) / (e^{r^2/2} - 1)).
 * The asymptotic formulas need N_e > 1; below 1.33 crossings it is taken as
 * 1.33 and *clamped (may be NULL) is set to 1. NaN for nu or T not
 * positive and finite. */
MHF_API double mhf_peak_factor(mhf_peak_method m, double nu, double delta, double duration,
                               int *clamped);

typedef struct mhf_rvt_options {
  mhf_peak_method peak; /* default Der Kiureghian */
  double rel_tol;       /* target relative error of every moment; 0 = 1e-6 */
  size_t max_intervals; /* 0 = 20000 */
  int keep_spectra;     /* 1: keep the integrands at the quadrature's nodes (rvt.csv) */
} mhf_rvt_options;

typedef struct mhf_rvt {
  size_t n, nd, nout;                            /* nout = 2 n + 2 nd + 1 */
  double *lambda;                                /* nout x 3: lambda[3 k + i] */
  double *rms, *nu, *delta, *peak_factor, *peak; /* nout each */
  double ground_lambda[3]; /* moments of the ground motion itself (lambda_0 = its variance) */
  double duration;         /* the peak-factor duration used */
  mhf_peak_method peak_method;
  size_t evaluations; /* transfer-function evaluations (one linear solve each) */
  size_t intervals;   /* final quadrature intervals */
  double rel_error;   /* the largest estimated relative error over every moment */
  int converged;      /* 1 when rel_error met the tolerance */
  /* keep_spectra: the two-sided integrands |H_x|^2 Phi at nfreq increasing
   * frequencies (rad/s): spec[k * (nout + 1)] = Phi(w[k]), then the outputs */
  size_t nfreq;
  double *w, *spec;
  mhf_warnings warnings;
} mhf_rvt;

/* Index of an output: kind 0 displacement, 1 absolute acceleration, 2
 * damper deformation, 3 damper force (j = DOF or damper, 0-based), 4 base
 * shear (j ignored). */
MHF_API size_t mhf_rvt_index(const mhf_rvt *r, int kind, size_t j);

/* Spectral moments, rms, crossing rates, bandwidths and expected peaks of
 * every output of the plan L under psd (validated with mhf_psd_validate).
 * L's workspace is used: one call at a time per plan. Amplitude-dependent
 * dampers (L->n_amplitude > 0) are refused (MHF_EUNSUPPORTED). On success
 * *out is new (mhf_rvt_destroy). Errors: MHF_EINPUT (the PSD),
 * MHF_ESINGULAR (a solve), MHF_ENOMEM. A quadrature that does not meet the
 * tolerance within max_intervals is not an error: converged = 0 and a
 * warning. Cost: about 15 linear solves per interval. */
MHF_API int mhf_rvt_compute(mhf_linear *L, const mhf_psd *psd, const mhf_rvt_options *opt,
                            mhf_rvt **out, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_rvt_destroy(mhf_rvt *r);

/* ---- the Monte Carlo check (docs/stochastic.md) ---- */

/* The synthetic-motion parameters that draw stationary motions from psd
 * (envelope none, level S0; a table or record PSD as a table borrowed
 * from psd, which must outlive *out): duration and dt of the motion, seed.
 * MHF_OK, or MHF_EINPUT when psd has a cutoff above pi / dt. */
MHF_API int mhf_synthetic_from_psd(const mhf_psd *psd, double duration, double dt, uint64_t seed,
                                   mhf_synthetic *out, mhf_error *err);

typedef struct mhf_montecarlo_options {
  size_t runs;                       /* motions, seeds first_seed .. first_seed + runs - 1 (>= 2) */
  uint64_t first_seed;               /* 0 = 1 */
  int jobs;                          /* threads (each its own plans); 0 = 1 */
  int linear, nonlinear;             /* which methods run (1 = yes) */
  double dt;                         /* sample step of the motions; 0 = automatic */
  double transient;                  /* seconds discarded at the start; < 0 = automatic */
  mhf_linear_options linear_options; /* the equivalent linear system (FFT response) */
  mhf_stepper_options stepper;       /* the nonlinear stepper (progress is ignored) */
} mhf_montecarlo_options;

/* Per output (numbered as mhf_rvt: y, a, d, f, V), over the runs: the mean
 * and its standard error of the rms and of the peak |x| over the window
 * after the transient; rms[run * nout + k] and peaks[run * nout + k] those
 * of every run. */
typedef struct mhf_montecarlo_stats {
  double *rms_mean, *rms_stderr, *peak_mean, *peak_stderr; /* nout each */
  double *rms, *peaks;                                     /* runs x nout */
} mhf_montecarlo_stats;

typedef struct mhf_montecarlo {
  size_t runs, n, nd, nout;
  uint64_t first_seed;
  double dt;        /* sample step of the motions */
  double transient; /* discarded, s */
  double duration;  /* kept after the transient (the PSD's duration), s */
  int has_linear, has_nonlinear;
  mhf_montecarlo_stats linear, nonlinear;
  mhf_warnings warnings;
} mhf_montecarlo;

/* Draw opt->runs stationary motions from psd (mhf_synthetic_from_psd,
 * duration transient + psd->duration), run each through the equivalent
 * linear system (mhf_linear_response) and/or the stepper, discard the
 * transient and gather the statistics. The automatic transient is five
 * time constants 1 / (zeta omega) of the least damped mode of the
 * equivalent linear system (mhf_linear_decay_min), at most 200 s; the
 * automatic dt the largest of 0.01 s / 2^k with pi / dt at least 8 times
 * the highest natural frequency, the PSD's filter frequencies and cutoff.
 * Peaks: the solver's continuous peak (h->peaks) when it falls after the
 * transient, else the largest sample there. m is borrowed. Errors: those
 * of the plans and runs (the first one, with its run's seed), MHF_ENOMEM.
 * Cost: runs x (one FFT response + one stepper run). */
MHF_API int mhf_montecarlo_run(const mhf_model *m, const mhf_psd *psd,
                               const mhf_montecarlo_options *opt, mhf_montecarlo **out,
                               mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_montecarlo_destroy(mhf_montecarlo *mc);

#ifdef __cplusplus
}
#endif
#endif
