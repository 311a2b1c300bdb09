/* stepper_step.h - the step of the time-stepper: the hot code of a step
 * and of an output sample, as inline functions of the sizes n (DOFs), nu
 * (units) and ng (groups), on the state of stepper_state.h. stepper.c
 * compiles them for any size (the generic body) and calls the copies for
 * small constant sizes (copy_size), which stepper_copies_lo.c and
 * stepper_copies_hi.c compile: in files of their own, so that a parallel
 * build compiles them side by side (they are most of the stepper's compile
 * time). Nothing here calls back into stepper.c: the relay solver
 * (relay.h), the laws (stepper_law.h) and the peaks (stepper_peaks.h) sit
 * below. Private to the library. */
#ifndef MHF_STEPPER_STEP_H
#define MHF_STEPPER_STEP_H

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "mhf/stepper.h"
#include "stepper_impl.h"
#include "stepper_law.h"
#include "stepper_reduce.h"

/* The small helpers of a step are inlined into every copy of step_core
 * (see copy_size), so that their loops see constant bounds. */
#define HOT_INLINE static inline __attribute__((always_inline))

#include "stepper_peaks.h"
#include "stepper_state.h"

/* ------------------------------------------------------------------ */
/* small dense helpers                                                 */

HOT_INLINE void gemv_acc(size_t n, const double *A, const double *x, double alpha, double *y) {
  /* y += alpha A x, A n x n column-major */
  for (size_t j = 0; j < n; j++) {
    double xj = alpha * x[j];
    if (xj == 0.0)
      continue;
    const double *c = A + j * n;
    for (size_t i = 0; i < n; i++)
      y[i] += c[i] * xj;
  }
}

/* a[0 .. n) and b[0 .. n) the same bit for bit */
HOT_INLINE int same_bits(size_t n, const double *a, const double *b) {
  int same = 1;
  for (size_t i = 0; i < n; i++) {
    unsigned long long x, y;
    memcpy(&x, a + i, sizeof x);
    memcpy(&y, b + i, sizeof y);
    same &= x == y;
  }
  return same;
}

HOT_INLINE double dot(size_t n, const double *a, const double *b) {
  double s = 0.0;
  for (size_t i = 0; i < n; i++)
    s += a[i] * b[i];
  return s;
}

/* x^T A x for symmetric A (M, K, C: mhf_model_validate) from its upper
 * triangle; each column's part above the diagonal in two lanes (a
 * diagonal A, the modal form's, gives the products' bits either way: its
 * off-diagonal terms are zeros) */
HOT_INLINE double quad_sym(size_t n, const double *A, const double *x) {
  double s = 0.0;
  for (size_t j = 0; j < n; j++) {
    const double *c = A + j * n;
    double t0 = 0.0, t1 = 0.0;
    size_t i = 0;
    for (; i + 2 <= j; i += 2) {
      t0 += c[i] * x[i];
      t1 += c[i + 1] * x[i + 1];
    }
    if (i < j)
      t0 += c[i] * x[i];
    s += (2.0 * (t0 + t1) + c[j] * x[j]) * x[j];
  }
  return s;
}

/* y = B1 v - B2 w + q a (n x n column-major B1, B2): the free motion of a step */
HOT_INLINE void free_motion(size_t n, const double *restrict B1, const double *restrict v,
                            const double *restrict B2, const double *restrict w,
                            const double *restrict q, double a, double *restrict y) {
  B1 = __builtin_assume_aligned(B1, 16); /* calloc's (see sal) */
  B2 = __builtin_assume_aligned(B2, 16);
  for (size_t i = 0; i < n; i++)
    y[i] = q[i] * a;
  for (size_t j = 0; j < n; j++) {
    const double *c1 = B1 + j * n, *c2 = B2 + j * n;
    double vj = v[j], wj = w[j];
    for (size_t i = 0; i < n; i++)
      y[i] += c1[i] * vj - c2[i] * wj;
  }
}

/* Two doubles in a register (GCC and Clang vector extensions): lane by
 * lane the same IEEE operations as the scalar code, so the same bits; gcc
 * leaves the modal form's elementwise loops scalar without them. Loads and
 * stores through memcpy (no alignment assumed). */
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2l __attribute__((vector_size(16))); /* a v2d comparison */
HOT_INLINE v2d ld2(const double *p) {
  v2d r;
  memcpy(&r, p, sizeof r);
  return r;
}
HOT_INLINE void st2(double *p, v2d x) {
  memcpy(p, &x, sizeof x);
}

/* free_motion for diagonal B1, B2 (b1, b2 their diagonals): the same bits,
 * the products' other terms being zeros */
HOT_INLINE void free_motion_diag(size_t n, const double *restrict b1, const double *restrict v,
                                 const double *restrict b2, const double *restrict w,
                                 const double *restrict q, double a, double *restrict y) {
  size_t i = 0;
  const v2d av = {a, a};
  for (; i + 2 <= n; i += 2)
    st2(y + i, ld2(q + i) * av + (ld2(b1 + i) * ld2(v + i) - ld2(b2 + i) * ld2(w + i)));
  for (; i < n; i++)
    y[i] = q[i] * a + (b1[i] * v[i] - b2[i] * w[i]);
}

/* The end of a step in the modal form: v1 = vf - gF, y1 = y + h/2 (v +
 * v1), and (M r)^T v1, v1^T C v1 (cd: C's diagonal) summed in the order of
 * dot and quad_sym (the same bits as those, C's other entries being zeros) */
HOT_INLINE void end_state_diag(size_t n, const double *restrict vf, const double *restrict gF,
                               const double *restrict y, const double *restrict v, double h,
                               const double *restrict Mr, const double *restrict cd,
                               double *restrict v1, double *restrict y1, double *mrv, double *vcv) {
  double sm = 0.0, sc = 0.0;
  const v2d hh = {0.5 * h, 0.5 * h};
  size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    v2d w = ld2(vf + i) - ld2(gF + i);
    st2(v1 + i, w);
    st2(y1 + i, ld2(y + i) + hh * (ld2(v + i) + w));
    v2d pm = ld2(Mr + i) * w, pc = (ld2(cd + i) * w) * w;
    sm += pm[0];
    sm += pm[1];
    sc += pc[0];
    sc += pc[1];
  }
  for (; i < n; i++) {
    double w = vf[i] - gF[i];
    v1[i] = w;
    y1[i] = y[i] + 0.5 * h * (v[i] + w);
    sm += Mr[i] * w;
    sc += (cd[i] * w) * w;
  }
  *mrv = sm;
  *vcv = sc;
}

/* y = A x (m x c column-major A), summed from +0 column by column; with
 * skip, the columns of the zero entries of x are left out, which gives the
 * same bits (from +0, adding a zero never changes a sum nor makes a -0) */
HOT_INLINE void gemv_set(size_t m, size_t c, const double *restrict A, const double *restrict x,
                         double *restrict y, const int skip) {
  A = __builtin_assume_aligned(A, 16); /* calloc's (see sal) */
  for (size_t i = 0; i < m; i++)
    y[i] = 0.0;
  for (size_t j = 0; j < c; j++) {
    double xj = x[j];
    if (skip && xj == 0.0)
      continue;
    for (size_t i = 0; i < m; i++)
      y[i] += A[i + j * m] * xj;
  }
}

/* 1 when the rates Lu v are formed as a dense product (LuC): small models */
HOT_INLINE int lu_dense(size_t n, size_t nu) {
  return n * nu <= 64;
}

/* Dot product of a row that is nonzero only in [lo, hi) with x. */
HOT_INLINE double dot_band(const double *a, const double *x, size_t lo, size_t hi) {
  double s = 0.0;
  if (hi - lo == 2) /* a storey damper: the same sum without a loop */
    return (s + a[lo] * x[lo]) + a[lo + 1] * x[lo + 1];
  for (size_t i = lo; i < hi; i++)
    s += a[i] * x[i];
  return s;
}

static inline double sgn(double x) {
  return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
}

/* ------------------------------------------------------------------ */
/* ground acceleration: piecewise linear, zero after the last sample     */

/* t0 / dt and floor(t0 / dt + 1e-9) of a step: its t1's from the step
 * before (see ag_step) */
typedef struct ag_cursor {
  double s0, i0f;
  /* the record, checked once a run (ag_cursor_init): ok = it has samples */
  int ok;
  const double *ag;
  size_t npts;
  double dt, last; /* last = npts - 1 */
} ag_cursor;

/* The cursor of a run from t0 = 0. */
static inline void ag_cursor_init(ag_cursor *c, const mhf_excitation *ex) {
  c->s0 = 0.0;
  c->i0f = 0.0; /* floor(0 + 1e-9) */
  c->ok = ex && ex->ag && ex->npts > 0;
  c->ag = c->ok ? ex->ag : NULL;
  c->npts = c->ok ? ex->npts : 0;
  c->dt = c->ok ? ex->dt : 1.0;
  c->last = c->ok ? (double)(ex->npts - 1) : 0.0;
}

/* a_g at the record position s = t / dt >= 0 (kf = floor(s + 1e-9)) */
HOT_INLINE double ag_sample(const ag_cursor *c, double s, double kf) {
  const double last = c->last, *const ag = c->ag;
  if (s > last + 1e-9)
    return 0.0;
  if (s >= last)
    return ag[c->npts - 1];
  size_t k = (size_t)kf;
  if (k >= c->npts - 1)
    return ag[c->npts - 1];
  double fr = s - kf;
  if (fr < 0)
    fr = 0;
  return ag[k] + (ag[k + 1] - ag[k]) * fr;
}

HOT_INLINE double ag_at(const mhf_excitation *ex, double t) {
  ag_cursor c;
  ag_cursor_init(&c, ex);
  if (!c.ok || t < 0)
    return 0.0;
  double s = t / c.dt;
  return ag_sample(&c, s, floor(s + 1e-9));
}

/* value of the piece of interval i at time t (i dt <= t <= (i+1) dt) */
static inline double ag_piece(const mhf_excitation *ex, size_t i, double t) {
  if (i + 1 >= ex->npts)
    return 0.0;
  double fr = t / ex->dt - (double)i;
  return ex->ag[i] + (ex->ag[i + 1] - ex->ag[i]) * fr;
}

/* exact average of the piecewise-linear a_g over [t0, t1]; a0, a1 are
 * ag_at(ex, t0) and ag_at(ex, t1) (the caller has them) */
HOT_INLINE double ag_avg(const mhf_excitation *ex, double t0, double t1, double a0, double a1) {
  if (!ex || !ex->ag || ex->npts == 0)
    return 0.0;
  double dt = ex->dt;
  double s0 = t0 / dt, s1 = t1 / dt;
  double last = (double)(ex->npts - 1);
  if (s0 >= last - 1e-9)
    return 0.0;
  double i0f = floor(s0 + 1e-9), i1f = ceil(s1 - 1e-9) - 1;
  if (i1f <= i0f) /* one piece: trapezoid is exact */
    return 0.5 * (a0 + a1);
  double sum = 0.0;
  for (double i = i0f; i <= i1f; i += 1.0) {
    double a = fmax(t0, i * dt), b = fmin(t1, (i + 1) * dt);
    if (b <= a)
      continue;
    size_t ii = (size_t)i;
    sum += 0.5 * (b - a) * (ag_piece(ex, ii, a) + ag_piece(ex, ii, b));
  }
  return sum / (t1 - t0);
}

/* ag_at(ex, t1) and, in *avg, ag_avg(ex, t0, t1, a0, ag_at(ex, t1)) for a
 * step, bit for bit, with t0's position from the step before (*c, updated
 * for the next step): one division a step instead of three */
HOT_INLINE double ag_step(const mhf_excitation *ex, double t0, double t1, double a0, double *avg,
                          ag_cursor *c) {
  if (!c->ok) {
    *avg = 0.0;
    return 0.0;
  }
  double s0 = c->s0, i0f = c->i0f, s1 = t1 / c->dt; /* t1 > 0 */
  /* kf = floor(s1 + 1e-9), counted up from t0's (s1 >= s0): the integers
   * are exact, and this costs a comparison a step instead of libm's floor
   * and ceil (calls on x86-64 without SSE4.1's roundsd) */
  double last = c->last, up = s1 + 1e-9, kf = i0f;
  while (kf + 1.0 <= up)
    kf += 1.0;
  double a1 = ag_sample(c, s1, kf);
  c->s0 = s1;
  c->i0f = kf;
  if (s0 >= last - 1e-9)
    *avg = 0.0;
  else if (s1 - 1e-9 <= i0f + 1.0) /* one piece (ceil(s1 - 1e-9) - 1 <= i0f): trapezoid is exact */
    *avg = 0.5 * (a0 + a1);
  else
    *avg = ag_avg(ex, t0, t1, a0, a1);
  return a1;
}

/* ------------------------------------------------------------------ */
/* one step                                                             */

/* Capacity (bound on the average force) of group j over the step and the
 * members' end contact forces Nn. Without a split: the whole step at the
 * current P. With a split at theta (peak value pkv of the unit): *c1 gets
 * the capacity before the peak, the return value the one after it. dend is
 * the expected end deformation of the unit (for the Reid law). */
HOT_INLINE double group_bounds(mhf_stepper *s, size_t j, int split, double theta, double pkv,
                               double dend, double *c1, const int one) {
  const mhf_model *m = s->m;
  const size_t *const rmem = s->rmem, *const rmul = s->rmul;
  /* one: every group has one distinct member (s->gone), rmem[j] */
  const size_t a0 = one ? j : s->rstart[j], a1 = one ? j + 1 : s->rstart[j + 1];
  double *const Nn = s->Nn, *const cw = s->cw;
  const double *const P = s->P;
  double h = s->h, C = 0.0, C1 = 0.0;
  /* a run of twins adds its capacity once per member, in the order of the
   * members (the same sum as over every member) */
  if (!split && s->gfast[j]) { /* N = max(g |P|, c) for every member: no lag, no Reid */
    const double *const lg = s->lg, *const lc = s->lc, *const la = s->la;
    for (size_t a = a0; a < a1; a++) {
      size_t k = rmem[a];
      double u = lg[k] * fabs(P[k]);
      u = u > lc[k] ? u : lc[k];
      Nn[k] = u;
      double c = la[k] * u;
      cw[k] = c;
      C += c;
      for (size_t r = 1; r < rmul[a]; r++)
        C += c;
    }
    *c1 = 0.0;
    return C;
  }
  for (size_t a = a0; a < a1; a++) {
    size_t k = rmem[a];
    const mhf_damper *d = &m->dampers[k];
    double bt = s->beta[k], ab = fabs(bt), cm = d->count * d->mu;
    double d0 = bt * s->unit_def[j], d1 = bt * dend;
    if (!split) {
      double na;
      Nn[k] = mhf__law_interval(d, P[k], s->N[k], d0, d1, h, &na);
      cw[k] = ab * cm * na;
      for (size_t r = 0; r < rmul[a]; r++)
        C += cw[k];
    } else {
      double na1, na2, dp = bt * pkv;
      double Nt = mhf__law_interval(d, P[k], s->N[k], d0, dp, theta * h, &na1);
      Nn[k] = mhf__law_interval(d, dp, Nt, dp, d1, (1 - theta) * h, &na2);
      for (size_t r = 0; r < rmul[a]; r++) {
        C1 += ab * cm * na1;
        C += ab * cm * na2;
      }
      cw[k] = ab * cm * (theta * na1 + (1 - theta) * na2);
    }
  }
  *c1 = C1;
  return C;
}

/* The shares wfr of a group's distinct members rmem[a0 .. a1) in its work:
 * in proportion to their capacities cw (wsum: the group's), equal among
 * its nmem members without capacity (the work is +-0 then, and +-0 / nmem
 * = +-0 (1 / nmem), bit for bit) */
HOT_INLINE void work_shares(double *wfr, const double *cw, const size_t *rmem, size_t a0, size_t a1,
                            double wsum, size_t nmem) {
  for (size_t a = a0; a < a1; a++)
    wfr[rmem[a]] = wsum > 0 ? cw[rmem[a]] / wsum : 1.0 / (double)nmem;
}

/* A group's work over the step to its distinct members by their shares */
HOT_INLINE void share_work(double *edis, const double *wfr, const size_t *rmem, size_t a0,
                           size_t a1, double work) {
  for (size_t a = a0; a < a1; a++)
    edis[rmem[a]] += work * wfr[rmem[a]];
}

typedef struct energy_acc {
  double in, inherent, vcv_prev, ag_prev, mrv_prev; /* ag(t0), (M r)^T v(t0) */
  ag_cursor agc;
  mhf__peak_track *pt; /* the run's continuous peaks (stepper_peaks.h) */
} energy_acc;

/* The end of a step (every step): v1 = v_free - G Ft, y1, and the energy
 * by the trapezoidal quadrature of the instantaneous powers. */
HOT_INLINE void commit_end(mhf_stepper *s, energy_acc *en, double ag1, const size_t n) {
  const double h = s->h;
  double *const y = s->y, *const v = s->v, *const y1 = s->y1, *const v1 = s->v1;
  const double *const vf = s->vf, *const gF = s->gF;
  double mrv1, vcv;
  if (s->diag) {
    end_state_diag(n, vf, gF, y, v, h, s->Mr, s->dg + 2 * n, v1, y1, &mrv1, &vcv);
  } else {
    for (size_t i = 0; i < n; i++)
      v1[i] = vf[i] - gF[i];
    for (size_t i = 0; i < n; i++)
      y1[i] = y[i] + 0.5 * h * (v[i] + v1[i]);
    mrv1 = dot(n, s->Mr, v1);
    vcv = s->sp ? mhf__sparse_vcv(s, v1) : quad_sym(n, s->m->C, v1);
  }
  en->in -= 0.5 * h * (en->ag_prev * en->mrv_prev + ag1 * mrv1);
  en->ag_prev = ag1;
  en->mrv_prev = mrv1;
  en->inherent += 0.5 * h * (en->vcv_prev + vcv);
  en->vcv_prev = vcv;
  for (size_t a = 0; a < s->nvis; a++) {
    size_t k = s->vis[a];
    const mhf_damper *d = &s->m->dampers[k];
    double r1 = s->sp ? mhf__sparse_row_dot(s, k, v1) : dot(n, d->L, v1);
    s->edis[k] += 0.5 * h * d->count * d->gain * (s->vr[k] * s->vr[k] + r1 * r1);
    s->vr[k] = r1;
  }
}

/* The commit of a step in which every group slid (a fixed force)
 * throughout, without an observer: only the work and the deformation
 * move, as in step_core's loop for MODE_FIXED; a quick step keeps the
 * capacities, so the shares of the step before. */
HOT_INLINE void commit_steady(mhf_stepper *s, const size_t ng, const int one, const int quick) {
  const double h = s->h;
  double *const dl = s->unit_def, *const dr = s->unit_rate, *const edis = s->edis,
                *const wfr = s->wfr;
  const double *const dl1 = s->unit_rate_end, *const Ft = s->Ft, *const cw = s->cw,
                      *const cg = s->cg;
  const size_t *const rstart = s->rstart, *const rmem = s->rmem, *const gstart = s->gstart;
  for (size_t j = 0; j < ng; j++) {
    double dd = 0.5 * h * (dr[j] + dl1[j]);
    size_t a0 = one ? j : rstart[j], a1 = one ? j + 1 : rstart[j + 1];
    if (!quick)
      work_shares(wfr, cw, rmem, a0, a1, cg[j], gstart[j + 1] - gstart[j]);
    share_work(edis, wfr, rmem, a0, a1, Ft[j] * dd);
    dl[j] += dd;
    dr[j] = dl1[j];
  }
}

/* The state of the step's end becomes the current one. N = Nn: every
 * friction damper's Nn was written in a full step (the others keep 0 in
 * both arrays); a quick step wrote none, N holds. */
HOT_INLINE void commit_swap(mhf_stepper *s, const int quick, const int steady) {
  double *t = s->y;
  s->y = s->y1;
  s->y1 = t;
  t = s->v;
  s->v = s->v1;
  s->v1 = t;
  if (!quick) {
    t = s->N;
    s->N = s->Nn;
    s->Nn = t;
  }
  s->steady = steady;
}

/* The quick step: after a step in which every group slid throughout
 * (steady), the bounds, F0 and W F0 are those of that step (P did not
 * change, and N is the peak form of P); if no group's rate vb - W F0
 * reverses, the step is the full one's with nothing to recompute (the
 * rates dl1 are set either way). Its force Ft = F0 and G Ft are the step
 * before's. Returns 1 when it took the step. (Steady: no braces, nu = ng.)
 * No reversal: each rate keeps the sign of its force F0 = dir C (a group
 * without capacity, F0 = +-0, takes the full step: that is only stricter,
 * and the full step gives the same bits). */
HOT_INLINE int quick_step(mhf_stepper *s, energy_acc *en, double ag1, const size_t n,
                          const size_t ng, const int one) {
  const double *const vb = s->vb, *const wF = s->wF, *const F0 = s->force_known;
  double *const dl1 = s->unit_rate_end;
  v2l ok = {-1, -1};
  size_t j = 0;
  for (; j + 2 <= ng; j += 2) {
    v2d d = ld2(vb + j) - ld2(wF + j);
    st2(dl1 + j, d);
    ok &= d * ld2(F0 + j) > 0.0;
  }
  int quick = ok[0] && ok[1];
  for (; j < ng; j++) {
    dl1[j] = vb[j] - wF[j];
    quick &= dl1[j] * F0[j] > 0.0;
  }
  if (!quick)
    return 0;
  commit_end(s, en, ag1, n);
  commit_steady(s, ng, one, 1);
  commit_swap(s, 1, s->quick_ok);
  return 1;
}

/* The body of a step, for n DOFs, nu units, ng groups. The arrays are read
 * into locals first: a store through one of the signed char arrays (mode,
 * dir, st, ev) may alias any object, so a field read through s would be
 * loaded again after every such store. */
/* The full step's start: each group's capacity over the step (its force
 * if it slides on, its bound if it is stuck), each brace's contact force,
 * bound, compliance and elastic rate. */
HOT_INLINE void step_setup(mhf_stepper *s, const size_t nu, const size_t ng, const int one) {
  const double h = s->h;
  const mhf_model *m = s->m;
  const mhf_damper *const dam = m->dampers;
  double *const x = s->relay_force;
  double *const F0 = s->force_known;
  double *const bnd = s->force_bound;
  double *const Dg = s->brace_compliance;
  double *const ext = s->brace_rate;
  double *const dl = s->unit_def;
  double *const dr = s->unit_rate;
  double *const zt = s->zt;
  double *const epre = s->epre;
  double *const P = s->P;
  double *const N = s->N;
  double *const Nn = s->Nn;
  double *const z = s->z;
  double *const f = s->f;
  double *const cg = s->cg;
  const double *const kbt = s->kbt;
  signed char *const mode = s->mode;
  signed char *const dir = s->dir;
  signed char *const st = s->st;
  signed char *const ev = s->ev;
  signed char *const pchg = s->pchg;
  const size_t *const ubr = s->ubr;
  const size_t *const rstart = s->rstart;
  const size_t *const rmem = s->rmem;
  for (size_t j = 0; j < ng; j++) {
    /* (Dg and ext of a group stay 0, ev is for braces only) */
    double C;
    if (!pchg[j]) { /* gfast, P as when cg was formed: the same bounds */
      C = cg[j];
      for (size_t a = one ? j : rstart[j]; a < (one ? j + 1 : rstart[j + 1]); a++)
        Nn[rmem[a]] = N[rmem[a]];
    } else {
      double c1;
      C = group_bounds(s, j, 0, 0.0, 0.0, dl[j] + h * dr[j], &c1, one);
      cg[j] = C;
      pchg[j] = !(s->reuse_ok && s->gfast[j]);
    }
    x[j] = 0.0;
    if (dir[j]) {
      mode[j] = MODE_FIXED;
      F0[j] = dir[j] * C;
      bnd[j] = 0.0;
    } else {
      mode[j] = MODE_VAR;
      F0[j] = 0.0;
      bnd[j] = C;
      st[j] = 0;
    }
  }
  for (size_t j = ng; j < nu; j++) {
    size_t k = ubr[j];
    const mhf_damper *d = &dam[k];
    double na;
    Nn[k] = mhf__law_interval(d, P[k], N[k], dl[j], dl[j] + h * dr[j], h, &na);
    ev[j] = 0;
    mode[j] = MODE_VAR;
    zt[j] = z[k];
    epre[j] = 0.0;
    F0[j] = 0.5 * f[k];
    bnd[j] = 0.5 * d->count * d->mu * Nn[k];
    Dg[j] = 4.0 / (h * kbt[j]);
    ext[j] = 2.0 / h * (dl[j] - zt[j]) + dr[j];
    x[j] = 0.0;
  }
}

/* The dense pass of step_relay: the rates with the known forces (W F0),
 * the relay problem of the units that can stick on W, their end rates. */
HOT_INLINE int dense_pass(mhf_stepper *s, double t1, mhf_error *err, const size_t nu,
                          const size_t ng, const int one) {
  const double *const vb = s->vb;
  const mhf_damper *const dam = s->m->dampers;
  double *const x = s->relay_force;
  double *const F0 = s->force_known;
  double *const bnd = s->force_bound;
  double *const Dg = s->brace_compliance;
  double *const ext = s->brace_rate;
  double *const uu = s->rate_known;
  double *const dl1 = s->unit_rate_end;
  const double *const W = s->W;
  const signed char *const mode = s->mode;
  signed char *const st = s->st;
  const size_t *const gstart = s->gstart;
  const size_t *const gmem = s->gmem;
  const size_t *const ubr = s->ubr;
  size_t *const vidx = s->vidx;
  size_t nv = 0;
  /* rates with the known forces F0: Lu (vf - G F0) = Lu vf - W F0
   * (small and dense: no branches) */
  if (!(s->wf_ok && same_bits(nu, F0, s->F0w))) {
    gemv_set(nu, nu, W, F0, s->wF, !one);
    memcpy(s->F0w, F0, nu * sizeof(double));
    s->wf_ok = s->reuse_ok;
  }
  for (size_t j = 0; j < nu; j++)
    uu[j] = vb[j] - s->wF[j];
  nv = 0;
  for (size_t j = 0; j < nu; j++) {
    if (mode[j] == MODE_FIXED)
      continue;
    if (bnd[j] > 0.0)
      vidx[nv++] = j;
    else {
      x[j] = 0.0;
      st[j] = 0;
    }
  }
  if (nv == 1) { /* one unit: mhf__relay_solve's closed form, without the copies */
    size_t ja = vidx[0];
    x[ja] = mhf__relay_one(uu[ja] + ext[ja], W[ja + ja * nu] + Dg[ja], bnd[ja], &st[ja]);
    const double xa = x[ja], *const wa = W + ja * nu;
    for (size_t j = 0; j < nu; j++)
      dl1[j] = uu[j] - wa[j] * xa;
  } else if (nv) {
    double *const Hq = s->Hq, *const uq = s->uq, *const bq = s->bq, *const xq = s->xq;
    signed char *const sq = s->sq;
    /* the relay matrix W_vv + Dg depends on the units only (and h): kept
     * while they are the same (with braces, every unit in every step) */
    if (!(s->hq_ok && s->hq_nv == nv && !memcmp(s->hq_key, vidx, nv * sizeof *vidx))) {
      for (size_t b = 0; b < nv; b++) { /* down W's columns (W is symmetric, bit for bit) */
        const double *wb = W + vidx[b] * nu;
        for (size_t a = 0; a < nv; a++)
          Hq[a + b * nv] = wb[vidx[a]];
        Hq[b + b * nv] += Dg[vidx[b]];
      }
      memcpy(s->hq_key, vidx, nv * sizeof *vidx);
      s->hq_nv = nv;
      s->hq_ok = 1;
    }
    for (size_t a = 0; a < nv; a++) {
      size_t ja = vidx[a];
      uq[a] = uu[ja] + ext[ja];
      bq[a] = bnd[ja];
      xq[a] = x[ja];
      sq[a] = st[ja];
    }
    size_t worst;
    if (mhf__relay_solve(nv, Hq, uq, bq, xq, s->rq, sq, s->qwork, s->qiw, &worst, s->relay_maxit,
                         s->relay_maxsweep, &s->rcache, vidx)) {
      size_t ju = vidx[worst];
      size_t kd = ju < ng ? gmem[gstart[ju]] : ubr[ju];
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "friction solve did not converge at t = %.9g s (damper %s, %zu "
                           "dampers in the relay problem)",
                           t1, dam[kd].name, nv);
    }
    for (size_t a = 0; a < nv; a++) {
      x[vidx[a]] = xq[a];
      st[vidx[a]] = sq[a];
    }
    /* the end rates dl1 = uu - W_{:,v} x_v: for the units in the relay
     * problem from its residuals (r = u - H x = dl1 + ext - Dg x: the
     * product is formed there already), for the others column by column
     * (vidx is increasing: the others are the gaps) */
    size_t *const oth = s->qiw, no = 0; /* (the relay's workspace, free now) */
    for (size_t j = 0, a = 0; j < nu; j++) {
      if (a < nv && vidx[a] == j)
        a++;
      else
        oth[no++] = j;
    }
    for (size_t o = 0; o < no; o++)
      dl1[oth[o]] = uu[oth[o]];
    for (size_t a = 0; no && a < nv; a++) {
      const double xa = x[vidx[a]], *const wa = W + vidx[a] * nu;
      for (size_t o = 0; o < no; o++)
        dl1[oth[o]] -= wa[oth[o]] * xa;
    }
    for (size_t a = 0; a < nv; a++) {
      size_t j = vidx[a];
      dl1[j] = s->rq[a] - ext[j] + Dg[j] * xq[a];
    }
  } else {
    memcpy(dl1, uu, nu * sizeof(double));
  }
  return MHF_OK;
}

/* The relay passes of a full step: the rates with the known forces, the
 * relay problem of the units that can stick, then the events (a sliding
 * group or a brace whose rate reverses inside the step: the peak located,
 * the impulse split there) and again, until no new event. */
HOT_INLINE int step_relay(mhf_stepper *s, double t1, mhf_error *err, const size_t nu,
                          const size_t ng, const int one) {
  const double h = s->h;
  const mhf_model *m = s->m;
  const mhf_damper *const dam = m->dampers;
  double *const x = s->relay_force;
  double *const F0 = s->force_known;
  double *const bnd = s->force_bound;
  double *const ext = s->brace_rate;
  double *const dl = s->unit_def;
  double *const dr = s->unit_rate;
  double *const dl1 = s->unit_rate_end;
  double *const th = s->peak_theta;
  double *const pk = s->peak_value;
  double *const zt = s->zt;
  double *const epre = s->epre;
  double *const P = s->P;
  double *const N = s->N;
  double *const Nn = s->Nn;
  double *const z = s->z;
  const double *const kbt = s->kbt;
  signed char *const mode = s->mode;
  signed char *const dir = s->dir;
  signed char *const st = s->st;
  signed char *const ev = s->ev;
  const size_t *const ubr = s->ubr;
  for (size_t pass = 0; pass <= nu + 1; pass++) {
    if (s->sp) { /* the pass on the structure (stepper_sparse.c) */
      int rc = mhf__sparse_relay(s, t1, err);
      if (rc)
        return rc;
    } else {
      int rc = dense_pass(s, t1, err, nu, ng, one);
      if (rc)
        return rc;
    }
    /* events: a sliding group whose rate changed sign inside the step */
    size_t newev = 0;
    for (size_t j = 0; j < ng; j++) {
      if (mode[j] != MODE_FIXED || (dir[j] > 0 ? dl1[j] > 0.0 : dl1[j] < 0.0))
        continue; /* (a fixed group slides: dir is +1 or -1) */
      double p1 = dl[j] + 0.5 * h * (dr[j] + dl1[j]), tj, pv;
      if (!mhf__hermite_peak(dl[j], h * dr[j], p1, h * dl1[j], dir[j], &tj, &pv)) {
        tj = 1.0;
        pv = p1;
      }
      th[j] = tj;
      pk[j] = pv;
      double c1, C = group_bounds(s, j, 1, tj, pv, p1, &c1, one);
      F0[j] = tj * c1 * dir[j];
      bnd[j] = (1 - tj) * C;
      mode[j] = MODE_SPLIT;
      st[j] = 0;
      x[j] = 0.0;
      newev++;
    }
    for (size_t j = ng; j < nu; j++) {
      if (ev[j] || dir[j] == 0 || dir[j] * dl1[j] > 0.0)
        continue;
      size_t k = ubr[j];
      const mhf_damper *d = &dam[k];
      double p1 = dl[j] + 0.5 * h * (dr[j] + dl1[j]), tj, pv, na, e1, e2;
      if (!mhf__hermite_peak(dl[j], h * dr[j], p1, h * dl1[j], dir[j], &tj, &pv)) {
        tj = 1.0;
        pv = p1;
      }
      double cm = d->count * d->mu;
      double Nt = mhf__law_interval(d, P[k], N[k], dl[j], pv, tj * h, &na);
      double zz = z[k];
      mhf__brace_return(kbt[j], cm * Nt, pv, &zz, &e1);
      double Nplus = d->tau > 0 ? Nt : mhf__law_command(d, pv, pv);
      mhf__brace_clip(kbt[j], cm * Nplus, pv, &zz, &e2);
      Nn[k] = mhf__law_interval(d, pv, Nplus, pv, p1, (1 - tj) * h, &na);
      zt[j] = zz;
      epre[j] = e1 + e2;
      ext[j] = 2.0 / h * (dl[j] - zz) + dr[j];
      bnd[j] = 0.5 * cm * Nn[k];
      th[j] = tj;
      pk[j] = pv;
      ev[j] = 1;
      st[j] = 0; /* the next pass starts it stuck: a brace unloads elastically after its peak */
      newev++;
    }
    if (!newev)
      break;
  }
  return MHF_OK;
}

/* The end of a full step: the units' average forces, the end state and
 * energy, then each group's and brace's work, P, stuck count, direction,
 * deformation and rate (and the observer's view). */
HOT_INLINE void step_commit(mhf_stepper *s, energy_acc *en, double ag1, double t1, const size_t n,
                            const size_t nu, const size_t ng, const int one) {
  const double h = s->h;
  const mhf_model *m = s->m;
  const mhf_damper *const dam = m->dampers;
  double *const x = s->relay_force;
  double *const F0 = s->force_known;
  double *const bnd = s->force_bound;
  double *const dl = s->unit_def;
  double *const dr = s->unit_rate;
  double *const dl1 = s->unit_rate_end;
  double *const pk = s->peak_value;
  double *const zt = s->zt;
  double *const epre = s->epre;
  double *const P = s->P;
  double *const z = s->z;
  double *const f = s->f;
  double *const cw = s->cw;
  double *const edis = s->edis;
  double *const cg = s->cg;
  double *const wfr = s->wfr;
  const double *const beta = s->beta;
  const double *const kbt = s->kbt;
  signed char *const mode = s->mode;
  signed char *const dir = s->dir;
  signed char *const st = s->st;
  signed char *const ev = s->ev;
  signed char *const pchg = s->pchg;
  const size_t *const gstart = s->gstart;
  const size_t *const gmem = s->gmem;
  const size_t *const ubr = s->ubr;
  const size_t *const rstart = s->rstart;
  const size_t *const rmem = s->rmem;
  const size_t *const rmul = s->rmul;
  size_t *const stk = s->stk;
  const mhf__stepper_observer obs = s->obs;
  /* commit the step */
  double *const Ft = s->Ft; /* the units' average forces over the step */
  int steady = s->quick_ok;
  for (size_t j = 0; j < nu; j++) {
    int fr = mode[j] != MODE_FIXED;
    Ft[j] = fr && bnd[j] > 0.0 ? F0[j] + x[j] : F0[j];
    steady &= !fr;
  }
  if (s->sp)
    mhf__sparse_force_velocity(s);
  else
    gemv_set(n, nu, s->G, Ft, s->gF, !one);
  commit_end(s, en, ag1, n);

  if (obs) /* its loop below reads the twins' cw */
    mhf__sync_twins(s);
  if (steady && !obs)
    commit_steady(s, ng, one, 0);
  for (size_t j = 0; !(steady && !obs) && j < ng; j++) {
    const int md = mode[j];
    double dd = 0.5 * h * (dr[j] + dl1[j]), dnew = dl[j] + dd;
    double F = Ft[j]; /* F0 + x: x is 0 where the bound is not positive */
    double work = F * dd, wsum = 0.0;
    /* stuck: the relay left the force inside its bound, or the rate is
     * exactly zero (force at the bound, e.g. capacity = load) */
    int stuck = md != MODE_FIXED && ((bnd[j] > 0.0 && st[j] == 0) || dl1[j] == 0.0);
    size_t a0 = one ? j : rstart[j], a1 = one ? j + 1 : rstart[j + 1];
    if (md == MODE_SPLIT) /* the split recomputed cw */
      for (size_t a = a0; a < a1; a++)
        for (size_t r = 0; r < rmul[a]; r++)
          wsum += cw[rmem[a]];
    else /* the same sum in the same order (group_bounds) */
      wsum = cg[j];
    /* while stuck P = delta (E4), after a peak P is the peak */
    size_t nmem = gstart[j + 1] - gstart[j];
    work_shares(wfr, cw, rmem, a0, a1, wsum, nmem);
    share_work(edis, wfr, rmem, a0, a1, work);
    int setp = stuck || md == MODE_SPLIT;
    double pu = stuck ? dnew : pk[j];
    pchg[j] |= (signed char)setp;
    for (size_t a = a0; a < a1; a++) {
      size_t k = rmem[a];
      if (setp)
        P[k] = beta[k] * pu;
      stk[k] += (size_t)stuck;
    }
    if (obs) {
      for (size_t a = gstart[j]; a < gstart[j + 1]; a++) {
        size_t k = gmem[a];
        double sh = wsum > 0 ? cw[k] / wsum : 1.0 / (double)nmem;
        s->o_rate[k] = beta[k] * dl1[j];
        s->o_favg[k] = (beta[k] < 0 ? -1 : 1) * F * sh;
        s->o_cap[k] = cw[k] / fabs(beta[k]);
        s->o_stuck[k] = (signed char)stuck;
      }
    }
    if (md != MODE_FIXED)
      dir[j] = stuck ? 0 : (signed char)sgn(dl1[j]);
    dl[j] = dnew;
    dr[j] = dl1[j];
  }
  for (size_t j = ng; j < nu; j++) {
    size_t k = ubr[j];
    double dd = 0.5 * h * (dr[j] + dl1[j]), dnew = dl[j] + dd;
    double fend = 2.0 * x[j], diss = 0.0;
    if (bnd[j] <= 0.0) {
      fend = 0.0;
      z[k] = dnew;
    } else if (st[j] == 0) {
      z[k] = zt[j]; /* elastic: the device did not slip */
    } else {
      double zn = dnew - fend / kbt[j];
      diss = fabs(fend) * fabs(zn - zt[j]);
      z[k] = zn;
    }
    edis[k] += epre[j] + diss;
    if (st[j] == 0 && epre[j] == 0.0 && bnd[j] > 0.0)
      stk[k]++;
    if (obs) {
      s->o_rate[k] = dl1[j];
      s->o_favg[k] = 0.5 * (f[k] + fend);
      s->o_cap[k] = 2.0 * bnd[j];
      s->o_stuck[k] = (signed char)(st[j] == 0 && epre[j] == 0.0);
    }
    f[k] = fend;
    if (ev[j])
      P[k] = pk[j];
    dir[j] = (signed char)sgn(dl1[j]);
    dl[j] = dnew;
    dr[j] = dl1[j];
  }
  if (obs) {
    for (size_t a = 0; a < s->nvis; a++) {
      size_t k = s->vis[a];
      s->o_rate[k] = s->vr[k];
      s->o_favg[k] = dam[k].count * dam[k].gain * s->vr[k];
      s->o_cap[k] = INFINITY;
      s->o_stuck[k] = 0;
    }
    obs(s->obs_ctx, t1, s->o_rate, s->o_favg, s->o_cap, s->o_stuck);
  }
  commit_swap(s, 0, steady);
}

HOT_INLINE int step_core(mhf_stepper *s, const mhf_excitation *ex, size_t istep, energy_acc *en,
                         mhf_error *err, const size_t n, const size_t nu, const size_t ng,
                         const int one) {
  const double h = s->h, t0 = (double)istep * h, t1 = (double)(istep + 1) * h;
  double aavg, ag1 = ag_step(ex, t0, t1, en->ag_prev, &aavg, &en->agc);
  double *const vb = s->vb, *const vf = s->vf;

  if (s->sp) /* band products and a band solve */
    mhf__sparse_free_motion(s, aavg);
  else if (s->diag) /* the modal form: n products instead of 2 n^2 */
    free_motion_diag(n, s->dg, s->v, s->dg + n, s->y, s->q, aavg, vf);
  else
    free_motion(n, s->B1, s->v, s->B2, s->y, s->q, aavg, vf);
  if (lu_dense(n, nu)) { /* rates of the free motion, Lu vf: dense for small models, */
    gemv_set(nu, n, s->LuC, vf, vb, 0); /* the same bits as by rows (see gemv_set) */
  } else {
    const double *const Lu = s->Lu;
    const size_t *const lulo = s->lulo, *const luhi = s->luhi;
    for (size_t j = 0; j < nu; j++)
      vb[j] = dot_band(Lu + j * n, vf, lulo[j], luhi[j]);
  }
  /* (with an observer every step is full: the same bits, and the observer
   * sees every group) */
  if (s->steady && !s->obs && quick_step(s, en, ag1, n, ng, one))
    return MHF_OK;
  s->full_steps++; /* (the peaks look at the forces after a full step only) */

  /* the full step; what it needs is read into locals here, not above, so
   * that a quick step does not load (and spill) it */
  step_setup(s, nu, ng, one);
  int rc = step_relay(s, t1, err, nu, ng, one);
  if (rc)
    return rc;
  step_commit(s, en, ag1, t1, n, nu, ng, one);
  return MHF_OK;
}

/* ------------------------------------------------------------------ */
/* outputs                                                              */

/* Instantaneous forces and absolute acceleration at the current state
 * (time t), written to sample idx of the history. Stuck groups carry the
 * reaction that keeps their acceleration zero (E1 at acceleration level,
 * the same relay problem with the matrix Lu M^{-1} Lu^T). */
HOT_INLINE int output_core(mhf_stepper *s, const mhf_excitation *ex, double t, mhf_history *hs,
                           size_t idx, mhf_error *err, const size_t n, const size_t nu,
                           const size_t ng) {
  const mhf_model *m = s->m;
  size_t nd = s->nd;
  double ag = ag_at(ex, t);
  mhf__sync_twins(s);
  if (s->diag) { /* the same bits as the products below (they add zeros;
                   from +0, as they start: at rest the sum is +0, not -0) */
    const double *mc = s->dg + 3 * n, *mk = s->dg + 4 * n;
    for (size_t i = 0; i < n; i++)
      s->acc[i] = (0.0 + mc[i] * -s->v[i]) + mk[i] * -s->y[i];
  } else if (!s->sp) { /* (the sparse path's acceleration follows the forces) */
    for (size_t i = 0; i < n; i++)
      s->acc[i] = 0.0;
    gemv_acc(n, s->MinvCe, s->v, -1.0, s->acc);
    gemv_acc(n, s->MinvK, s->y, -1.0, s->acc);
  }
  size_t ns = 0;
  for (size_t j = 0; j < ng; j++) {
    /* a run of twins (the same N after sync_twins) adds its capacity once
     * per member: the sum over the members in their order */
    double C = 0.0;
    for (size_t a = s->rstart[j]; a < s->rstart[j + 1]; a++) {
      size_t k = s->rmem[a];
      const mhf_damper *d = &m->dampers[k];
      double c = fabs(s->beta[k]) * d->count * d->mu * s->N[k];
      for (size_t r = 0; r < s->rmul[a]; r++)
        C += c;
    }
    s->cin[j] = C;
    if (s->dir[j] != 0)
      s->Fin[j] = s->dir[j] * C;
    else if (C > 0)
      s->vidx[ns++] = j;
    else
      s->Fin[j] = 0.0;
  }
  for (size_t j = ng; j < nu; j++)
    s->Fin[j] = s->f[s->ubr[j]];
  if (s->sp)
    mhf__sparse_output_acc(s);
  for (size_t j = 0; !s->sp && j < nu; j++) {
    if (s->dir[j] == 0 && j < ng && s->cin[j] > 0)
      continue;
    double F = s->Fin[j];
    if (F != 0.0)
      for (size_t i = 0; i < n; i++)
        s->acc[i] -= s->MinvLu[j * n + i] * F;
  }
  if (ns) {
    s->hq_ok = 0; /* (Hq now holds the reaction problem's matrix) */
    for (size_t a = 0; a < ns; a++) {
      size_t ja = s->vidx[a];
      for (size_t b = 0; b < ns; b++)
        s->Hq[a + b * ns] = s->W0[ja + s->vidx[b] * nu];
      const double *lj = s->Lu + ja * n;
      s->uq[a] = s->sp ? dot_band(lj, s->acc, s->lulo[ja], s->luhi[ja]) -
                             ag * dot_band(lj, m->r, s->lulo[ja], s->luhi[ja])
                       : dot(n, lj, s->acc) - ag * dot(n, lj, m->r);
      s->bq[a] = s->cin[ja];
      s->xq[a] = 0.0;
      s->sq[a] = 0;
    }
    size_t worst;
    if (mhf__relay_solve(ns, s->Hq, s->uq, s->bq, s->xq, s->rq, s->sq, s->qwork, s->qiw, &worst,
                         s->relay_maxit, s->relay_maxsweep, NULL, NULL)) {
      size_t kd = s->gmem[s->gstart[s->vidx[worst]]];
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "friction reaction solve did not converge at t = %.9g s (damper %s)", t,
                           m->dampers[kd].name);
    }
    for (size_t a = 0; a < ns; a++) {
      size_t j = s->vidx[a];
      s->Fin[j] = s->xq[a];
      if (s->sp)
        mhf__sparse_acc_unit(s, j, s->xq[a]);
      for (size_t i = 0; !s->sp && i < n; i++)
        s->acc[i] -= s->MinvLu[j * n + i] * s->xq[a];
    }
  }
  /* acc is now M^{-1}(-C y' - K y - sum L^T f) = y'' + r a_g (absolute) */
  if (s->rz.red) { /* back to the full coordinates: y = Psi q, a = Psi acc_r + (r - Psi r_r) a_g */
    size_t nf = s->nfull;
    double *yo = hs->y + idx * nf, *ao = hs->a + idx * nf;
    for (size_t i = 0; i < nf; i++) {
      yo[i] = 0.0;
      ao[i] = s->rres[i] * ag;
    }
    for (size_t a = 0; a < n; a++) {
      const double *psi = s->rz.Psi + a * nf;
      double qa = s->y[a], aa = s->acc[a];
      const v2d q2 = {qa, qa}, a2 = {aa, aa};
      size_t i = 0;
      for (; i + 2 <= nf; i += 2) { /* (lane by lane the loop below) */
        st2(yo + i, ld2(yo + i) + ld2(psi + i) * q2);
        st2(ao + i, ld2(ao + i) + ld2(psi + i) * a2);
      }
      for (; i < nf; i++) {
        yo[i] += psi[i] * qa;
        ao[i] += psi[i] * aa;
      }
    }
  } else {
    memcpy(hs->y + idx * n, s->y, n * sizeof(double));
    memcpy(hs->a + idx * n, s->acc, n * sizeof(double));
  }
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    double *row = hs->d + idx * nd;
    row[k] = s->sp ? mhf__sparse_row_dot(s, k, s->y) : dot(n, d->L, s->y);
    double fk = 0.0;
    long j = s->unit_of[k];
    if (d->law == MHF_LAW_VISCOUS)
      fk = d->count * d->gain * (s->sp ? mhf__sparse_row_dot(s, k, s->v) : dot(n, d->L, s->v));
    else if (j >= 0 && (size_t)j < ng) {
      double C = s->cin[j];
      fk = C > 0 ? sgn(s->beta[k]) * d->count * d->mu * s->N[k] * s->Fin[j] / C : 0.0;
    } else if (j >= 0)
      fk = s->f[k];
    hs->f[idx * nd + k] = fk;
    hs->N[idx * nd + k] = s->N[k];
    hs->P[idx * nd + k] = s->P[k];
  }
  return MHF_OK;
}

/* An output sample (output_core for some sizes). */
typedef int (*mhf__output_fn)(mhf_stepper *s, const mhf_excitation *ex, double t, mhf_history *hs,
                              size_t idx, mhf_error *err);

/* The steps 0 .. nsteps-1 with an output sample after every msub of them,
 * for n DOFs, nu units, ng groups, the samples by out (output_core for the
 * same sizes): the loop is compiled with each copy of step_core, so that
 * the per-size choice is made once a run. */
HOT_INLINE int run_core(mhf_stepper *s, const mhf_excitation *ex, size_t nsteps, size_t msub,
                        mhf_history *hs, energy_acc *en, mhf_error *err, const size_t n,
                        const size_t nu, const size_t ng, const int one, mhf__output_fn out) {
  const double h = s->h;
  int rc = 0;
  for (size_t it = 0, next = msub; !rc && it < nsteps; it++) {
    if (s->opt.progress && (it & 4095) == 0)
      s->opt.progress(s->opt.progress_user, (double)it / (double)nsteps);
    rc = step_core(s, ex, it, en, err, n, nu, ng, one);
    if (!rc)
      mhf__peaks_step(en->pt, s, ex, (double)it * h, en->ag_prev, n);
    if (!rc && it + 1 == next) {
      rc = out(s, ex, (double)(it + 1) * h, hs, (it + 1) / msub, err);
      next += msub;
    }
  }
  return rc;
}

/* The copies of output_core and run_core for n = nu = ng = c, one = 1
 * (see copy_size in stepper.c): declared for c = 1 .. MHF__COPY_N_MAX,
 * defined by MHF__STEP_COPY(c) in stepper_copies_lo.c (1-4) and
 * stepper_copies_hi.c (5-8); none with MHF_NO_STEP_COPIES. */
#define MHF__COPY_N_MAX 8
#define MHF__STEP_COPY_PROTOS(c)                                                                  \
  int mhf__stepper_output_c##c(mhf_stepper *s, const mhf_excitation *ex, double t,                \
                               mhf_history *hs, size_t idx, mhf_error *err);                      \
  int mhf__stepper_run_c##c(mhf_stepper *s, const mhf_excitation *ex, size_t nsteps, size_t msub, \
                            mhf_history *hs, energy_acc *en, mhf_error *err);
MHF__STEP_COPY_PROTOS(1)
MHF__STEP_COPY_PROTOS(2)
MHF__STEP_COPY_PROTOS(3)
MHF__STEP_COPY_PROTOS(4)
MHF__STEP_COPY_PROTOS(5)
MHF__STEP_COPY_PROTOS(6)
MHF__STEP_COPY_PROTOS(7)
MHF__STEP_COPY_PROTOS(8)
#define MHF__STEP_COPY(c)                                                                         \
  int mhf__stepper_output_c##c(mhf_stepper *s, const mhf_excitation *ex, double t,                \
                               mhf_history *hs, size_t idx, mhf_error *err) {                     \
    return output_core(s, ex, t, hs, idx, err, c, c, c);                                          \
  }                                                                                               \
  int mhf__stepper_run_c##c(mhf_stepper *s, const mhf_excitation *ex, size_t nsteps, size_t msub, \
                            mhf_history *hs, energy_acc *en, mhf_error *err) {                    \
    return run_core(s, ex, nsteps, msub, hs, en, err, c, c, c, 1, mhf__stepper_output_c##c);      \
  }

#endif
