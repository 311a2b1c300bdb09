/* mhf/design.h - design tools on top of the analyses: response spectra of
 * the friction-damped oscillator and the gain factor that meets a target
 * (issue 21; docs/design.md).
 *
 * Both are built from one evaluation that runs a model exactly as `mhf run`
 * runs a case (the same equivalent linear plan, amplitude iteration of
 * coulomb dampers, default duration and stepper defaults), so a spectrum
 * point or a design can be checked by writing the equivalent case and
 * running it. Peaks are those of the histories (mhf_history_peaks: the
 * solver's continuous maxima when it found them). Everything here is
 * re-entrant: points and evaluations may run in parallel threads (each
 * makes its own plans).
 */
#ifndef MHF_DESIGN_H
#define MHF_DESIGN_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/case.h"
#include "mhf/error.h"
#include "mhf/linear.h"
#include "mhf/model.h"
#include "mhf/record.h"
#include "mhf/suite.h"

#ifdef __cplusplus
extern "C" {
#endif

/* methods, as bits */
#define MHF_DESIGN_LINEAR 1
#define MHF_DESIGN_NONLINEAR 2

/* ---- response spectra ------------------------------------------------ */

typedef enum mhf_spectrum_law { MHF_SPECTRUM_MHF = 0, MHF_SPECTRUM_COULOMB } mhf_spectrum_law;

/* One oscillator of a spectrum: unit mass, period T, stiffness
 * k = (2 pi / T)^2, inherent viscous ratio `damping` (c = 2 zeta omega),
 * one damper named d1 with L = [1] and mu = 1:
 *  - mhf: gain g = alpha k, so that mu g = alpha m omega^2 (MODEL.md 4);
 *  - coulomb: constant N = slip_ratio * pga (slip force per unit mass over
 *    the peak ground acceleration);
 * brace_ratio > 0 puts a connector k_b = brace_ratio k in series (E7), tau
 * an actuator lag (E6). */
typedef struct mhf_oscillator {
  double period;  /* T > 0 */
  double damping; /* inherent viscous ratio, >= 0 */
  mhf_spectrum_law law;
  double parameter;   /* alpha (mhf) or slip ratio (coulomb), >= 0 */
  double brace_ratio; /* k_b / k; 0 = rigid */
  double tau;         /* actuator time constant; 0 = none */
  double pga;         /* peak |a_g| of the record (coulomb only) */
} mhf_oscillator;

/* The oscillator's model (destroy it). NULL on failure (MHF_EINPUT for a
 * period, ratio or parameter out of range; MHF_ENOMEM). */
MHF_API mhf_model *mhf_oscillator_model(const mhf_oscillator *o, mhf_error *err);

/* `duration: record`: the record's length npts dt plus 5 periods. */
MHF_API double mhf_spectrum_duration(double period, const mhf_record *rec);

/* Peaks of one oscillator's response: sd = max |y|, psv = omega sd,
 * psa = omega^2 sd, sa = max |y'' + a_g| (true absolute acceleration),
 * force = max |f| per unit mass (the equivalent linear force on the linear
 * method, the device force on the nonlinear). */
typedef struct mhf_spectrum_value {
  double sd, psv, psa, sa, force;
} mhf_spectrum_value;

/* One (period, parameter) on one record: `methods` (MHF_DESIGN_LINEAR |
 * MHF_DESIGN_NONLINEAR) into lin and nl (either may be NULL when its method
 * is not asked). duration <= 0 = mhf_spectrum_duration. Equal to `mhf run`
 * on the case with this model, this record and analysis.duration set to
 * the duration. warn (may be NULL) gets the warnings `mhf run` would print
 * (an undamped mode the padding cannot absorb, an energy balance error
 * above 1e-3, ...), each once. Errors: those of the plans and solvers.
 * Cost: one FFT response (a few for coulomb) and one stepper run of an
 * SDOF. */
MHF_API int mhf_spectrum_point(const mhf_oscillator *o, const mhf_record *rec, double duration,
                               int methods, mhf_spectrum_value *lin, mhf_spectrum_value *nl,
                               mhf_warnings *warn, mhf_error *err);

/* One (record, intensity) of a spectrum's excitation: the one record of a
 * ground or synthetic excitation (record 0, intensity 0), or each record
 * of a suite at each of its intensities, record-major. */
typedef struct mhf_spectrum_run {
  size_t record, intensity; /* indexes into suite->records and suite->intensities */
  mhf_record *rec;          /* NULL when it could not be loaded (err says why) */
  double pga;               /* max |a_g| of rec */
  mhf_error err;            /* the load's error: the record's FILE:LINE:COL */
} mhf_spectrum_run;

/* A spectrum file (SPEC, docs/design.md): the case reader's rigour
 * (unknown keys are errors, FILE:LINE:COL). */
typedef struct mhf_spectrum_spec {
  char name[256];
  char path[MHF_RECORD_PATH_MAX]; /* the file as given */
  char unit_force[MHF_UNIT_MAX], unit_length[MHF_UNIT_MAX], unit_time[MHF_UNIT_MAX];
  mhf_excitation_kind excitation;       /* ground or synthetic (suite: see `suite`) */
  mhf_record *record;                   /* the record (a suite: its first loaded run's, or NULL) */
  mhf_synthetic synthetic;              /* when synthetic */
  double pga;                           /* max |a_g| of the record */
  mhf_suite *suite;                     /* excitation.suite (owned); NULL for ground or synthetic */
  char suite_path[MHF_RECORD_PATH_MAX]; /* the suite file, relative to the SPEC file resolved */
  mhf_spectrum_run *runs; /* nruns (owned): 1, or nrecords x nintensities of the suite */
  size_t nruns;
  double *periods; /* nperiods, increasing (owned) */
  size_t nperiods;
  int periods_log; /* 1: {from, to, count} log-spaced; 0: a list */
  double periods_from, periods_to;
  double damping;       /* default 0.05 */
  mhf_spectrum_law law; /* default mhf */
  double *params;       /* nparams alpha or slip ratios (owned) */
  size_t nparams;
  double brace_ratio, tau; /* default 0 */
  int methods;             /* MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR (default both) */
  double duration;         /* seconds; 0 = record (mhf_spectrum_duration) */
} mhf_spectrum_spec;

/* Read a SPEC file; records resolve as in a case (the file's folder, then
 * opt's folders). `excitation.suite` reads the suite file (mhf/suite.h;
 * relative to the SPEC file) and loads each record at each intensity as
 * `mhf suite` does (mhf_suite_record_load: the suite's folder, then opt's
 * folders); a record that cannot be loaded is not an error of the spec: its
 * runs keep the error (runs[j].rec NULL, runs[j].err), as the suite runner
 * makes its runs error rows. On success *out owns a new spec. */
MHF_API int mhf_spectrum_read(const char *path, const mhf_case_options *opt,
                              mhf_spectrum_spec **out, mhf_error *err);
/* The same from text; name stands for the file, dir for its folder. */
MHF_API int mhf_spectrum_parse(const char *name, const char *dir, const char *text, size_t len,
                               const mhf_case_options *opt, mhf_spectrum_spec **out,
                               mhf_error *err);
/* NULL is harmless. */
MHF_API void mhf_spectrum_destroy(mhf_spectrum_spec *s);

/* The oscillator of point (period k, parameter q) of a spec on its record
 * (run 0). */
MHF_API void mhf_spectrum_oscillator(const mhf_spectrum_spec *s, size_t k, size_t q,
                                     mhf_oscillator *o);
/* The same on run j (its record's pga: the coulomb slip force). */
MHF_API void mhf_spectrum_run_oscillator(const mhf_spectrum_spec *s, size_t j, size_t k, size_t q,
                                         mhf_oscillator *o);

/* ---- gain design ------------------------------------------------------- */

typedef enum mhf_target_key {
  MHF_TARGET_Y = 0,      /* y<k>: peak displacement of DOF k           */
  MHF_TARGET_DRIFT,      /* drift: largest peak interstorey drift ratio */
  MHF_TARGET_A,          /* a<k>: peak absolute acceleration of DOF k  */
  MHF_TARGET_BASE_SHEAR, /* base_shear: max |r^T M a_abs|              */
  MHF_TARGET_ZETA        /* zeta<r>: equivalent viscous ratio of mode r (mhf show) */
} mhf_target_key;

typedef struct mhf_design_target {
  mhf_target_key key;
  size_t index;  /* 0-based DOF (y, a) or mode (zeta) */
  double value;  /* > 0 */
  char name[32]; /* as written: "drift", "y6", "zeta1" */
} mhf_design_target;

/* Parse KEY=VALUE for a model of n DOFs. MHF_EUSAGE with a message. */
MHF_API int mhf_design_target_parse(const char *s, size_t n, mhf_design_target *t, mhf_error *err);

typedef enum mhf_distribution {
  MHF_DISTRIBUTION_AS_GIVEN = 0, /* the case's gains                                */
  MHF_DISTRIBUTION_UNIFORM,      /* one gain for all: their mean (1 if all are 0)   */
  MHF_DISTRIBUTION_STIFFNESS     /* g_i proportional to L_i K L_i^T, same mean      */
} mhf_distribution;

/* The shape g_i(1) of the gains of the MHF dampers (0 for the others): the
 * design's gains are scale * shape. MHF_EINPUT when the model has no MHF
 * damper, or as-given with every MHF gain zero. */
MHF_API int mhf_design_shape(const mhf_model *m, mhf_distribution d, double *shape, mhf_error *err);

/* The scale at which every MHF damper locks: mu_i count_i scale shape_i
 * reaches the stiffness the structure offers along its row,
 * L_i K L_i^T / |L_i|^4 (alpha = 1 for an SDOF: it never slips). The top of
 * the search interval. 0 when no damper has a shape. */
MHF_API double mhf_design_lock_scale(const mhf_model *m, const double *shape);

/* What a design varies and what it measures. The case is borrowed: its
 * model (gains replaced by scale * shape), record and analysis settings
 * (duration, linearization, coulomb iteration, padding, solver, stepper)
 * are used as `mhf run` uses them. */
typedef struct mhf_design_problem {
  const mhf_case *cs;
  const double *shape;          /* nd (mhf_design_shape) */
  const double *storey_heights; /* n, for drifts; NULL = none (drift then refused) */
  mhf_design_target target;
  /* A suite of records (mhf design --suite): nrecords > 0 replaces the
   * case's record by these (each loaded at the design's intensity) and
   * every peak of a response by its median over them, elementwise per DOF,
   * storey and damper as `mhf suite`'s statistics (the sample median; the
   * drift target is the largest storey's median). duration > 0 is every
   * run's duration (the suite's `duration`); 0: the case's rule per
   * record, as mhf_suite_duration. */
  const mhf_record *const *records;
  size_t nrecords;
  double duration;
} mhf_design_problem;

/* The peaks at one scale by one method (mhf_design_response_create). */
typedef struct mhf_design_response {
  size_t n, nd;
  double *y, *a, *d, *f; /* n, n, nd, nd */
  double *drift;         /* n ratios (storey k: y_k - y_{k-1} over h_k), 0 without heights */
  double base_shear;
  double zeta;  /* equivalent ratio of the target's mode (zeta targets) */
  double value; /* the target's quantity; NaN where it has none (zeta, nonlinear) */
} mhf_design_response;

MHF_API mhf_design_response *mhf_design_response_create(size_t n, size_t nd, mhf_error *err);
MHF_API void mhf_design_response_destroy(mhf_design_response *r);

/* Run the case with the gains scale * shape by one method
 * (MHF_DESIGN_LINEAR or MHF_DESIGN_NONLINEAR) and fill r. Drifts come from
 * the rows of the history (the peaks in mhf_peaks are per DOF). */
MHF_API int mhf_design_evaluate(const mhf_design_problem *p, double scale, int method,
                                mhf_design_response *r, mhf_error *err);

typedef struct mhf_design_result {
  double scale;              /* the design's factor (NaN when infeasible) */
  double achieved_linear;    /* the target's quantity at scale, linear    */
  double achieved_nonlinear; /* and nonlinear (NaN for zeta targets)      */
  int feasible;
  double reachable[2];   /* [lo, hi] of the quantity over the scan of [0, lock]: linear (the
                                stepper's when a nonlinear design cannot reach the target on
                                the linear estimate) */
  double lock_scale;     /* mhf_design_lock_scale                     */
  int evaluations;       /* responses computed                        */
  int monotone;          /* 0: the scan saw the quantity turn (the smallest scale is given) */
  int met_at_zero;       /* 1: met with scale 0 (no damping needed)   */
  double tolerance_met;  /* |nonlinear - value| / value reached by a nonlinear design */
  mhf_warnings warnings; /* of the runs at the design's factor, as mhf run would print them */
} mhf_design_result;

/* The smallest scale in [0, lock] at which the target is met: for y, a,
 * drift and base_shear the quantity falls to the value (<= value), for
 * zeta it rises to it. method MHF_DESIGN_LINEAR: a scan of 0 and 24
 * log-spaced scales over [1e-4 lock, lock], then a bracketed root search
 * (Illinois false position) in the first bracket, to 1e-7 relative;
 * MHF_DESIGN_NONLINEAR: from the linear design, secant steps on the
 * stepper's quantity (bracketed once a bracket is found) until it meets the
 * value within 0.05 % (0.5 % at worst, after 16 runs: tolerance_met says).
 * An unreachable target is not an error: feasible 0, reachable set. */
MHF_API int mhf_design_solve(const mhf_design_problem *p, int method, mhf_design_result *res,
                             mhf_error *err);

/* The case file text with the gains of the dampers replaced by gains[j]
 * (MHF dampers with a shape only; each `gain:` value is spliced in place,
 * comments and layout kept) and a relative record path replaced by
 * record_path (NULL = keep). *out is malloc'd text. MHF_EINPUT when the
 * text is not the case's (a damper without a gain). */
MHF_API int mhf_design_case_text(const char *name, const char *text, size_t len, const mhf_model *m,
                                 const double *shape, const double *gains, const char *record_path,
                                 char **out, size_t *outlen, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
