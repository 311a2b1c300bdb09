/* stepper_peaks.h - the continuous peaks of a stepper run (issue 19):
 * between two step ends the step's own polynomials give every output
 * quantity, and their maxima fill the history's mhf_peaks. Private to the
 * library (stepper.c and the step, stepper_step.h).
 *
 * Within a step of length h (trapezoidal rule) the velocity is linear and
 * the displacement the quadratic y0 + v0 s + (v1 - v0) s^2 / (2 h), which
 * is also the cubic Hermite of y0, v0, y1, v1 (its cubic term vanishes
 * because y1 = y0 + h (v0 + v1) / 2). The damper deformations follow from
 * it; the absolute acceleration a = -M^-1 (Ce v + K y + Lu^T F) is a
 * quadratic in s for the step's damper forces F (each group's constant
 * force, the force before and after its peak for a group whose rate
 * reverses inside the step, a brace's force linear between its ends); the
 * base shear is (M r)^T a. Each quadratic's maximum over the step is at an
 * end or at its vertex. A gate (mhf__peaks_step, O(n) a step; then, when
 * its thresholds fail, each quantity's own bound, O(nf + nd)) skips the
 * steps in which no maximum can grow; the others cost the products that
 * map the state to the user's DOFs (tracked, mhf__peaks_track). The
 * peaks do not depend on the output rows (only row 0, the state at t = 0,
 * is read), so not on output_dt.
 *
 * Thread safety: a tracker belongs to one run of one stepper. */
#ifndef MHF_STEPPER_PEAKS_H
#define MHF_STEPPER_PEAKS_H

#include <math.h>
#include <stddef.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "mhf/history.h"
#include "mhf/stepper.h"
#include "stepper_state.h"

/* A map's row blocks' bands stored contiguously (stepper_peaks.c,
 * pack_blocks); val NULL: none. */
typedef struct mhf__pk_pack {
  double *val;
  size_t *off; /* each block's first value */
} mhf__pk_pack;

typedef struct mhf__peak_track {
  size_t nf;          /* DOFs of the user's model (the history's n) */
  size_t n, nd, nu;   /* stepper coordinates, dampers, units */
  const double *Psi;  /* nf x n basis, y = Psi q (leading dimension ld); NULL: identity */
  const double *PC;   /* nf x n: Psi M^-1 Ce (the velocity's share of -a), leading dim. ld */
  const double *PK;   /* nf x n: Psi M^-1 K (the displacement's share of -a), leading dim. ld */
  const double *PL;   /* nf x nu: Psi M^-1 Lu^T (the unit forces' share of -a) */
  size_t ld;          /* 3 nf: Psi, PC, PK stacked (a reduced stepper); n otherwise */
  const double *rres; /* nf: r - Psi r_r, the ground's share of a outside the basis; or NULL */
  const double *mr;   /* nf: M r of the user's model (the base shear V = (M r)^T a) */
  /* the physical state at the start (s) and end (e) of a tracked step;
   * ys, kys, dls one block (the same for e), vs, drs another */
  double *ys, *ye;   /* nf: displacement */
  double *vs, *ve;   /* 3 nf each: [v; PC v; PK v] */
  double *kys, *kye; /* nf: PK y */
  double *fa, *fb;   /* nf: PL F at the start and end of a piece of the step */
  double *dls, *drs; /* ndd: the deformation of each damper of dk and its rate */
  double *dle, *dre;
  double *Fs, *Fe, *Fp; /* nu: unit forces at the start / end of a piece; a brace's at t0 */
  double *brk;          /* nu + 2: the times that cut the step into pieces (sorted) */
  double *aend;         /* nf: the absolute acceleration at the end of the tracked step */
  double vend;          /* the base shear there */
  double ags;           /* a_g at the start of the step (with rres: every step tracked) */
  int start_ok;         /* ys .. drs hold the start of this step (the one before was tracked) */
  /* The gate: since the anchor (the end of the latest tracked step) the
   * state moved by at most Dq, Dv, DF (max norms of q - qa, v - va, F - Fa
   * over every instant), so each quantity moved by at most its row sums
   * (Ry, Rd; RK, RC, RL; Rf) times them; while that stays below its slack
   * to its running maximum (thq, thv, thF) no maximum can grow and the
   * step is not tracked. */
  int gate;             /* 0: every step tracked (the test hook's generic stepper) */
  double *qa, *va, *Fa; /* n, n, nu: the anchor */
  double eq0, vm0;      /* ||q - qa||, ||v|| at the start of the step */
  double ek0, vk0;      /* the same weighted by wk (the stiffness share) */
  double Dq, Dk, Dv, DF, thq, thk, thv, thF; /* Dk: Dq in the wk-weighted norm */
  double aga, Dg, thg;       /* a_g at the anchor, its largest change since, its threshold (rres) */
  double *wk;                /* n: |(M^-1 K)_aa| (1 where 0): weights of the stiffness bound */
  double *Ry, *RC, *RK, *RL; /* nf: row sums of |Psi|, |PC|, |PK| / wk, |PL| */
  double *Rd, *Rf;           /* nd: row sums of |L| (deformation), a viscous damper's force */
  double RVc, RVk, RVl;      /* the same for the base shear */
  double RVg;                /* |(M r)^T rres|: a_g's share of the base shear (rres) */
  /* the second look when the thresholds above fail (gate_rows): the slack
   * of each maximum at the anchor (times the share), against the sum of
   * the bounds of its row, Ry Dq; RK Dk + RC Dv + RL DF + |rres| Dg ... */
  double *sy, *sa; /* nf: displacements, accelerations */
  double *sd, *sf; /* nd: deformations, a viscous damper's force */
  double sV;       /* the base shear */
  size_t *dk, ndd; /* the dampers that are not twins (a twin's peaks are copied) */
  double *cm, *cg; /* nd: count mu, count gain (the same bits as d->count * d->mu) */
  double *inv;     /* 5 nf: 1 / Ry, 1 / (parts R) of RK, RC, RL, |rres| (or 0) */
  double *Eq, *Ev; /* mq x n, mv x n: the maps of state_of (stepper_peaks.c); NULL when banded
                     (pack[0], pack[1] hold their bands only) */
  size_t mq, mv;
  const size_t *rq, *rv; /* the column bands of their row blocks (in dk's), or NULL */
  const size_t *rl;      /* PL's (in dk's), or NULL */
  mhf__pk_pack pack[3];  /* the packed copies of Eq, Ev, PL on their bands */
  size_t full_seen;      /* s->full_steps at the latest look at the forces */
  mhf_peaks *pk;         /* the maxima so far */
  void *own;             /* the one allocation behind the arrays (dk apart) */
} mhf__peak_track;

/* Plan the tracker of a run of s from the state at t = 0 (s->y, s->v,
 * s->f set). Returns 0 or MHF_ENOMEM. */
int mhf__peaks_begin(mhf__peak_track *pt, const mhf_stepper *s, const mhf_excitation *ex,
                     mhf_error *err);

/* The step that ended at t0 + h, when the gate lets it (out of line). */
void mhf__peaks_track(mhf__peak_track *pt, const mhf_stepper *s, const mhf_excitation *ex,
                      double t0);

/* Two doubles in a register (GCC and Clang vector extensions), lane by
 * lane the scalar IEEE operations; |x| by clearing the sign bit, the
 * maximum as max(a, b) = a > b ? a : b (MAXPD with SSE2). */
typedef double mhf__pk2 __attribute__((vector_size(16)));
typedef long long mhf__pk2l __attribute__((vector_size(16)));
static inline __attribute__((always_inline)) mhf__pk2 mhf__pk_ld(const double *p) {
  mhf__pk2 r;
  memcpy(&r, p, sizeof r);
  return r;
}
static inline __attribute__((always_inline)) mhf__pk2 mhf__pk_abs(mhf__pk2 x) {
  const mhf__pk2l m = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
  return (mhf__pk2)((mhf__pk2l)x & m);
}
static inline __attribute__((always_inline)) mhf__pk2 mhf__pk_max(mhf__pk2 a, mhf__pk2 b) {
#ifdef __SSE2__
  return _mm_max_pd(a, b);
#else
  mhf__pk2l g = a > b;
  return (mhf__pk2)(((mhf__pk2l)a & g) | ((mhf__pk2l)b & ~g));
#endif
}
/* the larger lane of a and of b (lanes >= 0, not NaN: the maximum) */
static inline __attribute__((always_inline)) mhf__pk2 mhf__pk_hmax2(mhf__pk2 a, mhf__pk2 b) {
#ifdef __SSE2__
  return _mm_max_pd(_mm_unpacklo_pd(a, b), _mm_unpackhi_pd(a, b));
#else
  mhf__pk2 r = {a[1] > a[0] ? a[1] : a[0], b[1] > b[0] ? b[1] : b[0]};
  return r;
#endif
}

/* After the step that ends at t1 = t0 + h (s's state now at t1; s->y1,
 * s->v1 still hold the state at t0), ag1 = a_g(t1), n = s->n: the gate
 * (O(n): five running maxima over q, v, two lanes at a time; each lane's
 * from 0, NaN left out, as the scalar loop), and the
 * step's maxima when it lets them grow. */
static inline __attribute__((always_inline)) void mhf__peaks_step(mhf__peak_track *pt,
                                                                  const mhf_stepper *s,
                                                                  const mhf_excitation *ex,
                                                                  double t0, double ag1,
                                                                  const size_t n) {
  const double *const q = s->y, *const v = s->v, *const qa = pt->qa, *const va = pt->va;
  const double *const wk = pt->wk;
  double eq = 0.0, vm = 0.0, dv = 0.0, ek = 0.0, vk = 0.0;
  size_t i = 0;
  if (n >= 2) {
    mhf__pk2 e2 = {0.0, 0.0}, m2 = e2, d2 = e2, k2 = e2, w2 = e2;
    for (; i + 2 <= n; i += 2) {
      mhf__pk2 vi = mhf__pk_ld(v + i), wi = mhf__pk_ld(wk + i);
      mhf__pk2 a = mhf__pk_abs(mhf__pk_ld(q + i) - mhf__pk_ld(qa + i)), b = mhf__pk_abs(vi);
      e2 = mhf__pk_max(a, e2);
      m2 = mhf__pk_max(b, m2);
      d2 = mhf__pk_max(mhf__pk_abs(vi - mhf__pk_ld(va + i)), d2);
      k2 = mhf__pk_max(a * wi, k2);
      w2 = mhf__pk_max(b * wi, w2);
    }
    mhf__pk2 em = mhf__pk_hmax2(e2, m2), dk = mhf__pk_hmax2(d2, k2), ww = mhf__pk_hmax2(w2, w2);
    eq = em[0], vm = em[1], dv = dk[0], ek = dk[1], vk = ww[0];
  }
  for (; i < n; i++) {
    double a = fabs(q[i] - qa[i]), b = fabs(v[i]), c = fabs(v[i] - va[i]);
    eq = a > eq ? a : eq;
    vm = b > vm ? b : vm;
    dv = c > dv ? c : dv;
    a *= wk[i];
    b *= wk[i];
    ek = a > ek ? a : ek;
    vk = b > vk ? b : vk;
  }
  /* |q(t) - qa| <= |q0 - qa| + h max |v| over the step (v is linear) */
  double dq = pt->eq0 + s->h * (vm > pt->vm0 ? vm : pt->vm0);
  double dk = pt->ek0 + s->h * (vk > pt->vk0 ? vk : pt->vk0);
  pt->eq0 = eq;
  pt->vm0 = vm;
  pt->ek0 = ek;
  pt->vk0 = vk;
  pt->Dq = dq > pt->Dq ? dq : pt->Dq;
  pt->Dk = dk > pt->Dk ? dk : pt->Dk;
  pt->Dv = dv > pt->Dv ? dv : pt->Dv;
  double dg = fabs(ag1 - pt->aga); /* a_g is linear over a step (steps divide dt) */
  pt->Dg = dg > pt->Dg ? dg : pt->Dg;
  if (s->full_steps != pt->full_seen ||
      !(pt->Dq < pt->thq && pt->Dk < pt->thk && pt->Dv < pt->thv && pt->Dg < pt->thg))
    mhf__peaks_track(pt, s, ex, t0);
  else
    pt->start_ok = 0;
}

/* The end of the run: the peaks, from the state at t = 0 (row 0) and
 * every step after it, into h->peaks (not from the other rows, so that
 * they do not depend on output_dt), the twins' copied from the members
 * they repeat, continuous = 1; the tracker freed. */
void mhf__peaks_end(mhf__peak_track *pt, const mhf_stepper *s, mhf_history *h);

/* Free the tracker without touching the peaks (a run that failed). */
void mhf__peaks_free(mhf__peak_track *pt);

#endif
