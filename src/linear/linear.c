/* linear.c - the equivalent linear system (MODEL.md 3, E8-E10; see
 * mhf/linear.h): per-damper describing functions (mhf/describe.h) folded
 * into K, S and C, and the hysteretic, viscous and causal (Biot) forms of
 * E10. */
#include "mhf/linear.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"
#include "linear/linear_impl.h"
#include "mhf/describe.h"

typedef struct impl {
  mhf_model *own;      /* the plan's copy of the model (coulomb_off), or NULL */
  double complex *rhs; /* n: -M r */
  mhf_linear_options opt;
  double f_ref; /* Hz: the structure's fundamental, for rate-dependent describing functions */
  /* for the lower bound of A(W)'s reciprocal condition (solve_rcond_bound),
   * found by mhf_linear_assemble: the 1-norms of K, M, C and S, and
   * Gershgorin lower bounds of the least eigenvalues of C and S */
  double nK, nM, nC, nS, gC, gS;
  /* the upper bands of K, S, M and C (bandwidth + 1 rows each, entry (i, j)
   * at [(bandwidth + i - j) + j (bandwidth + 1)]), found by
   * mhf_linear_assemble when the band is narrower than the matrix, so that
   * a banded solve reads (b + 1) n contiguous numbers of each, not n
   * columns of n x n matrices; NULL otherwise */
  double *bK, *bS, *bM, *bC;
} impl;

/* A(W) with a reciprocal condition (1-norm) below this is refused: an
 * undamped mode on the frequency, or K singular at W = 0 */
#define RCOND_MIN 1e-13
/* The condition estimate is skipped only when the proven bound is this
 * many times RCOND_MIN: the estimate (a lower bound of ||A^-1||, so an
 * upper bound of rcond, computed in floating point) could not fail then */
#define RCOND_BOUND_MARGIN 2.0

const char *mhf_linearization_name(mhf_linearization kind) {
  switch (kind) {
  case MHF_LINEARIZATION_VISCOUS:
    return "viscous";
  case MHF_LINEARIZATION_CAUSAL:
    return "causal";
  default:
    return "hysteretic";
  }
}

void mhf_warnings_add(mhf_warnings *w, const char *fmt, ...) {
  if (w->n >= MHF_WARN_MAX)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(w->text[w->n], MHF_WARN_LEN, fmt, ap);
  va_end(ap);
  w->n++;
}

double mhf_damper_s(const mhf_damper *d) {
  /* first harmonic of f under delta = d0 sin(W t): MHF's rectangle gives
   * 4 mu g d0 / pi (E8); Reid's |sin| sgn(cos) gives 2 mu e d0 / pi */
  switch (d->law) {
  case MHF_LAW_MHF:
    return 4.0 / M_PI * d->mu * d->gain * d->count;
  case MHF_LAW_REID:
    return 2.0 / M_PI * d->mu * d->gain * d->count;
  default:
    return 0.0;
  }
}

static void add_outer(double *A, size_t n, double s, const double *L) {
  if (s == 0.0)
    return;
  for (size_t j = 0; j < n; j++) {
    double sl = s * L[j];
    if (sl == 0.0)
      continue;
    for (size_t i = 0; i < n; i++)
      A[i + j * n] += sl * L[i];
  }
}

void mhf_linear_S(const mhf_model *m, double *out) {
  memset(out, 0, m->n * m->n * sizeof(double));
  for (size_t k = 0; k < m->nd; k++)
    add_outer(out, m->n, mhf_damper_s(&m->dampers[k]), m->dampers[k].L);
}

/* ---------------------------------------------------------------------- */
/* per-damper equivalents                                                  */

/* Reid with a lag has a rate-dependent describing function; it (and Reid
 * behind a brace) is evaluated numerically at the reference frequency. */
static int damper_equivalent(const mhf_damper *d, double A, double f_ref, double complex *k,
                             mhf_error *err) {
  if (mhf_describe_flags(d) & MHF_DESCRIBE_CLOSED)
    return mhf_describe_closed(d, f_ref > 0 ? f_ref : 1.0, A, k, err);
  return mhf_describe(d, f_ref > 0 ? f_ref : 1.0, A, k, err);
}

/* stiffness the structure offers along L: L K L^T / |L|^4 */
static double along_stiffness(const mhf_model *m, const double *Lk) {
  size_t n = m->n;
  double l2 = 0;
  for (size_t i = 0; i < n; i++)
    l2 += Lk[i] * Lk[i];
  double q = mhf_quad(m->K, Lk, Lk, n);
  return l2 > 0 && q > 0 ? q / (l2 * l2) : 0.0;
}

static double fundamental_hz(const mhf_modes *modes) {
  for (size_t r = 0; r < modes->n; r++)
    if (modes->omega[r] > 0)
      return modes->omega[r] / (2 * M_PI);
  return 1.0;
}

/* The direct solves' factorisation: the band of A(W) when the plan is
 * banded (a band LU is O(n b^2); for a chain the tridiagonal LU, O(n)),
 * else the dense complex symmetric one (O(n^3)). Up to order 8 the dense
 * path's inline solver is faster than either. */
#define BAND_MIN_N 9
#define BAND_FRACTION 4 /* banded when BAND_FRACTION * bandwidth < n */

int mhf__linear_banded = -1;

int mhf__linear_is_banded(const mhf_linear *L) {
  if (mhf__linear_banded == 0 || L->n < BAND_MIN_N)
    return 0;
  if (mhf__linear_banded == 1)
    return L->bandwidth + 1 < L->n;
  return BAND_FRACTION * L->bandwidth < L->n;
}

struct mhf_linear_work {
  mhf__zsym zs;  /* dense A(W) and its factors (zs.A NULL until a dense solve needs it) */
  mhf__zband zb; /* banded A(W) and its factors (zb.AB NULL until a banded solve needs it) */
};

/* the factorisation the plan needs now, allocated if the workspace lacks it */
static int work_fit(const mhf_linear *L, mhf_linear_work *w, int banded) {
  if (banded) {
    if (w->zb.AB && w->zb.b == L->bandwidth)
      return 0;
    mhf__zband_free(&w->zb);
    return mhf__zband_init(&w->zb, L->n, L->bandwidth);
  }
  return w->zs.A ? 0 : mhf__zsym_init(&w->zs, L->n);
}

mhf_linear_work *mhf_linear_work_create(const mhf_linear *L, mhf_error *err) {
  mhf_linear_work *w = calloc(1, sizeof *w);
  if (!w || work_fit(L, w, mhf__linear_is_banded(L)) != 0) {
    mhf_linear_work_destroy(w);
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                  "out of memory for a linear solve's workspace (n = %zu)", L->n);
    return NULL;
  }
  return w;
}

void mhf_linear_work_destroy(mhf_linear_work *w) {
  if (!w)
    return;
  mhf__zsym_free(&w->zs);
  mhf__zband_free(&w->zb);
  free(w);
}

/* the model without its coulomb dampers (law off), or NULL when it has none
 * (*rc MHF_OK) or on failure (*rc set) */
static mhf_model *coulomb_off_copy(const mhf_model *m, int *rc, mhf_error *err) {
  *rc = MHF_OK;
  int any = 0;
  for (size_t k = 0; k < m->nd; k++)
    any |= m->dampers[k].law == MHF_LAW_COULOMB;
  if (!any)
    return NULL;
  mhf_model *c = mhf_model_copy(m, err);
  if (!c) {
    *rc = err ? err->code : MHF_ENOMEM;
    return NULL;
  }
  for (size_t k = 0; k < c->nd; k++)
    if (c->dampers[k].law == MHF_LAW_COULOMB)
      c->dampers[k].law = MHF_LAW_OFF;
  return c;
}

mhf_linear *mhf_linear_create(const mhf_model *m, const mhf_linear_options *opt, mhf_error *err) {
  mhf_linear_options o;
  memset(&o, 0, sizeof o);
  if (opt)
    o = *opt;
  mhf_model *own = NULL;
  if (o.coulomb_off) {
    int rc;
    own = coulomb_off_copy(m, &rc, err);
    if (rc)
      return NULL;
    if (own)
      m = own;
  }
  size_t n = m->n, nd = m->nd;
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (d->law == MHF_LAW_COULOMB && !o.amplitude_dependent) {
      mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                    "damper %s is a coulomb (passive friction) damper: its equivalent depends on "
                    "the amplitude and is not linearized by this plan (mhf_linear_create_ex with "
                    "amplitude_dependent and mhf_linear_iterate do)",
                    d->name);
      mhf_model_destroy(own);
      return NULL;
    }
    if (d->law == MHF_LAW_VISCOUS && d->brace_stiffness > 0) {
      mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                    "damper %s: a viscous damper with a flexible connector (a Maxwell element) "
                    "is not supported",
                    d->name);
      mhf_model_destroy(own);
      return NULL;
    }
  }
  mhf_linear *L = calloc(1, sizeof *L);
  impl *im = calloc(1, sizeof *im);
  if (!L || !im) {
    free(L);
    free(im);
    mhf_model_destroy(own);
    goto nomem;
  }
  L->impl = im;
  im->own = own;
  L->model = m;
  L->n = n;
  L->nd = nd;
  L->kind = o.kind;
  im->opt = o;
  L->K = calloc(n * n, sizeof(double));
  L->S = calloc(n * n, sizeof(double));
  L->S_full = calloc(n * n, sizeof(double));
  L->C = calloc(n * n, sizeof(double));
  L->s_damper = calloc(nd ? nd : 1, sizeof(double));
  L->c_damper = calloc(nd ? nd : 1, sizeof(double));
  L->k_damper = calloc(nd ? nd : 1, sizeof(double));
  L->amplitude = calloc(nd ? nd : 1, sizeof(double));
  L->amplitude_dependent = calloc(nd ? nd : 1, sizeof(int));
  L->locked = calloc(nd ? nd : 1, sizeof(int));
  L->zeta_inherent = calloc(n, sizeof(double));
  L->zeta_equivalent = calloc(n, sizeof(double));
  L->alpha_modal = calloc(n, sizeof(double));
  im->rhs = malloc(n * sizeof(double complex));
  if (!L->K || !L->k_damper || !L->S || !L->S_full || !L->C || !L->s_damper || !L->c_damper ||
      !L->amplitude || !L->amplitude_dependent || !L->locked || !L->zeta_inherent ||
      !L->zeta_equivalent || !L->alpha_modal || !im->rhs)
    goto nomem_destroy;
  {
    mhf_error e2;
    L->modes = mhf_modes_create(m->K, m->M, n, &e2);
    if (!L->modes) {
      mhf_linear_destroy(L);
      mhf_error_set(err, e2.code, NULL, 0, 0, "%s", e2.message);
      return NULL;
    }
  }
  im->f_ref = fundamental_hz(L->modes);
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    if (d->law == MHF_LAW_VISCOUS) {
      L->c_damper[k] = d->gain * d->count;
      continue;
    }
    if (d->law == MHF_LAW_OFF)
      continue;
    int fl = mhf_describe_flags(d);
    mhf_damper dd = *d;
    if (fl & MHF_DESCRIBE_AMPLITUDE) {
      if (o.amplitude_dependent) {
        L->amplitude_dependent[k] = 1;
        L->n_amplitude++;
        continue; /* zero until an amplitude is set */
      }
      dd.n_min = 0; /* only n_min makes MHF or Reid amplitude dependent */
      mhf_warnings_add(&L->warnings,
                       "damper %s: n_min is not part of this linearization (it makes the "
                       "equivalent amplitude dependent); the linear estimate ignores the floor of "
                       "the contact force",
                       d->name);
    }
    if (d->law == MHF_LAW_MHF && d->tau > 0)
      mhf_warnings_add(&L->warnings,
                       "damper %s: the actuator lag tau does not change the steady-state "
                       "describing function, so the linearization is blind to it: the transients "
                       "it causes are not represented (docs/linearization.md)",
                       d->name);
    if (fl & MHF_DESCRIBE_RATE)
      mhf_warnings_add(&L->warnings,
                       "damper %s: a Reid damper with a lag has a rate-dependent describing "
                       "function; it is evaluated at the fundamental frequency %.6g Hz",
                       d->name, im->f_ref);
    double complex kk;
    mhf_error e2;
    if (damper_equivalent(&dd, 1.0, im->f_ref, &kk, &e2) != MHF_OK) {
      mhf_linear_destroy(L);
      mhf_error_set(err, e2.code, NULL, 0, 0, "%s", e2.message);
      return NULL;
    }
    L->k_damper[k] = creal(kk);
    L->s_damper[k] = cimag(kk);
  }
  if (mhf_linear_assemble(L, err) != MHF_OK) {
    mhf_linear_destroy(L);
    return NULL;
  }
  /* F = -M r */
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t j = 0; j < n; j++)
      s += m->M[i + j * n] * m->r[j];
    im->rhs[i] = -s;
  }
  return L;
nomem_destroy:
  mhf_linear_destroy(L);
nomem:
  mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory planning the linear system (n = %zu)",
                n);
  return NULL;
}

int mhf_linear_set_amplitudes(mhf_linear *L, const double *amplitude, mhf_error *err) {
  impl *im = L->impl;
  const mhf_model *m = L->model;
  for (size_t k = 0; k < L->nd; k++) {
    if (!L->amplitude_dependent[k])
      continue;
    const mhf_damper *d = &m->dampers[k];
    double A = amplitude[k];
    if (!isfinite(A))
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                           "damper %s: the amplitude is not a finite number", d->name);
    double complex kk;
    int rc = damper_equivalent(d, A > 1e-250 ? A : 1e-250, im->f_ref, &kk, err);
    if (rc)
      return rc;
    double cap = 1e6 * along_stiffness(m, d->L) * d->count;
    double kr = creal(kk), ki = cimag(kk);
    L->locked[k] = cap > 0 && (kr > cap || ki > cap);
    if (cap > 0) {
      kr = fmin(kr, cap);
      ki = fmin(ki, cap);
    }
    L->k_damper[k] = kr;
    L->s_damper[k] = ki;
    L->amplitude[k] = A;
  }
  return mhf_linear_assemble(L, err);
}

/* ---------------------------------------------------------------------- */
/* the causal (Biot) hysteretic model                                     */

static double causal_beta(double r) {
  /* -kappa(0) for eps = r W_r */
  return log(hypot(1.0, 1.0 / r)) / atan(1.0 / r);
}

static double complex kappa(const mhf_linear *L, double w) {
  double aw = fabs(w), eps = L->causal_eps, wr = L->causal_wr;
  double complex v = (clog(1.0 + I * aw / eps) - log(hypot(1.0, wr / eps))) / atan(wr / eps);
  return w < 0 ? conj(v) : v;
}

/* W_r, eps and beta for the current K and S (see mhf/linear.h). */
static int causal_setup(mhf_linear *L, const mhf_modes *modes_eq, mhf_error *err) {
  impl *im = L->impl;
  size_t n = L->n;
  double ref = im->opt.causal_reference_hz;
  double r = im->opt.causal_cutoff_ratio > 0 ? im->opt.causal_cutoff_ratio : 0.1;
  L->causal_wr = ref > 0 ? 2 * M_PI * ref : 2 * M_PI * fundamental_hz(modes_eq);
  double smax = 0;
  for (size_t k = 0; k < n * n; k++)
    smax = fmax(smax, fabs(L->S_full[k]));
  if (smax > 0) {
    /* largest lambda of S phi = lambda K_eq phi: K_eq - beta S >= (1 - beta lambda) K_eq */
    mhf_error e2;
    mhf_modes *sk = mhf_modes_create(L->S_full, L->K, n, &e2);
    if (!sk)
      mhf_warnings_add(&L->warnings,
                       "causal linearization: cannot check the static stiffness K - beta S (%s)",
                       e2.message);
    else {
      double lam = sk->omega2[n - 1];
      mhf_modes_destroy(sk);
      if (lam * causal_beta(r) > 0.5) {
        double lo = r, hi = r;
        while (lam * causal_beta(hi) > 0.5 && hi < 1e6)
          hi *= 2;
        for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; it++) {
          double mid = 0.5 * (lo + hi);
          if (lam * causal_beta(mid) > 0.5)
            lo = mid;
          else
            hi = mid;
        }
        mhf_warnings_add(&L->warnings,
                         "causal linearization: the cut-off eps / W_r was raised from %.3g to "
                         "%.3g so that the static stiffness K - beta S keeps half of K (largest "
                         "S/K eigenvalue %.3g)",
                         r, hi, lam);
        r = hi;
      }
    }
  }
  (void)err;
  L->causal_eps = r * L->causal_wr;
  L->causal_beta = causal_beta(r);
  return MHF_OK;
}

double complex mhf_linear_force_extra(const mhf_linear *L, size_t j, double w) {
  double complex x = L->k_damper[j];
  if (L->kind == MHF_LINEARIZATION_CAUSAL && L->s_damper[j] != 0.0) {
    double sg = w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0;
    x += L->s_damper[j] * (kappa(L, w) - I * sg);
  }
  return x;
}

/* Gershgorin's lower bound of the least eigenvalue of a real symmetric A:
 * min_i (a_ii - sum_{j != i} |a_ij|) (the discs of the columns) */
static double gershgorin_min(const double *A, size_t n) {
  double g = INFINITY;
  for (size_t j = 0; j < n; j++) {
    double off = 0;
    for (size_t i = 0; i < n; i++)
      if (i != j)
        off += fabs(A[i + j * n]);
    g = fmin(g, A[j + j * n] - off);
  }
  return n > 0 ? g : 0.0;
}

int mhf_linear_assemble(mhf_linear *L, mhf_error *err) {
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd;
  /* dense, and no condition bound, until the band and the bounds are
   * found below (an error on the way leaves them so) */
  L->bandwidth = n > 0 ? n - 1 : 0;
  ((impl *)L->impl)->gC = ((impl *)L->impl)->gS = 0.0;
  memcpy(L->K, m->K, n * n * sizeof(double));
  memcpy(L->C, m->C, n * n * sizeof(double));
  memset(L->S_full, 0, n * n * sizeof(double));
  int stiff = 0;
  for (size_t k = 0; k < nd; k++) {
    const double *Lk = m->dampers[k].L;
    add_outer(L->K, n, L->k_damper[k], Lk);
    add_outer(L->S_full, n, L->s_damper[k], Lk);
    add_outer(L->C, n, L->c_damper[k], Lk);
    stiff |= L->k_damper[k] != 0.0;
  }
  /* inherent ratios and alpha (E14) against the undamped modes of the
   * structure's own (K, M); the equivalent ratios against the modes of
   * (K_eq, M) when braces add stiffness */
  const mhf_modes *me = L->modes;
  mhf_modes *meq = NULL;
  if (stiff) {
    meq = mhf_modes_create(L->K, m->M, n, err);
    if (!meq)
      return err ? err->code : MHF_ENUMERIC;
    me = meq;
  }
  /* and phi_r^T S phi_r of both bases (one when no brace adds stiffness) */
  int rq = mhf_modes_ratios(L->modes, L->C, L->zeta_inherent, err);
  rq = rq ? rq : mhf_modes_quads(L->S_full, L->modes->Phi, n, L->alpha_modal, err);
  if (!rq && me != L->modes)
    rq = mhf_modes_quads(L->S_full, me->Phi, n, L->zeta_equivalent, err);
  else if (!rq)
    memcpy(L->zeta_equivalent, L->alpha_modal, n * sizeof(double));
  if (rq) {
    mhf_modes_destroy(meq);
    return rq;
  }
  for (size_t r = 0; r < n; r++) {
    double w2 = L->modes->omega2[r], w2e = me->omega2[r];
    L->zeta_equivalent[r] = w2e > 0 ? L->zeta_equivalent[r] / (2.0 * w2e) : 0.0;
    L->alpha_modal[r] = w2 > 0 ? (M_PI / 4.0) * L->alpha_modal[r] / w2 : 0.0;
  }
  int rc = MHF_OK;
  if (L->kind == MHF_LINEARIZATION_VISCOUS) {
    double *Cx = malloc(n * n * sizeof(double));
    if (!Cx) {
      mhf_modes_destroy(meq);
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory assembling C");
    }
    rc = mhf_modes_damping(me, m->M, L->zeta_equivalent, Cx, err);
    if (rc == MHF_OK)
      for (size_t k = 0; k < n * n; k++)
        L->C[k] += Cx[k];
    free(Cx);
    memset(L->S, 0, n * n * sizeof(double));
  } else {
    memcpy(L->S, L->S_full, n * n * sizeof(double));
    if (L->kind == MHF_LINEARIZATION_CAUSAL)
      rc = causal_setup(L, me, err);
  }
  mhf_modes_destroy(meq);
  /* the band of A(W), for the direct solves (checked once here, not at
   * every frequency) */
  size_t b = mhf__bandwidth(m->M, n);
  const double *mats[3] = {L->K, L->C, L->S};
  for (int q = 0; q < 3; q++) {
    size_t bq = mhf__bandwidth(mats[q], n);
    b = bq > b ? bq : b;
  }
  impl *im = L->impl;
  free(im->bK);
  im->bK = im->bS = im->bM = im->bC = NULL;
  if (b + 1 < n) {
    size_t lb = (b + 1) * n;
    if (!(im->bK = malloc(4 * lb * sizeof(double))))
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory assembling the band");
    im->bS = im->bK + lb, im->bM = im->bS + lb, im->bC = im->bM + lb;
    const double *full[4] = {L->K, L->S, m->M, L->C};
    double *band[4] = {im->bK, im->bS, im->bM, im->bC};
    for (int q = 0; q < 4; q++)
      for (size_t j = 0; j < n; j++)
        for (size_t r = 0; r <= b; r++) /* (i = j - b + r; zeros above the first row) */
          band[q][r + j * (b + 1)] = j + r >= b ? full[q][j + r - b + j * n] : 0.0;
  }
  L->bandwidth = b;
  im->nK = mhf__norm1(L->K, n);
  im->nM = mhf__norm1(m->M, n);
  im->nC = mhf__norm1(L->C, n);
  im->nS = mhf__norm1(L->S, n);
  im->gC = gershgorin_min(L->C, n);
  im->gS = gershgorin_min(L->S, n);
  return rc;
}

void mhf_linear_destroy(mhf_linear *L) {
  if (!L)
    return;
  impl *im = L->impl;
  if (im) {
    mhf_model_destroy(im->own);
    free(im->rhs);
    free(im->bK);
    free(im);
  }
  mhf_modes_destroy(L->modes);
  free(L->K);
  free(L->k_damper);
  free(L->S);
  free(L->S_full);
  free(L->C);
  free(L->s_damper);
  free(L->c_damper);
  free(L->zeta_inherent);
  free(L->zeta_equivalent);
  free(L->alpha_modal);
  free(L->amplitude);
  free(L->amplitude_dependent);
  free(L->locked);
  free(L);
}

/* A lower bound of the reciprocal condition (1-norm) of A(W) = B + jD,
 * B = K + sr S - W^2 M, D = W C + si S (real symmetric): for a unit x,
 * |x^H A x| >= |x^H D x| >= lambda_min(|W| C + |si| S) (si has the sign
 * of W), so sigma_min(A) >= |W| gC + |si| gS (Gershgorin bounds of the
 * least eigenvalues), ||A^-1||_1 <= sqrt(n) / sigma_min(A), and ||A||_1 is
 * at most the sum of the terms' norms. 0 when D is not seen to be
 * definite (no inherent damping, W = 0). O(1). */
static double solve_rcond_bound(const mhf_linear *L, double w, double sr, double si) {
  const impl *im = L->impl;
  double aw = fabs(w), asi = fabs(si);
  double lo = aw * im->gC + asi * im->gS;
  double an = im->nK + fabs(sr) * im->nS + w * w * im->nM + aw * im->nC + asi * im->nS;
  if (!(lo > 0) || !(an > 0) || !isfinite(an))
    return 0.0;
  return lo / (sqrt((double)L->n) * an);
}

/* the coefficients of S in A(W): K + sr S - W^2 M + j (W C + si S) */
static void s_coefficients(const mhf_linear *L, double w, double *sr, double *si) {
  *sr = 0.0;
  *si = w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0;
  if (L->kind == MHF_LINEARIZATION_CAUSAL) {
    double complex kp = kappa(L, w);
    *sr = creal(kp);
    *si = cimag(kp);
  }
}

/* the upper band of A(W) into zb, from the plan's bands: O(n b) */
static void band_assemble(const mhf_linear *L, mhf__zband *zb, double w, double sr, double si) {
  size_t n = L->n, b = L->bandwidth;
  const impl *im = L->impl;
  const double *bK = im->bK, *bS = im->bS, *bM = im->bM, *bC = im->bC;
  double w2 = w * w;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j > b ? j - b : 0; i <= j; i++) {
      size_t k = b + i - j + j * (b + 1);
      *mhf__zband_upper(zb, i, j) =
          (bK[k] + sr * bS[k] - w2 * bM[k]) + I * (w * bC[k] + si * bS[k]);
    }
}

double mhf__linear_rcond_bound(const mhf_linear *L, double w) {
  double sr, si;
  s_coefficients(L, w, &sr, &si);
  return solve_rcond_bound(L, w, sr, si);
}

int mhf_linear_solve(const mhf_linear *L, mhf_linear_work *wk, double w, double complex *B,
                     size_t nrhs, mhf_error *err) {
  if (!wk) { /* a workspace for this call */
    mhf_linear_work *tmp = mhf_linear_work_create(L, err);
    if (!tmp)
      return MHF_ENOMEM;
    int rc = mhf_linear_solve(L, tmp, w, B, nrhs, err);
    mhf_linear_work_destroy(tmp);
    return rc;
  }
  size_t n = L->n;
  const mhf_model *m = L->model;
  double w2 = w * w;
  /* upper triangle of -W^2 M + j W C + K + j sgn(W) S, or kappa(W) S */
  double sr, si;
  s_coefficients(L, w, &sr, &si);
  int banded = mhf__linear_is_banded(L);
  if (work_fit(L, wk, banded) != 0)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory for a linear solve's workspace (n = %zu)", n);
  /* the condition estimate (zgtcon's: 4/5 of a chain's solve) only where
   * the bound cannot vouch for the check */
  double rcond = 0,
         *prc = solve_rcond_bound(L, w, sr, si) >= RCOND_BOUND_MARGIN * RCOND_MIN ? NULL : &rcond;
  int info, fused = 0;
  if (banded) { /* the band alone: O(n b) */
    band_assemble(L, &wk->zb, w, sr, si);
    /* a chain without the estimate: factor and solve in one pass */
    fused = !prc && L->bandwidth <= 1;
    info = fused ? mhf__zband_tri_solve(&wk->zb, B, nrhs) : mhf__zband_factor(&wk->zb, prc);
  } else {
    double complex *A = wk->zs.A;
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i <= j; i++) {
        size_t k = i + j * n;
        A[k] = (L->K[k] + sr * L->S[k] - w2 * m->M[k]) + I * (w * L->C[k] + si * L->S[k]);
      }
    info = mhf__zsym_factor(&wk->zs, prc);
  }
  double f = w / (2.0 * M_PI);
  if (info != 0 || (prc && !(rcond >= RCOND_MIN))) {
    if (w == 0) {
      mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                    "the system matrix is singular at W = 0 (the zero-frequency bin, where "
                    "it is K): the stiffness matrix is singular, so a ground-excited "
                    "structure has no static equilibrium (is it fixed to the ground?)");
      if (err)
        err->detail = MHF_DETAIL_FREE_FLOATING;
      return MHF_ESINGULAR;
    }
    {
      /* the undamped mode nearest to the bin: the one that falls on it */
      size_t r0 = 0;
      for (size_t r = 1; r < n; r++)
        if (fabs(L->modes->omega[r] - fabs(w)) < fabs(L->modes->omega[r0] - fabs(w)))
          r0 = r;
      return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                           "the system matrix is %s at f = %.9g Hz (W = %.9g rad/s, reciprocal "
                           "condition %.3g): undamped mode %zu (f = %.9g Hz) falls on this "
                           "frequency",
                           info != 0 ? "singular" : "ill-conditioned", f, w, rcond, r0 + 1,
                           L->modes->omega[r0] / (2.0 * M_PI));
    }
  }
  if (!fused &&
      (banded ? mhf__zband_solve(&wk->zb, B, nrhs) : mhf__zsym_solve(&wk->zs, B, nrhs)) != 0)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0, "the solve failed at f = %.9g Hz", f);
  return MHF_OK;
}

int mhf_linear_ground(const mhf_linear *L, mhf_linear_work *wk, double w, double complex *Y,
                      mhf_error *err) {
  const impl *im = L->impl;
  memcpy(Y, im->rhs, L->n * sizeof(double complex));
  return mhf_linear_solve(L, wk, w, Y, 1, err);
}

/* Up to this many frequencies go in one interleaved pass */
#define GROUND_K_MAX 32

int mhf__linear_ground_k(const mhf_linear *L, mhf_linear_work *const *wk, const double *w, size_t k,
                         double complex *const *Y, mhf_error *err) {
  const impl *im = L->impl;
  size_t n = L->n;
  /* the one-pass chain solve for all of them, or each on its own */
  int one_pass = k >= 2 && k <= GROUND_K_MAX && L->bandwidth <= 1 && mhf__linear_is_banded(L);
  double sr[GROUND_K_MAX], si[GROUND_K_MAX];
  for (size_t q = 0; one_pass && q < k; q++) {
    s_coefficients(L, w[q], &sr[q], &si[q]);
    one_pass = solve_rcond_bound(L, w[q], sr[q], si[q]) >= RCOND_BOUND_MARGIN * RCOND_MIN &&
               work_fit(L, wk[q], 1) == 0;
  }
  if (!one_pass) {
    for (size_t q = 0; q < k; q++) {
      int rc = mhf_linear_ground(L, wk[q], w[q], Y[q], err);
      if (rc)
        return rc;
    }
    return MHF_OK;
  }
  mhf__zband *zb[GROUND_K_MAX];
  int info[GROUND_K_MAX];
  for (size_t q = 0; q < k; q++) {
    zb[q] = &wk[q]->zb;
    band_assemble(L, zb[q], w[q], sr[q], si[q]);
    memcpy(Y[q], im->rhs, n * sizeof(double complex));
  }
  if (mhf__zband_tri_solve_k(zb, Y, k, info) != 0)
    for (size_t q = 0; q < k; q++) /* a singular one: its error, as a single solve gives it */
      if (info[q])
        return mhf_linear_ground(L, wk[q], w[q], Y[q], err);
  return MHF_OK;
}
