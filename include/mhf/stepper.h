/* mhf/stepper.h - the nonlinear time-stepper (MODEL.md sections 1-2).
 *
 * Integrates E1 with the damper laws E2-E7 (set-valued stick-slip friction,
 * MHF / Reid / Coulomb / viscous / off, actuator lag, connector
 * flexibility), under piecewise-linear ground acceleration or in free
 * vibration from an initial state. Plan/execute: mhf_stepper_create does
 * every allocation and factorisation; mhf_stepper_run allocates only the
 * output history, before its loop, and nothing inside it.
 *
 * Method (docs/stepper.md): trapezoidal rule (average acceleration) for
 * the linear part, damper forces as average forces over the step solving a
 * relay problem (set-valued friction, no regularisation), peaks located by
 * cubic Hermite interpolation with the impulse split there, exact lag and
 * return map. Second order; cost per step O(n^2 + n nu + nu^2), nu = number
 * of friction units (dampers with parallel rows L are merged into one).
 *
 * Conventions of a run:
 *  - a_g is piecewise linear between samples and zero after the last one
 *    (a jump there if the last sample is not zero).
 *  - Initial prior peak (E4): a damper whose initial rate L v0 is zero has
 *    P = L y0 (t = 0 is then the latest zero of its rate); otherwise P = 0
 *    (it was at rest before). N starts at its command (actuator settled).
 *    A connector starts as if delta had grown monotonically from 0 to L y0.
 *  - History: y, a = y'' + r a_g from equilibrium (stuck dampers carry the
 *    reaction that keeps their acceleration zero), d = L y, f = force of
 *    all `count` devices (+L^T f on the left of E1; opposes the motion),
 *    N per device, P. Dampers with parallel rows share a stuck reaction in
 *    proportion to their capacities (only the total is determined).
 *  - Energies use the trapezoidal rule on the instantaneous powers (input,
 *    inherent damping, viscous dampers) and the work of the average step
 *    forces (friction) or of the return map (connectors), so the balance
 *    error measures the integration error, not a tautology.
 */
#ifndef MHF_STEPPER_H
#define MHF_STEPPER_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mhf_stepper mhf_stepper;

typedef struct mhf_stepper_options {
  double dt;        /* integration step; 0 = automatic (record step, highest mode, braces) */
  double output_dt; /* output spacing; 0 = the record step, or the integration step without one */
  /* Reduced model (fast nonlinear analysis, docs/stepper.md section 8): the
   * stepper integrates y = Psi q, Psi the undamped modes chosen below plus
   * the static responses K^{-1} [M r, L_i^T] (Ritz vectors). The damper
   * laws, the set-valued friction and the peak location are unchanged:
   * the dampers see delta = L Psi q. Every criterion given is a lower bound
   * on the number of modes p (the largest wins). With none given, the
   * default keeps the modes up to the Nyquist frequency of the record being
   * run, 1 / (2 dt_record) (above it the record has no content of its own,
   * so the truncated modes respond quasi-statically, which the static
   * vectors carry), and all modes in free vibration. */
  int reduced;          /* 1 = reduced model; 0 = the full model (default)             */
  double cutoff;        /* keep the modes with frequency <= cutoff (cycles per time unit) */
  double mass_fraction; /* keep the modes until their effective mass along r reaches this
                           fraction of r^T M r                                          */
  size_t modes;         /* keep at least this many modes                                */
  int modes_only;       /* 1 = no static vectors (plain modal truncation, for comparison) */
  /* Progress: when set, called from mhf_stepper_run every 4096 steps with
   * the fraction of the steps done (0 .. 1); it must not call the stepper.
   * The CLI draws its progress bar with it. */
  void (*progress)(void *user, double fraction);
  void *progress_user;
  /* Linear algebra of the full model's step (docs/stepper.md section 10):
   * MHF_STEPPER_PATH_AUTO (0, the default) takes the sparse path for
   * models of at least 32 DOFs whose M, C, K and damper rows are banded
   * (half-bandwidth b with 16 (b + 1) <= n) and that have at most 32
   * groups of rigid friction dampers, the dense one otherwise (and the
   * modal form where it applies); the others force a path (the answers
   * agree to rounding). No effect on the reduced option. */
  int path;
} mhf_stepper_options;

/* mhf_stepper_options.path */
enum { MHF_STEPPER_PATH_AUTO = 0, MHF_STEPPER_PATH_DENSE = 1, MHF_STEPPER_PATH_SPARSE = 2 };

/* What a stepper integrates (mhf_stepper_basis). */
typedef struct mhf_stepper_basis_info {
  size_t n;             /* DOFs of the model                                   */
  size_t size;          /* coordinates integrated: n for the full model        */
  size_t modes;         /* undamped modes in the basis (n for the full model)  */
  size_t statics;       /* static Ritz vectors in the basis                    */
  double omega_mode;    /* highest retained mode (rad per time unit)           */
  double omega_max;     /* highest frequency integrated (K + braces): sets the automatic step */
  double mass_fraction; /* effective mass along r of the retained modes / r^T M r */
} mhf_stepper_basis_info;

/* Ground acceleration samples a_g(k dt), piecewise linear, zero after the
 * last sample. npts == 0 (or ag == NULL) means free vibration. */
typedef struct mhf_excitation {
  const double *ag;
  size_t npts;
  double dt;
} mhf_excitation;

typedef struct mhf_stepper_stats {
  double dt_step;              /* integration step used                     */
  size_t steps;                /* steps taken                               */
  double *energy_dissipated;   /* nd, caller-allocated or NULL: per damper  */
  double *stick_fraction;      /* nd, caller-allocated or NULL: fraction of time stuck */
  double energy_input;         /* work of the ground load (plus initial energy) */
  double energy_kinetic;       /* at the end                                */
  double energy_strain;        /* at the end (structure and braces)         */
  double energy_inherent;      /* dissipated by C                           */
  double energy_dampers;       /* dissipated by all dampers                 */
  double energy_balance_error; /* |input - (kin + strain + inherent + dampers)| / input */
} mhf_stepper_stats;

/* Plan a stepper for model m (borrowed; must outlive the stepper and not
 * change meanwhile). opt may be NULL for defaults. A full model whose C is
 * classical (the undamped modes diagonalise it), without viscous dampers
 * and with few damper rows (n x units <= 64) is stepped in the coordinates
 * of its modes: the same step, the same answer to rounding, O(n) instead
 * of O(n^2) for the free motion (docs/stepper.md section 1). Validates the model
 * (mhf_model_validate). NULL on failure, err filled; MHF_EUNSUPPORTED for a
 * viscous damper with a connector (a Maxwell element), MHF_EINPUT for a
 * negative or non-finite criterion of the reduced option. Cost O(n^3 + nd n)
 * (reduced: one full eigenproblem, O(n^3), plus O(n^2 m)). */
MHF_API mhf_stepper *mhf_stepper_create(const mhf_model *m, const mhf_stepper_options *opt,
                                        mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_stepper_destroy(mhf_stepper *s);

/* The linear algebra a stepper runs: "sparse" (band factors, the relay
 * on the structure), "dense" (n x n step matrices), "modal" (the modal
 * form: a full model in the coordinates of its modes), or "reduced" (the
 * reduced option; "sparse" or "dense" when its basis spans the whole
 * model and the full model runs). A static string; "dense" for NULL. For
 * a reduced stepper the answer may change with the excitation's record
 * step (its default basis), so ask after the run. */
MHF_API const char *mhf_stepper_path(const mhf_stepper *s);

/* Describe the coordinates the stepper integrates for excitation ex (the
 * default criterion of the reduced option depends on the record step; ex
 * may be NULL for free vibration). A reduced stepper plans the basis for ex
 * here if it has not yet (what the next run with ex would do). Full model:
 * size = modes = n, statics = 0, omega_mode = 0 (modes not computed).
 * MHF_OK, MHF_EUSAGE for NULL arguments, or an error of planning the basis. */
MHF_API int mhf_stepper_basis(mhf_stepper *s, const mhf_excitation *ex,
                              mhf_stepper_basis_info *info, mhf_error *err);

/* Integration step the stepper will use with this excitation: opt->dt if
 * given (reduced to divide the output spacing), otherwise the largest
 * sub-multiple of the record step not above T_min / 100 (of output_dt
 * instead when output_dt is not a multiple of that step),
 * T_min the shortest period of (K + sum count k_b L^T L, M) - for a
 * reduced stepper, of the reduced model: the highest retained Ritz vector
 * (braces included) sets the step, not the stiffest mode of the full
 * model. The output spacing is output_dt, else the record step, else the
 * step. Returns 0 if no step can be chosen (no stiffness, no record, no dt). */
MHF_API double mhf_stepper_step(const mhf_stepper *s, const mhf_excitation *ex);

/* Run from initial displacement y0 and velocity v0 (length n each; NULL =
 * zero) for `duration` seconds. On success *out is a new history on the
 * output grid (destroy it) and stats (may be NULL) is filled; outputs are
 * at k * spacing for k = 0 .. floor(duration / spacing). (*out)->peaks
 * holds the maxima of the continuous response over the duration and their
 * times (continuous = 1), found between steps from each step's own
 * polynomials (docs/stepper.md section 4a): they may exceed every row and
 * do not depend on the output spacing (at a given step).
 * Reduced stepper: the history is in the full coordinates (y = Psi q,
 * a = Psi (q'' + r_r a_g) + (r - Psi r_r) a_g) and the initial state is
 * projected, q0 = Psi^T M y0 (the part outside the basis is dropped).
 * With the default criterion the basis is planned here, before the loop,
 * at the first run and again only when a run's record needs another one
 * (O(n^2 m), and an allocation of the reduced stepper). Stats and damper
 * outputs are those of the reduced model (the same quantities).
 * Errors: MHF_EINPUT (non-finite state or record, record dt <= 0, no step
 * can be chosen), MHF_ESINGULAR (step matrix), MHF_ENUMERIC (friction solve
 * did not converge: names time and damper), MHF_ENOMEM. On error *out is
 * NULL. Not thread-safe on one stepper (it holds the run state); use one
 * stepper per thread. */
MHF_API int mhf_stepper_run(mhf_stepper *s, const mhf_excitation *ex, const double *y0,
                            const double *v0, double duration, mhf_history **out,
                            mhf_stepper_stats *stats, mhf_error *err);

#ifdef __cplusplus
}
#endif
#endif
