/* peaks.c - the continuous peaks of a linear time response (see peaks.h).
 *
 * The exact refinement: with S = 0 the linear method solves
 * M y'' + C y' + K y = -M r a_g(t) with a_g piecewise linear between the
 * record's samples (and zero before its first sample's ramp and after its
 * end, as the FFT's zero padding reads it). On a segment a_g = u + w s, so
 * z = [y; y'; u; w] obeys z' = Z z with a constant Z; exp(Z h) advances it
 * exactly by h. The outputs and their time derivatives are then known at
 * every sub-step (a_abs = -M^{-1}(K y + C y'), a_abs' = -M^{-1}(K y' + C y''),
 * d = L y, f = k d + c d'), and a cubic Hermite between sub-steps locates
 * each maximum.
 */
#include "response/peaks.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"

/* Sub-step of the exact refinement: omega_max h_sub at most this, so that
 * the cubic Hermite of an output with that frequency errs by at most
 * (0.2)^4 / 384 = 4e-6 of its amplitude. */
#define SUBSTEP_PHASE 0.2
/* Sub-steps per sample at most (a mode far above the sampling rate barely
 * moves the peaks of a piecewise-linear record's response). */
#define SUBSTEP_MAX 64
/* The exact refinement is skipped above this cost (multiply-adds), the
 * interpolation of samples used instead. */
#define EXACT_COST_MAX 4e8
/* Sampled extrema below this share of a channel's sampled peak are not
 * refined by interpolation: a sample next to a crest of frequency omega is
 * at least cos(omega dt / 2) of it, so with the fastest mode's omega the
 * share is that cosine (less 5 %), and never more than this. */
#define INTERP_FLOOR 0.3

/* The maximum of |c0 + c1 u + c2 u^2 + c3 u^3| over u in (0, 1) where it
 * exceeds *pk: *pk and *upk updated. */
static void cubic_max(const double c[4], double *pk, double *upk) {
  double r[2];
  int nr = 0;
  double qa = 3 * c[3], qb = 2 * c[2], qc = c[1];
  if (fabs(qa) <= 1e-14 * (fabs(qb) + fabs(qc))) {
    if (qb != 0)
      r[nr++] = -qc / qb;
  } else {
    double disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      double sq = sqrt(disc), q = -0.5 * (qb + (qb >= 0 ? sq : -sq));
      if (q != 0)
        r[nr++] = qc / q;
      r[nr++] = q / qa;
    }
  }
  for (int i = 0; i < nr; i++) {
    double u = r[i];
    if (!(u > 0 && u < 1))
      continue;
    double v = fabs(c[0] + u * (c[1] + u * (c[2] + u * c[3])));
    if (v > *pk) {
      *pk = v;
      *upk = u;
    }
  }
}

/* E = exp(A) for m x m column-major A: scaling and squaring of the Taylor
 * series (the norm scaled below 1/2, terms to machine precision). work
 * holds 2 m^2. */
static void expm(size_t m, const double *A, double *E, double *work) {
  double nrm = mhf__norm1(A, m);
  int sq = nrm > 0.5 ? (int)ceil(log2(nrm / 0.5)) : 0;
  double scale = ldexp(1.0, -sq);
  double *T = work, *U = work + m * m;
  for (size_t i = 0; i < m * m; i++) {
    T[i] = A[i] * scale;
    E[i] = T[i];
  }
  for (size_t i = 0; i < m; i++)
    E[i + i * m] += 1.0;
  for (int k = 2; k <= 30; k++) { /* T = B^k / k! */
    mhf__dgemm('N', 'N', m, m, m, 1.0 / k, T, m, A, m, 0.0, U, m);
    double tn = 0;
    for (size_t i = 0; i < m * m; i++) {
      U[i] *= scale;
      E[i] += U[i];
      tn = fmax(tn, fabs(U[i]));
    }
    memcpy(T, U, m * m * sizeof(double));
    if (tn < 1e-18)
      break;
  }
  for (int s = 0; s < sq; s++) {
    mhf__dgemm('N', 'N', m, m, m, 1.0, E, m, E, m, 0.0, U, m);
    memcpy(E, U, m * m * sizeof(double));
  }
}

/* One output channel of the refinement: its peak, and the value and
 * derivative at the previous sub-step. */
typedef struct chan {
  double pk, tpk, v0, d0;
  int on;
} chan;

static void chan_step(chan *c, double v, double d, double hs, double t) {
  if (!c->on)
    return;
  if (t > 0) {
    double av = fabs(v),
           bound = fmax(fabs(c->v0), av) + (4.0 / 27.0) * hs * (fabs(c->d0) + fabs(d));
    if (bound > c->pk) { /* the Hermite of this sub-step may exceed the peak */
      double cf[4] = {c->v0, hs * c->d0, -3 * c->v0 - 2 * hs * c->d0 + 3 * v - hs * d,
                      2 * c->v0 + hs * c->d0 - 2 * v + hs * d};
      double u = -1;
      cubic_max(cf, &c->pk, &u);
      if (u >= 0)
        c->tpk = t - hs + u * hs;
    }
  }
  if (t >= 0 && fabs(v) > c->pk) {
    c->pk = fabs(v);
    c->tpk = t;
  }
  c->v0 = v;
  c->d0 = d;
}

/* the exact refinement's matrices: the augmented transition over a
 * sub-step (Phi, g0, g1 of x <- Phi x + g0 u + g1 w), M^{-1} K and M^{-1} C */
typedef struct exact {
  size_t n, nd, q;
  double hs;
  double *Phi, *g0, *g1, *QK, *QC, *Lm, *mr;
} exact;

static int exact_plan(exact *e, const mhf_linear *L, double dt, size_t q) {
  const mhf_model *m = L->model;
  size_t n = L->n, n2 = 2 * n, na = n2 + 2;
  e->n = n;
  e->nd = L->nd;
  e->q = q;
  e->hs = dt / (double)q;
  double *Minv = calloc(n * n, sizeof(double));
  double *Z = calloc(4 * na * na, sizeof(double));
  e->Phi = malloc((n2 * n2 + 2 * n2 + 2 * n * n + L->nd * n + n) * sizeof(double));
  if (!Minv || !Z || !e->Phi) {
    free(Minv);
    free(Z);
    free(e->Phi);
    e->Phi = NULL;
    return -1;
  }
  e->g0 = e->Phi + n2 * n2;
  e->g1 = e->g0 + n2;
  e->QK = e->g1 + n2;
  e->QC = e->QK + n * n;
  e->Lm = e->QC + n * n;
  e->mr = e->Lm + L->nd * n;
  for (size_t i = 0; i < n; i++)
    Minv[i + i * n] = 1.0;
  int rc = mhf__solve_spd(m->M, n, Minv, n);
  if (rc == 0) {
    mhf__dgemm('N', 'N', n, n, n, 1.0, Minv, n, L->K, n, 0.0, e->QK, n);
    mhf__dgemm('N', 'N', n, n, n, 1.0, Minv, n, L->C, n, 0.0, e->QC, n);
    for (size_t j = 0; j < L->nd; j++)
      for (size_t i = 0; i < n; i++)
        e->Lm[j + i * L->nd] = m->dampers[j].L[i];
    mhf__dgemv(n, n, m->M, m->r, e->mr);
    /* Z = [0 I 0 0; -QK -QC -r 0; 0 0 0 1; 0 0 0 0] h */
    for (size_t i = 0; i < n; i++) {
      Z[i + (n + i) * na] = e->hs;
      for (size_t k = 0; k < n; k++) {
        Z[n + i + k * na] = -e->QK[i + k * n] * e->hs;
        Z[n + i + (n + k) * na] = -e->QC[i + k * n] * e->hs;
      }
      Z[n + i + n2 * na] = -m->r[i] * e->hs;
    }
    Z[n2 + (n2 + 1) * na] = e->hs;
    double *E = Z + na * na;
    expm(na, Z, E, E + na * na);
    for (size_t j = 0; j < n2; j++)
      memcpy(e->Phi + j * n2, E + j * na, n2 * sizeof(double));
    memcpy(e->g0, E + n2 * na, n2 * sizeof(double));
    memcpy(e->g1, E + (n2 + 1) * na, n2 * sizeof(double));
  }
  free(Minv);
  free(Z);
  return rc == 0 ? 0 : rc < 0 ? -1 : 1;
}

/* the outputs and their derivatives at state x = [y; v] under a_g = u,
 * into the channels (y, a, d, f, base shear) at time t */
static void exact_outputs(const exact *e, const mhf_linear *L, const double *x, double u, double t,
                          double *tmp, chan *ch) {
  size_t n = e->n, nd = e->nd;
  const double *y = x, *v = x + n;
  double *acc = tmp, *jerk = tmp + n, *ydd = tmp + 2 * n;
  const mhf_model *m = L->model;
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t k = 0; k < n; k++)
      s += e->QK[i + k * n] * y[k] + e->QC[i + k * n] * v[k];
    acc[i] = -s;
    ydd[i] = -s - m->r[i] * u;
  }
  double V = 0, Vd = 0;
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t k = 0; k < n; k++)
      s += e->QK[i + k * n] * v[k] + e->QC[i + k * n] * ydd[k];
    jerk[i] = -s;
    V += e->mr[i] * acc[i];
    Vd += e->mr[i] * jerk[i];
    chan_step(&ch[i], y[i], v[i], e->hs, t);
    chan_step(&ch[n + i], acc[i], jerk[i], e->hs, t);
  }
  for (size_t j = 0; j < nd; j++) {
    double d = 0, dd = 0, d2 = 0;
    for (size_t k = 0; k < n; k++) {
      double l = e->Lm[j + k * nd];
      d += l * y[k];
      dd += l * v[k];
      d2 += l * ydd[k];
    }
    chan_step(&ch[2 * n + j], d, dd, e->hs, t);
    chan_step(&ch[2 * n + nd + j], L->k_damper[j] * d + L->c_damper[j] * dd,
              L->k_damper[j] * dd + L->c_damper[j] * d2, e->hs, t);
  }
  chan_step(&ch[2 * n + 2 * nd], V, Vd, e->hs, t);
}

/* March the exact state from t = -dt (the ramp to the first sample) over
 * the history's samples. */
static int exact_refine(const mhf_linear *L, const mhf_record *rec, const double *y0,
                        const double *v0, const mhf_history *h, size_t q, chan *ch) {
  exact e;
  memset(&e, 0, sizeof e);
  int rc = exact_plan(&e, L, h->dt, q);
  if (rc) {
    free(e.Phi);
    return rc;
  }
  size_t n = L->n, n2 = 2 * n;
  double *x = calloc(2 * n2 + 3 * n, sizeof(double));
  if (!x) {
    free(e.Phi);
    return -1;
  }
  double *xn = x + n2, *tmp = xn + n2;
  for (size_t i = 0; i < n; i++) {
    x[i] = y0 ? y0[i] : 0.0;
    x[n + i] = v0 ? v0[i] : 0.0;
  }
  size_t npts = rec ? rec->npts : 0;
  /* sample k - 1 to k, k = 0 .. nt - 1 (sample -1 is the zero before the record) */
  for (size_t k = rec ? 0 : 1; k < h->nt; k++) {
    double a0 = k >= 1 && k - 1 < npts ? rec->a[k - 1] : 0.0;
    double a1 = k < npts ? rec->a[k] : 0.0;
    double w = (a1 - a0) / h->dt, t0 = ((double)k - 1.0) * h->dt;
    for (size_t s = 0; s < q; s++) {
      double u = a0 + w * (double)s * e.hs;
      exact_outputs(&e, L, x, u, t0 + (double)s * e.hs, tmp, ch);
      for (size_t i = 0; i < n2; i++) {
        double z = e.g0[i] * u + e.g1[i] * w;
        for (size_t j = 0; j < n2; j++)
          z += e.Phi[i + j * n2] * x[j];
        xn[i] = z;
      }
      memcpy(x, xn, n2 * sizeof(double));
    }
  }
  size_t kl = h->nt - 1;
  exact_outputs(&e, L, x, kl < npts ? rec->a[kl] : 0.0, (double)kl * h->dt, tmp, ch);
  free(x);
  free(e.Phi);
  return 0;
}

/* Band-limited interpolation: a Kaiser-windowed sinc of SINC_HALF samples
 * each side (beta = 10: about 1e-5 for content below 0.6 of the Nyquist
 * frequency). What lies above the Nyquist frequency (the aliases of the
 * piecewise-linear record's response) it does not see. */
#define SINC_HALF 16
#define SINC_BETA 10.0
/* sub-points a segment where the interpolant is evaluated; the parabola
 * through the best three gives the crest (at omega dt / SINC_SUB <= 0.1
 * rad a step, its error is below 1e-6 of the value) */
#define SINC_SUB 16

static double bessel_i0(double x) {
  double s = 1, t = 1, q = 0.25 * x * x;
  for (int k = 1; k < 60 && t > 1e-17 * s; k++) {
    t *= q / ((double)k * (double)k);
    s += t;
  }
  return s;
}

/* The kernel at the sub-points q / SINC_SUB (q = 1 .. SINC_SUB - 1) of a
 * sample interval. */
typedef struct sinc_table {
  double w[SINC_SUB][2 * SINC_HALF]; /* weight of sample k0 + j, j = -SINC_HALF + 1 .. */
} sinc_table;

/* The table is made once for the process (pthread_once): it depends on
 * nothing but the constants above. */
static sinc_table sinc_tab;
static pthread_once_t sinc_once = PTHREAD_ONCE_INIT;

static void sinc_table_init(void) {
  sinc_table *t = &sinc_tab;
  double i0b = bessel_i0(SINC_BETA);
  for (int q = 1; q < SINC_SUB; q++) {
    double fr = (double)q / SINC_SUB, sp = sin(M_PI * fr) / M_PI;
    for (int j = -SINC_HALF + 1; j <= SINC_HALF; j++) {
      double d = fr - j, r = d / SINC_HALF;
      double w = bessel_i0(SINC_BETA * sqrt(fmax(0.0, 1 - r * r))) / i0b;
      t->w[q][j + SINC_HALF - 1] = ((j & 1) ? -sp : sp) / d * w;
    }
  }
}

/* the interpolant at sample k0 + q / SINC_SUB from the table, NAN when its
 * window leaves [0, nt) */
static double sinc_sub(const double *x, size_t nt, size_t m, size_t k0, int q,
                       const sinc_table *t) {
  if (q == 0)
    return x[k0 * m];
  if (k0 + 1 < SINC_HALF || k0 + SINC_HALF >= nt)
    return NAN;
  const double *w = t->w[q];
  const double *xs = x + (k0 + 1 - SINC_HALF) * m;
  double s = 0;
  for (int j = 0; j < 2 * SINC_HALF; j++)
    s += xs[(size_t)j * m] * w[j];
  return s;
}

/* the largest |interpolant| on samples [k - 1, k + 1] into c; 0 when the
 * window does not fit */
static int sinc_refine_at(const double *x, size_t nt, size_t m, double dt, size_t k,
                          const sinc_table *t, chan *c) {
  double best = -1, ub = 0, v[2 * SINC_SUB + 1];
  for (int q = 0; q <= 2 * SINC_SUB; q++) {
    size_t k0 = k - 1 + (size_t)(q / SINC_SUB);
    v[q] = fabs(sinc_sub(x, nt, m, k0, q % SINC_SUB, t));
    if (isnan(v[q]))
      return 0;
    if (v[q] > best)
      best = v[q], ub = (double)k - 1 + (double)q / SINC_SUB;
  }
  int qb = (int)lround((ub - ((double)k - 1)) * SINC_SUB);
  if (qb > 0 && qb < 2 * SINC_SUB) { /* the vertex of the parabola through the best three */
    double y0 = v[qb - 1], y1 = v[qb], y2 = v[qb + 1], den = y0 - 2 * y1 + y2;
    if (den < 0) {
      double off = 0.5 * (y0 - y2) / den;
      double val = y1 - 0.25 * (y0 - y2) * off;
      if (val > best)
        best = val, ub += off / SINC_SUB;
    }
  }
  if (best > c->pk) {
    c->pk = best;
    c->tpk = ub * dt;
  }
  return 1;
}

/* the cubic through the four samples around segment [j, j + 1]: its
 * largest |value| on the segment into *pk, *tpk when above */
static void cubic_segment(const double *x, size_t nt, size_t m, double dt, size_t j, double *pk,
                          double *tpk) {
  double fm = x[(j > 0 ? j - 1 : j) * m], f0 = x[j * m], f1 = x[(j + 1) * m];
  double f2 = x[(j + 2 < nt ? j + 2 : j + 1) * m];
  if (j == 0)
    fm = 2 * f0 - f1; /* no sample before: a linear end */
  if (j + 2 >= nt)
    f2 = 2 * f1 - f0;
  double cf[4] = {f0, -fm / 3 - f0 / 2 + f1 - f2 / 6, fm / 2 - f0 + f1 / 2,
                  -fm / 6 + f0 / 2 - f1 / 2 + f2 / 6};
  double u = -1;
  cubic_max(cf, pk, &u);
  if (u >= 0)
    *tpk = ((double)j + u) * dt;
}

/* scratch of the interpolation: candidate (channel, sample) pairs and
 * their cubic estimates */
typedef struct cands {
  size_t *chan, *k, *ks, *off, *pos; /* cap, cap, cap, m + 1, m */
  double *est, *t, *best;            /* cap, cap, m */
  size_t cap;
} cands;

/* The interpolation of samples for the m channels of x (time-major, stride
 * m; c[i] for channel i): around each sampled extremum the cubic through
 * four samples gives an estimate; those within `margin` of the channel's
 * best estimate (the cubic's error bound) are refined by the band-limited
 * interpolant, the others keep the cubic's. One pass over the rows finds
 * the extremums of every channel. */
static void interp_refine(const double *x, size_t nt, size_t m, double dt, double margin,
                          double floor_ratio, const sinc_table *t, cands *cd, chan *c) {
  if (nt == 0)
    return;
  /* one pass over the rows: each channel's sampled maximum (NaN wins) and
   * its local maxima above floor_ratio of the running maximum (run[i]
   * infinite for a channel not refined here: none pass) */
  double *run = cd->best;
  size_t nc = 0;
  for (size_t i = 0; i < m; i++)
    run[i] = c[i].on == 1 ? 0.0 : INFINITY;
  for (size_t k = 0; k < nt; k++) {
    const double *xk = x + k * m;
    int inner = k > 0 && k + 1 < nt;
    for (size_t i = 0; i < m; i++) {
      double a = fabs(xk[i]);
      if (!(a <= run[i])) { /* a new maximum, or NaN */
        run[i] = a;
        c[i].tpk = (double)k * dt;
        if (isnan(a) && c[i].on == 1)
          c[i].on = 0, c[i].pk = NAN;
      }
      if (a >= floor_ratio * run[i] && inner && a >= fabs(x[(k - 1) * m + i]) &&
          a >= fabs(x[(k + 1) * m + i]) && nc < cd->cap) {
        cd->chan[nc] = i;
        cd->k[nc++] = k;
      }
    }
  }
  for (size_t i = 0; i < m; i++)
    if (c[i].on == 1)
      c[i].pk = run[i];
  /* the candidates above floor_ratio of the final maximum, grouped by channel
   * (cd->k reused as the grouped order: each channel's slice from off[i]) */
  size_t *off = cd->off, kept = 0;
  for (size_t i = 0; i <= m; i++)
    off[i] = 0;
  for (size_t q = 0; q < nc; q++) {
    size_t i = cd->chan[q], k = cd->k[q];
    if (c[i].on != 1 || fabs(x[k * m + i]) < floor_ratio * c[i].pk)
      continue;
    cd->chan[kept] = i;
    cd->k[kept++] = k;
    off[i + 1]++;
  }
  for (size_t i = 0; i < m; i++)
    off[i + 1] += off[i];
  size_t *pos = cd->pos;
  for (size_t i = 0; i < m; i++)
    pos[i] = off[i];
  for (size_t q = 0; q < kept; q++) { /* the cubic's estimate, into its channel's slice */
    size_t i = cd->chan[q], k = cd->k[q], at = pos[i]++;
    double e = fabs(x[k * m + i]), te = (double)k * dt;
    cubic_segment(x + i, nt, m, dt, k - 1, &e, &te);
    cubic_segment(x + i, nt, m, dt, k, &e, &te);
    cd->est[at] = e;
    cd->t[at] = te;
    cd->ks[at] = k;
  }
  /* per channel, the estimates from the largest down: refined while one
   * could still be the peak, given the cubic's error seen so far on the
   * refined ones (twice the largest, at least 1e-3) and never below the
   * bound `margin` */
  for (size_t i = 0; i < m; i++) {
    double rmax = 1e-3;
    for (;;) {
      size_t qb = off[i + 1];
      for (size_t q = off[i]; q < off[i + 1]; q++)
        if (cd->est[q] >= 0 && (qb == off[i + 1] || cd->est[q] > cd->est[qb]))
          qb = q;
      if (qb == off[i + 1])
        break;
      double e = cd->est[qb];
      cd->est[qb] = -1; /* taken */
      if (e < c[i].pk * (1 - margin) || e * (1 + 2 * rmax) < c[i].pk)
        break;
      chan r = c[i];
      r.pk = 0;
      if (sinc_refine_at(x + i, nt, m, dt, cd->ks[qb], t, &r)) {
        rmax = fmax(rmax, fabs(r.pk - e) / fmax(e, 1e-300));
        if (r.pk > c[i].pk)
          c[i].pk = r.pk, c[i].tpk = r.tpk;
      } else if (e > c[i].pk) {
        c[i].pk = e; /* at the ends: the cubic's */
        c[i].tpk = cd->t[qb];
      }
    }
  }
}

/* Candidates a call of interp_refine may hold at most: channels are taken
 * in groups small enough (every other sample of each a candidate, at
 * worst) to stay within it. */
#define CAND_MAX ((size_t)1 << 18)

/* interp_refine over the m channels of x, CAND_MAX / (nt / 2 + 1) at a time
 * (the others marked off meanwhile) */
static void interp_groups(const double *x, size_t nt, size_t m, double dt, double margin,
                          double floor_ratio, const sinc_table *t, cands *cd, chan *c) {
  size_t per = nt / 2 + 1, g = CAND_MAX / per > 0 ? CAND_MAX / per : 1;
  if (g >= m) {
    interp_refine(x, nt, m, dt, margin, floor_ratio, t, cd, c);
    return;
  }
  for (size_t i0 = 0; i0 < m; i0 += g) {
    size_t i1 = i0 + g < m ? i0 + g : m;
    for (size_t i = 0; i < m; i++) /* on: bit 0 as it was, bit 1 kept aside */
      if (i < i0 || i >= i1)
        c[i].on = c[i].on ? 2 : 0;
    interp_refine(x, nt, m, dt, margin, floor_ratio, t, cd, c);
    for (size_t i = 0; i < m; i++)
      if (c[i].on == 2)
        c[i].on = 1;
  }
}

static double max_omega(const mhf_linear *L) {
  double w = 0;
  for (size_t r = 0; r < L->n; r++)
    w = fmax(w, L->modes->omega[r]);
  return w;
}

int mhf__linear_peaks(const mhf_linear *L, const mhf_record *rec, const double *y0,
                      const double *v0, mhf_history *h, mhf_error *err) {
  size_t n = h->n, nd = h->nd, nc = 2 * n + 2 * nd + 1;
  double *mr = malloc(n * sizeof(double));
  chan *ch = calloc(nc, sizeof(chan));
  if (!mr || !ch) {
    free(mr);
    free(ch);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the peaks");
  }
  mhf__dgemv(n, n, L->model->M, L->model->r, mr);
  mhf_peaks *p = &h->peaks;
  double *pv[5] = {p->y, p->a, p->d, p->f, &p->base_shear};
  double *pt[5] = {p->t_y, p->t_a, p->t_d, p->t_f, &p->t_base_shear};
  size_t cnt[5] = {n, n, nd, nd, 1};
  /* a column not requested is NaN from its first row (the base shear when
   * an acceleration is not requested) */
  double v0row = 0;
  for (size_t i = 0; i < n && h->nt > 0; i++)
    v0row += mr[i] * h->a[i];
  const double *row0[5] = {h->y, h->a, h->d, h->f, &v0row};
  for (size_t g = 0, c = 0; g < 5; g++)
    for (size_t i = 0; i < cnt[g]; i++, c++) {
      ch[c].on = h->nt > 0 && !isnan(row0[g][i]);
      ch[c].pk = ch[c].on ? 0.0 : NAN;
    }
  /* the exact refinement when E10 has no hysteretic term */
  int s_zero = 1;
  for (size_t i = 0; i < n * n; i++)
    if (L->S[i] != 0)
      s_zero = 0;
  double wq = ceil(max_omega(L) * h->dt / SUBSTEP_PHASE);
  size_t q = wq < 1 ? 1 : wq > SUBSTEP_MAX ? SUBSTEP_MAX : (size_t)wq;
  double na = (double)(2 * n + 2);
  double cost = (double)h->nt * (double)q * (double)n * (double)(8 * n + 3 * nd) +
                40 * na * na * na; /* the sub-steps, and the matrix exponential */
  int use_exact = s_zero && cost <= EXACT_COST_MAX && h->nt > 0;
  if (use_exact) {
    chan *ex = malloc(nc * sizeof(chan));
    if (!ex) {
      free(mr);
      free(ch);
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the peaks");
    }
    memcpy(ex, ch, nc * sizeof(chan)); /* the exact response alone */
    int rc = exact_refine(L, rec, y0, v0, h, q, ex);
    if (rc < 0) {
      free(ex);
      free(mr);
      free(ch);
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the peaks");
    }
    if (rc == 0) {
      for (size_t c = 0; c < nc; c++) {
        /* hysteretic damper forces (s_j > 0) are not a function of the state */
        int is_f = c >= 2 * n + nd && c < 2 * n + 2 * nd;
        if (ch[c].on && !(is_f && L->s_damper[c - 2 * n - nd] != 0)) {
          ch[c] = ex[c];
          ch[c].on = 0; /* done */
        }
      }
    }
    free(ex);
  }
  /* the others: interpolation of the samples; the cubic's relative error
   * is about 0.0234 (omega dt)^4 for the fastest mode */
  double wdt = max_omega(L) * h->dt;
  double margin = fmin(0.5, fmax(1e-3, 2 * 0.0234 * wdt * wdt * wdt * wdt));
  /* (channel, sample) candidates: a local maximum every other sample of
   * every channel at most */
  size_t mmax = n > nd ? n : nd, per = h->nt / 2 + 1, grp = CAND_MAX / per > 0 ? CAND_MAX / per : 1;
  size_t cap = per * (grp < mmax ? grp : (mmax ? mmax : 1));
  pthread_once(&sinc_once, sinc_table_init);
  const sinc_table *tab = &sinc_tab;
  cands cd;
  memset(&cd, 0, sizeof cd);
  cd.cap = cap;
  cd.chan = malloc((3 * cap + 2 * mmax + 2) * sizeof(size_t));
  cd.est = malloc((2 * cap + mmax + 1) * sizeof(double));
  double *V = malloc((h->nt + 1) * sizeof(double));
  if (!cd.chan || !cd.est || !V) {
    free(cd.chan);
    free(cd.est);
    free(V);
    free(mr);
    free(ch);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the peaks");
  }
  cd.k = cd.chan + cap;
  cd.ks = cd.k + cap;
  cd.off = cd.ks + cap;
  cd.pos = cd.off + mmax + 1;
  cd.t = cd.est + cap;
  cd.best = cd.t + cap;
  double fl = fmax(INTERP_FLOOR, 0.95 * cos(fmin(0.5 * wdt, M_PI / 2)));
  interp_groups(h->y, h->nt, n, h->dt, margin, fl, tab, &cd, &ch[0]);
  interp_groups(h->a, h->nt, n, h->dt, margin, fl, tab, &cd, &ch[n]);
  interp_groups(h->d, h->nt, nd, h->dt, margin, fl, tab, &cd, &ch[2 * n]);
  interp_groups(h->f, h->nt, nd, h->dt, margin, fl, tab, &cd, &ch[2 * n + nd]);
  if (ch[nc - 1].on) {
    for (size_t k = 0; k < h->nt; k++) {
      double s = 0;
      for (size_t i = 0; i < n; i++)
        s += mr[i] * h->a[k * n + i];
      V[k] = s;
    }
    interp_refine(V, h->nt, 1, h->dt, margin, fl, tab, &cd, &ch[nc - 1]);
  }
  free(cd.chan);
  free(cd.est);
  free(V);
  for (size_t g = 0, c = 0; g < 5; g++)
    for (size_t i = 0; i < cnt[g]; i++, c++) {
      pv[g][i] = ch[c].pk;
      pt[g][i] = ch[c].tpk;
    }
  p->continuous = 1;
  free(mr);
  free(ch);
  return MHF_OK;
}
