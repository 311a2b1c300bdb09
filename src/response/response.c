/* response.c - FFT time responses of the equivalent linear system
 * (MODEL.md 3, E10; see mhf/response.h for the method).
 *
 * Each bin needs, for the exactly solved frequencies x of its alias sum
 * (the principal term, the conjugate at the Nyquist bin and, when the
 * highest mode is not far below the sampling frequency, the nearest
 * aliases), the sums of s2(x) {Y, sgn(x) Y, x Y, x^2 Y}. The direct solver
 * factors E10 at every x; the modal solver (mhf/freq_modal.h) forms the
 * same sums in modal coordinates, one scalar per mode and frequency, and
 * takes every bin back to the requested outputs with ZGEMMs. A negative x
 * is the conjugate of |x| (real load), carried by a second set of sums
 * whose products are conjugated. The rest of the alias sum is the
 * high-frequency expansion in both cases.
 */
#include "mhf/response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/cmplx.h"
#include "base/fft.h"
#include "base/la.h"
#include "base/util.h"
#include "linear/linear_impl.h"
#include "response/peaks.h"
#include "response/window.h"

/* Aliases beyond the principal band: terms decay like 1/m^4, so 64 pairs
 * leave < 1e-7 of an already small correction. */
#define ALIAS_TERMS 64
/* Residual amplitude the automatic padding lets the slowest mode decay to. */
#define PAD_DECAY 1e-5
/* Largest FFT length accepted (2^25 samples, ~ 270 MB per channel set). */
#define NFFT_MAX ((size_t)1 << 25)
/* complex entries (modes x bins) of one block of modal sums: 128 kB a set,
 * so that the block's sums stay in cache while they are formed */
#define MODAL_CACHE_ENTRIES ((size_t)8192)
/* bins of a block of free-vibration responses */
#define MODAL_BLOCK_ENTRIES ((size_t)1 << 18)

/* Numerically repeated undamped frequencies: within this relative gap the
 * modes form one cluster (a symmetric structure's pairs differ by ~1e-15) */
#define CLUSTER_GAP 1e-9

/* The least decay rate of the combinations of the modes a0 .. a1 - 1 of a
 * cluster: every combination of their shapes is a mode, and the ratios of
 * the eigensolver's basis inside the cluster depend on which basis it gave
 * (a ring with dampers at the nodes of one combination: that combination
 * is undamped, a rotated basis damps every member). For M-normalised phi
 * the decay rate is phi^T C phi / 2 + phi^T S phi / (2 w) (zeta_inherent and
 * zeta_equivalent), so the least one is the smallest eigenvalue of
 * Q = Phi_c^T (C + S / w) Phi_c / 2. INFINITY when it cannot be formed. */
static double cluster_sigma(const mhf_linear *L, size_t a0, size_t a1, double w) {
  size_t n = L->n, c = a1 - a0;
  double *Q = malloc((3 * c * c + c + n) * sizeof(double));
  if (!Q)
    return INFINITY;
  double *Id = Q + c * c, *Z = Id + c * c, *lam = Z + c * c, *t = lam + c;
  const double *Phi = L->modes->Phi;
  for (size_t b = 0; b < c; b++) {
    const double *pb = Phi + (a0 + b) * n;
    for (size_t i = 0; i < n; i++) { /* t = (C + S / w) phi_b */
      double x = 0.0;
      for (size_t k = 0; k < n; k++)
        x += (L->C[i + k * n] + L->S_full[i + k * n] / w) * pb[k];
      t[i] = x;
    }
    for (size_t a = 0; a < c; a++) {
      double q = 0.0;
      for (size_t i = 0; i < n; i++)
        q += Phi[i + (a0 + a) * n] * t[i];
      Q[a + b * c] = 0.5 * q;
      Id[a + b * c] = a == b ? 1.0 : 0.0;
    }
  }
  for (size_t b = 0; b < c; b++) /* symmetric to rounding: the mean */
    for (size_t a = 0; a < b; a++)
      Q[a + b * c] = Q[b + a * c] = 0.5 * (Q[a + b * c] + Q[b + a * c]);
  double s = mhf__eig_sym(Q, Id, c, lam, Z) == 0 ? fmax(lam[0], 0.0) : INFINITY;
  free(Q);
  return s;
}

static double sigma_min(const mhf_linear *L, double *omega1, double *omega_s) {
  double s = INFINITY, w1 = 0, ws = 0;
  for (size_t r = 0; r < L->n; r++) {
    double w = L->modes->omega[r];
    if (!(w > 0))
      continue;
    if (w1 == 0 || w < w1)
      w1 = w;
    double sr = w * (L->zeta_inherent[r] + L->zeta_equivalent[r]);
    if (sr < s)
      s = sr, ws = w;
  }
  /* clusters of repeated frequencies: the least damped combination (never
   * more than the members' own rates) */
  for (size_t a0 = 0; a0 < L->n;) {
    size_t a1 = a0 + 1;
    double w = L->modes->omega[a0];
    while (a1 < L->n && w > 0 && L->modes->omega[a1] - w <= CLUSTER_GAP * L->modes->omega[a1])
      a1++;
    if (a1 - a0 > 1) {
      double sc = cluster_sigma(L, a0, a1, w);
      if (sc < s)
        s = sc, ws = w;
    }
    a0 = a1;
  }
  if (omega1)
    *omega1 = w1;
  if (omega_s) /* the least damped mode's */
    *omega_s = ws;
  return isfinite(s) ? s : 0.0;
}

double mhf_linear_decay_min(const mhf_linear *L, double *omega_s) {
  double ws = 0;
  double s = L ? sigma_min(L, NULL, &ws) : 0.0;
  if (omega_s)
    *omega_s = ws;
  return s;
}

static double omega_max(const mhf_linear *L) {
  double w = 0;
  for (size_t r = 0; r < L->n; r++)
    w = fmax(w, L->modes->omega[r]);
  return w;
}

double mhf_default_duration(const mhf_linear *L, const mhf_record *rec) {
  double w1 = 0;
  double s = sigma_min(L, &w1, NULL);
  double T1 = w1 > 0 ? 2 * M_PI / w1 : 10.0;
  double t = s > 0 ? log(100.0) / s : 200 * T1;
  t = fmin(fmax(t, 5 * T1), 200 * T1);
  double rl = rec ? (double)rec->npts * rec->dt : 0.0;
  return rl + t;
}

double mhf_default_free_dt(const mhf_linear *L) {
  double wm = omega_max(L);
  return wm > 0 ? 2 * M_PI / wm / 40.0 : 0.01;
}

/* ---------------------------------------------------------------------- */

typedef struct acc {
  double complex *Y, *Ys, *Yx, *A; /* n each */
} acc;

/* add s2 * {Y, sgn(x) Y, x Y, r - x^2 Y} for one alias x with response Yv */
static void add_exact(acc *a, size_t n, double s2, double x, const double complex *Yv,
                      const double *r) {
  double sg = x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
  for (size_t i = 0; i < n; i++) {
    double complex v = s2 * Yv[i];
    a->Y[i] += v;
    a->Ys[i] += sg * v;
    a->Yx[i] += x * v;
    a->A[i] += s2 * r[i] - x * x * v;
  }
}

/* two doubles (GCC/Clang vector extension: one SSE2 operation) */
typedef double v2d __attribute__((vector_size(16)));

/* The terms of one bin's alias sum: the exactly solved ones (x, s2) and the
 * high-frequency sums P[p] = sum s2 / x^p, Q[p] = sum sgn(x) s2 / x^p of
 * the others. Returns the number of exact terms (at most 2 mex + 2). */
static size_t bin_terms(double w, double ws, double dt, int mex, int nyq, double *xs, double *s2s,
                        double P[5], double Q[5]) {
  for (int p = 0; p < 5; p++)
    P[p] = Q[p] = 0;
  double half = 0.5 * w * dt;
  double sn2 = sin(half) * sin(half);
  double s20 = w == 0 ? 1.0 : sn2 / (half * half);
  size_t ne = 0;
  xs[ne] = w;
  s2s[ne++] = s20;
  if (nyq) {
    xs[ne] = -w;
    s2s[ne++] = s20;
  }
  if (!(w > 0))
    return ne;
  double c4 = 4.0 * sn2 / (dt * dt);
  /* the exactly solved aliases: |m| <= mex (and m = -1 at the Nyquist bin,
   * the conjugate above) */
  for (int mm = -mex; mm <= mex; mm++) {
    if (mm == 0 || (nyq && mm == -1))
      continue;
    double x = w + mm * ws, hx = 0.5 * x * dt;
    xs[ne] = x;
    s2s[ne++] = sn2 / (hx * hx);
  }
  /* the others: s2 / x^p = c4 / x^(p+2), summed over m > 0 (x > 0) and
   * m < 0 (x < 0) apart, two terms at a time (one vector division) */
  v2d sp[4] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}}, sn[4] = {{0, 0}, {0, 0}, {0, 0}, {0, 0}};
  for (int side = 0; side < 2; side++) {
    int m0 = mex + 1 + (side && nyq && mex == 0); /* m = -1 is the conjugate term */
    v2d *sum = side ? sn : sp;
    double sg = side ? -1.0 : 1.0;
    int mm = m0;
    for (; mm + 1 <= ALIAS_TERMS; mm += 2) {
      v2d x = {w + sg * mm * ws, w + sg * (mm + 1) * ws};
      v2d xi = 1.0 / x, x2 = xi * xi, t1 = x2 * xi, t2 = t1 * xi, t3 = t2 * xi, t4 = t3 * xi;
      sum[0] += t1, sum[1] += t2, sum[2] += t3, sum[3] += t4;
    }
    if (mm <= ALIAS_TERMS) {
      double xi = 1.0 / (w + sg * mm * ws), x2 = xi * xi, t1 = x2 * xi, t2 = t1 * xi, t3 = t2 * xi,
             t4 = t3 * xi;
      v2d t[4] = {{t1, 0}, {t2, 0}, {t3, 0}, {t4, 0}};
      for (int q = 0; q < 4; q++)
        sum[q] += t[q];
    }
  }
  for (int q = 0; q < 4; q++) {
    double a = sp[q][0] + sp[q][1], b = sn[q][0] + sn[q][1];
    P[q + 1] = c4 * (a + b);
    Q[q + 1] = c4 * (a - b);
  }
  return ne;
}

/* the outputs asked for: DOF and damper indices */
typedef struct outsel {
  size_t ny, nds;
  size_t *dof, *dmp; /* owned */
  /* after outsel_twins: twin[2 t] has the columns of twin[2 t + 1] (not in
   * dmp), tmul[c] is how many requested dampers dmp[c] stands for */
  size_t *twin, *tmul, ntwin;
} outsel;

static int outsel_make(outsel *o, const mhf_response_options *req, size_t n, size_t nd,
                       mhf_error *err) {
  memset(o, 0, sizeof *o);
  o->dof = malloc((n ? n : 1) * sizeof(size_t));
  o->dmp = malloc((nd ? nd : 1) * sizeof(size_t));
  if (!o->dof || !o->dmp)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  if (req && req->dofs) {
    for (size_t c = 0; c < req->ndofs; c++) {
      size_t i = req->dofs[c];
      if (i >= n || (c > 0 && i <= req->dofs[c - 1]))
        return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                             "requested DOFs must be increasing indices below %zu", n);
      o->dof[o->ny++] = i;
    }
  } else
    for (size_t i = 0; i < n; i++)
      o->dof[o->ny++] = i;
  if (req && req->dampers) {
    for (size_t c = 0; c < req->ndampers; c++) {
      size_t j = req->dampers[c];
      if (j >= nd || (c > 0 && j <= req->dampers[c - 1]))
        return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                             "requested dampers must be increasing indices below %zu", nd);
      o->dmp[o->nds++] = j;
    }
  } else
    for (size_t j = 0; j < nd; j++)
      o->dmp[o->nds++] = j;
  if (o->ny + o->nds == 0)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "no outputs are requested");
  return MHF_OK;
}

static void outsel_free(outsel *o) {
  free(o->dof);
  free(o->dmp);
  free(o->twin);
  free(o->tmul);
}

/* Twins: a requested damper with the L row and the coefficients of the
 * requested damper before it has the same deformation and force (the
 * frame's pairs); dmp keeps the first of each run, whose channels the
 * ground path computes, and the twins' columns are copied at the end */
static int outsel_twins(outsel *o, const mhf_linear *L, const mhf_model *m, size_t n,
                        mhf_error *err) {
  if (o->nds < 2)
    return MHF_OK;
  o->twin = malloc(2 * o->nds * sizeof(size_t));
  o->tmul = malloc(o->nds * sizeof(size_t));
  if (!o->twin || !o->tmul)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  size_t kept = 0;
  for (size_t c = 0; c < o->nds; c++) {
    size_t j = o->dmp[c], jp = c ? o->dmp[c - 1] : 0; /* (c >= kept: dmp[c - 1] unchanged) */
    if (c && L->k_damper[j] == L->k_damper[jp] && L->s_damper[j] == L->s_damper[jp] &&
        L->c_damper[j] == L->c_damper[jp] &&
        memcmp(m->dampers[j].L, m->dampers[jp].L, n * sizeof(double)) == 0) {
      o->twin[2 * o->ntwin] = j;
      o->twin[2 * o->ntwin + 1] = o->dmp[kept - 1];
      o->ntwin++;
      o->tmul[kept - 1]++;
      continue;
    }
    o->tmul[kept] = 1;
    o->dmp[kept++] = j;
  }
  o->nds = kept;
  return MHF_OK;
}

/* What the ground spectra need. Channels, each nq bins (the bins kb of
 * one pass, or 0 .. nb - 1): Y of the DOFs (ny), deformations (nds),
 * absolute accelerations (ny), forces (nds). */
typedef struct ground {
  const mhf_linear *L;
  const mhf_model *m;
  const outsel *o;
  size_t n, kn; /* DOFs; the Nyquist bin N / 2 */
  double dt, dw, ws;
  int mex;
  const double complex *X; /* FFT of the record (every bin) */
  const double *qK, *qC, *qS;
  const size_t *kb; /* the bins of this pass */
  size_t nq;        /* how many */
  double complex *spec;
} ground_ctx;

/* ---- the direct solver: E10 factored at every exact frequency ---- */

/* Its workspace, made once a response: the solves' factor, the alias sums
 * and the requested damper rows L_j as lists of their nonzeros (a chain's
 * rows have two: the deformations cost O(nnz), not O(n nd), a bin) */
/* exact terms of a bin's alias sum at most (bin_terms: 2 mex + 2, mex <= 8) */
#define EXACT_MAX (2 * 8 + 2)

typedef struct dwork {
  mhf_linear_work *work[EXACT_MAX]; /* a chain: one a term, solved together; else work[0] */
  size_t nwork;
  double complex *Yv; /* 4 n: the sums Y, sgn Y, x Y, A */
  double complex *Ye; /* EXACT_MAX n: the terms' solutions */
  size_t *rp, *ri;    /* row c's nonzeros: ri[rp[c] .. rp[c + 1]) */
  double *rv;
} dwork;

static void dwork_free(dwork *d) {
  for (size_t q = 0; q < d->nwork; q++)
    mhf_linear_work_destroy(d->work[q]);
  free(d->Yv);
  free(d->Ye);
  free(d->rp);
  free(d->ri);
  free(d->rv);
  memset(d, 0, sizeof *d);
}

static int dwork_make(const ground_ctx *g, dwork *d, mhf_error *err) {
  size_t n = g->n, nds = g->o->nds, nnz = 0;
  memset(d, 0, sizeof *d);
  for (size_t c = 0; c < nds; c++)
    for (size_t i = 0; i < n; i++)
      nnz += g->m->dampers[g->o->dmp[c]].L[i] != 0;
  /* a chain's terms are solved together (mhf__linear_ground_k), each in
   * its own workspace of O(n); other models one at a time in one */
  int together = g->L->bandwidth <= 1 && mhf__linear_is_banded(g->L);
  size_t nw = together ? (size_t)(2 * g->mex + 2) : 1, bad = 0;
  for (; d->nwork < nw; d->nwork++)
    bad |= !(d->work[d->nwork] = mhf_linear_work_create(g->L, NULL));
  d->Yv = malloc(4 * n * sizeof(double complex));
  d->Ye = malloc(EXACT_MAX * n * sizeof(double complex));
  d->rp = malloc((nds + 1) * sizeof(size_t));
  d->ri = malloc((nnz ? nnz : 1) * sizeof(size_t));
  d->rv = malloc((nnz ? nnz : 1) * sizeof(double));
  if (bad || !d->Yv || !d->Ye || !d->rp || !d->ri || !d->rv) {
    dwork_free(d);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  }
  nnz = 0;
  for (size_t c = 0; c < nds; c++) {
    const double *Lj = g->m->dampers[g->o->dmp[c]].L;
    d->rp[c] = nnz;
    for (size_t i = 0; i < n; i++)
      if (Lj[i] != 0) {
        d->ri[nnz] = i;
        d->rv[nnz++] = Lj[i];
      }
  }
  d->rp[nds] = nnz;
  return MHF_OK;
}

static int ground_direct(const ground_ctx *g, dwork *d, mhf_error *err) {
  size_t n = g->n, nq = g->nq, ny = g->o->ny, nds = g->o->nds;
  const mhf_model *m = g->m;
  const mhf_linear *L = g->L;
  double complex *Yv = d->Yv;
  double xs[EXACT_MAX], s2s[EXACT_MAX], wsol[EXACT_MAX];
  double complex *ysol[EXACT_MAX];
  mhf_linear_work *wks[EXACT_MAX];
  acc a = {Yv, Yv + n, Yv + 2 * n, Yv + 3 * n};
  double complex *SY = g->spec, *SD = SY + ny * nq, *SA = SD + nds * nq, *SF = SA + ny * nq;
  for (size_t q = 0; q < nq; q++) {
    size_t k = g->kb[q];
    double w = (double)k * g->dw;
    int nyq = (k == g->kn);
    double P[5], Q[5];
    size_t ne = bin_terms(w, g->ws, g->dt, g->mex, nyq, xs, s2s, P, Q);
    memset(a.Y, 0, 4 * n * sizeof(double complex));
    size_t ns = 0; /* the terms solved: all but the Nyquist bin's conjugate */
    for (size_t t = 0; t < ne; t++)
      if (!(nyq && t == 1)) {
        wsol[ns] = xs[t];
        ysol[ns] = d->Ye + t * n;
        wks[ns] = d->work[d->nwork > 1 ? ns : 0];
        ns++;
      }
    int rc = MHF_OK;
    if (d->nwork > 1 && ns <= d->nwork)
      rc = mhf__linear_ground_k(L, wks, wsol, ns, ysol, err);
    else
      for (size_t e = 0; e < ns && rc == MHF_OK; e++)
        rc = mhf_linear_ground(L, d->work[0], wsol[e], ysol[e], err);
    if (rc)
      return rc;
    for (size_t t = 0; t < ne; t++) {
      const double complex *Yt = d->Ye + t * n;
      if (nyq && t == 1) { /* -w: the conjugate of the principal term */
        double complex *Y1 = d->Ye + n;
        for (size_t i = 0; i < n; i++)
          Y1[i] = conj(d->Ye[i]);
      }
      add_exact(&a, n, s2s[t], xs[t], Yt, m->r);
    }
    if (w > 0)
      /* Y(x) ~ r/x^2 + (qK + j x qC + j sgn(x) qS)/x^4 */
      for (size_t i = 0; i < n; i++) {
        double r = m->r[i], qK = g->qK[i], qC = g->qC[i], qS = g->qS[i];
        a.Y[i] += r * P[2] + qK * P[4] + I * (qC * P[3] + qS * Q[4]);
        a.Ys[i] += r * Q[2] + qK * Q[4] + I * (qC * Q[3] + qS * P[4]);
        a.Yx[i] += r * P[1] + qK * P[3] + I * (qC * P[2] + qS * Q[3]);
        a.A[i] -= qK * P[2] + I * (qC * P[1] + qS * Q[2]);
      }
    double complex Ak = g->X[k];
    for (size_t c = 0; c < ny; c++) {
      size_t i = g->o->dof[c];
      SY[c * nq + q] = a.Y[i] * Ak;
      SA[c * nq + q] = a.A[i] * Ak;
    }
    for (size_t c = 0; c < nds; c++) {
      size_t j = g->o->dmp[c];
      double complex dY = 0, dYs = 0, dYx = 0;
      for (size_t e = d->rp[c]; e < d->rp[c + 1]; e++) { /* (the zeros of L_j skipped) */
        size_t i = d->ri[e];
        double lj = d->rv[e];
        dY += lj * a.Y[i];
        dYs += lj * a.Ys[i];
        dYx += lj * a.Yx[i];
      }
      SD[c * nq + q] = dY * Ak;
      SF[c * nq + q] = I * (L->s_damper[j] * dYs + L->c_damper[j] * dYx) * Ak;
    }
  }
  return MHF_OK;
}

/* ---- the modal solver: the same sums in modal coordinates ---- */

/* The modal path's workspace: output rows, their modal projections, the
 * per-block sums and the high-frequency vectors. */
typedef struct mwork {
  size_t nm, ny, nds, nyd, nbk, nrow;
  int visc;                 /* some requested damper is viscous */
  double *R, *R1, *R2;      /* rows: [DOFs; deformations] (nyd x n), s_j L_j, c_j L_j (nds x n) */
  double complex *Pyd, *P2; /* projections of R and R2 (R1's rows need none) */
  double complex *Pm, *G, *T, *h;
  double *bs;                      /* per bin of a block: P[1..4], Q[1..4], sum s2 */
  const double *hr, *hK, *hC, *hS; /* r, qK, qC, qS through every row set */
} mwork;

static void mwork_free(mwork *w) {
  free(w->R);
  free(w->Pm);
  free(w->G);
  free(w->T);
  free(w->h);
  free(w->bs);
}

/* (nbmax: the most bins of a pass, which bounds the blocks) */
static int modal_setup(const ground_ctx *g, const mhf_freq_modal *p, size_t nbmax, mwork *w,
                       mhf_error *err) {
  size_t n = g->n, nm = p->nm;
  const mhf_model *m = g->m;
  const mhf_linear *L = g->L;
  memset(w, 0, sizeof *w);
  w->nm = nm;
  w->ny = g->o->ny;
  w->nds = g->o->nds;
  size_t ny = w->ny, nds = w->nds, nyd = w->nyd = ny + nds;
  for (size_t c = 0; c < nds; c++)
    if (L->c_damper[g->o->dmp[c]] != 0)
      w->visc = 1;
  /* blocks of bins: the sums of a block stay in cache for small models and
   * the ZGEMMs keep at least 256 rows for large ones */
  size_t nbk = MODAL_CACHE_ENTRIES / nm;
  if (nbk < 256)
    nbk = 256;
  if (nbk > nbmax)
    nbk = nbmax;
  w->nbk = nbk;
  size_t ncolmax = nyd > nds ? nyd : nds, nrow = w->nrow = nyd + 2 * nds;
  w->R = calloc(nrow * n + 4 * nrow, sizeof(double));
  w->Pm = malloc(nm * (nyd + nds) * sizeof(double complex));
  w->G = mhf__malloc_big(6 * nm * nbk * sizeof(double complex));
  w->T = malloc(nbk * (ncolmax ? ncolmax : 1) * sizeof(double complex));
  w->h = malloc((nm + n) * sizeof(double complex));
  w->bs = malloc(nbk * 11 * sizeof(double));
  if (!w->R || !w->Pm || !w->G || !w->T || !w->h || !w->bs)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                         "out of memory for the modal response (%zu modes, %zu outputs)", nm, nyd);
  double *R = w->R, *R1 = w->R1 = R + nyd * n, *R2 = w->R2 = R1 + nds * n;
  for (size_t c = 0; c < ny; c++)
    R[c + g->o->dof[c] * nyd] = 1.0;
  for (size_t c = 0; c < nds; c++) {
    size_t j = g->o->dmp[c];
    const double *Lj = m->dampers[j].L;
    for (size_t l = 0; l < n; l++) {
      R[ny + c + l * nyd] = Lj[l];
      R1[c + l * nds] = L->s_damper[j] * Lj[l];
      R2[c + l * nds] = L->c_damper[j] * Lj[l];
    }
  }
  w->Pyd = w->Pm;
  w->P2 = w->Pm + nm * nyd;
  mhf_freq_modal_project(p, R, nyd, w->Pyd);
  if (w->visc)
    mhf_freq_modal_project(p, R2, nds, w->P2);
  double *hv = R2 + nds * n; /* 4 x nrow */
  for (size_t i = 0; i < nrow; i++) {
    const double *Rs = i < nyd ? R : i < nyd + nds ? R1 : R2;
    size_t ld = i < nyd ? nyd : nds, ii = i < nyd ? i : i < nyd + nds ? i - nyd : i - nyd - nds;
    double v[4] = {0, 0, 0, 0};
    for (size_t l = 0; l < n; l++) {
      double a = Rs[ii + l * ld];
      v[0] += a * m->r[l];
      v[1] += a * g->qK[l];
      v[2] += a * g->qC[l];
      v[3] += a * g->qS[l];
    }
    for (int q = 0; q < 4; q++)
      hv[q * nrow + i] = v[q];
  }
  w->hr = hv, w->hK = hv + nrow, w->hC = hv + 2 * nrow, w->hS = hv + 3 * nrow;
  return MHF_OK;
}

/* The block's sums of s2 {1, x, x^2} beta h(|x|) A(k): plus (x > 0) and
 * minus (x < 0, with conj(A(k)) so that conjugating the product gives
 * A(k)); the sums weighted by sgn(x) are the plus ones and minus the minus
 * ones, and x-weighted ones are needed for viscous dampers only. [*qa,
 * *qb) are the rows with minus terms. The block is the pass's bins
 * kb[q0 .. q0 + nk). */
static int modal_block_sums(const ground_ctx *g, const mhf_freq_modal *p, mwork *w, size_t q0,
                            size_t nk, size_t *qa, size_t *qb, mhf_error *err) {
  size_t nm = w->nm;
  int visc = w->visc, nset = visc ? 3 : 2;
  double xs[2 * 8 + 2], s2s[2 * 8 + 2];
  double complex *G = w->G, *h = w->h;
  memset(G, 0, 2 * (size_t)nset * nm * nk * sizeof(double complex));
  double complex *Gp0 = G, *Gp3 = G + nm * nk, *Gp2 = visc ? G + 2 * nm * nk : NULL;
  double complex *Gn0 = G + (size_t)nset * nm * nk, *Gn3 = Gn0 + nm * nk,
                 *Gn2 = visc ? Gn0 + 2 * nm * nk : NULL;
  *qa = nk;
  *qb = 0;
  for (size_t q = 0; q < nk; q++) {
    size_t k = g->kb[q0 + q];
    double wk = (double)k * g->dw;
    double *b = w->bs + q * 11; /* P[1..4], Q[1..4], sum s2 */
    double P[5], Q[5];
    size_t ne = bin_terms(wk, g->ws, g->dt, g->mex, k == g->kn, xs, s2s, P, Q);
    double s2sum = 0;
    for (size_t t = 0; t < ne; t++)
      s2sum += s2s[t];
    for (int pp = 1; pp <= 4; pp++) {
      b[pp - 1] = P[pp];
      b[3 + pp] = Q[pp];
    }
    b[8] = s2sum;
    if (k == 0)
      continue; /* solved directly (modal_block_scalar) */
    double complex Ak = g->X[k];
    for (size_t t = 0; t < ne; t++) {
      double x = xs[t], ax = fabs(x);
      int rc = mhf_freq_modal_inverse(p, ax, h, err);
      if (rc)
        return rc;
      int neg = x < 0;
      double complex f = s2s[t] * (neg ? conj(Ak) : Ak);
      double x2 = x * x;
      double complex *g0 = (neg ? Gn0 : Gp0) + q * nm, *g3 = (neg ? Gn3 : Gp3) + q * nm;
      for (size_t r = 0; r < nm; r++) {
        double complex v = f * p->beta[r] * h[r];
        g0[r] += v;
        g3[r] += x2 * v;
      }
      if (visc) {
        double complex *g2 = (neg ? Gn2 : Gp2) + q * nm;
        for (size_t r = 0; r < nm; r++)
          g2[r] += x * (f * p->beta[r] * h[r]);
      }
      if (neg) {
        if (q < *qa)
          *qa = q;
        if (q + 1 > *qb)
          *qb = q + 1;
      }
    }
  }
  return MHF_OK;
}

/* Back to the outputs: spectra rows q0 .. q0 + nk of each channel. The
 * hysteretic forces' rows are s_j times the deformations' (R1 = diag(s)
 * R_d): j s_j times their product, not a product of their own (a quarter
 * of the flops with a damper per DOF); the viscous rows (c_j L_j, weighted
 * by x) need theirs. */
static void modal_block_back(const ground_ctx *g, const mwork *w, size_t q0, size_t nk, size_t qa,
                             size_t qb) {
  size_t nm = w->nm, nb = g->nq, ny = w->ny, nds = w->nds, nyd = w->nyd;
  const mhf_linear *L = g->L;
  int visc = w->visc, nset = visc ? 3 : 2;
  const double complex *G = w->G, *Pyd = w->Pyd, *P2 = w->P2;
  const double complex *Gp0 = G, *Gp3 = G + nm * nk, *Gp2 = G + 2 * nm * nk;
  const double complex *Gn0 = G + (size_t)nset * nm * nk, *Gn3 = Gn0 + nm * nk,
                       *Gn2 = Gn0 + 2 * nm * nk;
  double complex *SY = g->spec, *SA = SY + nyd * nb, *SF = SA + ny * nb; /* SD follows SY */
  double complex *T = w->T;
  size_t k0 = q0;
  mhf__zgemm('T', 'N', nk, nyd, nm, 1.0, Gp0, nm, Pyd, nm, 0.0, SY + k0, nb);
  mhf__zgemm('T', 'N', nk, ny, nm, -1.0, Gp3, nm, Pyd, nm, 0.0, SA + k0, nb);
  for (size_t c = 0; c < nds; c++) {
    double sj = L->s_damper[g->o->dmp[c]];
    const double complex *sd = SY + (ny + c) * nb + k0;
    double complex *sf = SF + c * nb + k0;
    for (size_t q = 0; q < nk; q++)
      sf[q] = CMPLX(-sj * cimag(sd[q]), sj * creal(sd[q]));
  }
  if (visc)
    mhf__zgemm('T', 'N', nk, nds, nm, I, Gp2, nm, P2, nm, 1.0, SF + k0, nb);
  if (qb <= qa)
    return;
  size_t cnt = qb - qa;
  mhf__zgemm('T', 'N', cnt, nyd, nm, 1.0, Gn0 + qa * nm, nm, Pyd, nm, 0.0, T, cnt);
  for (size_t c = 0; c < nyd; c++)
    for (size_t q = 0; q < cnt; q++)
      SY[c * nb + k0 + qa + q] += conj(T[q + c * cnt]);
  /* sgn(x) = -1 here: j conj(-s_j T_d) = j (-s_j) conj(T_d) */
  for (size_t c = 0; c < nds; c++) {
    double sj = L->s_damper[g->o->dmp[c]];
    const double complex *td = T + (ny + c) * cnt;
    double complex *sf = SF + c * nb + k0 + qa;
    for (size_t q = 0; q < cnt; q++)
      sf[q] += CMPLX(-sj * cimag(td[q]), -sj * creal(td[q]));
  }
  mhf__zgemm('T', 'N', cnt, ny, nm, 1.0, Gn3 + qa * nm, nm, Pyd, nm, 0.0, T, cnt);
  for (size_t c = 0; c < ny; c++)
    for (size_t q = 0; q < cnt; q++)
      SA[c * nb + k0 + qa + q] -= conj(T[q + c * cnt]);
  if (visc) {
    mhf__zgemm('T', 'N', cnt, nds, nm, 1.0, Gn2 + qa * nm, nm, P2, nm, 0.0, T, cnt);
    for (size_t c = 0; c < nds; c++)
      for (size_t q = 0; q < cnt; q++)
        SF[c * nb + k0 + qa + q] += I * conj(T[q + c * cnt]);
  }
}

/* the scalar parts: r s2 of the accelerations and the high-frequency
 * expansion, as in ground_direct; bin 0 solved directly */
static int modal_block_scalar(const ground_ctx *g, const mwork *w, size_t q0, size_t nk,
                              mhf_error *err) {
  size_t n = g->n, nb = g->nq, ny = w->ny, nds = w->nds, nyd = w->nyd;
  const double *hr = w->hr, *hK = w->hK, *hC = w->hC, *hS = w->hS;
  double complex *SY = g->spec, *SA = SY + nyd * nb, *SF = SA + ny * nb;
  for (size_t q = 0; q < nk; q++) {
    size_t s = q0 + q, k = g->kb[s]; /* spectra row, bin */
    const double *b = w->bs + q * 11;
    double complex Ak = g->X[k];
    if (k == 0) {
      double complex *y0 = w->h + w->nm;
      int rc = mhf_linear_ground(g->L, NULL, 0.0, y0, err);
      if (rc)
        return rc;
      for (size_t c = 0; c < nyd; c++) {
        double complex sm = 0;
        for (size_t l = 0; l < n; l++)
          sm += w->R[c + l * nyd] * y0[l];
        SY[c * nb + s] = sm * Ak;
      }
      for (size_t c = 0; c < ny; c++)
        SA[c * nb + s] = hr[c] * Ak;
      for (size_t c = 0; c < nds; c++)
        SF[c * nb + s] = 0;
      continue;
    }
    double P1s = b[0], P2s = b[1], P3s = b[2], P4s = b[3];
    double Q2s = b[5], Q3s = b[6], Q4s = b[7];
    for (size_t c = 0; c < nyd; c++)
      SY[c * nb + s] += (hr[c] * P2s + hK[c] * P4s + I * (hC[c] * P3s + hS[c] * Q4s)) * Ak;
    for (size_t c = 0; c < ny; c++)
      SA[c * nb + s] += (b[8] * hr[c] - (hK[c] * P2s + I * (hC[c] * P1s + hS[c] * Q2s))) * Ak;
    for (size_t c = 0; c < nds; c++) {
      size_t i1 = nyd + c, i2 = nyd + nds + c;
      double complex ys = hr[i1] * Q2s + hK[i1] * Q4s + I * (hC[i1] * Q3s + hS[i1] * P4s);
      double complex yx = hr[i2] * P1s + hK[i2] * P3s + I * (hC[i2] * P2s + hS[i2] * Q3s);
      SF[c * nb + s] += I * (ys + yx) * Ak;
    }
  }
  return MHF_OK;
}

/* the spectra of the pass's bins, in blocks */
static int ground_modal(const ground_ctx *g, const mhf_freq_modal *p, mwork *w, mhf_error *err) {
  int rc = MHF_OK;
  for (size_t q0 = 0; q0 < g->nq && rc == MHF_OK; q0 += w->nbk) {
    size_t nk = g->nq - q0 < w->nbk ? g->nq - q0 : w->nbk, qa, qb;
    rc = modal_block_sums(g, p, w, q0, nk, &qa, &qb, err);
    if (rc == MHF_OK) {
      modal_block_back(g, w, q0, nk, qa, qb);
      rc = modal_block_scalar(g, w, q0, nk, err);
    }
  }
  return rc;
}

/* ---- the response plan: what depends on the plan and the record's length ---- */

struct mhf_response_plan {
  const mhf_linear *L;
  int ground;            /* 1: ground records of npts samples; 0: free vibration */
  size_t npts;           /* record length planned for */
  double dt, D;          /* sample step, response duration */
  size_t nout, nsig;     /* output samples; samples of signal (record or output) */
  size_t N, nb;          /* FFT length, bins */
  double dw, ws, w1;     /* bin spacing, sampling frequency, fundamental (rad/s) */
  int mex;               /* ground: aliases solved exactly on each side */
  size_t N1;             /* ground: groups of the window's transform (1: all bins at once) */
  outsel os;             /* the outputs (ground: twins folded) */
  double *Minv;          /* n x n: M^{-1} */
  double *qK, *qC, *qS;  /* n each: M^{-1} K r, M^{-1} C r, M^{-1} S r */
  mhf_solver solver;     /* as asked */
  mhf_freq_modal *modal; /* ground: the verified modal plan, or NULL (direct) */
  mhf_solver_report rep; /* ground: the solver chosen at planning */
  mhf_warnings warn;     /* planning's warnings, reported by every execution */
};

/* dt, the duration, the output length and the zero padding: the FFT length */
static int plan_sizes(mhf_response_plan *P, const mhf_response_options *o, mhf_error *err) {
  const mhf_linear *L = P->L;
  double dt = P->dt, D = P->D;
  if (!(dt > 0) || !isfinite(dt))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the time step must be positive");
  double nout_d = floor(D / dt + 1e-9) + 1;
  if (nout_d > (double)NFFT_MAX)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "duration / dt = %.3g samples is more than the %zu supported", nout_d,
                         NFFT_MAX);
  P->nout = (size_t)nout_d;
  double w1 = 0, wsig = 0;
  double sig = sigma_min(L, &w1, &wsig);
  P->w1 = w1;
  double T1 = w1 > 0 ? 2 * M_PI / w1 : D;
  P->nsig = P->ground ? (P->npts > P->nout ? P->npts : P->nout) : P->nout;
  /* the longest padding the FFT allows: a mode that does not decay by 1/e
   * over it is not padded for (the full length would cost minutes for a
   * wrap-around error of the same order: a mode left undamped by rounding
   * only, at the nodes of every damper, asks for 1e34 s) */
  double pad_max = ((double)NFFT_MAX - (double)P->nsig) * dt;
  double pad;
  if (o->pad >= 0)
    pad = o->pad;
  else if (sig > 0 && sig * pad_max >= 1.0)
    pad = 1.25 * log(1.0 / PAD_DECAY) / sig; /* decay after + precursor before */
  else {
    pad = fmax(10 * T1, D);
    if (sig > 0)
      mhf_warnings_add(&P->warn,
                       "the least damped mode (%.6g Hz, damping ratio %.3g) does not decay "
                       "within the longest zero padding (%.6g s): not padded for; see "
                       "padding_energy_fraction for the wrap-around error",
                       wsig / (2 * M_PI), sig / wsig, pad_max);
    else if (wsig > 0)
      mhf_warnings_add(&P->warn,
                       "the mode at %.6g Hz is undamped: zero padding cannot absorb its "
                       "response; see padding_energy_fraction for the wrap-around error",
                       wsig / (2 * M_PI));
    else
      mhf_warnings_add(&P->warn,
                       "no mode is damped: zero padding cannot absorb the response; see "
                       "padding_energy_fraction for the wrap-around error");
  }
  double nreq = (double)P->nsig + ceil(pad / dt);
  if (nreq > (double)NFFT_MAX) {
    double cap = (double)NFFT_MAX - (double)P->nsig;
    if (cap < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the record is too long for the FFT");
    mhf_warnings_add(&P->warn, "zero padding capped at %.6g s (asked for %.6g s)", cap * dt, pad);
    nreq = (double)NFFT_MAX;
  }
  P->N = mhf__fft_good_size((size_t)nreq);
  if (P->N > NFFT_MAX * 2)
    P->N = NFFT_MAX;
  P->nb = P->N / 2 + 1;
  P->dw = 2 * M_PI / ((double)P->N * dt);
  P->ws = 2 * M_PI / dt;
  return MHF_OK;
}

/* M^{-1} (the high-frequency expansion, free-vibration equilibrium) and
 * the vectors M^{-1} {K, C, S} r of the expansion */
static int plan_matrices(mhf_response_plan *P, mhf_error *err) {
  const mhf_linear *L = P->L;
  const mhf_model *m = L->model;
  size_t n = L->n;
  P->Minv = malloc(n * n * sizeof(double));
  P->qK = malloc(4 * n * sizeof(double));
  if (!P->Minv || !P->qK)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory planning the response");
  P->qC = P->qK + n;
  P->qS = P->qK + 2 * n;
  double *tv = P->qK + 3 * n;
  memset(P->Minv, 0, n * n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    P->Minv[i + i * n] = 1.0;
  int spd = mhf__solve_spd(m->M, n, P->Minv, n);
  if (spd != 0) /* MHF__LA_NOMEM: its workspace could not be allocated */
    return spd == MHF__LA_NOMEM
               ? mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory inverting M")
               : mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                               "the mass matrix is not positive definite");
  mhf__dgemv(n, n, L->K, m->r, tv);
  mhf__dgemv(n, n, P->Minv, tv, P->qK);
  mhf__dgemv(n, n, L->C, m->r, tv);
  mhf__dgemv(n, n, P->Minv, tv, P->qC);
  mhf__dgemv(n, n, L->S, m->r, tv);
  mhf__dgemv(n, n, P->Minv, tv, P->qS);
  return MHF_OK;
}

/* ground: the exactly solved aliases and the solver (verified once here) */
static int plan_ground_solver(mhf_response_plan *P, mhf_error *err) {
  /* the high-frequency expansion of the aliases needs them well above
   * every mode; otherwise solve the nearest ones exactly */
  double wmax = omega_max(P->L), ws = P->ws;
  /* clamped before the conversion: a huge wmax / ws would overflow int */
  double mexf = wmax < ws / 20 ? 0.0 : fmin(ceil(4 * wmax / ws), 8.0);
  P->mex = (int)mexf;
  /* the solver: every exact alias is one more solve; the modal one is
   * also verified at two alias frequencies when there are any */
  size_t nsolve = P->nb * (size_t)(1 + 2 * P->mex);
  double extra[2] = {ws - wmax * 0.5, ws + 0.25 * ws};
  /* the modal product's columns: [DOFs; deformations] and accelerations */
  size_t nout = 2 * P->os.ny + P->os.nds;
  return mhf_freq_solver_setup(P->L, P->solver, nsolve, nout, NULL, P->dw, P->nb, extra,
                               P->mex > 0 ? 2 : 0, NULL, NULL, &P->modal, &P->rep, &P->warn, err);
}

mhf_response_plan *mhf_response_plan_create(const mhf_linear *L, size_t npts, double dt,
                                            const mhf_response_options *opt, mhf_error *err) {
  mhf_response_options o = {0, -1, 0, MHF_SOLVER_AUTO, NULL, 0, NULL, 0};
  if (opt)
    o = *opt;
  mhf_response_plan *P = calloc(1, sizeof *P);
  if (!P) {
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory planning the response");
    return NULL;
  }
  P->L = L;
  P->ground = npts > 0;
  P->npts = npts;
  P->solver = o.solver;
  P->rep.requested = o.solver;
  P->rep.used = MHF_SOLVER_DIRECT;
  P->dt = P->ground ? dt : (o.dt > 0 ? o.dt : mhf_default_free_dt(L));
  if (o.duration > 0)
    P->D = o.duration;
  else { /* the default of a record of npts samples */
    mhf_record r = {0};
    r.npts = npts;
    r.dt = P->dt;
    P->D = mhf_default_duration(L, P->ground ? &r : NULL);
  }
  int rc = plan_sizes(P, &o, err);
  if (!rc)
    rc = outsel_make(&P->os, &o, L->n, L->nd, err);
  if (!rc && P->ground) {
    rc = outsel_twins(&P->os, L, L->model, L->n, err);
    P->N1 = mhf__window_groups(P->N, P->nout, 2 * P->os.ny + 2 * P->os.nds, mhf__window_budget);
  }
  if (!rc)
    rc = plan_matrices(P, err);
  if (!rc && P->ground)
    rc = plan_ground_solver(P, err);
  if (rc) {
    mhf_response_plan_destroy(P);
    return NULL;
  }
  return P;
}

void mhf_response_plan_destroy(mhf_response_plan *P) {
  if (!P)
    return;
  outsel_free(&P->os);
  free(P->Minv);
  free(P->qK);
  mhf_freq_modal_destroy(P->modal);
  free(P);
}

size_t mhf_response_plan_npts(const mhf_response_plan *P) {
  return P->npts;
}

static int nomem_response(const mhf_response_plan *P, mhf_error *err) {
  size_t nch = P->ground ? 2 * P->os.ny + 2 * P->os.nds : 2 * P->L->n;
  return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                       "out of memory for the FFT response (%zu bins, %zu channels)", P->nb, nch);
}

/* ---- execution ---- */

/* columns nobody asked for are NaN: not computed, and visibly so */
/* Where channel c of the selected outputs goes in h: y, d, a, f columns
 * (the channels' order: displacements, deformations, accelerations,
 * forces), its stride and offset. */
static double *channel_dst(const outsel *os, mhf_history *h, size_t c, size_t *stride,
                           size_t *off) {
  size_t ny = os->ny, nyd = ny + os->nds, n = h->n, nd = h->nd;
  if (c < ny)
    return *stride = n, *off = os->dof[c], h->y;
  if (c < nyd)
    return *stride = nd, *off = os->dmp[c - ny], h->d;
  if (c < nyd + ny)
    return *stride = n, *off = os->dof[c - nyd], h->a;
  return *stride = nd, *off = os->dmp[c - nyd - ny], h->f;
}

static int mark_unrequested(const outsel *os, mhf_history *h, size_t n, size_t nd) {
  if (os->ny >= n && os->nds + os->ntwin >= nd)
    return 0;
  char *want = calloc(n + nd + 1, 1);
  if (!want)
    return -1;
  for (size_t c = 0; c < os->ny; c++)
    want[os->dof[c]] = 1;
  for (size_t c = 0; c < os->nds; c++)
    want[n + os->dmp[c]] = 1;
  for (size_t t = 0; t < os->ntwin; t++)
    want[n + os->twin[2 * t]] = 1;
  for (size_t t = 0; t < h->nt; t++) {
    for (size_t i = 0; i < n; i++)
      if (!want[i])
        h->y[t * n + i] = h->a[t * n + i] = NAN;
    for (size_t j = 0; j < nd; j++)
      if (!want[n + j])
        h->d[t * nd + j] = h->f[t * nd + j] = NAN;
  }
  free(want);
  return 0;
}

static void fill_info(const mhf_response_plan *P, mhf_response_info *info, double pad_s,
                      long double ein, long double eall) {
  if (!info)
    return;
  info->duration = P->D;
  info->pad_s = pad_s;
  info->padding_energy_fraction = eall > 0 ? (double)(ein / eall) : 0.0;
  info->nfft = P->N;
  info->dt = P->dt;
}

/* The response to a ground record pass by pass (all the bins at once, or
 * the group pairs of the window's decimation: src/response/window.h): the
 * solver's workspace and the pass's spectra, made once. */
typedef struct gpass {
  const mhf_response_plan *P;
  mhf__window win;      /* N1 > 1 */
  double complex *spec; /* nch x (bins of a pass) */
  size_t *kb;           /* the bins of a pass */
  double *acc;          /* N1 > 1: nch x nout, each channel's window (unnormalised), by channel */
  long double *eall;    /* N1 > 1: nch: each channel's whole energy, sum |X|^2 (Parseval) */
  dwork dw;             /* the direct solver's */
  mwork mw;             /* the modal solver's */
  int have_mw;
} gpass;

static void gpass_free(gpass *gp) {
  mhf__window_free(&gp->win);
  free(gp->spec);
  free(gp->kb);
  free(gp->acc);
  free(gp->eall);
  dwork_free(&gp->dw);
  if (gp->have_mw)
    mwork_free(&gp->mw);
}

static int gpass_make(gpass *gp, const mhf_response_plan *P, const ground_ctx *g, mhf_error *err) {
  const outsel *os = &P->os;
  size_t nch = 2 * os->ny + 2 * os->nds, bmax = P->nb;
  memset(gp, 0, sizeof *gp);
  gp->P = P;
  if (P->N1 > 1) {
    if (mhf__window_init(&gp->win, P->N, P->N1, P->nout) != 0)
      return nomem_response(P, err);
    bmax = gp->win.bmax;
    gp->acc = mhf__malloc_big(nch * P->nout * sizeof(double));
    gp->eall = calloc(nch, sizeof(long double));
    if (!gp->acc || !gp->eall)
      return nomem_response(P, err);
  }
  gp->spec = mhf__malloc_big(nch * bmax * sizeof(double complex));
  gp->kb = malloc(bmax * sizeof(size_t));
  if (!gp->spec || !gp->kb)
    return nomem_response(P, err);
  if (P->modal) {
    gp->have_mw = 1;
    return modal_setup(g, P->modal, bmax, &gp->mw, err);
  }
  return dwork_make(g, &gp->dw, err);
}

/* N1 = 1: every channel back to time (two at a time in one complex
 * transform, within a kind: y, d, a, f are numbers of one size, so that
 * each channel's extra rounding is of its own size); the padding energy is
 * that of the displacements asked for (of the deformations when no DOF is) */
static int ground_to_time(const mhf_response_plan *P, mhf__fft *fft, const double complex *spec,
                          mhf_history *h, long double *ein, long double *eall) {
  const outsel *os = &P->os;
  size_t N = P->N, nb = P->nb, nout = P->nout;
  size_t ny = os->ny, nds = os->nds, nyd = ny + nds, nch = 2 * ny + 2 * nds;
  double *x2 = malloc(N * sizeof(double));
  if (!x2)
    return -1;
  for (size_t c = 0; c < nch;) {
    size_t kend = c < ny ? ny : c < nyd ? nyd : c < nyd + ny ? nyd + ny : nch;
    size_t cnt = c + 1 < kend ? 2 : 1;
    if (cnt == 2) {
      mhf__fft_inverse_pair(fft, spec + c * nb, spec + (c + 1) * nb, fft->x, x2);
    } else {
      memcpy(fft->X, spec + c * nb, nb * sizeof(double complex));
      fft->X[0] = creal(fft->X[0]);
      fft->X[nb - 1] = creal(fft->X[nb - 1]);
      mhf__fft_inverse(fft);
    }
    for (size_t e = 0; e < cnt; e++, c++) {
      const double *xc = e ? x2 : fft->x;
      double inv = 1.0 / (double)N;
      double *dst;
      size_t stride, off;
      if ((ny > 0 && c < ny) || (ny == 0 && c < nds)) {
        long double wt = ny > 0 || !os->tmul ? 1 : (long double)os->tmul[c]; /* (twins) */
        for (size_t t = 0; t < N; t++) {
          long double v = (long double)xc[t] * inv;
          *eall += wt * v * v;
          if (t >= nout)
            *ein += wt * v * v;
        }
      }
      dst = channel_dst(os, h, c, &stride, &off);
      for (size_t t = 0; t < nout; t++)
        dst[t * stride + off] = xc[t] * inv;
    }
  }
  free(x2);
  return 0;
}

/* N1 > 1: the pass's share of every channel's window (channel pairs within
 * a kind, as ground_to_time), and of each channel's energy: sum_k c_k
 * |X_k|^2 with c = 1 at bins 0 and N / 2 (their real parts) and 2 between
 * (the conjugate bins above N / 2) is N sum_t x(t)^2 */
static void window_pass(gpass *gp, size_t p, size_t nq) {
  const mhf_response_plan *P = gp->P;
  const outsel *os = &P->os;
  size_t ny = os->ny, nds = os->nds, nyd = ny + nds, nch = 2 * ny + 2 * nds, nout = P->nout;
  const double complex *spec = gp->spec;
  for (size_t c = 0; c < nch;) {
    size_t kend = c < ny ? ny : c < nyd ? nyd : c < nyd + ny ? nyd + ny : nch;
    size_t cnt = c + 1 < kend ? 2 : 1;
    mhf__window_pair(&gp->win, spec + c * nq, cnt == 2 ? spec + (c + 1) * nq : NULL, p == 0,
                     gp->acc + c * nout, cnt == 2 ? gp->acc + (c + 1) * nout : NULL);
    c += cnt;
  }
  for (size_t c = 0; c < nch; c++) {
    long double e = 0;
    for (size_t q = 0; q < nq; q++) {
      size_t k = gp->kb[q];
      double complex x = spec[c * nq + q];
      if (k == 0 || k == P->nb - 1)
        e += (long double)creal(x) * creal(x);
      else
        e += 2 * ((long double)creal(x) * creal(x) + (long double)cimag(x) * cimag(x));
    }
    gp->eall[c] += e;
  }
}

/* N1 > 1: the windows into the history, and the padding energy: the
 * whole (Parseval) less the window's */
static void window_finish(gpass *gp, mhf_history *h, long double *ein, long double *eall) {
  const mhf_response_plan *P = gp->P;
  const outsel *os = &P->os;
  size_t N = P->N, nout = P->nout;
  size_t ny = os->ny, nds = os->nds, nch = 2 * ny + 2 * nds;
  double inv = 1.0 / (double)N;
  long double ewin = 0;
  for (size_t c = 0; c < nch; c++) {
    const double *xc = gp->acc + c * nout;
    double *dst;
    size_t stride, off;
    dst = channel_dst(os, h, c, &stride, &off);
    for (size_t t = 0; t < nout; t++)
      dst[t * stride + off] = xc[t] * inv;
    if ((ny > 0 && c < ny) || (ny == 0 && c < nds)) {
      long double wt = ny > 0 || !os->tmul ? 1 : (long double)os->tmul[c]; /* (twins) */
      long double ew = 0;
      for (size_t t = 0; t < nout; t++) {
        long double v = (long double)xc[t] * inv;
        ew += v * v;
      }
      ewin += wt * ew;
      *eall += wt * gp->eall[c] * (long double)inv;
    }
  }
  *ein = *eall > ewin ? *eall - ewin : 0;
}

/* the response to a ground record: the spectra of every channel pass by
 * pass (the bins of one group pair of the window at a time when N1 > 1, so
 * that the memory is the window's, not every channel's spectrum), then
 * time */
static int execute_ground(const mhf_response_plan *P, const mhf_record *rec, mhf__fft *fft,
                          mhf_history *h, mhf_response_info *info, mhf_error *err) {
  const mhf_linear *L = P->L;
  const outsel *os = &P->os;
  size_t nb = P->nb;
  memset(fft->x, 0, P->N * sizeof(double));
  for (size_t k = 0; k < rec->npts; k++)
    fft->x[k] = rec->a[k];
  mhf__fft_forward(fft);
  ground_ctx g = {L,      L->model, os,    L->n,  nb - 1, P->dt, P->dw, P->ws,
                  P->mex, fft->X,   P->qK, P->qC, P->qS,  NULL,  0,     NULL};
  gpass gp;
  int rc = gpass_make(&gp, P, &g, err);
  long double ein = 0, eall = 0; /* long double: squares of 1e200 must not overflow */
  size_t npairs = P->N1 > 1 ? gp.win.npairs : 1;
  for (size_t p = 0; p < npairs && rc == MHF_OK; p++) {
    size_t nq = nb;
    if (P->N1 > 1)
      nq = mhf__window_bins(&gp.win, p, gp.kb);
    else
      for (size_t k = 0; k < nb; k++)
        gp.kb[k] = k;
    g.kb = gp.kb;
    g.nq = nq;
    g.spec = gp.spec;
    rc = P->modal ? ground_modal(&g, P->modal, &gp.mw, err) : ground_direct(&g, &gp.dw, err);
    if (rc)
      break;
    /* force beyond j sgn(W) s + j W c (braces, causal model): linear.h */
    for (size_t c = 0; c < os->nds; c++)
      for (size_t q = 0; q < nq; q++)
        gp.spec[(2 * os->ny + os->nds + c) * nq + q] +=
            mhf_linear_force_extra(L, os->dmp[c], (double)gp.kb[q] * P->dw) *
            gp.spec[(os->ny + c) * nq + q];
    if (P->N1 > 1)
      window_pass(&gp, p, nq);
    else if (ground_to_time(P, fft, gp.spec, h, &ein, &eall))
      rc = nomem_response(P, err);
  }
  if (rc == MHF_OK && P->N1 > 1)
    window_finish(&gp, h, &ein, &eall);
  gpass_free(&gp);
  if (rc)
    return rc;
  for (size_t t = 0; t < os->ntwin; t++) /* the twins' columns */
    for (size_t k = 0; k < P->nout; k++) {
      h->d[k * L->nd + os->twin[2 * t]] = h->d[k * L->nd + os->twin[2 * t + 1]];
      h->f[k * L->nd + os->twin[2 * t]] = h->f[k * L->nd + os->twin[2 * t + 1]];
    }
  fill_info(P, info, (double)(P->N - P->nsig) * P->dt, ein, eall);
  return MHF_OK;
}

/* Free vibration from y0, v0: the load M v0 + C y0 + jW M y0; the jumps of
 * y, y' and y'' at t = 0 are carried by r(t) = (y0 + c1 t + c2 t^2 / 2)
 * e^{-bt} (r(0) = y0, r'(0) = v0, r''(0) = a0) and r_v(t) = (v0 + (a0 + b
 * v0) t) e^{-bt}, removed before the FFT and added back after, so that the
 * remainders fall off like W^-4 and W^-3 and barely alias. a0 is the
 * viscous-elastic initial acceleration -M^{-1}(C v0 + K y0): the
 * hysteretic force of a jump is log-singular at t = 0+ and stays in the
 * remainder. */
typedef struct freevib {
  double beta;                     /* decay of the removed jumps, 1/s */
  double *y0, *v0, *a0, *b0, *My0; /* n each */
  double complex *SY, *SV;         /* n x nb spectra of the remainders of y and v */
} freevib;

/* the spectra of the remainders: Y(W) = A(W)^{-1} (b0 + jW M y0) minus the
 * transform of r, and jW Y - y0 minus that of r_v */
static int free_spectra(const mhf_response_plan *P, const freevib *fv, const mhf_freq_modal *plan,
                        mhf_error *err) {
  const mhf_linear *L = P->L;
  size_t n = L->n, nb = P->nb;
  double dt = P->dt, dw = P->dw, beta = fv->beta;
  double complex *Yb = NULL, *Gb = NULL, *Pt = NULL, *be = NULL;
  double complex *Yv = malloc(n * sizeof(double complex));
  mhf_linear_work *work = mhf_linear_work_create(L, NULL);
  size_t nm = plan ? plan->nm : 0, nbk = nb;
  if (plan) {
    nbk = MODAL_BLOCK_ENTRIES / nm;
    nbk = nbk < 16 ? 16 : nbk > nb ? nb : nbk;
    Yb = malloc(n * nbk * sizeof(double complex));
    Gb = malloc(nm * nbk * sizeof(double complex));
    Pt = malloc(nm * n * sizeof(double complex));
    be = malloc(2 * nm * sizeof(double complex));
  }
  int rc = MHF_OK;
  if (!Yv || !work || (plan && (!Yb || !Gb || !Pt || !be))) {
    rc = nomem_response(P, err);
    goto done;
  }
  if (plan) {
    for (size_t i = 0; i < n; i++)
      for (size_t r = 0; r < nm; r++)
        Pt[r + i * nm] = plan->Psi[i + r * n];
    mhf_freq_modal_load(plan, fv->b0, be);
    mhf_freq_modal_load(plan, fv->My0, be + nm);
  }
  for (size_t k0 = 0; k0 < nb && rc == MHF_OK; k0 += nbk) {
    size_t nk = nb - k0 < nbk ? nb - k0 : nbk;
    if (plan) {
      /* Y(W) = Psi diag(h(W)) (beta0 + jW beta1) for the block */
      for (size_t q = 0; q < nk && rc == MHF_OK; q++) {
        double w = (double)(k0 + q) * dw;
        double complex *gq = Gb + q * nm;
        if (w == 0) {
          memset(gq, 0, nm * sizeof(double complex));
          continue;
        }
        if ((rc = mhf_freq_modal_inverse(plan, w, gq, err)))
          break;
        for (size_t r = 0; r < nm; r++)
          gq[r] *= be[r] + I * w * be[nm + r];
      }
      if (rc)
        break;
      mhf__zgemm('T', 'N', n, nk, nm, 1.0, Pt, nm, Gb, nm, 0.0, Yb, n);
    }
    for (size_t q = 0; q < nk; q++) {
      size_t k = k0 + q;
      double w = (double)k * dw;
      if (plan && w != 0)
        memcpy(Yv, Yb + q * n, n * sizeof(double complex));
      else {
        for (size_t i = 0; i < n; i++)
          Yv[i] = fv->b0[i] + I * w * fv->My0[i];
        if ((rc = mhf_linear_solve(L, work, w, Yv, 1, err)))
          break;
      }
      double complex z = beta + I * w;
      for (size_t i = 0; i < n; i++) {
        double y0 = fv->y0[i], v0 = fv->v0[i], a0 = fv->a0[i];
        double c1 = v0 + beta * y0, c2 = a0 + 2 * beta * v0 + beta * beta * y0;
        double complex R = y0 / z + c1 / (z * z) + c2 / (z * z * z);
        double complex Rv = v0 / z + (a0 + beta * v0) / (z * z);
        double complex V = I * w * Yv[i] - y0;
        fv->SY[i * nb + k] = (Yv[i] - R) / dt;
        fv->SV[i * nb + k] = (V - Rv) / dt;
      }
    }
  }
done:
  free(Yv);
  free(Yb);
  free(Gb);
  free(Pt);
  free(be);
  mhf_linear_work_destroy(work);
  return rc;
}

/* y and v on the whole buffer (the removed jumps added back) and the
 * Hilbert-type transform g = j sgn(W) Y of the sampled displacement */
static void free_inverse(const mhf_response_plan *P, const freevib *fv, mhf__fft *fft, double *yt,
                         double *vt, double *gt) {
  size_t n = P->L->n, N = P->N, nb = P->nb;
  double dt = P->dt, beta = fv->beta;
  for (size_t i = 0; i < n; i++) {
    double y0 = fv->y0[i], v0 = fv->v0[i], a0 = fv->a0[i];
    double c1 = v0 + beta * y0, c2 = a0 + 2 * beta * v0 + beta * beta * y0;
    for (int pass = 0; pass < 2; pass++) {
      const double complex *S = pass ? fv->SV : fv->SY;
      double *dst = pass ? vt : yt;
      memcpy(fft->X, S + i * nb, nb * sizeof(double complex));
      mhf__fft_inverse(fft);
      for (size_t t = 0; t < N; t++) {
        double tt = (double)t * dt, e = exp(-beta * tt);
        double add =
            pass ? (v0 + (a0 + beta * v0) * tt) * e : (y0 + c1 * tt + 0.5 * c2 * tt * tt) * e;
        dst[i * N + t] = fft->x[t] / (double)N + add;
      }
    }
    memcpy(fft->x, yt + i * N, N * sizeof(double));
    mhf__fft_forward(fft);
    fft->X[0] = 0;
    fft->X[nb - 1] = 0;
    for (size_t k = 1; k + 1 < nb; k++)
      fft->X[k] *= I;
    mhf__fft_inverse(fft);
    for (size_t t = 0; t < N; t++)
      gt[i * N + t] = fft->x[t] / (double)N;
  }
}

/* the outputs on the window, a = -M^{-1} (C v + K y + S g); every DOF is
 * computed here, so the padding energy is over all of them */
static void free_outputs(const mhf_response_plan *P, const double *yt, const double *vt,
                         const double *gt, double *tmp, mhf_history *h, mhf_response_info *info) {
  const mhf_linear *L = P->L;
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd, N = P->N, nout = P->nout;
  double *yv = tmp, *vv = tmp + n, *gv = tmp + 2 * n, *f1 = tmp + 3 * n, *f2 = tmp + 4 * n;
  for (size_t t = 0; t < nout; t++) {
    for (size_t i = 0; i < n; i++) {
      yv[i] = yt[i * N + t];
      vv[i] = vt[i * N + t];
      gv[i] = gt[i * N + t];
    }
    mhf__dgemv(n, n, L->C, vv, f1);
    mhf__dgemv(n, n, L->K, yv, f2);
    for (size_t i = 0; i < n; i++)
      f1[i] += f2[i];
    mhf__dgemv(n, n, L->S, gv, f2);
    for (size_t i = 0; i < n; i++)
      f1[i] += f2[i];
    mhf__dgemv(n, n, P->Minv, f1, f2);
    for (size_t c = 0; c < P->os.ny; c++) {
      size_t i = P->os.dof[c];
      h->y[t * n + i] = yv[i];
      h->a[t * n + i] = -f2[i];
    }
    for (size_t c = 0; c < P->os.nds; c++) {
      size_t j = P->os.dmp[c];
      const double *Lj = m->dampers[j].L;
      double dd = 0, dg = 0, dv = 0;
      for (size_t i = 0; i < n; i++) {
        dd += Lj[i] * yv[i];
        dg += Lj[i] * gv[i];
        dv += Lj[i] * vv[i];
      }
      h->d[t * nd + j] = dd;
      h->f[t * nd + j] = L->k_damper[j] * dd + L->s_damper[j] * dg + L->c_damper[j] * dv;
    }
  }
  long double ein = 0, eall = 0; /* long double: squares of 1e200 must not overflow */
  for (size_t i = 0; i < n; i++)
    for (size_t t = 0; t < N; t++) {
      long double v = (long double)yt[i * N + t] * yt[i * N + t];
      eall += v;
      if (t >= nout)
        ein += v;
    }
  fill_info(P, info, (double)(N - nout) * P->dt, ein, eall);
}

/* free vibration: the loads, the solver (verified for this load), spectra,
 * time */
static int execute_free(const mhf_response_plan *P, const double *y0, const double *v0,
                        mhf__fft *fft, mhf_history *h, mhf_response_info *info,
                        mhf_solver_report *rep, mhf_warnings *warn, mhf_error *err) {
  const mhf_linear *L = P->L;
  const mhf_model *m = L->model;
  size_t n = L->n, N = P->N, nb = P->nb;
  freevib fv;
  fv.beta = fmax(P->w1 > 0 ? P->w1 : 1.0, 20.0 / ((double)N * P->dt));
  double *buf = calloc(10 * n, sizeof(double));
  double complex *spec = mhf__malloc_big(2 * n * nb * sizeof(double complex));
  double *ysamp = NULL;
  mhf_freq_modal *plan = NULL;
  int rc = MHF_OK;
  if (!buf || !spec) {
    rc = nomem_response(P, err);
    goto done;
  }
  fv.y0 = buf, fv.v0 = buf + n, fv.b0 = buf + 2 * n, fv.My0 = buf + 3 * n, fv.a0 = buf + 4 * n;
  double *t1 = buf + 5 * n, *t2 = buf + 6 * n;
  fv.SY = spec;
  fv.SV = spec + n * nb;
  for (size_t i = 0; i < n; i++) {
    fv.y0[i] = y0 ? y0[i] : 0.0;
    fv.v0[i] = v0 ? v0[i] : 0.0;
  }
  mhf__dgemv(n, n, m->M, fv.y0, fv.My0);
  mhf__dgemv(n, n, L->C, fv.y0, t1);
  mhf__dgemv(n, n, m->M, fv.v0, fv.b0);
  for (size_t i = 0; i < n; i++)
    fv.b0[i] += t1[i];
  mhf__dgemv(n, n, L->C, fv.v0, t1);
  mhf__dgemv(n, n, L->K, fv.y0, t2);
  for (size_t i = 0; i < n; i++)
    t1[i] = -(t1[i] + t2[i]);
  mhf__dgemv(n, n, P->Minv, t1, fv.a0);
  if ((rc = mhf_freq_solver_setup(L, P->solver, nb, 0, NULL, P->dw, nb, NULL, 0, fv.b0, fv.My0,
                                  &plan, rep, warn, err)))
    goto done;
  if ((rc = free_spectra(P, &fv, plan, err)))
    goto done;
  ysamp = mhf__malloc_big(3 * n * N * sizeof(double));
  if (!ysamp) {
    rc = nomem_response(P, err);
    goto done;
  }
  free_inverse(P, &fv, fft, ysamp, ysamp + n * N, ysamp + 2 * n * N);
  free_outputs(P, ysamp, ysamp + n * N, ysamp + 2 * n * N, buf + 5 * n, h, info);
done:
  mhf_freq_modal_destroy(plan);
  free(buf);
  free(spec);
  free(ysamp);
  return rc;
}

int mhf_response_execute(const mhf_response_plan *P, const mhf_record *rec, const double *y0,
                         const double *v0, mhf_history **out, mhf_response_info *info,
                         mhf_error *err) {
  *out = NULL;
  const mhf_linear *L = P->L;
  int ground = rec && rec->npts > 0;
  if (ground != P->ground || (ground && (rec->npts != P->npts || rec->dt != P->dt)))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "the response was planned for %s; this one is %zu samples at dt = %.9g",
                         P->ground ? "a ground record of another length or step" : "free vibration",
                         ground ? rec->npts : 0, ground ? rec->dt : 0.0);
  mhf_response_info local;
  mhf_response_info *inf = info ? info : &local;
  memset(inf, 0, sizeof *inf);
  inf->warnings = P->warn;
  inf->solver = P->rep;
  mhf__fft fft;
  memset(&fft, 0, sizeof fft);
  mhf_history *h = mhf_history_create(L->n, L->nd, P->nout, P->dt, err);
  int rc = MHF_OK;
  if (!h || mhf__fft_init(&fft, P->N) != 0 || mark_unrequested(&P->os, h, L->n, L->nd)) {
    rc = nomem_response(P, err);
    goto done;
  }
  if (ground)
    rc = execute_ground(P, rec, &fft, h, inf, err);
  else {
    inf->solver.requested = P->solver;
    rc = execute_free(P, y0, v0, &fft, h, inf, &inf->solver, &inf->warnings, err);
  }
  if (!rc)
    rc = mhf__linear_peaks(L, ground ? rec : NULL, y0, v0, h, err);
  if (!rc) {
    *out = h;
    h = NULL;
  }
done:
  mhf__fft_free(&fft);
  mhf_history_destroy(h);
  return rc;
}

int mhf_linear_response(const mhf_linear *L, const mhf_record *rec, const double *y0,
                        const double *v0, const mhf_response_options *opt, mhf_history **out,
                        mhf_response_info *info, mhf_error *err) {
  *out = NULL;
  if (info)
    memset(info, 0, sizeof *info);
  int ground = rec && rec->npts > 0;
  mhf_error e;
  mhf_error_clear(&e);
  mhf_response_plan *P =
      mhf_response_plan_create(L, ground ? rec->npts : 0, ground ? rec->dt : 0.0, opt, &e);
  if (!P) {
    if (err)
      *err = e;
    return e.code;
  }
  int rc = mhf_response_execute(P, rec, y0, v0, out, info, err);
  mhf_response_plan_destroy(P);
  return rc;
}
