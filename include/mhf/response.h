/* mhf/response.h - time responses of the equivalent linear system through
 * the FFT (MODEL.md 3).
 *
 * Ground excitation: the record is taken as piecewise linear between its
 * samples (as the nonlinear stepper takes it), so the response at the
 * sample instants is computed exactly for that excitation: each bin's
 * transfer is sum_m H(W + m Ws) sinc^2((W + m Ws) dt / 2) over the aliases
 * m (the principal term solved exactly with E10, the aliases by their
 * high-frequency expansion, or solved too when the highest mode is not
 * well below the sampling frequency). Free vibration from an initial state
 * uses the impulsive load M v0 + C y0 + jW M y0 and removes the jumps at
 * t = 0 analytically before the FFT.
 *
 * Zero padding: chosen from the decay of the slowest mode (inherent plus
 * equivalent damping) and the non-causal precursor of the hysteretic model;
 * the fraction of response energy that lands in the padding is reported as
 * the wrap/precursor error estimate.
 */
#ifndef MHF_RESPONSE_H
#define MHF_RESPONSE_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/freq_modal.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/record.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What a response computes; zero-initialised = defaults (the first three
 * fields keep their order: {duration, pad, dt} initialisers stay valid).
 * dofs (0-based, increasing) are the DOFs whose displacement and absolute
 * acceleration are wanted, dampers (0-based, increasing) the dampers whose
 * deformation and force are; NULL means all of them, a non-NULL pointer
 * with a count of 0 none. With the modal solver and a ground record the
 * cost follows the outputs (the ZGEMMs have one column per output); the
 * direct solver and free vibration solve for every DOF anyway. */
typedef struct mhf_response_options {
  double duration;   /* seconds of response on output; 0 = default (mhf_default_duration) */
  double pad;        /* seconds of zero padding; < 0 = automatic (0 is no padding) */
  double dt;         /* output step for free vibration (no record); 0 = automatic */
  mhf_solver solver; /* MHF_SOLVER_AUTO, _DIRECT or _MODAL (mhf/freq_modal.h) */
  const size_t *dofs;
  size_t ndofs;
  const size_t *dampers;
  size_t ndampers;
} mhf_response_options;

typedef struct mhf_response_info {
  double duration;                /* response duration on output */
  double pad_s;                   /* zero padding used, seconds */
  double padding_energy_fraction; /* share of the displacement energy in the padding */
  size_t nfft;                    /* FFT length */
  double dt;                      /* sample step */
  mhf_solver_report solver;       /* which solver ran, and its checks */
  mhf_warnings warnings;          /* of this response (padding capped, solver fell back, ...) */
} mhf_response_info;

/* The least decay rate (1/s) of the plan's undamped modes under its
 * inherent plus equivalent damping, omega (zeta_inherent +
 * zeta_equivalent): within a cluster of repeated frequencies that of the
 * least damped combination of its shapes, whatever basis the eigensolver
 * gave inside it. 0 when a mode is undamped. omega_s (or NULL): that
 * mode's frequency, rad/s. What the automatic padding and duration use. */
MHF_API double mhf_linear_decay_min(const mhf_linear *L, double *omega_s);

/* Default response duration: the record (if any) plus the time the slowest
 * mode takes to decay to 1 % (inherent plus equivalent damping), at least
 * 5 and at most 200 fundamental periods. */
MHF_API double mhf_default_duration(const mhf_linear *L, const mhf_record *rec);

/* Automatic step for free vibration: the highest natural period / 40. */
MHF_API double mhf_default_free_dt(const mhf_linear *L);

/* Response of the equivalent linear system L to the ground record rec
 * (NULL for free vibration from y0, v0; either may be NULL = zero), with
 * options opt (NULL = defaults). On success *out is a new history
 * (destroy it): y, a (absolute), d, f (equivalent linear damper forces) on
 * the output grid, and out->peaks, the maxima of the continuous response
 * between the samples (docs/linear.md: exact when E10 has no
 * hysteretic term, else interpolated). Columns not requested are NaN.
 * The solver is chosen and the modal one verified as
 * mhf_freq_solver_setup says (auto falls back to direct with a warning;
 * modal forced on an ill-conditioned basis is an error). With a ground
 * record the padding energy fraction is over the requested DOFs (the
 * requested deformations when no DOF is). info (may be NULL) receives the
 * sizes, the solver report and the warnings.
 *
 * Threads: L is only read, and every workspace is the call's own, so any
 * number of threads may run responses of one plan at once (each with its
 * own out and info). Cost: the frequency solves (nfft / 2 bins, times the
 * exactly solved aliases), one FFT per output channel; allocates. Memory
 * (ground records): the history, and when every channel's spectrum would
 * take more than 64 MB, a window accumulator of the history's size and
 * one group of bins of every channel (the larger of 64 MB and the
 * history), not the channels' whole spectra (docs/linear.md). */
MHF_API int mhf_linear_response(const mhf_linear *L, const mhf_record *rec, const double *y0,
                                const double *v0, const mhf_response_options *opt,
                                mhf_history **out, mhf_response_info *info, mhf_error *err);

/* ---- the same as plan and execute ---- */

/* A response plan: what a response depends on besides the record's
 * samples (the duration, the zero padding and FFT length, the outputs, the
 * frequency-domain solver chosen and verified, M^{-1}) for ground records
 * of npts samples at step dt (npts = 0: free vibration, dt then from
 * opt->dt or automatic). L (borrowed) must outlive it and not change while
 * it exists. The planning's warnings (padding capped, solver fell back)
 * are reported by every execution. Errors: those of the sizes (MHF_EINPUT)
 * and of the solver's setup; MHF_ENOMEM. Cost: the modal plan when the
 * modal solver is chosen (O(n^3)); allocates. */
typedef struct mhf_response_plan mhf_response_plan;
MHF_API mhf_response_plan *mhf_response_plan_create(const mhf_linear *L, size_t npts, double dt,
                                                    const mhf_response_options *opt,
                                                    mhf_error *err);

/* Execute plan P for the record rec (npts samples at dt, as planned; NULL
 * for a free-vibration plan, from y0, v0): as mhf_linear_response. The
 * plan is only read: any number of threads may execute one plan at once,
 * each with its own out and info. A record of another length or step is
 * MHF_EINPUT. Cost: the frequency solves and FFTs of one response;
 * allocates its buffers (the FFTW plans are made once per length). */
MHF_API int mhf_response_execute(const mhf_response_plan *P, const mhf_record *rec,
                                 const double *y0, const double *v0, mhf_history **out,
                                 mhf_response_info *info, mhf_error *err);

/* The record length P was planned for (0: free vibration). */
MHF_API size_t mhf_response_plan_npts(const mhf_response_plan *P);

/* NULL is harmless. */
MHF_API void mhf_response_plan_destroy(mhf_response_plan *P);

#ifdef __cplusplus
}
#endif
#endif
