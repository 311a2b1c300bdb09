/* stepper_sparse.h - the sparse path of the time-stepper (issue 23,
 * docs/scale.md, docs/stepper.md section 10): the same discrete model as
 * the dense step (trapezoidal rule, the relay problem of the units), with
 * M, C, K and the friction units' rows kept as bands instead of the dense
 * n x n step matrices B1, B2 and the n x nu, nu x nu products G and W.
 *
 *  - The free motion is a band product and a band solve with the factor
 *    of A = M + h/2 Ce + h^2/4 K, made once per step size.
 *  - The relay problem is solved on the structure (its primal form): a
 *    sliding unit's force is known; a stuck braced device is a spring, so
 *    the stuck braces add h l l^T / D to A (the same band: a storey row
 *    joins two DOFs K joins already), and one factor of A + h Lu_S^T
 *    D_S^-1 Lu_S, kept while the stuck set lasts, gives the end velocity.
 *    Stuck rigid units (no brace) are constraints, solved by the Schur
 *    complement on them (|R| band solves and a dense |R| x |R| factor,
 *    kept while the set lasts). The active set is the dense relay's
 *    (relay.h: the same tolerances and classification), changing every
 *    violator at once for its first iterations; when it does not settle, the
 *    relay matrix of the units is formed explicitly (nv band solves) and
 *    mhf__relay_solve takes over, projected Gauss-Seidel included.
 *  - The outputs and the energy use band products; the peaks keep the
 *    maps M^-1 Ce, M^-1 K, M^-1 Lu^T (banded when M is diagonal: the
 *    tracker packs and reads their bands only, stepper_peaks.c).
 *
 * Cost per step O(n b^2) when the stuck set changes, O(n b) otherwise;
 * memory O(n b) besides the peaks' maps and the units' rows. Private to
 * the library. */
#ifndef MHF_STEPPER_SPARSE_H
#define MHF_STEPPER_SPARSE_H

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/history.h"
#include "mhf/stepper.h"

/* Models of at least this many DOFs take the sparse path automatically
 * when their half-bandwidth b keeps (b + 1) MHF__SPARSE_BAND_RATIO <= n
 * and they have at most MHF__SPARSE_MAX_RIGID groups of rigid friction
 * dampers (each stuck one costs a band solve a set change). At 20 storeys
 * with a device in every one the two paths take the same time, at 50 the
 * sparse one 25 % less (cases/scale/chain_20, chain_50). */
#define MHF__SPARSE_MIN_N 32
#define MHF__SPARSE_BAND_RATIO 16
#define MHF__SPARSE_MAX_RIGID 32
/* Active-set iterations that change every violator at once; then one at
 * a time, as mhf__relay_solve. */
#define MHF__SPARSE_BLOCK_ITERS 8

typedef struct mhf__sparse {
  size_t b, w;                /* half-bandwidth and b + 1 (the band's rows) */
  int mdiag;                  /* M is diagonal */
  double *Mb, *Cb, *Ceb, *Kb; /* bands of M, C (inherent), Ce (C + viscous), K */
  double *Mf;                 /* M's factor, or 1 / M_ii when mdiag */
  double *Ab, *Af;            /* A's band and its factor (setup_h) */
  double *Rb;                 /* the band of M - h/2 Ce - h^2/4 K */
  double *AF;                 /* the factor of A + h sum over key's braces l l^T / D */
  signed char *key;           /* nu: 1 for a brace in AF */
  signed char *nkey;          /* nu: the key being formed (stuck_factor) */
  size_t *bord;               /* nu - ng: the braces ordered by luhi (their rows' ends) */
  int key_ok;                 /* AF is the factor for key (0: none yet) */
  double *b0;                 /* n: A vf, the free motion's right-hand side */
  double *gK;                 /* n: h A^-1 Lu^T F0, the velocity the known forces take */
  double *v1;                 /* n: the end velocity of the latest relay pass */
  double *t;                  /* n: work */
  double *Wd;                 /* nu: the diagonal of W = h Lu A^-1 Lu^T */
  double *Dinv;               /* nu: a brace's 1 / D, D = 4 / (h k_b) (0 for groups) */
  size_t *dlo, *dhi;          /* nd: damper k's row is zero outside [dlo, dhi) */
  double *lv;                 /* nu x lw: unit j's row on [lulo[j], luhi[j]), compact */
  size_t lw;                  /* the longest such band */
  size_t *plo, *phi;          /* nu: M^-1 Lu^T's column j is zero outside [plo, phi) */
  /* the stuck rigid units R of the latest Schur complement: Z = A_F^-1 h
   * Lu_R^T (n x nR), S the factor of Lu_R Z (nR x nR), for key and R */
  double *Z, *S;
  size_t *R, nR;
  int R_ok;
  const double *zf;  /* the factor Z was formed with (Af or AF) */
  size_t kgen, zgen; /* AF's refactorings so far, and at Z's forming */
  signed char *ist;  /* nu: the active set's classification */
  signed char *inv;  /* nu: 1 for a unit in the relay problem (s->vidx) */
  double *xw, *rw;   /* nu: the forces and residuals of the active set */
  size_t *lst;       /* nu: work */
  size_t solves;     /* band solves so far (the tests' cost checks) */
  size_t nchol;      /* factors of the stuck set so far (the same) */
  size_t explicit_n; /* relay problems that went to explicit_relay (the same) */
  void *own[40];     /* the arrays above */
  size_t nown;
} mhf__sparse;

struct mhf_stepper;

/* Whether the stepper s (full model, units built) takes the sparse path:
 * plans s->sp when it does (opt.path, or the rule above for
 * MHF_STEPPER_PATH_AUTO). Returns 0 (s->sp set or left NULL) or
 * MHF_ENOMEM. */
int mhf__sparse_plan(struct mhf_stepper *s, mhf_error *err);

/* The h-independent part on the sparse path: Ce, M r, the bands, M's
 * factor, the peaks' maps M^-1 [Ce K Lu^T], W0, and the highest natural
 * frequency of K + braces (omega_max, hmax). */
int mhf__sparse_static(struct mhf_stepper *s, mhf_error *err);

/* The step matrices for step h (setup_h on the sparse path). */
int mhf__sparse_setup_h(struct mhf_stepper *s, double h, mhf_error *err);

/* The free motion vf of a step (aavg: the average ground acceleration). */
void mhf__sparse_free_motion(struct mhf_stepper *s, double aavg);

/* One relay pass of a full step: the rates with the known forces, the
 * relay problem of the units that may stick, their end rates (the dense
 * pass of step_relay on the structure). */
int mhf__sparse_relay(struct mhf_stepper *s, double t1, mhf_error *err);

/* gF = G Ft of the step (the velocity the damper forces took away). */
void mhf__sparse_force_velocity(struct mhf_stepper *s);

/* v^T C v, and a damper row's dot product with x on its band. */
double mhf__sparse_vcv(const struct mhf_stepper *s, const double *v);
double mhf__sparse_row_dot(const struct mhf_stepper *s, size_t k, const double *x);

/* The absolute acceleration of an output sample without the stuck
 * groups' reactions, into s->acc: -M^-1 (Ce v + K y + sum_j l_j Fin_j)
 * over the units with a known force (all but the stuck groups with a
 * capacity, dir 0 and cin > 0, as output_core). */
void mhf__sparse_output_acc(struct mhf_stepper *s);

/* acc -= M^-1 l_j F (a stuck group's reaction), on the column's band. */
void mhf__sparse_acc_unit(struct mhf_stepper *s, size_t j, double F);

void mhf__sparse_free(mhf__sparse *sp);

#endif
