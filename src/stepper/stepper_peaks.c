/* stepper_peaks.c - the continuous peaks of a stepper run (stepper_peaks.h). */
#include "stepper_peaks.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stepper_law.h"

/* A gate threshold keeps this share of its slack: the bounds are exact in
 * exact arithmetic, and this covers their rounding many times over. */
#define MHF__PEAK_GATE_SHARE (1.0 - 1e-9)

/* min and max without libm's calls (no NaN here but in the rows) */
static inline double dmin(double a, double b) {
  return b < a ? b : a;
}
static inline double dmax(double a, double b) {
  return b > a ? b : a;
}

/* a larger |value| at time t replaces the running maximum (a NaN once) */
static inline void upd(double v, double t, double *pk, double *tp) {
  v = fabs(v);
  if (__builtin_expect(!(v <= *pk), 0) && (v > *pk || (isnan(v) && !isnan(*pk)))) {
    *pk = v; /* (!(v <= pk): one comparison on the common path) */
    *tp = t;
  }
}

/* The maximum of |c0 + c1 s + c2 s^2| over [sa, sb] (its ends and its
 * vertex), at times t0 + s. */
static inline void quad_peak(double c0, double c1, double c2, double sa, double sb, double t0,
                             double *pk, double *tp) {
  upd(c0 + sa * (c1 + c2 * sa), t0 + sa, pk, tp);
  upd(c0 + sb * (c1 + c2 * sb), t0 + sb, pk, tp);
  double ra = c1 + 2.0 * c2 * sa, rb = c1 + 2.0 * c2 * sb; /* the rate at the ends */
  if ((ra > 0.0 && rb < 0.0) || (ra < 0.0 && rb > 0.0)) {  /* (the division only then) */
    double sv = -c1 / (2.0 * c2);
    upd(c0 + sv * (c1 + c2 * sv), t0 + sv, pk, tp);
  }
}

/* The maximum of |x| over a step whose x is quadratic with rate linear:
 * x0, r0 at its start, x1, r1 at its end (h long, from t0): at the end,
 * or at the zero of the rate, x0 + r0 s / 2 with s = r0 h / (r0 - r1). */
static inline void rate_peak(double x0, double r0, double x1, double r1, double h, double t0,
                             double *pk, double *tp) {
  upd(x1, t0 + h, pk, tp);
  if ((r0 > 0.0 && r1 < 0.0) || (r0 < 0.0 && r1 > 0.0)) {
    double sv = r0 * h / (r0 - r1);
    upd(x0 + 0.5 * r0 * sv, t0 + sv, pk, tp);
  }
}

static inline void st_2(double *p, mhf__pk2 x) {
  memcpy(p, &x, sizeof x);
}

/* y += a x over m entries, two lanes at a time (each entry the scalar
 * y_i + a_i x: the same bits) */
static inline void axpy_2(size_t m, const double *restrict a, double x, double *restrict y) {
  const mhf__pk2 x2 = {x, x};
  size_t i = 0;
  for (; i + 2 <= m; i += 2)
    st_2(y + i, mhf__pk_ld(y + i) + mhf__pk_ld(a + i) * x2);
  for (; i < m; i++)
    y[i] += a[i] * x;
}

/* y = A x for column-major A (m x c, leading dimension lda), from +0,
 * column by column (leaving out the zero entries of x gives the same
 * bits: from +0 a sum never becomes -0, and adding a zero keeps it) */
static void gemv_ld(size_t m, size_t c, const double *A, size_t lda, const double *x, double *y) {
  for (size_t i = 0; i < m; i++)
    y[i] = 0.0;
  for (size_t j = 0; j < c; j++) {
    double xj = x[j];
    if (xj == 0.0)
      continue;
    axpy_2(m, A + j * lda, xj, y);
  }
}

/* 1 / (part R_i), 0 where R_i = 0 (the thresholds of set_anchor by
 * products: they only decide which steps are tracked, with the margin of
 * MHF__PEAK_GATE_SHARE, so their last bits do not matter) */
static double recip(double x) { /* (DBL_MAX where 1 / x overflows: smaller, so safe) */
  double r = 1.0 / x;
  return isfinite(r) ? r : DBL_MAX;
}
static void recips(size_t m, const double *R, double part, double *out) {
  for (size_t i = 0; i < m; i++)
    out[i] = R[i] > 0 ? recip(part * R[i]) : 0.0;
}

/* sum_j |A_ij| of the rows of column-major A (m x c, leading dimension lda) */
static void row_sums(size_t m, size_t c, const double *A, size_t lda, double *out) {
  for (size_t i = 0; i < m; i++) {
    double t = 0.0;
    for (size_t j = 0; j < c; j++)
      t += fabs(A[i + j * lda]);
    out[i] = t;
  }
}

/* sum_j |A_ij| / cw_j (cw NULL: 1) of the rows of A as row_sums' */
static void row_sums_w(size_t m, size_t c, const double *A, size_t lda, const double *cw,
                       double *out) {
  for (size_t i = 0; i < m; i++) {
    double t = 0.0;
    for (size_t j = 0; j < c; j++)
      t += fabs(A[i + j * lda]) / (cw ? cw[j] : 1.0);
    out[i] = t;
  }
}

/* sum_j |sum_i w_i A_ij| / cw_j (cw NULL: 1): the row sum of w^T A */
static double wrow_sum(size_t m, size_t c, const double *A, size_t lda, const double *w,
                       const double *cw) {
  double t = 0.0;
  for (size_t j = 0; j < c; j++) {
    double u = 0.0;
    for (size_t i = 0; i < m; i++)
      u += w[i] * A[i + j * lda];
    t += fabs(u) / (cw ? cw[j] : 1.0);
  }
  return t;
}

/* a_g(t) of the piecewise-linear record, 0 after its last sample */
static double ag_of(const mhf_excitation *ex, double t) {
  if (!ex || !ex->ag || ex->npts == 0 || !(ex->dt > 0) || t < 0)
    return 0.0;
  double sp = t / ex->dt, kf = floor(sp + 1e-9), last = (double)(ex->npts - 1);
  if (sp > last + 1e-9)
    return 0.0;
  if (kf >= last)
    return ex->ag[ex->npts - 1];
  size_t k = (size_t)kf;
  double fr = sp - kf;
  return ex->ag[k] + (ex->ag[k + 1] - ex->ag[k]) * (fr < 0 ? 0 : fr);
}

/* The row blocks of gemv_rows for m rows: eight at a time, then two, then
 * one: their count, and the first row and the size of block b. */
static size_t row_blocks(size_t m) {
  return m / 8 + (m % 8) / 2 + m % 2;
}
static size_t block_row(size_t m, size_t b, size_t *size) {
  size_t n8 = m / 8, n2 = (m % 8) / 2;
  if (b < n8)
    return *size = 8, 8 * b;
  if (b < n8 + n2)
    return *size = 2, 8 * n8 + 2 * (b - n8);
  return *size = 1, m - 1;
}

/* The columns [lo, hi) outside which every entry of each row block of A
 * (m x c, column-major) is zero, into rng (2 per block): a banded matrix
 * (a shear building's M^-1 K, its dampers' rows L) costs its band. Returns
 * rng, or NULL when the bands cover more than half of A (no gain). */
static const size_t *block_ranges(size_t m, size_t c, const double *A, size_t *rng) {
  size_t band = 0;
  for (size_t b = 0, nb = row_blocks(m); b < nb; b++) {
    size_t sz, i0 = block_row(m, b, &sz), lo = c, hi = 0;
    for (size_t j = 0; j < c; j++)
      for (size_t i = i0; i < i0 + sz; i++)
        if (A[i + j * m] != 0.0) {
          lo = j < lo ? j : lo;
          hi = j + 1;
        }
    rng[2 * b] = lo < hi ? lo : 0;
    rng[2 * b + 1] = hi;
    band += hi - rng[2 * b];
  }
  return 2 * band < c * row_blocks(m) ? rng : NULL; /* (dense: every column) */
}

/* y = A x (m x c, column-major, leading dimension m; A finite), each
 * entry summed from +0 over the columns in order, as gemv_ld sums it (the
 * same bits: gemv_ld's zero entries of x add +-0 here), rows eight and two
 * at a time in registers. With rng (block_ranges) and x finite, only the
 * columns of each block's band: the entries left out are zeros, whose
 * products +-0 do not change a sum from +0 (a non-finite x: every column). */
/* The packed copy of A (m x c) for its block bands rng (gemv_rows):
 * pk->val NULL when there is none (no bands, or no memory: gemv_rows then
 * reads A). */
static void pack_blocks(size_t m, const double *A, const size_t *rng, mhf__pk_pack *pk) {
  pk->val = NULL;
  pk->off = NULL;
  if (!rng)
    return;
  size_t nb = row_blocks(m), tot = 0;
  for (size_t b = 0; b < nb; b++) {
    size_t sz;
    block_row(m, b, &sz);
    tot += sz * (rng[2 * b + 1] - rng[2 * b]);
  }
  double *val = malloc((tot ? tot : 1) * sizeof *val);
  size_t *off = malloc(nb * sizeof *off);
  if (!val || !off) {
    free(val);
    free(off);
    return;
  }
  for (size_t b = 0, o = 0; b < nb; b++) {
    size_t sz, i0 = block_row(m, b, &sz);
    off[b] = o;
    for (size_t j = rng[2 * b]; j < rng[2 * b + 1]; j++)
      for (size_t i = i0; i < i0 + sz; i++)
        val[o++] = A[i + j * m];
  }
  pk->val = val;
  pk->off = off;
}

static void gemv_rows(size_t m, size_t c, const double *restrict A, const double *restrict x,
                      double *restrict y, const size_t *rng, const mhf__pk_pack *pk) {
  if (rng) {
    double fin = 0.0;
    for (size_t j = 0; j < c; j++)
      fin += x[j] * 0.0; /* (NaN when some x_j is not finite) */
    if (fin != 0.0 || isnan(fin))
      rng = NULL;
    if (!rng && !A) { /* (a packed map only: every row is NaN then, as 0 x inf) */
      for (size_t i = 0; i < m; i++)
        y[i] = NAN;
      return;
    }
  }
  /* with the packed copy (pack_blocks): each block's band contiguous,
   * column after column, so that a banded map much larger than the caches
   * streams through them; the same sums in the same order either way */
  const int packed = rng && pk && pk->val;
  size_t i = 0, b = 0;
  for (; i + 8 <= m; i += 8, b++) {
    mhf__pk2 a0 = {0.0, 0.0}, a1 = a0, a2 = a0, a3 = a0;
    size_t j0 = rng ? rng[2 * b] : 0, j1 = rng ? rng[2 * b + 1] : c, step = packed ? 8 : m;
    const double *col = packed ? pk->val + pk->off[b] : A + j0 * m + i;
    for (size_t j = j0; j < j1; j++, col += step) {
      const mhf__pk2 x2 = {x[j], x[j]};
      a0 += mhf__pk_ld(col) * x2;
      a1 += mhf__pk_ld(col + 2) * x2;
      a2 += mhf__pk_ld(col + 4) * x2;
      a3 += mhf__pk_ld(col + 6) * x2;
    }
    st_2(y + i, a0);
    st_2(y + i + 2, a1);
    st_2(y + i + 4, a2);
    st_2(y + i + 6, a3);
  }
  for (; i + 2 <= m; i += 2, b++) {
    mhf__pk2 a0 = {0.0, 0.0};
    size_t j0 = rng ? rng[2 * b] : 0, j1 = rng ? rng[2 * b + 1] : c, step = packed ? 2 : m;
    const double *col = packed ? pk->val + pk->off[b] : A + j0 * m + i;
    for (size_t j = j0; j < j1; j++, col += step) {
      const mhf__pk2 x2 = {x[j], x[j]};
      a0 += mhf__pk_ld(col) * x2;
    }
    st_2(y + i, a0);
  }
  for (; i < m; i++, b++) {
    double t = 0.0;
    size_t j0 = rng ? rng[2 * b] : 0, j1 = rng ? rng[2 * b + 1] : c, step = packed ? 1 : m;
    const double *col = packed ? pk->val + pk->off[b] : A + j0 * m + i;
    for (size_t j = j0; j < j1; j++, col += step)
      t += *col * x[j];
    y[i] = t;
  }
}

/* The physical state of the stepper's coordinates q, v: xq = [y; PK y;
 * dl] (y nf, dl ndd: the deformations of the dampers of dk), xv = [v; PC
 * v; PK v; dr] (dr: their rates), as Eq q and Ev v (the identity rows of
 * a full stepper's y, v copied): every entry summed from +0 over the
 * columns in order, as gemv_ld and a dot product sum it (gemv_rows). */
static void state_of(const mhf__peak_track *pt, const double *q, const double *v, double *xq,
                     double *xv) {
  size_t n = pt->n, o = pt->Psi ? 0 : pt->nf;
  if (o) {
    memcpy(xq, q, n * sizeof(double));
    memcpy(xv, v, n * sizeof(double));
  }
  gemv_rows(pt->mq, n, pt->Eq, q, xq + o, pt->rq, &pt->pack[0]);
  gemv_rows(pt->mv, n, pt->Ev, v, xv + o, pt->rv, &pt->pack[1]);
}

/* Column j of Eq (v = 0) or Ev (v = 1), state_of's maps, from Psi, PC, PK
 * (leading dimension ld) and the rows L of the dampers of dk, into out
 * (mq or mv entries). */
static void map_column(const mhf__peak_track *pt, const mhf_stepper *s, int v, size_t j,
                       double *out) {
  size_t nf = pt->nf, ndd = pt->ndd, ld = pt->ld;
  if (pt->Psi)
    for (size_t i = 0; i < nf; i++)
      *out++ = pt->Psi[i + j * ld];
  const double *first = v ? pt->PC : pt->PK;
  for (size_t i = 0; i < nf; i++)
    *out++ = first[i + j * ld];
  for (size_t i = 0; v && i < nf; i++)
    *out++ = pt->PK[i + j * ld];
  for (size_t e = 0; e < ndd; e++)
    *out++ = s->m->dampers[pt->dk[e]].L[j];
}

/* Eq or Ev (m rows, n columns; v as map_column): its row blocks' bands
 * into rng and, when it has them, only their packed copy (pack: the n x m
 * map itself is never formed, a large banded model's 5 nf + 2 nd rows of
 * n); without them the dense map (*dense, allocated). Returns the bands
 * or NULL; 0 or -1 out of memory in *rc. */
static const size_t *build_map(const mhf__peak_track *pt, const mhf_stepper *s, int v, size_t m,
                               size_t *rng, mhf__pk_pack *pack, double **dense, int *rc) {
  size_t n = pt->n, nb = row_blocks(m), band = 0;
  *rc = 0;
  *dense = NULL;
  double *col = malloc((m ? m : 1) * sizeof *col);
  if (!col)
    return *rc = -1, NULL;
  for (size_t b = 0; b < nb; b++)
    rng[2 * b] = n, rng[2 * b + 1] = 0;
  for (size_t j = 0; j < n; j++) { /* the bands, column by column */
    map_column(pt, s, v, j, col);
    for (size_t b = 0; b < nb; b++) {
      size_t sz, i0 = block_row(m, b, &sz);
      for (size_t i = i0; i < i0 + sz; i++)
        if (col[i] != 0.0) {
          rng[2 * b] = j < rng[2 * b] ? j : rng[2 * b];
          rng[2 * b + 1] = j + 1;
        }
    }
  }
  for (size_t b = 0; b < nb; b++) {
    if (rng[2 * b] >= rng[2 * b + 1])
      rng[2 * b] = rng[2 * b + 1] = 0;
    band += rng[2 * b + 1] - rng[2 * b];
  }
  int banded = 2 * band < n * nb; /* (as block_ranges) */
  size_t tot = 0;
  for (size_t b = 0; banded && b < nb; b++) {
    size_t sz;
    block_row(m, b, &sz);
    tot += sz * (rng[2 * b + 1] - rng[2 * b]);
  }
  size_t cnt = banded ? tot : m * n;
  double *val = malloc((cnt ? cnt : 1) * sizeof *val);
  size_t *off = banded ? malloc((nb ? nb : 1) * sizeof *off) : NULL;
  if (!val || (banded && !off)) {
    free(col), free(val), free(off);
    return *rc = -1, NULL;
  }
  for (size_t b = 0, o = 0; banded && b < nb; b++) {
    size_t sz;
    block_row(m, b, &sz);
    off[b] = o;
    o += sz * (rng[2 * b + 1] - rng[2 * b]);
  }
  for (size_t j = 0; j < n; j++) { /* the values */
    map_column(pt, s, v, j, col);
    if (!banded) {
      memcpy(val + j * m, col, m * sizeof *col);
      continue;
    }
    for (size_t b = 0; b < nb; b++) {
      size_t sz, i0 = block_row(m, b, &sz);
      if (j >= rng[2 * b] && j < rng[2 * b + 1])
        memcpy(val + off[b] + (j - rng[2 * b]) * sz, col + i0, sz * sizeof *col);
    }
  }
  free(col);
  if (!banded) {
    *dense = val;
    return NULL;
  }
  pack->val = val;
  pack->off = off;
  return rng;
}

/* the arrays of pt, from p (the count: peaks_count) */
static size_t peaks_count(size_t nf, size_t n, size_t nd, size_t nu, int red) {
  return (red ? 3 * nf * n + nf * nu : 0) /* [Psi; PC; PK], PL */
         + nf + 14 * nf                   /* mr; inv; fa, fb, aend, Ry, RC, RK, RL, sy, sa */
         + 2 * (5 * nf + 2 * nd)          /* [y; ky; dl], [v; PC v; PK v; dr] twice */
         + 6 * nd + 5 * nu + 2            /* Rd, Rf, sd, sf, cm, cg; Fs, Fe, Fp, Fa; brk */
         + 3 * n                          /* qa, va, wk */
         + 4 * nf + 4 * nd;               /* the maxima and their times */
}

static void peaks_layout(mhf__peak_track *pt, double *p) {
  size_t nf = pt->nf, nd = pt->nd, nu = pt->nu, n = pt->n;
  for (int e = 0; e < 2; e++) { /* the state at the start and at the end */
    double **xq = e ? &pt->ye : &pt->ys, **ky = e ? &pt->kye : &pt->kys;
    double **dl = e ? &pt->dle : &pt->dls, **xv = e ? &pt->ve : &pt->vs;
    double **dr = e ? &pt->dre : &pt->drs;
    *xq = p, *ky = p + nf, *dl = p + 2 * nf, p += 2 * nf + nd;
    *xv = p, *dr = p + 3 * nf, p += 3 * nf + nd;
  }
  pt->inv = p, p += 5 * nf;
  double **nfv[] = {&pt->fa, &pt->fb, &pt->aend, &pt->Ry, &pt->RC,
                    &pt->RK, &pt->RL, &pt->sy,   &pt->sa};
  for (size_t a = 0; a < sizeof nfv / sizeof *nfv; a++)
    *nfv[a] = p, p += nf;
  double **ndv[] = {&pt->Rd, &pt->Rf, &pt->sd, &pt->sf, &pt->cm, &pt->cg};
  for (size_t a = 0; a < sizeof ndv / sizeof *ndv; a++)
    *ndv[a] = p, p += nd;
  pt->Fs = p, p += nu;
  pt->Fe = p, p += nu;
  pt->Fp = p, p += nu;
  pt->Fa = p, p += nu;
  pt->brk = p, p += nu + 2;
  pt->qa = p, p += n;
  pt->va = p, p += n;
  pt->wk = p, p += n;
  mhf_peaks *q = pt->pk;
  q->y = p, p += nf;
  q->a = p, p += nf;
  q->t_y = p, p += nf;
  q->t_a = p, p += nf;
  q->d = p, p += nd;
  q->f = p, p += nd;
  q->t_d = p, p += nd;
  q->t_f = p, p += nd;
}

/* the products of a reduced stepper: [Psi; Psi M^-1 Ce; Psi M^-1 K]
 * stacked by columns (3 nf x n) at S, Psi M^-1 Lu^T (nf x nu) at PL */
static void reduced_products(const mhf_stepper *s, size_t nf, double *S, double *PL) {
  size_t n = s->n, nu = s->nu;
  for (size_t c = 0; c < n; c++)
    for (size_t i = 0; i < nf; i++) {
      double a = 0.0, b = 0.0;
      for (size_t k = 0; k < n; k++) {
        a += s->rz.Psi[i + k * nf] * s->MinvCe[k + c * n];
        b += s->rz.Psi[i + k * nf] * s->MinvK[k + c * n];
      }
      S[c * 3 * nf + i] = s->rz.Psi[i + c * nf];
      S[c * 3 * nf + nf + i] = a;
      S[c * 3 * nf + 2 * nf + i] = b;
    }
  for (size_t j = 0; j < nu; j++)
    gemv_ld(nf, n, s->rz.Psi, nf, s->MinvLu + j * n, PL + j * nf);
}

int mhf__peaks_begin(mhf__peak_track *pt, const mhf_stepper *s, const mhf_excitation *ex,
                     mhf_error *err) {
  memset(pt, 0, sizeof *pt);
  size_t nf = s->nfull, n = s->n, nd = s->nd, nu = s->nu;
  int red = s->rz.red != NULL;
  pt->nf = nf, pt->n = n, pt->nd = nd, pt->nu = nu;
  double *p = calloc(peaks_count(nf, n, nd, nu, red), sizeof(double));
  mhf_peaks *q = calloc(1, sizeof *q);
  /* dk, then the row blocks' bands of Eq and Ev (at most 5 nf + 2 nd + 2
   * blocks), then PL's (at most nf + 2) */
  size_t *dk = malloc((nd + 2 * (5 * nf + 2 * nd + 2) + 2 * (nf + 2)) * sizeof *dk);
  if (!p || !q || !dk) {
    free(p);
    free(q);
    free(dk);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory (stepper peaks)");
  }
  pt->own = p;
  pt->pk = q;
  pt->dk = dk;
  const mhf_model *mf = red ? s->mfull : s->m;
  if (red) {
    reduced_products(s, nf, p, p + 3 * nf * n);
    pt->Psi = p;
    pt->PC = p + nf;
    pt->PK = p + 2 * nf;
    pt->PL = p + 3 * nf * n;
    pt->ld = 3 * nf;
    p += 3 * nf * n + nf * nu;
    /* r outside the basis: only beyond rounding (a basis of every mode
     * leaves 1e-16 of r) */
    double rmax = 0.0, rr = 0.0;
    for (size_t i = 0; i < nf; i++) {
      rmax = dmax(rmax, fabs(mf->r[i]));
      rr = dmax(rr, fabs(s->rres[i]));
    }
    if (rr > 1e-12 * rmax)
      pt->rres = s->rres;
  } else {
    pt->PC = s->MinvCe;
    pt->PK = s->MinvK;
    pt->PL = s->MinvLu;
    pt->ld = n;
  }
  double *mr = p;
  p += nf;
  for (size_t i = 0; i < nf; i++)
    for (size_t k = 0; k < nf; k++)
      mr[i] += mf->M[i + k * nf] * mf->r[k];
  pt->mr = mr;
  peaks_layout(pt, p);
  /* the gate's row sums */
  for (size_t i = 0; i < nf; i++)
    pt->Ry[i] = 1.0;
  if (pt->Psi)
    row_sums(nf, n, pt->Psi, pt->ld, pt->Ry);
  row_sums(nf, n, pt->PC, pt->ld, pt->RC);
  for (size_t a = 0; a < n; a++) { /* modal: omega_a^2, so PK / wk = Psi */
    double w = fabs(s->MinvK[a + a * n]);
    pt->wk[a] = w > 0 && isfinite(w) ? w : 1.0;
  }
  row_sums_w(nf, n, pt->PK, pt->ld, pt->wk, pt->RK);
  row_sums(nf, nu, pt->PL, nf, pt->RL);
  double parts = pt->rres ? 4.0 : 3.0;
  recips(nf, pt->Ry, 1.0, pt->inv);
  recips(nf, pt->RK, parts, pt->inv + nf);
  recips(nf, pt->RC, parts, pt->inv + 2 * nf);
  recips(nf, pt->RL, parts, pt->inv + 3 * nf);
  for (size_t i = 0; pt->rres && i < nf; i++)
    pt->inv[4 * nf + i] = pt->rres[i] != 0 ? recip(parts * fabs(pt->rres[i])) : 0.0;
  pt->RVc = wrow_sum(nf, n, pt->PC, pt->ld, mr, NULL);
  pt->RVk = wrow_sum(nf, n, pt->PK, pt->ld, mr, pt->wk);
  pt->RVl = wrow_sum(nf, nu, pt->PL, nf, mr, NULL);
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &s->m->dampers[k];
    double t = 0.0;
    for (size_t i = 0; i < n; i++)
      t += fabs(d->L[i]);
    pt->Rd[k] = t;
    pt->Rf[k] = d->law == MHF_LAW_VISCOUS ? d->count * d->gain * t : 0.0;
    pt->cm[k] = d->count * d->mu;
    pt->cg[k] = d->count * d->gain;
  }
  for (size_t k = 0; k < nd; k++) { /* the dampers that are not twins */
    int tw = 0;
    for (size_t t = 0; t < s->ntwin; t++)
      tw |= s->twin[t] == k;
    if (!tw)
      pt->dk[pt->ndd++] = k;
  }
  pt->mq = (pt->Psi ? 2 * nf : nf) + pt->ndd;
  pt->mv = (pt->Psi ? 3 * nf : 2 * nf) + pt->ndd;
  int r0, r1;
  pt->rq = build_map(pt, s, 0, pt->mq, dk + nd, &pt->pack[0], &pt->Eq, &r0);
  pt->rv =
      build_map(pt, s, 1, pt->mv, dk + nd + 2 * row_blocks(pt->mq), &pt->pack[1], &pt->Ev, &r1);
  if (r0 || r1) {
    mhf__peaks_free(pt);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory (stepper peaks)");
  }
  /* (the unit forces' map: a storey damper's column M^-1 l is banded for a
   * diagonal M) */
  pt->rl = block_ranges(nf, nu, pt->PL, dk + nd + 2 * row_blocks(pt->mq) + 2 * row_blocks(pt->mv));
  pack_blocks(nf, pt->PL, pt->rl, &pt->pack[2]);
  if (pt->rres) {
    double rv = 0.0;
    for (size_t i = 0; i < nf; i++)
      rv += mr[i] * pt->rres[i];
    pt->RVg = fabs(rv);
  }
  /* the gate bounds a_g's change by its values at the steps' ends: a_g
   * must be linear over each step (the steps divide the record step) */
  int divides = 1;
  if (pt->rres && ex && ex->ag && ex->npts && ex->dt > 0 && s->h > 0) {
    double ratio = ex->dt / s->h;
    divides = fabs(ratio - floor(ratio + 0.5)) <= 1e-9 * ratio;
  }
  pt->gate = !s->generic && divides;
  /* the anchor at t = 0 (every maximum 0: the first step is tracked) */
  memcpy(pt->qa, s->y, n * sizeof(double));
  memcpy(pt->va, s->v, n * sizeof(double));
  for (size_t j = s->ng; j < nu; j++)
    pt->Fp[j] = pt->Fa[j] = s->f[s->ubr[j]];
  pt->full_seen = s->full_steps;
  pt->ags = pt->aga = pt->rres ? ag_of(ex, 0.0) : 0.0;
  pt->thg = pt->rres ? 0.0 : INFINITY;
  return MHF_OK;
}

/* The unit forces on the piece [sa, sb] of the step that contains the
 * local time sm: a group's force (constant, or before / after a peak
 * inside the step), a brace's linear from its force at t0 (Fp). */
static void piece_forces(const mhf__peak_track *pt, const mhf_stepper *s, double sa, double sb,
                         double sm) {
  double h = s->h;
  for (size_t j = 0; j < s->ng; j++) {
    double F = s->Ft[j];
    if (s->mode[j] == MODE_SPLIT) {
      double th = s->peak_theta[j];
      if (sm < th * h)
        F = th > 0 ? s->force_known[j] / th : 0.0;
      else
        F = th < 1 ? (s->Ft[j] - s->force_known[j]) / (1.0 - th) : 0.0;
    }
    pt->Fs[j] = pt->Fe[j] = F;
  }
  for (size_t j = s->ng; j < pt->nu; j++) {
    double f0 = pt->Fp[j], f1 = s->f[s->ubr[j]];
    pt->Fs[j] = f0 + (f1 - f0) * sa / h;
    pt->Fe[j] = f0 + (f1 - f0) * sb / h;
  }
}

static int cmp_dbl(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* the times that cut the step into pieces (0, the peaks inside it, h) */
static size_t step_pieces(const mhf__peak_track *pt, const mhf_stepper *s) {
  size_t nb = 0;
  double h = s->h, *brk = pt->brk;
  brk[nb++] = 0.0;
  for (size_t j = 0; j < s->ng; j++)
    if (s->mode[j] == MODE_SPLIT && s->peak_theta[j] > 0 && s->peak_theta[j] < 1)
      brk[nb++] = s->peak_theta[j] * h;
  brk[nb++] = h;
  if (nb > 3)
    qsort(brk + 1, nb - 2, sizeof *brk, cmp_dbl);
  return nb;
}

/* The absolute accelerations and the base shear over the step: on each
 * piece a(s) = -(PC v(s) + PK y(s) + PL F(s)) + rres a_g(s), a quadratic. */
static void acc_peaks(mhf__peak_track *pt, const mhf_stepper *s, const mhf_excitation *ex,
                      double t0) {
  size_t nf = pt->nf, nu = pt->nu, nb = step_pieces(pt, s);
  double h = s->h, ih = 1.0 / h, *brk = pt->brk;
  if (pt->rres)
    pt->ags = ag_of(ex, t0); /* (the steps before may not have been tracked) */
  double age = pt->rres ? ag_of(ex, t0 + h) : 0.0, gsl = (age - pt->ags) * ih;
  const double *cvs = pt->vs + nf, *kvs = pt->vs + 2 * nf;
  const double *cve = pt->ve + nf, *kve = pt->ve + 2 * nf;
  mhf_peaks *q = pt->pk;
  for (size_t b = 0; b + 1 < nb; b++) {
    double sa = brk[b], sb = brk[b + 1];
    if (!(sb > sa))
      continue;
    piece_forces(pt, s, sa, sb, 0.5 * (sa + sb));
    gemv_rows(nf, nu, pt->PL, pt->Fs, pt->fa, pt->rl, &pt->pack[2]);
    if (nu > s->ng)
      gemv_rows(nf, nu, pt->PL, pt->Fe, pt->fb, pt->rl, &pt->pack[2]);
    else
      memcpy(pt->fb, pt->fa, nf * sizeof(double));
    double v0 = 0.0, v1 = 0.0, v2 = 0.0, il = 1.0 / (sb - sa);
    for (size_t i = 0; i < nf; i++) {
      double c0 = -(cvs[i] + pt->kys[i]), c1 = -((cve[i] - cvs[i]) * ih + kvs[i]);
      double c2 = -(kve[i] - kvs[i]) * (0.5 * ih);
      if (pt->rres) {
        c0 += pt->rres[i] * pt->ags;
        c1 += pt->rres[i] * gsl;
      }
      double sl = (pt->fb[i] - pt->fa[i]) * il;
      c0 -= pt->fa[i] - sl * sa;
      c1 -= sl;
      quad_peak(c0, c1, c2, sa, sb, t0, &q->a[i], &q->t_a[i]);
      pt->aend[i] = c0 + sb * (c1 + c2 * sb);
      v0 += pt->mr[i] * c0;
      v1 += pt->mr[i] * c1;
      v2 += pt->mr[i] * c2;
    }
    quad_peak(v0, v1, v2, sa, sb, t0, &q->base_shear, &q->t_base_shear);
    pt->vend = v0 + sb * (v1 + v2 * sb);
  }
  memcpy(pt->Fa, pt->Fe, nu * sizeof(double)); /* the forces at the end: the anchor's */
  pt->ags = age;
}

/* The damper forces after a full step: a group that slid throughout
 * (fixed, no peak inside) has each member at its capacity count mu N,
 * largest at an end of the step (N is monotone between peaks); otherwise
 * the group's force on each piece, shared as the step shares it (by the
 * capacities cw); a brace's force at the end (linear over the step). The
 * largest change of the unit forces from the anchor's into DF. */
static void force_peaks(mhf__peak_track *pt, const mhf_stepper *s, double t0) {
  const size_t ng = s->ng, nu = pt->nu;
  const signed char *const mode = s->mode, *const dir = s->dir;
  const double *const Ft = s->Ft, *const fkn = s->force_known, *const pth = s->peak_theta;
  const double *const Fa = pt->Fa, *const N = s->N, *const cw = s->cw, *const beta = s->beta;
  const double *const cm = pt->cm;
  const size_t *const rstart = s->rstart, *const rmem = s->rmem, *const rmul = s->rmul;
  double *const pf = pt->pk->f, *const tf = pt->pk->t_f;
  const double h = s->h, te = t0 + h;
  const int one = s->gone; /* (every group one distinct member) */
  double dF = 0.0;
  for (size_t j = 0; j < ng; j++) {
    int slid = mode[j] == MODE_FIXED, split = mode[j] == MODE_SPLIT;
    double wsum = 0.0, pre = 0.0, post = Ft[j], th = 0.0;
    if (split) {
      th = pth[j];
      pre = th > 0 ? fkn[j] / th : 0.0;
      post = th < 1 ? (Ft[j] - fkn[j]) / (1 - th) : 0.0;
      dF = dmax(dF, fabs(pre - Fa[j]));
    }
    dF = dmax(dF, fabs(post - Fa[j]));
    const size_t a0 = rstart[j], a1 = rstart[j + 1];
    if (one) { /* a single distinct member: the loops below, unrolled */
      size_t k = rmem[a0];
      if (slid || dir[j] != 0)
        upd(cm[k] * N[k], te, &pf[k], &tf[k]);
      if (slid)
        continue;
      wsum += (double)rmul[a0] * cw[k];
      if (!(wsum > 0))
        continue;
      double sh = cw[k] / (fabs(beta[k]) * wsum);
      if (split)
        upd(pre * sh, t0 + 0.5 * th * h, &pf[k], &tf[k]);
      upd(post * sh, t0 + 0.5 * (1 + th) * h, &pf[k], &tf[k]);
      continue;
    }
    if (slid) { /* sliding throughout: each member at its capacity */
      for (size_t a = a0; a < a1; a++)
        upd(cm[rmem[a]] * N[rmem[a]], te, &pf[rmem[a]], &tf[rmem[a]]);
      continue;
    }
    for (size_t a = a0; a < a1; a++)
      wsum += (double)rmul[a] * cw[rmem[a]];
    const int sliding = dir[j] != 0;
    for (size_t a = a0; a < a1; a++) {
      size_t k = rmem[a];
      if (sliding) /* sliding at the end: its capacity */
        upd(cm[k] * N[k], te, &pf[k], &tf[k]);
      if (!(wsum > 0))
        continue;
      double sh = cw[k] / (fabs(beta[k]) * wsum);
      if (split)
        upd(pre * sh, t0 + 0.5 * th * h, &pf[k], &tf[k]);
      upd(post * sh, t0 + 0.5 * (1 + th) * h, &pf[k], &tf[k]);
    }
  }
  for (size_t j = ng; j < nu; j++) {
    size_t k = s->ubr[j];
    upd(s->f[k], te, &pf[k], &tf[k]);
    dF = dmax(dF, dmax(fabs(pt->Fp[j] - Fa[j]), fabs(s->f[k] - Fa[j])));
  }
  pt->DF = dmax(pt->DF, dF);
}

/* The anchor at the end of a tracked step, and the gate's thresholds: the
 * slack of every maximum to the quantity's value there, shared among the
 * bounds that move it (an acceleration: a third each to q, v and F); the
 * slacks themselves for the second look (gate_rows). */
static void set_anchor(mhf__peak_track *pt, const mhf_stepper *s) {
  size_t nf = pt->nf, n = pt->n;
  const mhf_peaks *q = pt->pk;
  memcpy(pt->qa, s->y, n * sizeof(double));
  memcpy(pt->va, s->v, n * sizeof(double));
  pt->eq0 = pt->ek0 = 0.0;
  pt->Dq = pt->Dk = pt->Dv = pt->DF = pt->Dg = 0.0;
  pt->aga = pt->ags; /* (acc_peaks left a_g at the step's end there) */
  double vm = 0.0, vk = 0.0;
  for (size_t i = 0; i < n; i++) {
    double b = fabs(s->v[i]);
    vm = b > vm ? b : vm;
    vk = b * pt->wk[i] > vk ? b * pt->wk[i] : vk;
  }
  pt->vm0 = vm;
  pt->vk0 = vk;
  if (!pt->gate) {
    pt->thq = pt->thk = pt->thv = pt->thF = pt->thg = 0.0;
    return;
  }
  /* an acceleration's slack: a share to each of q, v, F (and a_g) */
  const double G = MHF__PEAK_GATE_SHARE, parts = pt->rres ? 4.0 : 3.0;
  double sv = q->base_shear - fabs(pt->vend);
  pt->sV = G * sv;
  sv /= parts;
  double thq = INFINITY, thk = INFINITY, thv = INFINITY, thF = INFINITY, thg = INFINITY;
  const double *iv = pt->inv; /* 1 / Ry, 1 / (parts RK), RC, RL, |rres| (nf each) */
  for (size_t i = 0; i < nf; i++) {
    double dy = q->y[i] - fabs(pt->ye[i]), da = q->a[i] - fabs(pt->aend[i]);
    pt->sy[i] = G * dy;
    pt->sa[i] = G * da;
    if (pt->Ry[i] > 0)
      thq = dmin(thq, dy * iv[i]);
    if (pt->RK[i] > 0)
      thk = dmin(thk, da * iv[nf + i]);
    if (pt->RC[i] > 0)
      thv = dmin(thv, da * iv[2 * nf + i]);
    if (pt->RL[i] > 0)
      thF = dmin(thF, da * iv[3 * nf + i]);
    if (pt->rres && pt->rres[i] != 0)
      thg = dmin(thg, da * iv[4 * nf + i]);
  }
  for (size_t e = 0; e < pt->ndd; e++) { /* (a twin's peaks are its member's) */
    size_t k = pt->dk[e];
    double d = q->d[k] - fabs(pt->dle[e]);
    pt->sd[k] = G * d;
    if (pt->Rd[k] > 0)
      thq = dmin(thq, d / pt->Rd[k]);
    if (pt->Rf[k] > 0) { /* a viscous damper's force: Rf times the rate's change */
      double f = q->f[k] - pt->Rf[k] / pt->Rd[k] * fabs(pt->dre[e]);
      pt->sf[k] = G * f;
      thv = dmin(thv, f / pt->Rf[k]);
    }
  }
  if (pt->rres && pt->RVg != 0)
    thg = dmin(thg, sv / pt->RVg);
  if (pt->RVk > 0)
    thk = dmin(thk, sv / pt->RVk);
  if (pt->RVc > 0)
    thv = dmin(thv, sv / pt->RVc);
  if (pt->RVl > 0)
    thF = dmin(thF, sv / pt->RVl);
  pt->thg = G * thg;
  pt->thq = G * thq;
  pt->thk = G * thk;
  pt->thv = G * thv;
  pt->thF = G * thF;
}

/* The second look, when a threshold above fails: each quantity's own
 * bound, the sum over what moves it (since the anchor q moved by at most
 * Dq, Dk in the stiffness norm, v by Dv, the unit forces by DF, a_g by
 * Dg) against its own slack, instead of the smallest slack shared in
 * fixed parts. 1: no maximum can grow in this step. O(nf + nd). */
static int gate_rows(const mhf__peak_track *pt) {
  double Dq = pt->Dq, Dk = pt->Dk, Dv = pt->Dv, DF = pt->DF, Dg = pt->rres ? pt->Dg : 0.0;
  if (!(pt->RVk * Dk + pt->RVc * Dv + pt->RVl * DF + pt->RVg * Dg < pt->sV))
    return 0;
  for (size_t i = 0; i < pt->nf; i++) {
    double g = pt->rres ? fabs(pt->rres[i]) * Dg : 0.0;
    if (!(pt->RK[i] * Dk + pt->RC[i] * Dv + pt->RL[i] * DF + g < pt->sa[i]) ||
        !(pt->Ry[i] * Dq < pt->sy[i]))
      return 0;
  }
  for (size_t e = 0; e < pt->ndd; e++) {
    size_t k = pt->dk[e];
    if (!(pt->Rd[k] * Dq < pt->sd[k]) || (pt->Rf[k] > 0 && !(pt->Rf[k] * Dv < pt->sf[k])))
      return 0;
  }
  return 1;
}

/* After gate_rows let a step through: new thresholds for the first look,
 * lam D (D each norm so far, at least half its threshold), where lam is
 * the smallest ratio of a slack to its row's bound lam at D: any later
 * norms below them keep every row below its slack, so the next steps need
 * not look twice. Kept only when lam > 1 (they let D itself through); a
 * threshold that no row needs (+inf) stays. */
static void widen(mhf__peak_track *pt) {
  const double G = MHF__PEAK_GATE_SHARE;
  double D[5] = {pt->Dq, pt->Dk, pt->Dv, pt->DF, pt->rres ? pt->Dg : 0.0};
  double *th[5] = {&pt->thq, &pt->thk, &pt->thv, &pt->thF, &pt->thg};
  for (int x = 0; x < 5; x++)
    D[x] = isfinite(*th[x]) ? dmax(D[x], 0.5 * *th[x]) : 0.0;
  double lam = INFINITY, b = pt->RVk * D[1] + pt->RVc * D[2] + pt->RVl * D[3] + pt->RVg * D[4];
  if (b > 0)
    lam = pt->sV / b;
  for (size_t i = 0; i < pt->nf; i++) {
    double g = pt->rres ? fabs(pt->rres[i]) * D[4] : 0.0;
    b = pt->RK[i] * D[1] + pt->RC[i] * D[2] + pt->RL[i] * D[3] + g;
    if (b > 0)
      lam = dmin(lam, pt->sa[i] / b);
    b = pt->Ry[i] * D[0];
    if (b > 0)
      lam = dmin(lam, pt->sy[i] / b);
  }
  for (size_t e = 0; e < pt->ndd; e++) {
    size_t k = pt->dk[e];
    b = pt->Rd[k] * D[0];
    if (b > 0)
      lam = dmin(lam, pt->sd[k] / b);
    b = pt->Rf[k] * D[2];
    if (b > 0)
      lam = dmin(lam, pt->sf[k] / b);
  }
  if (!(lam > 1) || !isfinite(lam))
    return;
  for (int x = 0; x < 5; x++)
    if (isfinite(*th[x]))
      *th[x] = G * lam * D[x];
}

void mhf__peaks_track(mhf__peak_track *pt, const mhf_stepper *s, const mhf_excitation *ex,
                      double t0) {
  size_t nf = pt->nf;
  double h = s->h;
  mhf_peaks *q = pt->pk;
  if (s->full_steps != pt->full_seen) {
    force_peaks(pt, s, t0);
    pt->full_seen = s->full_steps;
  }
  if (pt->gate && ((pt->Dq < pt->thq && pt->Dk < pt->thk && pt->Dv < pt->thv && pt->DF < pt->thF &&
                    pt->Dg < pt->thg) ||
                   (gate_rows(pt) && (widen(pt), 1)))) {
    for (size_t j = s->ng; j < pt->nu; j++)
      pt->Fp[j] = s->f[s->ubr[j]];
    pt->start_ok = 0;
    return;
  }
  if (!pt->start_ok)
    state_of(pt, s->y1, s->v1, pt->ys, pt->vs);
  state_of(pt, s->y, s->v, pt->ye, pt->ve);
  for (size_t i = 0; i < nf; i++)
    rate_peak(pt->ys[i], pt->vs[i], pt->ye[i], pt->ve[i], h, t0, &q->y[i], &q->t_y[i]);
  for (size_t e = 0; e < pt->ndd; e++) {
    size_t k = pt->dk[e];
    rate_peak(pt->dls[e], pt->drs[e], pt->dle[e], pt->dre[e], h, t0, &q->d[k], &q->t_d[k]);
    if (s->m->dampers[k].law == MHF_LAW_VISCOUS) /* its rate is linear over the step */
      upd(pt->cg[k] * pt->dre[e], t0 + h, &q->f[k], &q->t_f[k]);
  }
  acc_peaks(pt, s, ex, t0);
  for (size_t j = s->ng; j < pt->nu; j++)
    pt->Fp[j] = s->f[s->ubr[j]];
  set_anchor(pt, s);
  double *t;
  t = pt->ys, pt->ys = pt->ye, pt->ye = t;
  t = pt->vs, pt->vs = pt->ve, pt->ve = t;
  t = pt->kys, pt->kys = pt->kye, pt->kye = t;
  t = pt->dls, pt->dls = pt->dle, pt->dle = t;
  t = pt->drs, pt->drs = pt->dre, pt->dre = t;
  pt->start_ok = 1;
}

/* the larger of the row maximum (in out) and the tracked one */
static void merge(size_t m, double *out, double *tout, const double *tr, const double *ttr) {
  for (size_t i = 0; i < m; i++)
    if (tr[i] > out[i] || (isnan(tr[i]) && !isnan(out[i]))) {
      out[i] = tr[i];
      tout[i] = ttr[i];
    }
}

void mhf__peaks_end(mhf__peak_track *pt, const mhf_stepper *s, mhf_history *h) {
  mhf_peaks *q = pt->pk, *o = &h->peaks;
  size_t nf = pt->nf, nd = pt->nd;
  /* the maxima start from the state at t = 0 (row 0, on every output grid:
   * the other rows are not used, so that the peaks do not depend on
   * output_dt; the steps cover every instant after 0) */
  double v0 = 0.0;
  for (size_t i = 0; i < nf; i++) {
    o->y[i] = fabs(h->y[i]), o->a[i] = fabs(h->a[i]);
    o->t_y[i] = o->t_a[i] = 0.0;
    v0 += pt->mr[i] * h->a[i];
  }
  for (size_t k = 0; k < nd; k++) {
    o->d[k] = fabs(h->d[k]), o->f[k] = fabs(h->f[k]);
    o->t_d[k] = o->t_f[k] = 0.0;
  }
  o->base_shear = fabs(v0);
  o->t_base_shear = 0.0;
  merge(nf, o->y, o->t_y, q->y, q->t_y);
  merge(nf, o->a, o->t_a, q->a, q->t_a);
  merge(nd, o->d, o->t_d, q->d, q->t_d);
  merge(nd, o->f, o->t_f, q->f, q->t_f);
  merge(1, &o->base_shear, &o->t_base_shear, &q->base_shear, &q->t_base_shear);
  for (size_t t = 0; t < s->ntwin; t++) { /* a twin moves as the member it repeats */
    size_t k = s->twin[t], r = s->twin_of[t];
    o->d[k] = o->d[r], o->t_d[k] = o->t_d[r];
    o->f[k] = o->f[r], o->t_f[k] = o->t_f[r];
  }
  o->continuous = 1;
  mhf__peaks_free(pt);
}

void mhf__peaks_free(mhf__peak_track *pt) {
  free(pt->Eq);
  free(pt->Ev);
  pt->Eq = pt->Ev = NULL;
  for (int i = 0; i < 3; i++) {
    free(pt->pack[i].val);
    free(pt->pack[i].off);
    pt->pack[i].val = NULL;
    pt->pack[i].off = NULL;
  }
  free(pt->own);
  free(pt->pk);
  free(pt->dk);
  pt->own = NULL;
  pt->pk = NULL;
  pt->dk = NULL;
}
