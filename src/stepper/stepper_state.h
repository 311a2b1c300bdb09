/* stepper_state.h - the state of the time-stepper (struct mhf_stepper):
 * what a stepper plans once, what depends on the step h, and what a run
 * changes step by step. Private to the library: stepper.c, the step
 * (stepper_step.h) and the peaks (stepper_peaks.c) read it. */
#ifndef MHF_STEPPER_STATE_H
#define MHF_STEPPER_STATE_H

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "base/la.h"
#include "mhf/stepper.h"
#include "relay.h"
#include "stepper_impl.h"
#include "stepper_reduce.h"
#include "stepper_sparse.h"

/* Automatic step: at least this many steps per period of the highest mode
 * (trapezoidal period error (2 pi / 100)^2 / 12 = 3e-4 there, far less in
 * the modes that carry the response; at T/20 a SDOF's energy balance error
 * was 5e-3, at T/100 it is below 1e-3, and the frame still runs 60 s in
 * about 20 ms). */
#define MHF__STEPS_PER_PERIOD 100.0

#define MHF__PI 3.14159265358979323846

enum { MODE_FIXED = 0, MODE_VAR = 1, MODE_SPLIT = 2 };

struct mhf_stepper {
  const mhf_model *m;      /* the model integrated (the reduced one for a reduced stepper) */
  mhf_stepper_options opt; /* as given (opt.reduced cleared in the inner stepper) */
  size_t n;                /* coordinates integrated */
  size_t nd;               /* dampers */
  size_t ng;               /* groups: units of rigid friction dampers with parallel rows */
  size_t nb;               /* braced friction dampers (units ng .. nu-1) */
  size_t nu;               /* units in the relay problem: ng + nb */
  size_t nvis;             /* viscous dampers */
  double omega_max;        /* highest natural frequency of K + braces, rad/s */
  double hmax;             /* the automatic step's bound 2 pi / omega_max / 100 */

  /* units: groups of rigid friction dampers (0 .. ng-1), then braces */
  double *Lu;     /* nu x n, row j contiguous */
  double *LuC;    /* the same, column-major (nu x n), when lu_dense(n, nu); else NULL */
  double *kbt;    /* nu: total brace stiffness count * k_b (0 for groups) */
  size_t *ubr;    /* nu: damper index of a brace unit */
  long *unit_of;  /* nd: unit of a damper, -1 for viscous / off */
  double *beta;   /* nd: delta_k = beta_k * delta_unit */
  size_t *gstart; /* ng + 1: members of group j are gmem[gstart[j] .. gstart[j+1]) */
  size_t *gmem;   /* the members of the groups, group by group */
  /* the hot loops see each run of identical members of a group (twins: the
   * same law, parameters and L, so always the same state) once: group j's
   * distinct members are rmem[rstart[j] .. rstart[j+1]), rmem[a] standing
   * for rmul[a] members in a row; a twin's state is copied from the member
   * it repeats (twin_of) by sync_twins before anything reads it */
  size_t *rstart, *rmem, *rmul;
  size_t *twin, *twin_of, ntwin;
  int gone; /* every group has one distinct member (rstart[j] = j) */
  /* the quick step (step_core): while every group slides on, a step with
   * no reversal keeps the bounds and forces of the step before, so it
   * reuses their products wF = W F0 (nu) and gF = G Ft (n) */
  int quick_ok; /* every group's N is the peak form (gfast), no braces */
  int steady;   /* the latest step had every group sliding throughout */
  double *wF;   /* nu: W F0 of the latest full step */
  double *gF;   /* n: G Ft, the velocity the damper forces take away over the step */
  /* a full step reuses what does not change (the same bits; not in the
   * test hook's generic step, reuse_ok = 0): a gfast group whose P has not
   * changed since its bounds were formed (pchg[j] = 0) keeps them (cg,
   * cw, and N for Nn), and W F0 is formed again only when F0 differs, bit
   * for bit, from F0w, the forces wF was formed with (wf_ok) */
  int reuse_ok, wf_ok;
  signed char *pchg; /* ng: P changed since the group's bounds were formed */
  double *F0w;       /* nu: the forces wF was formed with */
  size_t *vis;       /* viscous damper indices */

  /* independent of h */
  double *Ce;     /* n x n: C + viscous dampers */
  double *MinvCe; /* n x n: M^-1 Ce */
  double *MinvK;  /* n x n: M^-1 K */
  double *MinvLu; /* n x nu: M^-1 Lu^T */
  double *W0;     /* nu x nu: Lu M^-1 Lu^T (the outputs' reaction problem) */
  double *Mr;     /* n: M r */

  /* depends on h (setup_h): the step v1 = B1 v0 - B2 y0 + q a_avg - G F */
  double h;   /* the step (0: none set up) */
  double *B1; /* n x n: A^-1 (M - h/2 Ce - h^2/4 K), A = M + h/2 Ce + h^2/4 K */
  double *B2; /* n x n: h A^-1 K */
  double *q;  /* n: -h A^-1 M r */
  double *G;  /* n x nu: h A^-1 Lu^T */
  double *W;  /* nu x nu: Lu G (the relay matrix, Delassus) */
  /* diag: M, C, Ce, K and so B1, B2 are diagonal (the modal form, or a
   * model given so): dg holds the diagonals of B1, B2, C, M^-1 Ce, M^-1 K,
   * n each, and the step and the outputs use them instead of the n x n
   * products (the same bits: the products only add zeros) */
  int diag;
  double *dg;
  double *A, *RHS, *lawork; /* setup workspace: the step matrix, right-hand sides, factor */

  /* run state */
  double *y, *v;        /* n: displacement and velocity (the current state) */
  double *y1, *v1;      /* n: the end of the step being solved (swapped with y, v) */
  double *vf;           /* n: the end velocity without damper forces (the free motion) */
  double *acc;          /* n: absolute acceleration at an output sample */
  double *vb;           /* nu: Lu vf, the rates of the motion without damper forces */
  size_t *lulo, *luhi;  /* nu: row j of Lu is zero outside [lulo[j], luhi[j]) */
  signed char *gfast;   /* ng: every member's N is max(lg |P|, lc) (mhf__law_peak_form) */
  double *la, *lg, *lc; /* nd: |beta| count mu, and g, c of that form */
  /* per unit (nu entries): its deformation Lu y, its state in the step */
  double *unit_def;         /* deformation at the start of the step (then at its end) */
  double *unit_rate;        /* its rate at the start of the step (then at its end) */
  double *unit_rate_end;    /* the rate at the end of the step being solved */
  double *force_known;      /* the known part of the average force (sliding, or before a peak) */
  double *force_bound;      /* the bound on the relay's part (0: none; the capacity left) */
  double *relay_force;      /* the relay's part of the average force, |.| <= force_bound */
  double *rate_known;       /* the end rate with the known forces only, Lu vf - W F */
  double *brace_compliance; /* 4 / (h k_b) of a brace, added to the relay diagonal (0: group) */
  double *brace_rate;       /* a brace's elastic rate term 2 (delta - z) / h + delta' */
  double *peak_theta;       /* the located peak inside the step, as a fraction of h */
  double *peak_value;       /* the deformation at that peak (the new P) */
  double *Ft;               /* the average force over the step (known + relay) */
  double *Fin;              /* the instantaneous force at an output sample */
  double *epre;             /* a brace's energy released at its peak in the step */
  double *zt;               /* a brace's device slip after its peak (or at the start) */
  signed char *mode;        /* MODE_FIXED (slides on), MODE_VAR (may stick), MODE_SPLIT (peak) */
  signed char *dir;         /* the sliding direction, 0 stuck */
  signed char *st;          /* the relay's classification: -1, +1 at a bound, 0 inside */
  signed char *ev;          /* a brace's peak located in this step */
  /* per damper (nd entries) */
  double *P;    /* prior local peak P[delta] (E4) */
  double *N;    /* contact force per device at the start of the step */
  double *Nn;   /* ... at its end (swapped with N) */
  double *z;    /* a brace's device slip (E7) */
  double *f;    /* a brace's force at the start of the step (all devices) */
  double *cw;   /* the capacity of a group member over the step */
  double *edis; /* energy dissipated */
  double *vr;   /* a viscous damper's rate at the start of the step */
  size_t *stk;  /* steps stuck */

  /* relay workspace: the units in the relay problem (vidx) and its matrix,
   * demand, bounds, solution, residual, classification (Hq .. sq) */
  size_t *vidx, *qiw;
  double *Hq, *uq, *bq, *xq, *rq, *qwork;
  mhf__relay_cache rcache; /* the factor of the latest free (stuck) block of the relay */
  /* Hq holds W_vv + Dg for the units hq_key[0 .. hq_nv) when hq_ok (the
   * dense pass keeps it while the units are the same; setup_h, a run's
   * start and an output sample's reaction problem drop it) */
  size_t *hq_key, hq_nv;
  int hq_ok;
  signed char *sq;

  double *wfr; /* nd: a distinct member's share in its group's work (share_work) */
  double *cin; /* nu: instantaneous capacity of a group (outputs) */
  double *cg;  /* nu: capacity of a group over the step (the sum of its cw) */

  /* reduced option: m above is rz.red (n = rz.m coordinates q, y = Psi q) */
  mhf__ritz rz; /* rz.red == NULL for the full model */
  size_t nfull; /* DOFs of the user's model (= n for the full model) */
  const mhf_model *mfull;
  double *tmpn; /* nfull: M y0 for the projection of the initial state */
  double *rres; /* nfull: r - Psi r_r, the part of r outside the basis */

  /* the public handle of a reduced stepper is a shell: it keeps the modes
   * of the full model and the stepper on the reduced model for the basis
   * of the latest run (rebuilt when an excitation needs another basis) */
  int shell;
  /* modal_form: the shell runs a full model in its modal coordinates (all
   * n undamped modes, no static vectors; stepper.c, modal_form_create):
   * asked for as the full model, and described as it (mhf_stepper_basis) */
  int modal_form;
  mhf__modal *modal;  /* the full model's modes (a shell) */
  mhf_stepper *inner; /* the stepper the shell runs */
  size_t inner_p;     /* its modes */
  /* a basis that spans the whole model (p modes plus static vectors, n in
   * all) gives the full model's answer: inner is then the full model's
   * stepper (inner->rz.red NULL), without the reduced coordinates' dense
   * matrices, and span_info the basis as planned, for mhf_stepper_basis */
  mhf_stepper_basis_info span_info;
  int keep_reduced; /* test hook (stepper_impl.h): the reduced stepper even then */

  /* the sparse path (stepper_sparse.h): NULL for the dense step; then
   * B1, B2, G, W, A, RHS and lawork are not allocated */
  mhf__sparse *sp;

  mhf__stepper_observer obs; /* test hook (stepper_impl.h) */
  void *obs_ctx;
  size_t relay_maxit, relay_maxsweep; /* test caps (stepper_impl.h); 0 = none */
  int generic;       /* test hook (stepper_impl.h): never the per-size copies of the step */
  size_t full_steps; /* full (not quick) steps so far in the run: the forces changed */
  double *o_rate, *o_favg, *o_cap; /* the observer's view of a step (nd each) */
  signed char *o_stuck;

  void *allocs[96]; /* every array above; freed by destroy */
  size_t nalloc;    /* entries of allocs */
};

/* calloc(cnt, size) recorded in tab (*used of cap entries), for the owner
 * to free; NULL on failure or when the table is full (the stepper's
 * allocs, the sparse path's own) */
static inline void *mhf__calloc_kept(void **tab, size_t *used, size_t cap, size_t cnt,
                                     size_t size) {
  if (*used >= cap)
    return NULL;
  void *p = calloc(cnt ? cnt : 1, size);
  if (p)
    tab[(*used)++] = p;
  return p;
}

/* omega_max and the automatic step's bound hmax from the largest w^2 of
 * K + braces (info: the eigensolver's return, la.h; an error for any but
 * 0), for the dense (stepper.c) and the sparse (stepper_sparse.c) plans. */
static inline int mhf__stepper_set_omega(mhf_stepper *s, int info, double w2max, mhf_error *err) {
  if (info == MHF__LA_NOMEM)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory in the eigenvalue problem (K + braces) phi = w^2 M phi");
  if (info)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the eigenvalue problem (K + braces) phi = w^2 M phi failed (%s %d)",
                         info == MHF__LA_NAN ? "a matrix is not finite:" : "LAPACK info", info);
  if (!(w2max > 0))
    w2max = 0.0;
  s->omega_max = sqrt(w2max);
  s->hmax =
      s->omega_max > 0 ? 2 * MHF__PI / s->omega_max / MHF__STEPS_PER_PERIOD : (double)INFINITY;
  return MHF_OK;
}

/* The state of each twin from the member it repeats (see rstart), before
 * anything reads a twin's state. */
static inline void mhf__sync_twins(mhf_stepper *s) {
  for (size_t t = 0; t < s->ntwin; t++) {
    size_t k = s->twin[t], r = s->twin_of[t];
    s->P[k] = s->P[r];
    s->N[k] = s->N[r];
    s->cw[k] = s->cw[r];
    s->edis[k] = s->edis[r];
    s->stk[k] = s->stk[r];
  }
}

#endif
