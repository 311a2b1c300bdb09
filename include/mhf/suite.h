/* mhf/suite.h - record suites: one case under many records and intensities,
 * per-run peaks and RMS values, their statistics and the normalised
 * criteria of the structural-control benchmarks (Ohtori et al. 2004).
 * docs/suites.md is the specification of the file and the outputs.
 *
 * The pieces, in the order a driver uses them:
 *  - mhf_suite_read: the suite file (YAML, the case reader's rigour:
 *    unknown keys are errors, every error FILE:LINE:COL);
 *  - mhf_suite_methods: the runs of one (record, intensity): the baseline
 *    and the case, by method;
 *  - mhf_suite_plan_create: the plans one worker needs (linear plans and
 *    steppers of the case and of the baseline); one per thread;
 *  - mhf_suite_record_load, mhf_suite_duration, mhf_suite_run: one run;
 *  - mhf_suite_statistics, mhf_suite_criteria: the summaries.
 * Nothing here prints, exits or keeps global state; a plan is used by one
 * thread at a time, and a run's result depends only on its inputs (not on
 * which plan or thread computed it, nor on the runs before it).
 */
#ifndef MHF_SUITE_H
#define MHF_SUITE_H

#include "mhf/export.h"

#include <stddef.h>
#include <stdint.h>

#include "mhf/case.h"
#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/record.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MHF_SUITE_NAME_MAX 128

/* One record of a suite: a file (read when its runs start, so that a
 * missing or malformed record is an error of its runs, not of the suite)
 * or a synthetic motion. */
typedef struct mhf_suite_record {
  char name[MHF_SUITE_NAME_MAX];    /* unique; [A-Za-z0-9._+-], not starting with '.' */
  int synthetic;                    /* 1: generated from synth */
  char record[MHF_RECORD_PATH_MAX]; /* the file as written (searched like mhf run's) */
  mhf_record_options opt;           /* format, dt, scale (0 = 1), column */
  mhf_synthetic synth;              /* synthetic: the parameters */
  const char *where;                /* the file that defines it (the suite or its CSV) */
  long line, col;                   /* where in that file */
} mhf_suite_record;

typedef enum mhf_suite_baseline {
  MHF_SUITE_BASELINE_UNCONTROLLED = 0, /* the case without its dampers (linear, exact) */
  MHF_SUITE_BASELINE_NONE,             /* no baseline: criteria but J11 are left out */
  MHF_SUITE_BASELINE_CASE              /* another case file, run with the case's methods */
} mhf_suite_baseline;

typedef struct mhf_suite {
  char name[MHF_SUITE_NAME_MAX];       /* `name`, else the suite file's stem */
  char path[MHF_RECORD_PATH_MAX];      /* the suite file as given */
  char dir[MHF_RECORD_PATH_MAX];       /* its folder (records are searched there first) */
  char case_path[MHF_RECORD_PATH_MAX]; /* the case, relative to the suite's folder resolved */
  long line_case, col_case;            /* where `case` is */
  mhf_suite_baseline baseline;
  char baseline_path[MHF_RECORD_PATH_MAX]; /* MHF_SUITE_BASELINE_CASE: its file */
  long line_baseline;
  char records_csv[MHF_RECORD_PATH_MAX]; /* `records` given as a CSV file ("" otherwise) */
  mhf_suite_record *records;
  size_t nrecords;
  double *intensities; /* multipliers of every record's scale (default [1]) */
  size_t nintensities;
  double duration;        /* > 0: the response duration of every run; 0 = per record */
  double *storey_heights; /* criteria.storey_heights (NULL when absent) */
  size_t nheights;
  long line_heights, col_heights;
  double gravity; /* criteria.gravity; 0 when absent */
} mhf_suite;

/* Read and check a suite file (records are not read: mhf_suite_record_load
 * does that per run). On success *out owns a new suite. Errors: MHF_EIO
 * (cannot open the file or its records CSV), MHF_EINPUT with
 * file:line:col, MHF_ENOMEM. */
MHF_API int mhf_suite_read(const char *path, mhf_suite **out, mhf_error *err);
/* NULL is harmless. */
MHF_API void mhf_suite_destroy(mhf_suite *s);
/* Check the suite against its case (the number of storey heights is the
 * number of DOFs). MHF_OK or MHF_EINPUT at the suite's line. */
MHF_API int mhf_suite_check(const mhf_suite *s, const mhf_case *cs, mhf_error *err);

/* ---- methods ---- */

/* What a run computes: the baseline or the case, linear or nonlinear. */
typedef enum mhf_suite_method {
  MHF_SUITE_BASELINE = 0,       /* the uncontrolled structure, linear ("baseline") */
  MHF_SUITE_BASELINE_LINEAR,    /* a baseline case file, linear ("baseline_linear") */
  MHF_SUITE_BASELINE_NONLINEAR, /* a baseline case file, nonlinear ("baseline_nonlinear") */
  MHF_SUITE_LINEAR,             /* the case, linear ("linear") */
  MHF_SUITE_NONLINEAR           /* the case, nonlinear ("nonlinear") */
} mhf_suite_method;
#define MHF_SUITE_NMETHODS 5
/* The method's name in suite.csv and suite.json. */
MHF_API const char *mhf_suite_method_name(mhf_suite_method m);
/* The runs of one (record, intensity), in output order, into out (at most
 * MHF_SUITE_NMETHODS): the baseline's first, then the case's; `linear` and
 * `nonlinear` say which methods of the case are asked for. Returns how
 * many. */
MHF_API size_t mhf_suite_methods(const mhf_suite *s, int linear, int nonlinear,
                                 mhf_suite_method *out);
/* The baseline run a run of the case is compared with (criteria), or -1
 * when there is none (baseline none, or m is itself a baseline). */
MHF_API int mhf_suite_baseline_of(const mhf_suite *s, mhf_suite_method m);

/* ---- the values of a run ---- */

/* Keys of the per-run values, in suite.json's order. */
typedef enum mhf_suite_key {
  MHF_SUITE_DISPLACEMENT = 0, /* n: peak |y_i| */
  MHF_SUITE_ACCELERATION,     /* n: peak |a_i| (absolute) */
  MHF_SUITE_DEFORMATION,      /* nd: peak |d_j| */
  MHF_SUITE_FORCE,            /* nd: peak |f_j| */
  MHF_SUITE_BASE_SHEAR,       /* 1: peak |r^T M a(t)| */
  MHF_SUITE_DRIFT             /* n (with storey heights, else 0): peak |y_k - y_(k-1)| / h_k */
} mhf_suite_key;
#define MHF_SUITE_NKEYS 6
/* suite.json's name of a key ("displacement", ...). */
MHF_API const char *mhf_suite_key_name(mhf_suite_key k);

/* Where each key's values sit in a run's value vector (peaks and RMS
 * alike): key k at off[k], len[k] entries; nv in all. */
typedef struct mhf_suite_layout {
  size_t n, nd;
  size_t off[MHF_SUITE_NKEYS], len[MHF_SUITE_NKEYS];
  size_t nv;
} mhf_suite_layout;
MHF_API void mhf_suite_layout_make(mhf_suite_layout *lay, size_t n, size_t nd, int drifts);

/* ---- runs ---- */

/* What one worker needs: plans of the case and of the baseline, built once
 * and reused run after run. One plan per thread. */
typedef struct mhf_suite_plan mhf_suite_plan;

/* Plan the runs of suite s on case cs (and baseline case bcs when the
 * suite's baseline is a case file, else NULL). All borrowed: they must
 * outlive the plan. `linear`/`nonlinear` as for mhf_suite_methods. NULL
 * on failure (err filled: the case's plans could not be made). */
MHF_API mhf_suite_plan *mhf_suite_plan_create(const mhf_suite *s, const mhf_case *cs,
                                              const mhf_case *bcs, int linear, int nonlinear,
                                              mhf_error *err);
/* NULL is harmless. */
MHF_API void mhf_suite_plan_destroy(mhf_suite_plan *p);
/* The plan's value layout. */
MHF_API const mhf_suite_layout *mhf_suite_plan_layout(const mhf_suite_plan *p);
/* The seismic weight's r^T M r of the case (J11 divides by gravity times it). */
MHF_API double mhf_suite_plan_rmr(const mhf_suite_plan *p);

/* Load record k of the suite at intensity multiplier x: the file found as
 * mhf run finds it (the suite's folder, then dirs[0..ndirs-1]) and read
 * with scale * x, or the synthetic motion with pga * x. On failure *out is
 * NULL and err holds the record's FILE:LINE:COL (or the suite's line for
 * a record that cannot be found). */
MHF_API int mhf_suite_record_load(const mhf_suite *s, size_t k, double x, const char *const *dirs,
                                  size_t ndirs, mhf_record **out, mhf_error *err);

/* The response duration of every run of record rec: the suite's
 * `duration`, else the case's analysis.duration, else the record's length
 * plus the tail mhf run's default duration adds (mhf_default_duration with
 * the case's coulomb dampers left out). */
MHF_API int mhf_suite_duration(mhf_suite_plan *p, const mhf_record *rec, double *duration,
                               mhf_error *err);

/* One run: method m under record rec for `duration`, computed as `mhf run`
 * computes the case (the same plans, options and defaults). peak and rms
 * (layout nv each) receive the maxima of the absolute values (the
 * solver's continuous peaks: mhf_history_peaks) and sqrt((1/T) int_0^T
 * x^2 dt) (trapezoid over the history's rows, T its span). Warnings are
 * appended to warn (may be NULL). hist (may be NULL) receives the history
 * (the caller destroys it). Errors are those of the solvers; a result that
 * is not finite is MHF_ENUMERIC. */
MHF_API int mhf_suite_run(mhf_suite_plan *p, mhf_suite_method m, const mhf_record *rec,
                          double duration, double *peak, double *rms, mhf_warnings *warn,
                          mhf_history **hist, mhf_error *err);

/* A 64-bit FNV-1a hash of len bytes, continuing from h (start with
 * MHF_SUITE_HASH_SEED): what --resume and the shards compare. */
#define MHF_SUITE_HASH_SEED 14695981039346656037ull
MHF_API uint64_t mhf_suite_hash(uint64_t h, const void *data, size_t len);
/* The hash of one run's inputs: the case (and baseline case) files' bytes
 * as given by case_hash, the record's samples, step and the intensity, the
 * method, the duration and the mhf version. */
MHF_API uint64_t mhf_suite_run_hash(uint64_t case_hash, const mhf_record *rec, double intensity,
                                    mhf_suite_method m, double duration);

/* ---- summaries ---- */

/* Statistics of count values (the runs that succeeded). */
typedef struct mhf_suite_stat {
  size_t count;
  double median;  /* the sample median (mean of the middle two for an even count) */
  double log_std; /* sample standard deviation of ln(x), count - 1; NaN when count < 2 or
                     a value is <= 0 */
  double mean, min, max;
} mhf_suite_stat;
/* scratch: count doubles (the values are sorted there). NaN fields when
 * count is 0. */
MHF_API void mhf_suite_statistics(const double *x, size_t count, double *scratch,
                                  mhf_suite_stat *out);

/* Criteria of one run against its baseline run (Ohtori et al. 2004), into
 * J[MHF_SUITE_NJ] in the order J1 J2 J3 J4 J5 J6 J11 J12:
 *   J1 max_k drift_k / max_k drift_k(base)   J4 the same with RMS values
 *   J2 max_i |a_i| / max_i |a_i|(base)       J5 the same with RMS values
 *   J3 V / V(base)                           J6 the same with RMS values
 *   J11 max_j |f_j| / W, W = gravity r^T M r (weight; NaN when gravity 0)
 *   J12 max_j |d_j| / max_i |y_i|(base)
 * base_peak/base_rms NULL (no baseline): only J11. A criterion whose
 * inputs are absent (drifts without heights) is NaN. */
#define MHF_SUITE_NJ 8
MHF_API const char *mhf_suite_criterion_name(size_t j);
MHF_API void mhf_suite_criteria(const mhf_suite_layout *lay, const double *peak, const double *rms,
                                const double *base_peak, const double *base_rms, double weight,
                                double *J);

#ifdef __cplusplus
}
#endif
#endif
