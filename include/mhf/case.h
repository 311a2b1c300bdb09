/* mhf/case.h - YAML case files (libfyaml) -> a model, an excitation and
 * the analysis settings. Every key is documented in docs/case-format.md.
 *
 * Unknown keys are errors (with a "did you mean" when one is close), and
 * every error names the file, line and column. Relative paths (records,
 * Matrix Market files of `{matrix_market: FILE}` matrices) start at the
 * case file's folder; an error inside a Matrix Market file names that
 * file, its line and column. `structure: {chain: ...}` builds a shear
 * chain's M and K.
 */
#ifndef MHF_CASE_H
#define MHF_CASE_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"
#include "mhf/model.h"
#include "mhf/psd.h"
#include "mhf/record.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_excitation_kind {
  MHF_EXCITATION_NONE = 0,  /* free vibration from `initial`   */
  MHF_EXCITATION_GROUND,    /* a record file                   */
  MHF_EXCITATION_SYNTHETIC, /* generated (mhf_record_synthetic) */
  MHF_EXCITATION_PSD        /* a stationary process given by its PSD (mhf/psd.h; `mhf rvt`) */
} mhf_excitation_kind;

#define MHF_UNIT_MAX 32

typedef struct mhf_case {
  char name[256];
  char path[MHF_RECORD_PATH_MAX]; /* the case file as given          */
  char dir[MHF_RECORD_PATH_MAX];  /* its folder                       */
  char unit_force[MHF_UNIT_MAX], unit_length[MHF_UNIT_MAX], unit_time[MHF_UNIT_MAX];
  mhf_model *model; /* owned */

  mhf_excitation_kind excitation;
  mhf_record *record;      /* ground acceleration in case units (owned); NULL for free vibration */
  mhf_synthetic synthetic; /* the parameters, when excitation is synthetic */
  mhf_psd psd;             /* excitation psd (its table owned; a record PSD's record is cs->record);
                  a synthetic table model's table lives here too */

  int has_initial;
  double *y0, *v0; /* n each, zero when absent (owned) */

  double duration; /* analysis.duration; 0 = default (mhf_case_default_duration) */
  mhf_linearization linearization;
  double pad;       /* seconds of zero padding; < 0 = auto */
  double dt;        /* analysis.dt (stepper step); 0 = auto */
  double output_dt; /* analysis.output_dt; 0 = default */
  mhf_solver solver;

  /* where things were written, for errors found after parsing */
  long line_mass, line_stiffness, line_damping, line_dampers, line_excitation, line_analysis;

  /* analysis.coulomb: the amplitude iteration of amplitude-dependent
   * dampers (coulomb, n_min > 0) in the linear analysis; 0 = default
   * (mhf/linear_iter.h) */
  double coulomb_amplitude_ratio; /* effective amplitude / peak (0.65) */
  double coulomb_tol;             /* relative change of the amplitudes (1e-4) */
  double coulomb_max_iter;        /* whole number (50) */
  double coulomb_relax;           /* in (0, 1] (0.5) */
  /* analysis.causal: the causal linearization (mhf/linear.h) */
  double causal_reference_hz; /* 0 = the fundamental frequency */
  double causal_cutoff_ratio; /* eps / W_r (0.1) */
  /* analysis.stepper: 1 = reduced (Ritz) nonlinear stepper, 0 = full (default) */
  int stepper_reduced;
  /* analysis.stepper dense / sparse: the path of the full model's stepper,
   * as mhf_stepper_options.path: 1 dense, 2 sparse, 0 (auto) for full */
  int stepper_path;
  /* analysis.outputs: the outputs to compute and write; has_outputs 0 =
   * every one. 0-based, increasing (owned; non-NULL when has_outputs). */
  int has_outputs;
  size_t *out_dofs, nout_dofs;
  size_t *out_dampers, nout_dampers;
} mhf_case;

typedef struct mhf_case_options {
  const char *const
      *record_dirs; /* extra record folders, searched in order after the case folder */
  size_t nrecord_dirs;
  /* 1: the excitation is checked (keys, values, direction) but its record
   * is neither looked for nor read or generated: cs->record stays NULL. For
   * callers that replace the excitation (record suites, mhf/suite.h). */
  int skip_record;
} mhf_case_options;

/* Read and validate a case file. On success *out owns a new case.
 * Errors: MHF_EIO (cannot open the case or a record), MHF_EINPUT (with
 * file:line:col), MHF_ENOMEM. */
MHF_API int mhf_case_read(const char *path, const mhf_case_options *opt, mhf_case **out,
                          mhf_error *err);

/* The same from text in memory; `name` stands for the file in messages and
 * `dir` is where relative record and Matrix Market paths start (NULL =
 * current folder). */
MHF_API int mhf_case_parse(const char *name, const char *dir, const char *text, size_t len,
                           const mhf_case_options *opt, mhf_case **out, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_case_destroy(mhf_case *c);

/* The linear plan's options of a case: its linearization and the causal
 * keys of `analysis` (docs/case-format.md), with amplitude_dependent set
 * (coulomb and n_min dampers are iterated). */
MHF_API void mhf_linear_options_from_case(const mhf_case *cs, mhf_linear_options *opt);

/* The analysis.coulomb keys of a case (zero = default; mhf/linear_iter.h). */
MHF_API void mhf_linear_iteration_from_case(const mhf_case *cs, mhf_linear_iteration *it);

#ifdef __cplusplus
}
#endif
#endif
