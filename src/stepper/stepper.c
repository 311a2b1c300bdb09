/* stepper.c - the nonlinear time-stepper (MODEL.md sections 1-2, E1-E7).
 *
 * Method (docs/stepper.md has the derivation):
 *  - The linear part of E1 (M, C + viscous dampers, K, ground load) is
 *    integrated by the trapezoidal rule (Newmark average acceleration)
 *    written for the velocity at the end of the step:
 *        A v1 = (M - h/2 Ce - h^2/4 K) v0 - h K y0 + h p_avg - h Lu^T F,
 *        y1 = y0 + h/2 (v0 + v1),        A = M + h/2 Ce + h^2/4 K,
 *    where F is the average damper force over the step (impulse / h).
 *    Everything that depends only on h (A^{-1} times the right-hand
 *    matrices, G = h A^{-1} Lu^T, the Delassus matrix W = Lu G) is
 *    computed once per step size, so a step costs O(n^2 + n nu + nu^2).
 *  - Rigid friction dampers (E2) are set-valued. Dampers whose rows L are
 *    parallel act as one relay ("group": their stuck reactions are not
 *    unique individually, only the total is, so they are merged; members
 *    share the total in proportion to their capacities). Per step the
 *    average group forces solve the relay problem
 *        delta'_1 = u - W F,  |F| <= c,  F in c Sgn(delta'_1)
 *    (a box-constrained convex QP): closed form for one unknown, an
 *    active-set method with a Cholesky solve for several, projected
 *    Gauss-Seidel as the fallback when the active-set matrix is singular.
 *  - Connectors (E7): the end-of-step force solves the return map
 *    implicitly inside the same relay problem (the brace adds 4/(h k_b) to
 *    the diagonal), so stiff braces tend to the rigid damper.
 *  - Events: a sliding group is first advanced with its sliding force; if
 *    its rate changes sign the peak is located by cubic Hermite
 *    interpolation (E4), P takes the located value, the impulse is split
 *    at the peak (old force before it, the relay with the new capacity
 *    after it) and the step is solved again.
 *  - Actuator lag (E6) exactly between peaks (stepper_law.c).
 */
#include "mhf/stepper.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"
#include "stepper_impl.h"
#include "stepper_law.h"
#include "stepper_reduce.h"
#include "relay.h"
#include "stepper_step.h"

/* Most output samples of a run (2^25, as the FFT response) */
#define MHF__MAX_SAMPLES 33554432.0
/* Most integration steps of a run (hours for a frame; a six-storey frame
 * takes 1e5 for a minute of response) */
#define MHF__MAX_STEPS 1e10

/* up to this many DOFs the step matrix is factored inline (see setup_h) */
#define MHF__SMALL_N 64

/* A pivot of the inline Cholesky of M or of the step matrix at or below
 * this times the largest diagonal entry: the matrix is taken as singular
 * (with M and K positive definite by validation, only a badly scaled
 * model comes near it). */
#define MHF__CHOL_PIVOT_TOL 1e-11

/* In-place Cholesky of an m x m column-major SPD matrix (lower factor).
 * Returns 0, or 1 if a pivot is not safely positive. */
static int chol(size_t m, double *H) {
  return mhf__chol(m, H, MHF__CHOL_PIVOT_TOL);
}

/* ------------------------------------------------------------------ */
/* create / destroy                                                     */

void mhf_stepper_destroy(mhf_stepper *s) {
  if (!s)
    return;
  for (size_t i = 0; i < s->nalloc; i++)
    free(s->allocs[i]);
  mhf__ritz_free(&s->rz);
  mhf__sparse_free(s->sp);
  mhf_stepper_destroy(s->inner);
  if (s->modal) {
    mhf__modal_free(s->modal);
    free(s->modal);
  }
  free(s);
}

/* calloc recorded for destroy; NULL on failure (or when the table is full) */
static void *sal(mhf_stepper *s, size_t cnt, size_t size) {
  return mhf__calloc_kept(s->allocs, &s->nalloc, sizeof s->allocs / sizeof s->allocs[0], cnt, size);
}

static int parallel_rows(const double *a, const double *b, size_t n, double *beta) {
  double ab = dot(n, a, b), aa = dot(n, a, a), bb = dot(n, b, b);
  if (aa == 0 || bb == 0)
    return 0;
  double bt = ab / bb;
  for (size_t i = 0; i < n; i++)
    if (fabs(a[i] - bt * b[i]) > 1e-12 * sqrt(aa))
      return 0;
  *beta = bt;
  return 1;
}

/* Two friction dampers that always have the same state: the same law and
 * parameters and the same L, bit for bit (then beta, P, N are the same) */
static int twins(const mhf_damper *a, const mhf_damper *b, size_t n) {
  return a->law == b->law && a->mu == b->mu && a->gain == b->gain && a->count == b->count &&
         a->tau == b->tau && a->brace_stiffness == b->brace_stiffness && a->n_min == b->n_min &&
         memcmp(a->L, b->L, n * sizeof(double)) == 0;
}

/* the state of each twin from the member it repeats (see rstart) */

/* rstart, rmem, rmul and the twins of the groups; merge = 0: every member
 * on its own (the test hook's generic step) */
static void build_runs(mhf_stepper *s, int merge) {
  size_t nr = 0;
  s->ntwin = 0;
  for (size_t j = 0; j < s->ng; j++) {
    s->rstart[j] = nr;
    for (size_t a = s->gstart[j]; a < s->gstart[j + 1]; a++) {
      size_t k = s->gmem[a];
      if (merge && a > s->gstart[j] &&
          twins(&s->m->dampers[s->rmem[nr - 1]], &s->m->dampers[k], s->n)) {
        s->rmul[nr - 1]++;
        s->twin[s->ntwin] = k;
        s->twin_of[s->ntwin++] = s->rmem[nr - 1];
      } else {
        s->rmem[nr] = k;
        s->rmul[nr++] = 1;
      }
    }
  }
  s->rstart[s->ng] = nr;
  s->gone = nr == s->ng;
}

/* quick steps allowed (allow = 0: never, the test hook's generic step)
 * when every group's N is the peak form and there are no braces */
static void set_quick(mhf_stepper *s, int allow) {
  s->reuse_ok = allow;
  s->quick_ok = allow && s->nb == 0;
  for (size_t j = 0; j < s->ng; j++)
    s->quick_ok &= s->gfast[j];
}

static int check_create(const mhf_model *m, const mhf_stepper_options *opt, mhf_error *err) {
  if (!m)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_stepper_create: no model");
  int rc = mhf_model_validate(m, err);
  if (rc)
    return rc;
  if (opt && (!(opt->dt >= 0) || !(opt->output_dt >= 0) || !isfinite(opt->dt) ||
              !isfinite(opt->output_dt)))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "stepper options: dt and output_dt must be finite and >= 0");
  if (opt && opt->reduced &&
      (!(opt->cutoff >= 0) || !isfinite(opt->cutoff) || !(opt->mass_fraction >= 0) ||
       !(opt->mass_fraction <= 1)))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "stepper options: the reduced basis needs a finite cutoff >= 0 and "
                         "0 <= mass_fraction <= 1");
  for (size_t k = 0; k < m->nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (d->law == MHF_LAW_VISCOUS && d->brace_stiffness > 0)
      return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                           "damper %s: a viscous damper with a flexible connector (a Maxwell "
                           "element) is not supported by the stepper",
                           d->name);
  }
  return MHF_OK;
}

/* Every array of a stepper of n DOFs and nd dampers (at most one unit a
 * damper), zeroed (sal). Returns 0, or -1 out of memory. */
static int alloc_arrays(mhf_stepper *s, size_t n, size_t nd) {
  size_t nn = n * n;
  size_t U = nd ? nd : 1; /* at most one unit per damper */
#define AL(ptr, cnt, type)                              \
  do {                                                  \
    if (!((ptr) = (type *)sal(s, (cnt), sizeof(type)))) \
      return -1;                                        \
  } while (0)
  AL(s->Lu, U * n, double);
  AL(s->kbt, U, double);
  AL(s->unit_of, U, long);
  AL(s->beta, U, double);
  AL(s->gstart, U + 1, size_t);
  AL(s->rstart, U + 1, size_t);
  size_t **svec[] = {&s->ubr, &s->gmem, &s->rmem, &s->rmul, &s->twin, &s->twin_of,
                     &s->vis, &s->stk,  &s->lulo, &s->luhi, &s->vidx, &s->qiw};
  for (size_t i = 0; i < sizeof svec / sizeof svec[0]; i++)
    AL(*svec[i], U, size_t);
  AL(s->gF, n, double);
  AL(s->Ce, nn, double);
  AL(s->MinvCe, nn, double);
  AL(s->MinvK, nn, double);
  AL(s->MinvLu, n * U, double);
  AL(s->W0, U * U, double);
  AL(s->Mr, n, double);
  AL(s->dg, 5 * n, double);
  AL(s->q, n, double);
  double **nvec[] = {&s->y, &s->v, &s->y1, &s->v1, &s->vf, &s->acc};
  for (size_t i = 0; i < sizeof nvec / sizeof nvec[0]; i++)
    AL(*nvec[i], n, double);
  double **uvec[] = {&s->vb,
                     &s->unit_def,
                     &s->unit_rate,
                     &s->unit_rate_end,
                     &s->force_known,
                     &s->force_bound,
                     &s->relay_force,
                     &s->rate_known,
                     &s->brace_compliance,
                     &s->brace_rate,
                     &s->peak_theta,
                     &s->peak_value,
                     &s->Ft,
                     &s->Fin,
                     &s->epre,
                     &s->zt,
                     &s->cin,
                     &s->cg,
                     &s->uq,
                     &s->bq,
                     &s->xq,
                     &s->rq,
                     &s->wF};
  for (size_t i = 0; i < sizeof uvec / sizeof uvec[0]; i++)
    AL(*uvec[i], U, double);
  signed char **cvec[] = {&s->mode, &s->dir, &s->st, &s->ev, &s->sq};
  for (size_t i = 0; i < sizeof cvec / sizeof cvec[0]; i++)
    AL(*cvec[i], U, signed char);
  double **dvec[] = {&s->P,  &s->N,  &s->Nn, &s->z,  &s->f,      &s->cw,     &s->edis, &s->wfr,
                     &s->vr, &s->la, &s->lg, &s->lc, &s->o_rate, &s->o_favg, &s->o_cap};
  for (size_t i = 0; i < sizeof dvec / sizeof dvec[0]; i++)
    AL(*dvec[i], U, double);
  AL(s->gfast, U, signed char);
  AL(s->o_stuck, U, signed char);
  AL(s->Hq, U * U, double);
  AL(s->qwork, U * U + U, double);
  AL(s->rcache.L, U * U, double);
  AL(s->pchg, U, signed char);
  AL(s->F0w, U, double);
  AL(s->rcache.key, U, size_t);
  AL(s->rcache.pos, U, size_t);
  AL(s->hq_key, U, size_t);
  AL(s->tmpn, s->nfull, double);
  AL(s->rres, s->nfull, double);
#undef AL
  return 0;
}

/* The dense step's matrices (not on the sparse path). */
static int alloc_dense(mhf_stepper *s) {
  size_t n = s->n, nn = n * n, U = s->nd ? s->nd : 1;
  double **mats[] = {&s->B1, &s->B2, &s->A, &s->lawork};
  for (size_t i = 0; i < sizeof mats / sizeof mats[0]; i++)
    if (!(*mats[i] = (double *)sal(s, nn, sizeof(double))))
      return -1;
  if (!(s->G = (double *)sal(s, n * U, sizeof(double))) ||
      !(s->W = (double *)sal(s, U * U, sizeof(double))) ||
      !(s->RHS = (double *)sal(s, n * (2 * n + 1 + U), sizeof(double))))
    return -1;
  return 0;
}

/* The units: groups of rigid friction dampers with parallel rows (twins
 * merged), then the braced dampers; the viscous ones; the rows' bands.
 * Returns 0, or -1 out of memory. */
static int build_units(mhf_stepper *s) {
  const mhf_model *m = s->m;
  size_t n = s->n, nd = s->nd;
  for (size_t k = 0; k < nd; k++)
    s->unit_of[k] = -1;
  size_t ng = 0, nmem = 0;
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (!mhf__law_is_friction(d->law) || d->brace_stiffness > 0 || s->unit_of[k] >= 0)
      continue;
    size_t j = ng++;
    memcpy(s->Lu + j * n, d->L, n * sizeof(double));
    s->gstart[j] = nmem;
    s->gmem[nmem++] = k;
    s->unit_of[k] = (long)j;
    s->beta[k] = 1.0;
    for (size_t k2 = k + 1; k2 < nd; k2++) {
      const mhf_damper *d2 = &m->dampers[k2];
      double bt;
      if (!mhf__law_is_friction(d2->law) || d2->brace_stiffness > 0 || s->unit_of[k2] >= 0)
        continue;
      if (!parallel_rows(d2->L, d->L, n, &bt))
        continue;
      s->gmem[nmem++] = k2;
      s->unit_of[k2] = (long)j;
      s->beta[k2] = bt;
    }
  }
  s->gstart[ng] = nmem;
  s->ng = ng;
  build_runs(s, 1);
  for (size_t j = 0; j < ng; j++) {
    s->gfast[j] = 1;
    for (size_t a = s->gstart[j]; a < s->gstart[j + 1]; a++) {
      size_t k = s->gmem[a];
      const mhf_damper *d = &m->dampers[k];
      s->la[k] = fabs(s->beta[k]) * d->count * d->mu;
      if (!mhf__law_peak_form(d, &s->lg[k], &s->lc[k]))
        s->gfast[j] = 0;
    }
  }
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (mhf__law_is_friction(d->law) && d->brace_stiffness > 0) {
      size_t j = ng + s->nb++;
      memcpy(s->Lu + j * n, d->L, n * sizeof(double));
      s->ubr[j] = k;
      s->unit_of[k] = (long)j;
      s->beta[k] = 1.0;
      s->kbt[j] = d->count * d->brace_stiffness;
    } else if (d->law == MHF_LAW_VISCOUS) {
      s->vis[s->nvis++] = k;
    }
  }
  s->nu = ng + s->nb;
  set_quick(s, 1);
  size_t nu = s->nu;
  if (lu_dense(n, nu) && !(s->LuC = (double *)sal(s, nu * n, sizeof(double))))
    return -1;
  for (size_t j = 0; j < nu; j++) { /* storey dampers touch two DOFs: skip the zeros */
    const double *row = s->Lu + j * n;
    size_t lo = 0, hi = n;
    while (lo < n && row[lo] == 0.0)
      lo++;
    while (hi > lo && row[hi - 1] == 0.0)
      hi--;
    s->lulo[j] = lo;
    s->luhi[j] = hi;
    for (size_t i = 0; s->LuC && i < n; i++)
      s->LuC[j + i * nu] = row[i];
  }

  return 0;
}

/* The h-independent matrices: Ce, M r, M^-1 [Ce K Lu^T] and W0 = Lu M^-1 Lu^T. */
static int static_matrices(mhf_stepper *s, mhf_error *err) {
  const mhf_model *m = s->m;
  size_t n = s->n, nn = n * n, nu = s->nu;
  mhf_model_damping_total(m, s->Ce);
  for (size_t i = 0; i < n; i++) {
    double t = 0;
    for (size_t j = 0; j < n; j++)
      t += m->M[i + j * n] * m->r[j];
    s->Mr[i] = t;
  }
  { /* M^{-1} [Ce  K  Lu^T] in one solve */
    double *R = s->RHS;
    memcpy(R, s->Ce, nn * sizeof(double));
    memcpy(R + nn, m->K, nn * sizeof(double));
    for (size_t j = 0; j < nu; j++)
      memcpy(R + 2 * nn + j * n, s->Lu + j * n, n * sizeof(double));
    int info;
    if (n <= MHF__SMALL_N) { /* inline, see setup_h */
      memcpy(s->lawork, m->M, nn * sizeof(double));
      info = chol(n, s->lawork);
      if (!info)
        for (size_t c = 0; c < 2 * n + nu; c++)
          mhf__chol_solve(n, s->lawork, R + c * n);
    } else {
      info = mhf__solve_spd_work(m->M, n, R, 2 * n + nu, s->lawork);
    }
    if (info) {
      mhf_error_set(err, info == MHF__LA_NOMEM ? MHF_ENOMEM : MHF_ESINGULAR, NULL, 0, 0,
                    "the mass matrix could not be factored (LAPACK info %d)", info);
      return err->code;
    }
    memcpy(s->MinvCe, R, nn * sizeof(double));
    memcpy(s->MinvK, R + nn, nn * sizeof(double));
    memcpy(s->MinvLu, R + 2 * nn, n * nu * sizeof(double));
    for (size_t a = 0; a < nu; a++)
      for (size_t b = 0; b < nu; b++)
        s->W0[a + b * nu] = 0.5 * (dot(n, s->Lu + a * n, s->MinvLu + b * n) +
                                   dot(n, s->Lu + b * n, s->MinvLu + a * n));
  }
  return 0;
}

/* The highest natural frequency of K + sum k_b L^T L (the braces) and the
 * automatic step's bound hmax. */
static int highest_frequency(mhf_stepper *s, mhf_error *err) {
  const mhf_model *m = s->m;
  size_t n = s->n, nn = n * n, ng = s->ng, nu = s->nu;
  { /* highest natural frequency of K + sum k_b L^T L (the braces) */
    double *Kb = s->A, *Phi = s->lawork, *w2 = s->RHS;
    memcpy(Kb, m->K, nn * sizeof(double));
    for (size_t j = ng; j < nu; j++)
      for (size_t c = 0; c < n; c++)
        for (size_t r = 0; r < n; r++)
          Kb[r + c * n] += s->kbt[j] * s->Lu[j * n + r] * s->Lu[j * n + c];
    int info = mhf__eig_sym(Kb, m->M, n, w2, Phi);
    return mhf__stepper_set_omega(s, info, info ? 0.0 : w2[n - 1], err);
  }
}

/* The stepper proper, on model m (already checked). With rz (not NULL) m
 * is rz->red: the stepper takes the basis over (rz is left empty), projects
 * initial states with it and writes histories in the coordinates of mfull. */
static mhf_stepper *core_create(const mhf_model *m, const mhf_stepper_options *opt, mhf__ritz *rz,
                                const mhf_model *mfull, mhf_error *err) {
  size_t n = m->n, nd = m->nd;
  mhf_stepper *s = calloc(1, sizeof *s);
  if (!s) {
    mhf__ritz_free(rz);
    goto nomem;
  }
  if (rz) {
    s->rz = *rz;
    memset(rz, 0, sizeof *rz);
  }
  s->m = m;
  s->mfull = mfull;
  s->nfull = mfull->n;
  if (opt)
    s->opt = *opt;
  s->opt.reduced = 0;
  s->n = n;
  s->nd = nd;
  if (alloc_arrays(s, n, nd) || build_units(s))
    goto nomem;
  if (s->rz.red) {
    size_t nf = s->nfull;
    memcpy(s->rres, mfull->r, nf * sizeof(double));
    for (size_t a = 0; a < n; a++)
      for (size_t i = 0; i < nf; i++)
        s->rres[i] -= s->rz.Psi[i + a * nf] * m->r[a];
  }
  if (mhf__sparse_plan(s, err))
    goto fail;
  if (s->sp) {
    if (mhf__sparse_static(s, err))
      goto fail;
  } else if (alloc_dense(s)) {
    goto nomem;
  } else if (static_matrices(s, err) || highest_frequency(s, err)) {
    goto fail;
  }
  s->h = 0.0;
  return s;
nomem:
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory creating a stepper for %zu DOFs", n);
fail:
  mhf_stepper_destroy(s);
  return NULL;
}

/* ------------------------------------------------------------------ */
/* the reduced option: a shell around a stepper on the reduced model     */

/* Number of modes for a run with ex: the stated criterion, or by default
 * the modes up to the Nyquist frequency of the record (all of them in free
 * vibration, where nothing says which ones are negligible). */
static size_t shell_modes(const mhf_stepper *s, const mhf_excitation *ex) {
  const mhf_stepper_options *o = &s->opt;
  if (o->cutoff > 0 || o->mass_fraction > 0 || o->modes > 0)
    return mhf__ritz_modes_for(s->modal, o->cutoff, o->mass_fraction, o->modes);
  if (ex && ex->ag && ex->npts > 0 && ex->dt > 0 && isfinite(ex->dt))
    return mhf__ritz_modes_for(s->modal, 0.5 / ex->dt, 0.0, 0);
  return s->modal->n;
}

/* A stepper on the reduced model with p modes (NULL on failure); when
 * the basis spans the whole model, the full model's stepper (its rz.red
 * NULL; bi, unless NULL, then describes the basis): the same equations in the original
 * coordinates, where the damper rows are sparse (a damper in every storey
 * of a 200-storey building: 0.54-0.83 times the full model's speed in
 * the reduced coordinates, for rounding-level differences). */
static mhf_stepper *shell_inner(const mhf_stepper *s, size_t p, mhf_stepper_basis_info *bi,
                                mhf_error *err) {
  mhf__ritz rz;
  if (mhf__ritz_build(s->mfull, s->modal, p, s->opt.modes_only, &rz, err))
    return NULL;
  if (s->modal_form && !mhf__ritz_diagonal_damping(&rz)) {
    mhf__ritz_free(&rz); /* not classically damped: the caller keeps the original coordinates */
    mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0, "no modal form: C is not classical");
    return NULL;
  }
  mhf_stepper *in;
  if (rz.m == s->nfull && !s->keep_reduced) {
    if (bi) {
      memset(bi, 0, sizeof *bi);
      bi->n = bi->size = s->nfull;
      bi->modes = rz.modes;
      bi->statics = rz.statics;
      bi->omega_mode = rz.omega_mode;
      bi->mass_fraction = rz.mass_fraction;
    }
    mhf__ritz_free(&rz);
    in = core_create(s->mfull, &s->opt, NULL, s->mfull, err);
  } else {
    in = core_create(rz.red, &s->opt, &rz, s->mfull, err);
    mhf__ritz_free(&rz); /* empty unless core_create failed before taking it */
  }
  if (in) { /* the test hooks of stepper_impl.h follow the shell */
    in->obs = s->obs;
    in->obs_ctx = s->obs_ctx;
    in->relay_maxit = s->relay_maxit;
    in->relay_maxsweep = s->relay_maxsweep;
    if (s->generic)
      mhf__stepper_set_generic(in, 1);
  }
  return in;
}

/* Make the inner stepper the one for ex (rebuilt only when p changes). */
static int shell_ensure(mhf_stepper *s, const mhf_excitation *ex, mhf_error *err) {
  size_t p = shell_modes(s, ex);
  if (s->inner && s->inner_p == p)
    return MHF_OK;
  mhf_stepper_basis_info bi;
  mhf_stepper *in = shell_inner(s, p, &bi, err);
  if (!in)
    return err && err->code ? err->code : MHF_ENOMEM;
  mhf_stepper_destroy(s->inner);
  s->inner = in;
  s->inner_p = p;
  if (!in->rz.red)
    s->span_info = bi;
  return MHF_OK;
}

/* A shell for model m with options opt and the undamped modes of m; NULL
 * on failure, err filled. */
static mhf_stepper *shell_create(const mhf_model *m, const mhf_stepper_options *opt,
                                 mhf_error *err) {
  mhf_stepper *s = calloc(1, sizeof *s);
  mhf__modal *md = calloc(1, sizeof *md);
  if (!s || !md) {
    free(s);
    free(md);
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory creating a stepper");
    return NULL;
  }
  s->shell = 1;
  s->m = s->mfull = m;
  s->n = s->nfull = m->n;
  s->nd = m->nd;
  s->opt = *opt;
  s->modal = md;
  if (mhf__modal_compute(m, md, err)) {
    mhf_stepper_destroy(s);
    return NULL;
  }
  return s;
}

/* The modal form of a full model (docs/stepper.md section 1): the same
 * trapezoidal step in the coordinates of all n undamped modes, where M, K
 * and a classical C are diagonal, so that the free motion and the
 * inherent-damping power cost O(n) a step instead of O(n^2). Taken for
 * the models whose damper rows are dense products anyway (lu_dense) and
 * without viscous dampers (which would couple the modes again), when C is
 * classical to rounding (mhf__ritz_diagonal_damping); phys is the stepper
 * in the original coordinates, returned when the modal form is not taken.
 * NULL (phys destroyed, err filled) when planning it failed: out of
 * memory, or the eigenproblem. */
static mhf_stepper *modal_form_create(mhf_stepper *phys, const mhf_model *m, mhf_error *err) {
  size_t n = phys->n;
  if (n < 2 || !lu_dense(n, phys->nu) || phys->nvis > 0 || phys->sp ||
      phys->opt.path != MHF_STEPPER_PATH_AUTO)
    return phys;
  int diagonal = 1; /* M, C and K diagonal already (then the step is) */
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++)
      if (i != j &&
          (m->M[i + j * n] != 0.0 || phys->Ce[i + j * n] != 0.0 || m->K[i + j * n] != 0.0))
        diagonal = 0;
  if (diagonal)
    return phys;
  mhf_stepper_options o = phys->opt;
  o.reduced = 1;
  o.modes = m->n;
  o.modes_only = 1;
  o.cutoff = 0.0;
  o.mass_fraction = 0.0;
  mhf_error e = {0};
  mhf_stepper *s = shell_create(m, &o, &e);
  if (s) {
    s->modal_form = 1;
    s->keep_reduced = 1;
    if (shell_ensure(s, NULL, &e)) {
      mhf_stepper_destroy(s);
      s = NULL;
    }
  }
  if (!s && e.code != MHF_ENOMEM) /* C is not classical (or the modes failed) */
    return phys;
  mhf_stepper_destroy(phys);
  if (!s && err)
    *err = e;
  return s;
}

mhf_stepper *mhf_stepper_create(const mhf_model *m, const mhf_stepper_options *opt,
                                mhf_error *err) {
  if (!(opt && opt->reduced)) {
    mhf_stepper *s = mhf__stepper_create_original(m, opt, err);
    return s ? modal_form_create(s, m, err) : NULL;
  }
  if (check_create(m, opt, err))
    return NULL;
  mhf_stepper *s = shell_create(m, opt, err);
  if (!s)
    return NULL;
  /* a stated criterion does not depend on the excitation: plan it now */
  if ((opt->cutoff > 0 || opt->mass_fraction > 0 || opt->modes > 0) && shell_ensure(s, NULL, err)) {
    mhf_stepper_destroy(s);
    return NULL;
  }
  return s;
}

/* ------------------------------------------------------------------ */
/* step size and output grid                                            */

static int have_record(const mhf_excitation *ex) {
  return ex && ex->ag && ex->npts > 0;
}

/* Integration step h, output spacing and steps per output; 0 h if none can
 * be chosen (no stiffness, no record, no dt). */
static double choose_step(const mhf_stepper *s, const mhf_excitation *ex, double *outdt,
                          size_t *msub) {
  int rec = have_record(ex) && ex->dt > 0;
  double target = s->opt.dt > 0 ? s->opt.dt : s->hmax;
  double out = s->opt.output_dt > 0 ? s->opt.output_dt : (rec ? ex->dt : 0.0);
  double h;
  if (out <= 0) {
    if (!isfinite(target))
      return *outdt = 0, *msub = 0, 0.0;
    h = target;
    out = h;
  } else {
    /* Prefer steps that divide the record step too, so that the
     * breakpoints of a_g fall on step boundaries: the record step's own
     * division (the step of the default output spacing) whenever out is a
     * multiple of it, so that the step, and with it the response and its
     * peaks, does not depend on the output spacing. */
    double base = out;
    if (rec && (s->opt.dt <= 0 || s->opt.dt <= ex->dt * (1 + 1e-9))) {
      double kr = isfinite(target) ? ceil(ex->dt / target - 1e-9) : 1.0;
      kr = kr < 1 ? 1 : kr;
      double ratio = out / (ex->dt / kr), rr = floor(ratio + 0.5);
      if (rr >= 1 && fabs(ratio - rr) < 1e-9 * rr)
        base = ex->dt;
    }
    double k = isfinite(target) ? ceil(base / target - 1e-9) : 1.0;
    if (k < 1)
      k = 1;
    h = base / k;
  }
  *outdt = out;
  double ms = floor(out / h + 0.5);
  /* clamped before the conversion (a stiffness of 1e120 makes h tiny); the
   * run refuses the step count anyway */
  *msub = ms < 1 ? 1 : ms > 4503599627370496.0 ? (size_t)4503599627370496.0 : (size_t)ms;
  return h;
}

double mhf_stepper_step(const mhf_stepper *s, const mhf_excitation *ex) {
  if (!s)
    return 0.0;
  if (s->shell) {
    size_t p = shell_modes(s, ex);
    if (s->inner && s->inner_p == p)
      return mhf_stepper_step(s->inner, ex);
    mhf_error e;
    mhf_stepper *in = shell_inner(s, p, NULL, &e); /* a query: planned and dropped */
    double h = in ? mhf_stepper_step(in, ex) : 0.0;
    mhf_stepper_destroy(in);
    return h;
  }
  double outdt;
  size_t msub;
  return choose_step(s, ex, &outdt, &msub);
}

/* A = M + h/2 Ce + h^2/4 K;  B1 = A^{-1}(M - h/2 Ce - h^2/4 K), B2 = h A^{-1} K,
 * q = -h A^{-1} M r, G = h A^{-1} Lu^T, W = Lu G. */
static int setup_h(mhf_stepper *s, double h, mhf_error *err) {
  if (s->h == h)
    return MHF_OK;
  if (s->sp)
    return mhf__sparse_setup_h(s, h, err);
  const mhf_model *m = s->m;
  size_t n = s->n, nn = n * n, nu = s->nu;
  double *R = s->RHS;
  for (size_t k = 0; k < nn; k++) {
    double mc = m->M[k], cc = 0.5 * h * s->Ce[k], kk = 0.25 * h * h * m->K[k];
    s->A[k] = mc + cc + kk;
    R[k] = mc - cc - kk;
    R[nn + k] = h * m->K[k];
  }
  for (size_t i = 0; i < n; i++)
    R[2 * nn + i] = -h * s->Mr[i];
  for (size_t j = 0; j < nu; j++)
    for (size_t i = 0; i < n; i++)
      R[2 * nn + n + j * n + i] = h * s->Lu[j * n + i];
  int info;
  if (n <= MHF__SMALL_N) {
    /* Small models: an inline Cholesky. Besides being cheap it keeps a
     * threaded BLAS from waking (and spinning) its worker pool for a 6 x 6
     * factorisation, which would otherwise dominate the CPU time of a run. */
    memcpy(s->lawork, s->A, nn * sizeof(double));
    info = chol(n, s->lawork);
    if (!info)
      for (size_t c = 0; c < 2 * n + 1 + nu; c++)
        mhf__chol_solve(n, s->lawork, R + c * n);
  } else {
    info = mhf__solve_spd_work(s->A, n, R, 2 * n + 1 + nu, s->lawork);
  }
  if (info)
    return mhf_error_set(err, info == MHF__LA_NOMEM ? MHF_ENOMEM : MHF_ESINGULAR, NULL, 0, 0,
                         "the step matrix M + h/2 C + h^2/4 K (h = %g) could not be factored "
                         "(LAPACK info %d)",
                         h, info);
  memcpy(s->B1, R, nn * sizeof(double));
  memcpy(s->B2, R + nn, nn * sizeof(double));
  /* diagonal step matrices (the modal form): the step uses the diagonals
   * (not in the test hook's generic step, which checks they give the
   * dense products' bits) */
  const double *diag_of[5] = {s->B1, s->B2, m->C, s->MinvCe, s->MinvK};
  s->diag = !s->generic;
  for (size_t c = 0; c < 5; c++)
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) {
        double e = diag_of[c][i + j * n];
        if (i == j)
          s->dg[c * n + i] = e;
        else if (e != 0.0)
          s->diag = 0;
      }
  memcpy(s->q, R + 2 * nn, n * sizeof(double));
  memcpy(s->G, R + 2 * nn + n, n * nu * sizeof(double));
  for (size_t a = 0; a < nu; a++)
    for (size_t b = 0; b < nu; b++)
      s->W[a + b * nu] =
          0.5 * (dot(n, s->Lu + a * n, s->G + b * n) + dot(n, s->Lu + b * n, s->G + a * n));
  s->rcache.m = 0; /* W changed */
  s->hq_ok = 0;
  s->wf_ok = 0;
  s->h = h;
  return MHF_OK;
}

/* ------------------------------------------------------------------ */
/* the step, by its copy for the model's size (stepper_step.h)          */

/* The size n of the copies of step_core and output_core compiled with
 * n = nu = ng constant (stepper_copies_lo.c, stepper_copies_hi.c), for
 * the small models whose friction dampers are rigid, one group per DOF,
 * each group one damper or a run of twins (a damper, or an identical
 * pair, in every storey: the frame); 0 for the generic body. Constant trip
 * counts let the compiler unroll and vectorise their loops (a quarter less
 * time per step for the frame). */
static size_t copy_size(const mhf_stepper *s) {
  return !s->generic && s->gone && s->nu == s->n && s->ng == s->n && s->n <= MHF__COPY_N_MAX ? s->n
                                                                                             : 0;
}

/* CALL(c) for the constant c = copy_size(s), when there is a copy. With
 * MHF_NO_STEP_COPIES (the fuzz build, CMakeLists.txt: instrumented for
 * libFuzzer, ASan and UBSan, the eight copies took 3.5 of its 6 minutes of
 * compiling on the Zen 1 host) the generic body only, which the copies
 * match bit for bit (tests/unit/test_stepper_mdof.c, test_specialised). */
#ifdef MHF_NO_STEP_COPIES
#define WITH_COPY_SIZE(s, CALL) (void)copy_size(s);
#else
// clang-format off
#define WITH_COPY_SIZE(s, CALL)                                                                    \
  switch (copy_size(s)) {                                                                          \
  case 1: CALL(1); case 2: CALL(2); case 3: CALL(3); case 4: CALL(4);                              \
  case 5: CALL(5); case 6: CALL(6); case 7: CALL(7); case 8: CALL(8);                              \
  default: break;                                                                                  \
  }
// clang-format on
#endif

/* The generic bodies (any size) are compiled twice, for x86-64's baseline
 * and for AVX2, the copy chosen when the library loads (GCC's and
 * Clang's target_clones, an ifunc): the dense path's n^2 loops (the free
 * motion, G F, W F0, the end rates, x^T C x) run four lanes wide instead
 * of two on a large model. The same IEEE operations lane by lane, no FMA
 * (ISO C: no contraction), no reassociated sums: the same bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(MHF_NO_TARGET_CLONES)
#define MHF__WIDE __attribute__((target_clones("avx2", "default")))
#else
#define MHF__WIDE
#endif

/* An output sample, by output_core's copy for the model's size when it
 * has one (stepper_copies_*.c). */
MHF__WIDE static int output_generic(mhf_stepper *s, const mhf_excitation *ex, double t,
                                    mhf_history *hs, size_t idx, mhf_error *err) {
  return output_core(s, ex, t, hs, idx, err, s->n, s->nu, s->ng);
}

static int output_sample(mhf_stepper *s, const mhf_excitation *ex, double t, mhf_history *hs,
                         size_t idx, mhf_error *err) {
#define OUTPUT_COPY(c) return mhf__stepper_output_c##c(s, ex, t, hs, idx, err)
  WITH_COPY_SIZE(s, OUTPUT_COPY)
#undef OUTPUT_COPY
  return output_generic(s, ex, t, hs, idx, err);
}

MHF__WIDE static int run_generic(mhf_stepper *s, const mhf_excitation *ex, size_t nsteps,
                                 size_t msub, mhf_history *hs, energy_acc *en, mhf_error *err) {
  return run_core(s, ex, nsteps, msub, hs, en, err, s->n, s->nu, s->ng, 0, output_generic);
}

static int run_steps(mhf_stepper *s, const mhf_excitation *ex, size_t nsteps, size_t msub,
                     mhf_history *hs, energy_acc *en, mhf_error *err) {
#define RUN_COPY(c) return mhf__stepper_run_c##c(s, ex, nsteps, msub, hs, en, err)
  WITH_COPY_SIZE(s, RUN_COPY)
#undef RUN_COPY
  return run_generic(s, ex, nsteps, msub, hs, en, err);
}

/* ------------------------------------------------------------------ */
/* run                                                                  */

/* The state at t = 0 from y0, v0 (NULL: zero; reduced: the M-orthogonal
 * projection q = Psi^T M y), the dampers' P, N, z, f there (E4, E7).
 * Returns the initial energy (kinetic, strain, braces). */
static double initial_state(mhf_stepper *s, const double *y0, const double *v0) {
  const mhf_model *m = s->m;
  size_t n = s->n, nd = s->nd, nu = s->nu, ng = s->ng;
  if (s->rz.red) {
    const double *src[2] = {y0, v0};
    double *dst[2] = {s->y, s->v};
    size_t nf = s->nfull;
    const double *Mf = s->mfull->M;
    for (int w = 0; w < 2; w++) {
      for (size_t a = 0; a < n; a++)
        dst[w][a] = 0.0;
      if (!src[w])
        continue;
      for (size_t i = 0; i < nf; i++)
        s->tmpn[i] = 0.0;
      gemv_acc(nf, Mf, src[w], 1.0, s->tmpn);
      for (size_t a = 0; a < n; a++)
        dst[w][a] = dot(nf, s->rz.Psi + a * nf, s->tmpn);
    }
  } else {
    for (size_t i = 0; i < n; i++) {
      s->y[i] = y0 ? y0[i] : 0.0;
      s->v[i] = v0 ? v0[i] : 0.0;
    }
  }
  for (size_t j = 0; j < nu; j++) {
    s->unit_def[j] = dot(n, s->Lu + j * n, s->y);
    s->unit_rate[j] = dot(n, s->Lu + j * n, s->v);
    s->dir[j] = (signed char)sgn(s->unit_rate[j]);
    s->st[j] = 0;
  }
  double e0 = 0.5 * quad_sym(n, m->M, s->v) + 0.5 * quad_sym(n, m->K, s->y);
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    double dk = dot(n, d->L, s->y), rk = dot(n, d->L, s->v);
    /* E4 at t = 0: a zero initial rate makes t = 0 the latest zero of the
     * rate, so P = delta(0); otherwise the structure was at rest: P = 0. */
    s->P[k] = rk == 0.0 ? dk : 0.0;
    s->N[k] = mhf__law_command(d, s->P[k], dk); /* actuator at its command */
    s->z[k] = 0.0;
    s->f[k] = 0.0;
    s->edis[k] = 0.0;
    s->stk[k] = 0;
    s->vr[k] = rk;
    long j = s->unit_of[k];
    if (j >= (long)ng) {
      /* a braced device deformed monotonically from 0 to delta(0) */
      s->f[k] = mhf__brace_return(s->kbt[j], d->count * d->mu * s->N[k], dk, &s->z[k], NULL);
      e0 += 0.5 * s->f[k] * s->f[k] / s->kbt[j];
    }
  }
  return e0;
}

/* The run's statistics: step, steps, energies and their balance (e0 the
 * initial energy), per damper the energy dissipated and the stuck share. */
static void fill_stats(const mhf_stepper *s, mhf_stepper_stats *stats, const energy_acc *en,
                       double e0, double h, size_t nsteps) {
  const mhf_model *m = s->m;
  size_t n = s->n, nd = s->nd, nu = s->nu, ng = s->ng;
  stats->dt_step = h;
  stats->steps = nsteps;
  double ed = 0.0;
  for (size_t k = 0; k < nd; k++) {
    ed += s->edis[k];
    if (stats->energy_dissipated)
      stats->energy_dissipated[k] = s->edis[k];
    if (stats->stick_fraction)
      stats->stick_fraction[k] = nsteps ? (double)s->stk[k] / (double)nsteps : 0.0;
  }
  double es = 0.5 * quad_sym(n, m->K, s->y);
  for (size_t j = ng; j < nu; j++) {
    double fk = s->f[s->ubr[j]];
    es += 0.5 * fk * fk / s->kbt[j];
  }
  stats->energy_input = en->in + e0;
  stats->energy_kinetic = 0.5 * quad_sym(n, m->M, s->v);
  stats->energy_strain = es;
  stats->energy_inherent = en->inherent;
  stats->energy_dampers = ed;
  double bal = stats->energy_kinetic + es + en->inherent + ed;
  double in = stats->energy_input;
  stats->energy_balance_error = in != 0 ? fabs(in - bal) / fabs(in) : fabs(bal);
}

int mhf_stepper_run(mhf_stepper *s, const mhf_excitation *ex, const double *y0, const double *v0,
                    double duration, mhf_history **out, mhf_stepper_stats *stats, mhf_error *err) {
  if (!s || !out)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_stepper_run: no stepper or output");
  *out = NULL;
  if (s->shell) {
    /* check what the inner stepper cannot see before planning for ex */
    if (have_record(ex) && !(ex->dt > 0 && isfinite(ex->dt)))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the record step must be > 0");
    int rc = shell_ensure(s, ex, err);
    return rc ? rc : mhf_stepper_run(s->inner, ex, y0, v0, duration, out, stats, err);
  }
  if (!(duration >= 0) || !isfinite(duration))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "duration must be finite and >= 0");
  if (have_record(ex) && !(ex->dt > 0 && isfinite(ex->dt)))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the record step must be > 0");
  if (have_record(ex))
    for (size_t k = 0; k < ex->npts; k++)
      if (!isfinite(ex->ag[k]))
        return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                             "the ground acceleration is not finite at sample %zu", k);
  const mhf_model *m = s->m;
  size_t n = s->n, nd = s->nd, ng = s->ng;
  for (size_t i = 0; i < s->nfull; i++)
    if ((y0 && !isfinite(y0[i])) || (v0 && !isfinite(v0[i])))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the initial state is not finite");
  double outdt;
  size_t msub;
  double h = choose_step(s, ex, &outdt, &msub);
  if (!(h > 0))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "cannot choose a time step (no stiffness, no record): give dt");
  int rc = setup_h(s, h, err);
  if (rc)
    return rc;
  double ntf = floor(duration / outdt + 1e-9);
  /* refused before the history is allocated (the FFT response has the same cap) */
  if (ntf + 1 > MHF__MAX_SAMPLES)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "duration / output spacing = %.3g samples is more than the %zu "
                         "supported",
                         ntf + 1, (size_t)MHF__MAX_SAMPLES);
  size_t nt = (size_t)ntf + 1;
  /* days of computing are refused as an input error, not started */
  double steps_d = fmax((double)(nt - 1) * (double)msub, duration / h);
  if (steps_d > MHF__MAX_STEPS)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "duration / step = %.3g steps is more than the %.0e supported (step "
                         "%.3g s: the highest natural frequency is %.3g rad/s)",
                         steps_d, MHF__MAX_STEPS, h, s->omega_max);
  size_t nsteps = (nt - 1) * msub;
  mhf_history *hs = mhf_history_create(s->nfull, nd, nt, outdt, err);
  if (!hs)
    return MHF_ENOMEM;

  double e0 = initial_state(s, y0, v0);
  energy_acc en = {0};
  en.ag_prev = ag_at(ex, 0.0);
  ag_cursor_init(&en.agc, ex);
  en.vcv_prev = quad_sym(n, m->C, s->v);
  en.mrv_prev = dot(n, s->Mr, s->v);

  s->steady = 0; /* (the quick step needs a full one before it) */
  s->full_steps = 0;
  memset(s->pchg, 1, ng); /* no bounds formed yet */
  s->wf_ok = 0;
  s->hq_ok = 0;
  s->rcache.m = 0; /* the kept relay factor's bits depend on its updates: none from a run before */
  mhf__peak_track pt;
  rc = mhf__peaks_begin(&pt, s, ex, err);
  en.pt = &pt;
  if (!rc)
    rc = output_sample(s, ex, 0.0, hs, 0, err);
  if (!rc)
    rc = run_steps(s, ex, nsteps, msub, hs, &en, err);
  if (rc) {
    mhf__peaks_free(&pt);
    mhf_history_destroy(hs);
    return rc;
  }
  mhf__sync_twins(s);
  mhf__peaks_end(&pt, s, hs);
  if (stats)
    fill_stats(s, stats, &en, e0, h, nsteps);
  *out = hs;
  return MHF_OK;
}

int mhf_stepper_basis(mhf_stepper *s, const mhf_excitation *ex, mhf_stepper_basis_info *info,
                      mhf_error *err) {
  if (!s || !info)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_stepper_basis: no stepper or output");
  memset(info, 0, sizeof *info);
  if (s->shell) {
    int rc = shell_ensure(s, ex, err);
    if (rc)
      return rc;
    if (!s->inner->rz.red) { /* the basis spans: the full model runs */
      *info = s->span_info;
      info->omega_max = s->inner->omega_max;
      return MHF_OK;
    }
    if (s->modal_form) { /* the full model, in other coordinates */
      info->n = info->size = info->modes = s->nfull;
      info->omega_max = s->inner->omega_max;
      info->mass_fraction = 1.0;
      return MHF_OK;
    }
    s = s->inner;
  }
  info->n = s->nfull;
  info->size = s->n;
  info->omega_max = s->omega_max;
  if (s->rz.red) {
    info->modes = s->rz.modes;
    info->statics = s->rz.statics;
    info->omega_mode = s->rz.omega_mode;
    info->mass_fraction = s->rz.mass_fraction;
  } else {
    info->modes = s->n;
    info->mass_fraction = 1.0;
  }
  return MHF_OK;
}

void mhf__stepper_set_observer(mhf_stepper *s, mhf__stepper_observer fn, void *ctx) {
  s->obs = fn;
  s->obs_ctx = ctx;
  if (s->inner)
    mhf__stepper_set_observer(s->inner, fn, ctx);
}

void mhf__stepper_set_generic(mhf_stepper *s, int generic) {
  if (!s)
    return;
  s->generic = generic;
  s->h = 0.0; /* the step matrices again (setup_h: diag) */
  if (!s->shell) {
    build_runs(s, !generic);
    set_quick(s, !generic);
  }
  if (s->inner)
    mhf__stepper_set_generic(s->inner, generic);
}

void mhf__stepper_set_keep_reduced(mhf_stepper *s, int keep) {
  if (!s || !s->shell)
    return;
  s->keep_reduced = keep != 0;
  mhf_stepper_destroy(s->inner); /* planned again by the next run or query */
  s->inner = NULL;
  s->inner_p = 0;
}

void mhf__stepper_set_relay_limits(mhf_stepper *s, size_t max_iterations, size_t max_sweeps) {
  s->relay_maxit = max_iterations;
  s->relay_maxsweep = max_sweeps;
  if (s->inner)
    mhf__stepper_set_relay_limits(s->inner, max_iterations, max_sweeps);
}

mhf_stepper *mhf__stepper_create_original(const mhf_model *m, const mhf_stepper_options *opt,
                                          mhf_error *err) {
  if (check_create(m, opt, err))
    return NULL;
  if (opt && opt->reduced)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "the original coordinates of a full model"),
           NULL;
  return core_create(m, opt, NULL, m, err);
}

const char *mhf_stepper_path(const mhf_stepper *s) {
  if (!s)
    return "dense";
  if (s->modal_form)
    return "modal";
  if (s->shell)
    return s->inner && !s->inner->rz.red ? mhf_stepper_path(s->inner) : "reduced";
  return s->sp ? "sparse" : "dense";
}

int mhf__stepper_modal_form(const mhf_stepper *s) {
  return s && s->modal_form;
}
