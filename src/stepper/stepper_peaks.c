/* stepper_peaks.c - the continuous peaks of a stepper run (stepper_peaks.h). */
#include "stepper_peaks.h"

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
  if (v > *pk || (isnan(v) && !isnan(*pk))) {
    *pk = v;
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

/* y = A x for column-major A (m x c, leading dimension lda), from +0 */
static void gemv_ld(size_t m, size_t c, const double *A, size_t lda, const double *x, double *y) {
  for (size_t i = 0; i < m; i++)
    y[i] = 0.0;
  for (size_t j = 0; j < c; j++) {
    double xj = x[j];
    if (xj == 0.0)
      continue;
    const double *a = A + j * lda;
    for (size_t i = 0; i < m; i++)
      y[i] += a[i] * xj;
  }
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

/* The physical state of the stepper's coordinates q, v: y (nf), w = [v;
 * PC v; PK v] (3 nf), ky = PK y (nf), the dampers' deformations and rates
 * dl, dr (nd). */
static void state_of(const mhf__peak_track *pt, const mhf_stepper *s, const double *q,
                     const double *v, double *y, double *w, double *ky, double *dl, double *dr) {
  size_t nf = pt->nf, n = pt->n;
  if (pt->Psi) {
    gemv_ld(nf, n, pt->Psi, pt->ld, q, y);
    gemv_ld(3 * nf, n, pt->Psi, pt->ld, v, w); /* [Psi; PC; PK] stacked */
    gemv_ld(nf, n, pt->PK, pt->ld, q, ky);
  } else {
    memcpy(y, q, n * sizeof(double));
    memcpy(w, v, n * sizeof(double));
    gemv_ld(n, n, pt->PC, n, v, w + n);
    gemv_ld(n, n, pt->PK, n, v, w + 2 * n);
    gemv_ld(n, n, pt->PK, n, q, ky);
  }
  for (size_t k = 0; k < pt->nd; k++) {
    const double *L = s->m->dampers[k].L;
    double a = 0.0, b = 0.0;
    for (size_t i = 0; i < n; i++) {
      a += L[i] * q[i];
      b += L[i] * v[i];
    }
    dl[k] = a;
    dr[k] = b;
  }
}

/* the arrays of pt, from p (the count: peaks_count) */
static size_t peaks_count(size_t nf, size_t n, size_t nd, size_t nu, int red) {
  return (red ? 3 * nf * n + nf * nu : 0) /* [Psi; PC; PK], PL */
         + nf + 17 * nf                   /* mr; ys .. c2, aend, Ry .. RL... */
         + 6 * nd + 5 * nu + 2            /* dls .. dre, Rd, Rf; Fs, Fe, Fp, Fa; brk */
         + 3 * n                          /* qa, va, wk */
         + 4 * nf + 4 * nd;               /* the maxima and their times */
}

static void peaks_layout(mhf__peak_track *pt, double *p) {
  size_t nf = pt->nf, nd = pt->nd, nu = pt->nu, n = pt->n;
  double **nfv[] = {&pt->ys,   &pt->ye, &pt->kys, &pt->kye, &pt->fa, &pt->fb,
                    &pt->aend, &pt->Ry, &pt->RC,  &pt->RK,  &pt->RL};
  for (size_t a = 0; a < sizeof nfv / sizeof *nfv; a++)
    *nfv[a] = p, p += nf;
  pt->vs = p, p += 3 * nf;
  pt->ve = p, p += 3 * nf;
  double **ndv[] = {&pt->dls, &pt->drs, &pt->dle, &pt->dre, &pt->Rd, &pt->Rf};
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
  if (!p || !q) {
    free(p);
    free(q);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory (stepper peaks)");
  }
  pt->own = p;
  pt->pk = q;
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
    gemv_ld(nf, nu, pt->PL, nf, pt->Fs, pt->fa);
    if (nu > s->ng)
      gemv_ld(nf, nu, pt->PL, nf, pt->Fe, pt->fb);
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
  double h = s->h, dF = 0.0;
  mhf_peaks *q = pt->pk;
  for (size_t j = 0; j < s->ng; j++) {
    int slid = s->mode[j] == MODE_FIXED, split = s->mode[j] == MODE_SPLIT;
    double wsum = 0.0, pre = 0.0, post = s->Ft[j], th = 0.0;
    if (split) {
      th = s->peak_theta[j];
      pre = th > 0 ? s->force_known[j] / th : 0.0;
      post = th < 1 ? (s->Ft[j] - s->force_known[j]) / (1 - th) : 0.0;
      dF = dmax(dF, fabs(pre - pt->Fa[j]));
    }
    dF = dmax(dF, fabs(post - pt->Fa[j]));
    if (!slid)
      for (size_t a = s->rstart[j]; a < s->rstart[j + 1]; a++)
        wsum += (double)s->rmul[a] * s->cw[s->rmem[a]];
    for (size_t a = s->rstart[j]; a < s->rstart[j + 1]; a++) {
      size_t k = s->rmem[a];
      const mhf_damper *d = &s->m->dampers[k];
      if (s->dir[j] != 0 || slid) /* sliding at the end: its capacity */
        upd(d->count * d->mu * s->N[k], t0 + h, &q->f[k], &q->t_f[k]);
      if (slid || !(wsum > 0))
        continue;
      double sh = s->cw[k] / (fabs(s->beta[k]) * wsum);
      if (split)
        upd(pre * sh, t0 + 0.5 * th * h, &q->f[k], &q->t_f[k]);
      upd(post * sh, t0 + 0.5 * (1 + th) * h, &q->f[k], &q->t_f[k]);
    }
  }
  for (size_t j = s->ng; j < pt->nu; j++) {
    size_t k = s->ubr[j];
    upd(s->f[k], t0 + h, &q->f[k], &q->t_f[k]);
    dF = dmax(dF, dmax(fabs(pt->Fp[j] - pt->Fa[j]), fabs(s->f[k] - pt->Fa[j])));
  }
  pt->DF = dmax(pt->DF, dF);
}

/* min over i of slack_i / R_i (+inf where R_i = 0), slack_i = pk_i - |x_i| */
static double min_ratio(size_t m, const double *pk, const double *x, const double *R, double part) {
  double t = INFINITY;
  for (size_t i = 0; i < m; i++)
    if (R[i] > 0)
      t = dmin(t, (pk[i] - fabs(x[i])) / (part * R[i]));
  return t;
}

/* The anchor at the end of a tracked step, and the gate's thresholds: the
 * slack of every maximum to the quantity's value there, shared among the
 * bounds that move it (an acceleration: a third each to q, v and F). */
static void set_anchor(mhf__peak_track *pt, const mhf_stepper *s) {
  size_t nf = pt->nf, nd = pt->nd, n = pt->n;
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
  double parts = pt->rres ? 4.0 : 3.0;
  double sv = (q->base_shear - fabs(pt->vend)) / parts;
  double thq =
      dmin(min_ratio(nf, q->y, pt->ye, pt->Ry, 1.0), min_ratio(nd, q->d, pt->dle, pt->Rd, 1.0));
  double thk = min_ratio(nf, q->a, pt->aend, pt->RK, parts);
  double thv = min_ratio(nf, q->a, pt->aend, pt->RC, parts);
  for (size_t k = 0; k < nd; k++) /* a viscous damper's force: Rf times the rate's change */
    if (pt->Rf[k] > 0)
      thv = dmin(thv, (q->f[k] - pt->Rf[k] / pt->Rd[k] * fabs(pt->dre[k])) / pt->Rf[k]);
  double thF = min_ratio(nf, q->a, pt->aend, pt->RL, parts);
  double thg = INFINITY;
  if (pt->rres) {
    double rv = 0.0;
    for (size_t i = 0; i < nf; i++) {
      rv += pt->mr[i] * pt->rres[i];
      double ri = fabs(pt->rres[i]);
      if (ri > 0)
        thg = dmin(thg, (q->a[i] - fabs(pt->aend[i])) / (parts * ri));
    }
    if (rv != 0)
      thg = dmin(thg, sv / fabs(rv));
  }
  pt->thg = MHF__PEAK_GATE_SHARE * thg;
  if (pt->RVk > 0)
    thk = dmin(thk, sv / pt->RVk);
  if (pt->RVc > 0)
    thv = dmin(thv, sv / pt->RVc);
  if (pt->RVl > 0)
    thF = dmin(thF, sv / pt->RVl);
  pt->thq = MHF__PEAK_GATE_SHARE * thq;
  pt->thk = MHF__PEAK_GATE_SHARE * thk;
  pt->thv = MHF__PEAK_GATE_SHARE * thv;
  pt->thF = MHF__PEAK_GATE_SHARE * thF;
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
  if (pt->gate && pt->Dq < pt->thq && pt->Dk < pt->thk && pt->Dv < pt->thv && pt->DF < pt->thF &&
      pt->Dg < pt->thg) {
    for (size_t j = s->ng; j < pt->nu; j++)
      pt->Fp[j] = s->f[s->ubr[j]];
    pt->start_ok = 0;
    return;
  }
  if (!pt->start_ok)
    state_of(pt, s, s->y1, s->v1, pt->ys, pt->vs, pt->kys, pt->dls, pt->drs);
  state_of(pt, s, s->y, s->v, pt->ye, pt->ve, pt->kye, pt->dle, pt->dre);
  for (size_t i = 0; i < nf; i++)
    rate_peak(pt->ys[i], pt->vs[i], pt->ye[i], pt->ve[i], h, t0, &q->y[i], &q->t_y[i]);
  for (size_t k = 0; k < pt->nd; k++) {
    rate_peak(pt->dls[k], pt->drs[k], pt->dle[k], pt->dre[k], h, t0, &q->d[k], &q->t_d[k]);
    const mhf_damper *d = &s->m->dampers[k];
    if (d->law == MHF_LAW_VISCOUS) /* its rate is linear over the step */
      upd(d->count * d->gain * pt->dre[k], t0 + h, &q->f[k], &q->t_f[k]);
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
  free(pt->own);
  free(pt->pk);
  pt->own = NULL;
  pt->pk = NULL;
}
