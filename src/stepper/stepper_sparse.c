/* stepper_sparse.c - the sparse path of the time-stepper (stepper_sparse.h). */
#include "stepper_sparse.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "base/band.h"
#include "base/la.h"
#include "mhf/model.h"
#include "relay.h"
#include "stepper_law.h"
#include "stepper_state.h"

/* the same pivot test as the dense step matrices' (stepper.c) */
#define SPARSE_PIVOT_TOL 1e-11

static void *own(mhf__sparse *sp, size_t cnt, size_t size) {
  return mhf__calloc_kept(sp->own, &sp->nown, sizeof sp->own / sizeof sp->own[0], cnt, size);
}

void mhf__sparse_free(mhf__sparse *sp) {
  if (!sp)
    return;
  for (size_t i = 0; i < sp->nown; i++)
    free(sp->own[i]);
  free(sp);
}

/* the band [lo, hi) of the nonzeros of x (n entries); lo = hi = 0 if none */
static void nz_range(const double *x, size_t n, size_t *lo, size_t *hi) {
  size_t a = 0, b = n;
  while (a < n && x[a] == 0.0)
    a++;
  while (b > a && x[b - 1] == 0.0)
    b--;
  *lo = a < b ? a : 0;
  *hi = a < b ? b : 0;
}

static double dot_rng(const double *a, const double *x, size_t lo, size_t hi) {
  double s = 0.0;
  if (hi - lo == 2) /* a storey row */
    return (s + a[lo] * x[lo]) + a[lo + 1] * x[lo + 1];
  for (size_t i = lo; i < hi; i++)
    s += a[i] * x[i];
  return s;
}

/* x += c a on a's band */
static void axpy_rng(double c, const double *a, double *x, size_t lo, size_t hi) {
  if (hi - lo == 2) { /* a storey row */
    x[lo] += c * a[lo];
    x[lo + 1] += c * a[lo + 1];
    return;
  }
  for (size_t i = lo; i < hi; i++)
    x[i] += c * a[i];
}

/* A unit's row on its band [lulo, luhi): compact, lw entries a unit (the
 * dense rows are n apart: a page each at n = 512) */
static inline const double *urow(const mhf__sparse *sp, size_t j) {
  return sp->lv + j * sp->lw;
}

static inline double udot(const mhf_stepper *s, size_t j, const double *x) {
  const double *l = urow(s->sp, j);
  size_t lo = s->lulo[j], len = s->luhi[j] - lo;
  double t = 0.0;
  if (len == 2) /* a storey row */
    return (t + l[0] * x[lo]) + l[1] * x[lo + 1];
  for (size_t i = 0; i < len; i++)
    t += l[i] * x[lo + i];
  return t;
}

static inline void uaxpy(const mhf_stepper *s, size_t j, double c, double *x) {
  const double *l = urow(s->sp, j);
  size_t lo = s->lulo[j], len = s->luhi[j] - lo;
  if (len == 2) {
    x[lo] += c * l[0];
    x[lo + 1] += c * l[1];
    return;
  }
  for (size_t i = 0; i < len; i++)
    x[lo + i] += c * l[i];
}

/* ------------------------------------------------------------------ */
/* planning                                                             */

/* The half-bandwidth of M, C, Ce (C + viscous dampers, into Ce) and K and
 * of the friction units' rows. */
static size_t model_band(const mhf_stepper *s, double *Ce) {
  const mhf_model *m = s->m;
  size_t n = s->n, b = 0;
  mhf_model_damping_total(m, Ce);
  const double *mats[4] = {m->M, m->C, Ce, m->K};
  for (size_t c = 0; c < 4; c++) {
    size_t bc = mhf__band_width(mats[c], n);
    b = bc > b ? bc : b;
  }
  for (size_t j = 0; j < s->nu; j++)
    if (s->luhi[j] > s->lulo[j] + 1 && s->luhi[j] - s->lulo[j] - 1 > b)
      b = s->luhi[j] - s->lulo[j] - 1;
  return b;
}

static int plan_arrays(mhf__sparse *sp, size_t n, size_t nu, size_t nd, size_t ng) {
  size_t wn = sp->w * n;
  double **bands[] = {&sp->Mb, &sp->Cb, &sp->Ceb, &sp->Kb, &sp->Ab, &sp->Af, &sp->Rb, &sp->AF};
  for (size_t i = 0; i < sizeof bands / sizeof bands[0]; i++)
    if (!(*bands[i] = own(sp, wn, sizeof(double))))
      return -1;
  double **vecs[] = {&sp->Mf, &sp->b0, &sp->gK, &sp->v1};
  for (size_t i = 0; i < sizeof vecs / sizeof vecs[0]; i++)
    if (!(*vecs[i] = own(sp, n, sizeof(double))))
      return -1;
  if (!(sp->t = own(sp, n > ng ? n : ng, sizeof(double)))) /* (also the rigid units' forces) */
    return -1;
  size_t **idx[] = {&sp->plo, &sp->phi, &sp->R, &sp->lst};
  for (size_t i = 0; i < sizeof idx / sizeof idx[0]; i++)
    if (!(*idx[i] = own(sp, nu, sizeof(size_t))))
      return -1;
  if (!(sp->dlo = own(sp, nd, sizeof(size_t))) || !(sp->dhi = own(sp, nd, sizeof(size_t))) ||
      !(sp->Wd = own(sp, nu, sizeof(double))) || !(sp->xw = own(sp, nu, sizeof(double))) ||
      !(sp->rw = own(sp, nu, sizeof(double))) || !(sp->Dinv = own(sp, nu, sizeof(double))) ||
      !(sp->key = own(sp, nu, 1)) || !(sp->ist = own(sp, nu, 1)) || !(sp->inv = own(sp, nu, 1)) ||
      !(sp->nkey = own(sp, nu, 1)) || !(sp->bord = own(sp, nu, sizeof(size_t))) ||
      !(sp->Z = own(sp, n * ng, sizeof(double))) || !(sp->S = own(sp, ng * ng, sizeof(double))))
    return -1;
  return 0;
}

int mhf__sparse_plan(mhf_stepper *s, mhf_error *err) {
  s->sp = NULL;
  int path = s->opt.path;
  if (s->rz.red || path == MHF_STEPPER_PATH_DENSE || s->n < 1)
    return MHF_OK;
  size_t n = s->n, b = model_band(s, s->Ce);
  if (path != MHF_STEPPER_PATH_SPARSE &&
      !(n >= MHF__SPARSE_MIN_N && (b + 1) * MHF__SPARSE_BAND_RATIO <= n &&
        s->ng <= MHF__SPARSE_MAX_RIGID))
    return MHF_OK;
  mhf__sparse *sp = calloc(1, sizeof *sp);
  if (sp) {
    sp->b = b;
    sp->w = b + 1;
  }
  if (!sp || plan_arrays(sp, n, s->nu, s->nd, s->ng)) {
    mhf__sparse_free(sp);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory creating a sparse stepper for %zu DOFs", n);
  }
  for (size_t k = 0; k < s->nd; k++)
    nz_range(s->m->dampers[k].L, n, &sp->dlo[k], &sp->dhi[k]);
  sp->lw = 1;
  for (size_t j = 0; j < s->nu; j++)
    if (s->luhi[j] - s->lulo[j] > sp->lw)
      sp->lw = s->luhi[j] - s->lulo[j];
  if (!(sp->lv = own(sp, s->nu * sp->lw, sizeof(double)))) {
    mhf__sparse_free(sp);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory creating a sparse stepper for %zu DOFs", n);
  }
  for (size_t j = 0; j < s->nu; j++)
    memcpy(sp->lv + j * sp->lw, s->Lu + j * n + s->lulo[j],
           (s->luhi[j] - s->lulo[j]) * sizeof(double));
  /* the braces by the end of their rows' bands (insertion: in storey
   * order already for a chain, O(nb) then) */
  for (size_t k = 0, nb = s->nu - s->ng; k < nb; k++) {
    size_t j = s->ng + k, i = k;
    for (; i > 0 && s->luhi[sp->bord[i - 1]] > s->luhi[j]; i--)
      sp->bord[i] = sp->bord[i - 1];
    sp->bord[i] = j;
  }
  s->sp = sp;
  return MHF_OK;
}

/* ------------------------------------------------------------------ */
/* the h-independent part                                               */

/* x = M^-1 x */
static void mass_solve(const mhf__sparse *sp, size_t n, double *x) {
  if (sp->mdiag)
    for (size_t i = 0; i < n; i++)
      x[i] *= sp->Mf[i];
  else
    mhf__band_solve(n, sp->b, sp->Mf, x);
}

/* M's factor (or its inverse diagonal) */
static int mass_factor(mhf__sparse *sp, const mhf_model *m, size_t n, mhf_error *err) {
  sp->mdiag = mhf__band_width(m->M, n) == 0;
  int bad = 0;
  if (sp->mdiag) {
    for (size_t i = 0; i < n; i++) {
      double d = m->M[i + i * n];
      bad |= !(d > 0);
      sp->Mf[i] = 1.0 / d;
    }
  } else {
    double *F = sp->AF; /* (free until setup_h) */
    memcpy(F, sp->Mb, sp->w * n * sizeof(double));
    bad = mhf__band_chol(n, sp->b, F, SPARSE_PIVOT_TOL);
    if (!bad) { /* the factor into Mf's place: a band (w n), so Mf grows */
      double *Mf = own(sp, sp->w * n, sizeof(double));
      if (!Mf)
        return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory (sparse stepper)");
      memcpy(Mf, F, sp->w * n * sizeof(double));
      sp->Mf = Mf;
    }
  }
  if (bad)
    return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                         "the mass matrix could not be factored (a band pivot is not positive)");
  return MHF_OK;
}

/* The peaks' and outputs' dense maps M^-1 Ce, M^-1 K, M^-1 Lu^T (the bands
 * of its columns) and W0 = Lu M^-1 Lu^T on the groups. */
static void mass_maps(mhf_stepper *s) {
  mhf__sparse *sp = s->sp;
  const mhf_model *m = s->m;
  size_t n = s->n, nu = s->nu;
  for (size_t j = 0; j < n; j++) {
    memcpy(s->MinvCe + j * n, s->Ce + j * n, n * sizeof(double));
    memcpy(s->MinvK + j * n, m->K + j * n, n * sizeof(double));
    mass_solve(sp, n, s->MinvCe + j * n);
    mass_solve(sp, n, s->MinvK + j * n);
  }
  for (size_t j = 0; j < nu; j++) {
    double *c = s->MinvLu + j * n;
    memcpy(c, s->Lu + j * n, n * sizeof(double));
    mass_solve(sp, n, c);
    nz_range(c, n, &sp->plo[j], &sp->phi[j]);
  }
  /* (only the groups' block: the outputs' reaction problem is theirs) */
  for (size_t a = 0; a < s->ng; a++)
    for (size_t b = 0; b < s->ng; b++) {
      const double *la = s->Lu + a * n, *lb = s->Lu + b * n;
      s->W0[a + b * nu] = 0.5 * (dot_rng(la, s->MinvLu + b * n, s->lulo[a], s->luhi[a]) +
                                 dot_rng(lb, s->MinvLu + a * n, s->lulo[b], s->luhi[b]));
    }
}

int mhf__sparse_static(mhf_stepper *s, mhf_error *err) {
  mhf__sparse *sp = s->sp;
  const mhf_model *m = s->m;
  size_t n = s->n, b = sp->b, w = sp->w;
  mhf__band_from_dense(m->M, n, b, sp->Mb);
  mhf__band_from_dense(m->C, n, b, sp->Cb);
  mhf__band_from_dense(s->Ce, n, b, sp->Ceb);
  mhf__band_from_dense(m->K, n, b, sp->Kb);
  mhf__band_symv(n, b, sp->Mb, m->r, s->Mr);
  int rc = mass_factor(sp, m, n, err);
  if (rc)
    return rc;
  mass_maps(s);
  /* the highest natural frequency of K + sum k_b L^T L (the braces) */
  double *Kbr = sp->Ab; /* (free until setup_h) */
  memcpy(Kbr, sp->Kb, w * n * sizeof(double));
  for (size_t j = s->ng; j < s->nu; j++)
    mhf__band_add_outer(n, b, Kbr, urow(sp, j), s->lulo[j], s->luhi[j], s->kbt[j]);
  double w2max = 0.0;
  int info = mhf__eig_band_max(Kbr, sp->Mb, n, b, &w2max);
  return mhf__stepper_set_omega(s, info, w2max, err);
}

/* ------------------------------------------------------------------ */
/* the step matrices                                                    */

/* x = A^-1 x */
static void a_solve(mhf_stepper *s, double *x) {
  mhf__band_solve(s->n, s->sp->b, s->sp->Af, x);
  s->sp->solves++;
}

int mhf__sparse_setup_h(mhf_stepper *s, double h, mhf_error *err) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, wn = sp->w * n, nu = s->nu;
  for (size_t k = 0; k < wn; k++) {
    double mc = sp->Mb[k], cc = 0.5 * h * sp->Ceb[k], kk = 0.25 * h * h * sp->Kb[k];
    sp->Ab[k] = mc + cc + kk;
    sp->Rb[k] = mc - cc - kk;
  }
  memcpy(sp->Af, sp->Ab, wn * sizeof(double));
  if (mhf__band_chol(n, sp->b, sp->Af, SPARSE_PIVOT_TOL))
    return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                         "the step matrix M + h/2 C + h^2/4 K (h = %g) could not be factored "
                         "(a band pivot is not positive)",
                         h);
  s->h = h;                         /* (a_solve reads the factor only) */
  for (size_t j = 0; j < nu; j++) { /* W's diagonal h l_j^T A^-1 l_j (the relay's scales) */
    double *t = sp->t;
    memset(t, 0, n * sizeof(double));
    uaxpy(s, j, h, t);
    a_solve(s, t);
    sp->Wd[j] = udot(s, j, t);
  }
  for (size_t j = s->ng; j < nu; j++) /* a brace's 1 / D = h k_b / 4 (D of step_setup) */
    sp->Dinv[j] = 1.0 / (4.0 / (h * s->kbt[j]));
  sp->key_ok = 0;
  sp->R_ok = 0;
  s->diag = 0;
  s->rcache.m = 0;
  s->wf_ok = 0;
  return MHF_OK;
}

void mhf__sparse_free_motion(mhf_stepper *s, double aavg) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, b = sp->b;
  double h = s->h, *b0 = sp->b0;
  mhf__band_symv(n, b, sp->Rb, s->v, b0);
  mhf__band_symv_acc(n, b, sp->Kb, s->y, -h, b0);
  for (size_t i = 0; i < n; i++)
    b0[i] -= h * s->Mr[i] * aavg;
  memcpy(s->vf, b0, n * sizeof(double));
  a_solve(s, s->vf);
}

/* ------------------------------------------------------------------ */
/* the relay on the structure                                           */

/* t = h sum_j c_j l_j over the units (c_j = 0 skipped) */
static void scatter_units(const mhf_stepper *s, const double *c, double *t) {
  size_t n = s->n;
  memset(t, 0, n * sizeof(double));
  for (size_t j = 0; j < s->nu; j++)
    if (c[j] != 0.0)
      uaxpy(s, j, s->h * c[j], t);
}

/* The factor AF of A + h sum over the stuck braces of the active set
 * (ist 0) l l^T / D: the kept one when it is for the same braces, else
 * refactored from the first column a change touches (the columns before
 * it keep their factor). Returns the factor to solve with, or NULL when it
 * is singular. */
static const double *stuck_factor(mhf_stepper *s) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, ng = s->ng, nu = s->nu, w = sp->w;
  signed char *nk = sp->nkey; /* the new key */
  size_t p = sp->key_ok ? n : 0;
  int any = 0;
  for (size_t j = ng; j < nu; j++) {
    nk[j] = (signed char)(sp->inv[j] && sp->ist[j] == 0);
    any |= nk[j];
    if (sp->key[j] != nk[j] && s->lulo[j] < p)
      p = s->lulo[j];
  }
  if (!any) /* (AF stays the factor of its key) */
    return sp->Af;
  if (p == n)
    return sp->AF;
  memcpy(sp->key + ng, nk + ng, nu - ng);
  memcpy(sp->AF + p * w, sp->Ab + p * w, (n - p) * w * sizeof(double));
  /* the stuck braces whose rows reach column p or beyond (bord: by luhi) */
  size_t lo = 0, hi = nu - ng;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (s->luhi[sp->bord[mid]] > p)
      hi = mid;
    else
      lo = mid + 1;
  }
  for (size_t k = lo; k < nu - ng; k++) {
    size_t j = sp->bord[k];
    if (!nk[j])
      continue;
    const double *l = urow(sp, j), c = s->h * sp->Dinv[j];
    size_t a = s->lulo[j];
    if (s->luhi[j] - a == 2 && a >= p) { /* a storey row, in the columns refactored */
      double *col = sp->AF + a * w;
      col[0] += c * l[0] * l[0];
      col[1] += c * l[0] * l[1];
      col[w] += c * l[1] * l[1];
    } else {
      mhf__band_add_outer_from(n, sp->b, sp->AF, l, a, s->luhi[j], c, p);
    }
  }
  sp->kgen++;
  sp->nchol++;
  sp->key_ok = !mhf__band_chol_from(n, sp->b, sp->AF, SPARSE_PIVOT_TOL, p);
  return sp->key_ok ? sp->AF : NULL;
}

/* The Schur complement of the stuck rigid units (R: ist 0, j < ng) with
 * the factor F: Z = F^-1 h Lu_R^T, S = chol(Lu_R Z), kept while R and F
 * last. Returns 0, or 1 when S is singular (dependent rows). */
static int rigid_schur(mhf_stepper *s, size_t nv, const double *F) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, nr = 0;
  if (s->ng == 0) /* no rigid units */
    return 0;
  /* (Z is for one factor: A's, or AF for one key) */
  int same = sp->R_ok && sp->zf == F && (F == sp->Af || sp->zgen == sp->kgen);
  for (size_t a = 0; a < nv; a++) {
    size_t j = s->vidx[a];
    if (j < s->ng && sp->ist[j] == 0) {
      same &= nr < sp->nR && sp->R[nr] == j;
      sp->lst[nr++] = j;
    }
  }
  same &= nr == sp->nR;
  if (same)
    return 0;
  sp->zf = F;
  sp->zgen = sp->kgen;
  sp->nR = nr;
  memcpy(sp->R, sp->lst, nr * sizeof(size_t));
  for (size_t c = 0; c < nr; c++) {
    size_t j = sp->R[c];
    double *z = sp->Z + c * n;
    memset(z, 0, n * sizeof(double));
    uaxpy(s, j, s->h, z);
    mhf__band_solve(n, sp->b, F, z);
    sp->solves++;
  }
  for (size_t c = 0; c < nr; c++)
    for (size_t r = 0; r < nr; r++) {
      size_t jr = sp->R[r], jc = sp->R[c];
      sp->S[r + c * nr] = 0.5 * (udot(s, jr, sp->Z + c * n) + udot(s, jc, sp->Z + r * n));
    }
  sp->R_ok = !mhf__chol(nr, sp->S, MHF__RELAY_PIVOT_TOL);
  return !sp->R_ok;
}

/* The end velocity v1 of the active set ist over the units vidx[0 .. nv)
 * (bound ones at ist b, stuck ones solved), their forces xw and every
 * unit's end rate dl1. Returns 0, or 1 when a factor is singular. */
static int active_solve(mhf_stepper *s, size_t nv) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, nu = s->nu, ng = s->ng;
  const double *F0 = s->force_known, *bnd = s->force_bound, *ext = s->brace_rate;
  double *v1 = sp->v1, *xw = sp->xw, *dl1 = s->unit_rate_end;
  const double *F = stuck_factor(s);
  if (!F)
    return 1;
  /* A_F v1 = b0 - h Lu^T (F0 + the bound units' forces + the stuck braces'
   * ext / D) */
  memcpy(v1, sp->b0, n * sizeof(double));
  for (size_t j = 0; j < nu; j++) {
    double cj = F0[j];
    if (sp->inv[j] && sp->ist[j])
      cj += sp->ist[j] * bnd[j];
    else if (sp->inv[j] && j >= ng)
      cj += ext[j] * sp->Dinv[j];
    if (cj != 0.0)
      uaxpy(s, j, -s->h * cj, v1);
  }
  mhf__band_solve(n, sp->b, F, v1);
  sp->solves++;
  if (rigid_schur(s, nv, F))
    return 1;
  if (sp->nR) { /* Lu_R Z x_R = Lu_R v_a (a rigid unit's ext is 0) */
    double *xr = sp->t;
    for (size_t r = 0; r < sp->nR; r++) {
      size_t j = sp->R[r];
      xr[r] = udot(s, j, v1);
    }
    mhf__chol_solve(sp->nR, sp->S, xr);
    for (size_t r = 0; r < sp->nR; r++) {
      xw[sp->R[r]] = xr[r];
      axpy_rng(-xr[r], sp->Z + r * n, v1, 0, n);
    }
  }
  for (size_t j = 0; j < nu; j++) { /* every rate; the forces of the units in the relay */
    double d = udot(s, j, v1);
    dl1[j] = d;
    if (sp->inv[j] && sp->ist[j])
      xw[j] = sp->ist[j] * bnd[j];
    else if (sp->inv[j] && j >= ng)
      xw[j] = (d + ext[j]) * sp->Dinv[j];
  }
  return 0;
}

/* The dual violation of a bound unit j (> its tolerance: release it):
 * -st r with r = u - H x, the tolerance relay.h's; *H gets H_jj */
static inline double dual_violation(const mhf_stepper *s, size_t j, const double *uu, double *tol,
                                    double *H) {
  const mhf__sparse *sp = s->sp;
  const double *bnd = s->force_bound, *Dg = s->brace_compliance, *ext = s->brace_rate;
  *H = sp->Wd[j] + Dg[j];
  double u = uu[j] + ext[j], r = s->unit_rate_end[j] + ext[j] - Dg[j] * sp->xw[j];
  *tol = MHF__RELAY_DUAL_TOL * (fabs(u) + *H * bnd[j]);
  return -sp->ist[j] * r;
}

/* One change of the active set (relay.h's tests). Block: every stuck unit
 * above its bound is clamped and every bound unit whose residual points
 * inward released, in one change (each judged by its state at the solve).
 * Else as mhf__relay_solve: the worst primal violator clamped, or when
 * there is none the worst dual one released. Returns 1 when it changed
 * something. */
static int active_change(mhf_stepper *s, size_t nv, const double *uu, int block) {
  mhf__sparse *sp = s->sp;
  const double *bnd = s->force_bound;
  size_t wi = SIZE_MAX, wd = SIZE_MAX;
  double wv = 1.0 + MHF__RELAY_BOUND_TOL, wdv = 0.0, tol, H;
  int changed = 0;
  for (size_t a = 0; a < nv; a++) {
    size_t j = s->vidx[a];
    double x = sp->xw[j];
    if (sp->ist[j]) { /* at its bound: released when its residual points inward */
      double viol = dual_violation(s, j, uu, &tol, &H);
      if (!(viol > tol))
        continue;
      if (block) {
        sp->ist[j] = 0;
        changed = 1;
      } else if (viol / H > wdv) {
        wdv = viol / H;
        wd = j;
      }
      continue;
    }
    if (!(fabs(x) > bnd[j]))
      continue;
    double ratio = fabs(x) / bnd[j];
    if (ratio > 1.0 + MHF__RELAY_BOUND_TOL && block) {
      sp->ist[j] = x > 0 ? 1 : -1;
      changed = 1;
    } else if (ratio > wv) {
      wv = ratio;
      wi = j;
    }
  }
  if (block || changed)
    return changed;
  if (wi != SIZE_MAX) {
    sp->ist[wi] = sp->xw[wi] > 0 ? 1 : -1;
    return 1;
  }
  if (wd != SIZE_MAX) {
    sp->ist[wd] = 0;
    return 1;
  }
  return 0;
}

/* The relay problem formed explicitly (the columns of W by nv solves) and
 * solved by mhf__relay_solve, projected Gauss-Seidel included: the
 * fallback of an active set that did not settle or a singular factor. */
static int explicit_relay(mhf_stepper *s, size_t nv, const double *uu, double t1, mhf_error *err) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, nu = s->nu;
  double *H = s->Hq, *t = sp->t;
  s->hq_ok = 0; /* (Hq is this problem's now) */
  for (size_t b = 0; b < nv; b++) {
    size_t jb = s->vidx[b];
    memset(t, 0, n * sizeof(double));
    uaxpy(s, jb, s->h, t);
    a_solve(s, t);
    for (size_t a = 0; a < nv; a++) {
      size_t ja = s->vidx[a];
      H[a + b * nv] = udot(s, ja, t);
    }
  }
  for (size_t a = 0; a < nv; a++) { /* symmetric to rounding: its mean, as W */
    for (size_t b = a + 1; b < nv; b++)
      H[a + b * nv] = H[b + a * nv] = 0.5 * (H[a + b * nv] + H[b + a * nv]);
    size_t ja = s->vidx[a];
    H[a + a * nv] += s->brace_compliance[ja];
    s->uq[a] = uu[ja] + s->brace_rate[ja];
    s->bq[a] = s->force_bound[ja];
    s->xq[a] = 0.0;
    s->sq[a] = 0;
  }
  size_t worst;
  if (mhf__relay_solve(nv, H, s->uq, s->bq, s->xq, s->rq, s->sq, s->qwork, s->qiw, &worst,
                       s->relay_maxit, s->relay_maxsweep, NULL, NULL)) {
    size_t ju = s->vidx[worst];
    size_t kd = ju < s->ng ? s->gmem[s->gstart[ju]] : s->ubr[ju];
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "friction solve did not converge at t = %.9g s (damper %s, %zu "
                         "dampers in the relay problem)",
                         t1, s->m->dampers[kd].name, nv);
  }
  double *c = sp->rw; /* the end velocity with these forces */
  for (size_t j = 0; j < nu; j++)
    c[j] = s->force_known[j];
  for (size_t a = 0; a < nv; a++) {
    size_t j = s->vidx[a];
    c[j] += s->xq[a];
    s->relay_force[j] = s->xq[a];
    s->st[j] = s->sq[a];
  }
  scatter_units(s, c, sp->v1);
  for (size_t i = 0; i < n; i++)
    sp->v1[i] = sp->b0[i] - sp->v1[i];
  a_solve(s, sp->v1);
  for (size_t j = 0; j < nu; j++)
    s->unit_rate_end[j] = udot(s, j, sp->v1);
  return MHF_OK;
}

int mhf__sparse_relay(mhf_stepper *s, double t1, mhf_error *err) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, nu = s->nu;
  const double *F0 = s->force_known, *vb = s->vb;
  double *uu = s->rate_known, *x = s->relay_force, *dl1 = s->unit_rate_end;
  /* the rates with the known forces: Lu (vf - G F0); G F0 formed again
   * only when F0 changed, bit for bit, since the latest pass (a brace's
   * known force is its force at the step's start: every pass of a step) */
  if (!(s->wf_ok && memcmp(F0, s->F0w, nu * sizeof(double)) == 0)) {
    scatter_units(s, F0, sp->gK);
    a_solve(s, sp->gK);
    for (size_t j = 0; j < nu; j++)
      s->wF[j] = udot(s, j, sp->gK);
    memcpy(s->F0w, F0, nu * sizeof(double));
    s->wf_ok = s->reuse_ok;
  }
  for (size_t j = 0; j < nu; j++)
    uu[j] = vb[j] - s->wF[j];
  size_t nv = 0;
  for (size_t j = 0; j < nu; j++) {
    sp->inv[j] = 0;
    if (s->mode[j] == MODE_FIXED)
      continue;
    if (s->force_bound[j] > 0.0) {
      s->vidx[nv++] = j;
      sp->inv[j] = 1;
    } else {
      x[j] = 0.0;
      s->st[j] = 0;
    }
  }
  if (!nv) {
    memcpy(dl1, uu, nu * sizeof(double));
    for (size_t i = 0; i < n; i++)
      sp->v1[i] = s->vf[i] - sp->gK[i];
    return MHF_OK;
  }
  for (size_t a = 0; a < nv; a++)
    sp->ist[s->vidx[a]] = s->st[s->vidx[a]];
  size_t maxit = 4 * nv + 10 + MHF__SPARSE_BLOCK_ITERS;
  if (s->relay_maxit && s->relay_maxit < maxit) /* a test hook (stepper_impl.h) */
    maxit = s->relay_maxit - 1;
  int settled = 0;
  for (size_t it = 0; it < maxit; it++) {
    if (active_solve(s, nv))
      break;
    if (!active_change(s, nv, uu, it < MHF__SPARSE_BLOCK_ITERS)) {
      settled = 1;
      break;
    }
  }
  if (!settled) {
    sp->explicit_n++;
    return explicit_relay(s, nv, uu, t1, err);
  }
  for (size_t a = 0; a < nv; a++) {
    size_t j = s->vidx[a];
    double xj = sp->xw[j], b = s->force_bound[j];
    s->st[j] = sp->ist[j];
    x[j] = s->st[j] ? xj : xj > b ? b : xj < -b ? -b : xj;
  }
  return MHF_OK;
}

void mhf__sparse_force_velocity(mhf_stepper *s) {
  size_t n = s->n;
  for (size_t i = 0; i < n; i++)
    s->gF[i] = s->vf[i] - s->sp->v1[i];
}

/* ------------------------------------------------------------------ */
/* energy and outputs                                                   */

double mhf__sparse_vcv(const mhf_stepper *s, const double *v) {
  return mhf__band_quad(s->n, s->sp->b, s->sp->Cb, v);
}

double mhf__sparse_row_dot(const mhf_stepper *s, size_t k, const double *x) {
  return dot_rng(s->m->dampers[k].L, x, s->sp->dlo[k], s->sp->dhi[k]);
}

void mhf__sparse_output_acc(mhf_stepper *s) {
  mhf__sparse *sp = s->sp;
  size_t n = s->n, b = sp->b;
  double *acc = s->acc;
  mhf__band_symv(n, b, sp->Ceb, s->v, acc);
  mhf__band_symv_acc(n, b, sp->Kb, s->y, 1.0, acc);
  for (size_t j = 0; j < s->nu; j++) {
    if (s->dir[j] == 0 && j < s->ng && s->cin[j] > 0)
      continue;
    if (s->Fin[j] != 0.0)
      uaxpy(s, j, s->Fin[j], acc);
  }
  for (size_t i = 0; i < n; i++)
    acc[i] = -acc[i];
  mass_solve(sp, n, acc);
}

void mhf__sparse_acc_unit(mhf_stepper *s, size_t j, double F) {
  axpy_rng(-F, s->MinvLu + j * s->n, s->acc, s->sp->plo[j], s->sp->phi[j]);
}
