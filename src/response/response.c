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
      double xi = 1.0 / (w + sg * mm * ws), x2 = xi * xi, t1 = x2 * xi, t2 = t1 * xi,
             t3 = t2 * xi, t4 = t3 * xi;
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

static int outsel_make(outsel *o, const mhf_response_request *req, size_t n, size_t nd,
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

/* What the ground spectra need. Channels, each nb bins: Y of the DOFs
 * (ny), deformations (nds), absolute accelerations (ny), forces (nds). */
typedef struct ground {
  mhf_linear *L;
  const mhf_model *m;
  const outsel *o;
  size_t n, nb;
  double dt, dw, ws;
  int mex;
  const double complex *X; /* FFT of the record */
  const double *qK, *qC, *qS;
  double complex *spec;
} ground_ctx;

/* ---- the direct solver: E10 factored at every exact frequency ---- */
static int ground_direct(const ground_ctx *g, mhf_error *err) {
  size_t n = g->n, nb = g->nb, ny = g->o->ny, nds = g->o->nds;
  const mhf_model *m = g->m;
  mhf_linear *L = g->L;
  double complex *Yv = malloc(5 * n * sizeof(double complex));
  double xs[2 * 8 + 2], s2s[2 * 8 + 2];
  if (!Yv)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  acc a = {Yv + n, Yv + 2 * n, Yv + 3 * n, Yv + 4 * n};
  double complex *SY = g->spec, *SD = SY + ny * nb, *SA = SD + nds * nb, *SF = SA + ny * nb;
  int rc = MHF_OK;
  for (size_t k = 0; k < nb; k++) {
    double w = (double)k * g->dw;
    int nyq = (k == nb - 1);
    double P[5], Q[5];
    size_t ne = bin_terms(w, g->ws, g->dt, g->mex, nyq, xs, s2s, P, Q);
    memset(a.Y, 0, 4 * n * sizeof(double complex));
    for (size_t t = 0; t < ne; t++) {
      double x = xs[t];
      if (nyq && t == 1) { /* -w: the conjugate of the principal term */
        for (size_t i = 0; i < n; i++)
          Yv[i] = conj(Yv[i]);
      } else if ((rc = mhf_linear_ground(L, x, Yv, err)))
        goto done;
      add_exact(&a, n, s2s[t], x, Yv, m->r);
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
      SY[c * nb + k] = a.Y[i] * Ak;
      SA[c * nb + k] = a.A[i] * Ak;
    }
    for (size_t c = 0; c < nds; c++) {
      size_t j = g->o->dmp[c];
      const double *Lj = m->dampers[j].L;
      double complex dY = 0, dYs = 0, dYx = 0;
      for (size_t i = 0; i < n; i++) {
        dY += Lj[i] * a.Y[i];
        dYs += Lj[i] * a.Ys[i];
        dYx += Lj[i] * a.Yx[i];
      }
      SD[c * nb + k] = dY * Ak;
      SF[c * nb + k] = I * (L->s_damper[j] * dYs + L->c_damper[j] * dYx) * Ak;
    }
  }
done:
  free(Yv);
  return rc;
}

/* ---- the modal solver: the same sums in modal coordinates ---- */
static int ground_modal(const ground_ctx *g, const mhf_freq_modal *p, mhf_error *err) {
  size_t n = g->n, nb = g->nb, ny = g->o->ny, nds = g->o->nds, nyd = ny + nds, nm = p->nm;
  const mhf_model *m = g->m;
  mhf_linear *L = g->L;
  int visc = 0;
  for (size_t c = 0; c < nds; c++)
    if (L->c_damper[g->o->dmp[c]] != 0)
      visc = 1;
  /* blocks of bins: the sums of a block stay in cache for small models and
   * the ZGEMMs keep at least 256 rows for large ones */
  size_t nbk = MODAL_CACHE_ENTRIES / nm;
  if (nbk < 256)
    nbk = 256;
  if (nbk > nb)
    nbk = nb;
  size_t ncolmax = nyd > nds ? nyd : nds;
  /* rows: [DOFs; deformations] (nyd x n), s_j L_j and c_j L_j (nds x n) */
  double *R = calloc((nyd + 2 * nds) * n + 4 * (nyd + 2 * nds), sizeof(double));
  double complex *Pm = malloc(nm * (nyd + nds) * sizeof(double complex));
  double complex *G = mhf__malloc_big(6 * nm * nbk * sizeof(double complex));
  double complex *T = malloc(nbk * (ncolmax ? ncolmax : 1) * sizeof(double complex));
  double complex *h = malloc((nm + n) * sizeof(double complex));
  double *bs = malloc(nbk * 11 * sizeof(double));
  int rc = MHF_OK;
  if (!R || !Pm || !G || !T || !h || !bs) {
    rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                       "out of memory for the modal response (%zu modes, %zu outputs)", nm, nyd);
    goto done;
  }
  double *R1 = R + nyd * n, *R2 = R1 + nds * n;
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
  double complex *Pyd = Pm, *P2 = Pm + nm * nyd; /* R1's rows need no projection */
  mhf_freq_modal_project(p, R, nyd, Pyd);
  if (visc)
    mhf_freq_modal_project(p, R2, nds, P2);
  /* the high-frequency vectors r, qK, qC, qS through every row set */
  double *hv = R2 + nds * n; /* 4 x (nyd + 2 nds) */
  size_t nrow = nyd + 2 * nds;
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
  const double *hr = hv, *hK = hv + nrow, *hC = hv + 2 * nrow, *hS = hv + 3 * nrow;
  double complex *y0 = h + nm;
  double complex *SY = g->spec, *SA = SY + nyd * nb, *SF = SA + ny * nb; /* SD follows SY */
  size_t kn = nb - 1;
  double xs[2 * 8 + 2], s2s[2 * 8 + 2];

  for (size_t k0 = 0; k0 < nb; k0 += nbk) {
    size_t nk = nb - k0 < nbk ? nb - k0 : nbk;
    /* sums of s2 {1, x, x^2} beta h(|x|) A(k): plus (x > 0) and minus
     * (x < 0, with conj(A(k)) so that conjugating the product gives A(k));
     * the sums weighted by sgn(x) are the plus ones and minus the minus
     * ones, and x-weighted ones are needed for viscous dampers only */
    int nset = visc ? 3 : 2;
    memset(G, 0, 2 * (size_t)nset * nm * nk * sizeof(double complex));
    double complex *Gp0 = G, *Gp3 = G + nm * nk, *Gp2 = visc ? G + 2 * nm * nk : NULL;
    double complex *Gn0 = G + (size_t)nset * nm * nk, *Gn3 = Gn0 + nm * nk,
                   *Gn2 = visc ? Gn0 + 2 * nm * nk : NULL;
    size_t qa = nk, qb = 0; /* rows with minus terms */
    for (size_t q = 0; q < nk; q++) {
      size_t k = k0 + q;
      double w = (double)k * g->dw;
      double *b = bs + q * 11; /* P[1..4], Q[1..4], sum s2 */
      double P[5], Q[5];
      size_t ne = bin_terms(w, g->ws, g->dt, g->mex, k == kn, xs, s2s, P, Q);
      double s2sum = 0;
      for (size_t t = 0; t < ne; t++)
        s2sum += s2s[t];
      for (int pp = 1; pp <= 4; pp++) {
        b[pp - 1] = P[pp];
        b[3 + pp] = Q[pp];
      }
      b[8] = s2sum;
      if (k == 0)
        continue; /* solved directly below */
      double complex Ak = g->X[k];
      for (size_t t = 0; t < ne; t++) {
        double x = xs[t], ax = fabs(x);
        if ((rc = mhf_freq_modal_inverse(p, ax, h, err)))
          goto done;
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
          if (q < qa)
            qa = q;
          if (q + 1 > qb)
            qb = q + 1;
        }
      }
    }
    /* back to the outputs: spectra rows k0 .. k0 + nk of each channel */
    /* the hysteretic forces' rows are s_j times the deformations' (R1 =
     * diag(s) R_d): j s_j times their product, not a product of their own
     * (a quarter of the flops with a damper per DOF); the viscous rows
     * (c_j L_j, weighted by x) need theirs */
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
    if (qb > qa) {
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
     * expansion, as in ground_direct */
    for (size_t q = 0; q < nk; q++) {
      size_t k = k0 + q;
      const double *b = bs + q * 11;
      double complex Ak = g->X[k];
      if (k == 0) {
        if ((rc = mhf_linear_ground(L, 0.0, y0, err)))
          goto done;
        for (size_t c = 0; c < nyd; c++) {
          double complex s = 0;
          for (size_t l = 0; l < n; l++)
            s += R[c + l * nyd] * y0[l];
          SY[c * nb] = s * Ak;
        }
        for (size_t c = 0; c < ny; c++)
          SA[c * nb] = hr[c] * Ak;
        for (size_t c = 0; c < nds; c++)
          SF[c * nb] = 0;
        continue;
      }
      double P1s = b[0], P2s = b[1], P3s = b[2], P4s = b[3];
      double Q2s = b[5], Q3s = b[6], Q4s = b[7];
      for (size_t c = 0; c < nyd; c++)
        SY[c * nb + k] +=
            (hr[c] * P2s + hK[c] * P4s + I * (hC[c] * P3s + hS[c] * Q4s)) * Ak;
      for (size_t c = 0; c < ny; c++)
        SA[c * nb + k] +=
            (b[8] * hr[c] - (hK[c] * P2s + I * (hC[c] * P1s + hS[c] * Q2s))) * Ak;
      for (size_t c = 0; c < nds; c++) {
        size_t i1 = nyd + c, i2 = nyd + nds + c;
        double complex ys = hr[i1] * Q2s + hK[i1] * Q4s + I * (hC[i1] * Q3s + hS[i1] * P4s);
        double complex yx = hr[i2] * P1s + hK[i2] * P3s + I * (hC[i2] * P2s + hS[i2] * Q3s);
        SF[c * nb + k] += I * (ys + yx) * Ak;
      }
    }
  }
done:
  free(R);
  free(Pm);
  free(G);
  free(T);
  free(h);
  free(bs);
  return rc;
}

int mhf_linear_response(mhf_linear *L, const mhf_record *rec, const double *y0, const double *v0,
                        const mhf_response_options *opt, mhf_history **out,
                        mhf_response_info *info, mhf_error *err) {
  return mhf_linear_response_request(L, rec, y0, v0, opt, NULL, out, info, NULL, err);
}

int mhf_linear_response_request(mhf_linear *L, const mhf_record *rec, const double *y0,
                                const double *v0, const mhf_response_options *opt,
                                const mhf_response_request *req, mhf_history **out,
                                mhf_response_info *info, mhf_solver_report *rep,
                                mhf_error *err) {
  *out = NULL;
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd;
  int ground = rec && rec->npts > 0;
  mhf_response_options o = {0, -1, 0};
  if (opt)
    o = *opt;
  mhf_solver solver = req ? req->solver : MHF_SOLVER_AUTO;
  if (rep) {
    memset(rep, 0, sizeof *rep);
    rep->requested = solver;
    rep->used = MHF_SOLVER_DIRECT;
  }
  double dt = ground ? rec->dt : (o.dt > 0 ? o.dt : mhf_default_free_dt(L));
  double D = o.duration > 0 ? o.duration : mhf_default_duration(L, rec);
  if (!(dt > 0) || !isfinite(dt))
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the time step must be positive");
  double nout_d = floor(D / dt + 1e-9) + 1;
  if (nout_d > (double)NFFT_MAX)
    return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                         "duration / dt = %.3g samples is more than the %zu supported", nout_d,
                         NFFT_MAX);
  size_t nout = (size_t)nout_d;
  double w1 = 0, wsig = 0;
  double sig = sigma_min(L, &w1, &wsig);
  double T1 = w1 > 0 ? 2 * M_PI / w1 : D;
  size_t nsig = ground ? (rec->npts > nout ? rec->npts : nout) : nout;
  /* the longest padding the FFT allows: a mode that does not decay by 1/e
   * over it is not padded for (the full length would cost minutes for a
   * wrap-around error of the same order: a mode left undamped by rounding
   * only, at the nodes of every damper, asks for 1e34 s) */
  double pad_max = ((double)NFFT_MAX - (double)nsig) * dt;
  double pad;
  if (o.pad >= 0)
    pad = o.pad;
  else if (sig > 0 && sig * pad_max >= 1.0)
    pad = 1.25 * log(1.0 / PAD_DECAY) / sig; /* decay after + precursor before */
  else {
    pad = fmax(10 * T1, D);
    if (sig > 0)
      mhf_warnings_add(&L->warnings,
                       "the least damped mode (%.6g Hz, damping ratio %.3g) does not decay "
                       "within the longest zero padding (%.6g s): not padded for; see "
                       "padding_energy_fraction for the wrap-around error",
                       wsig / (2 * M_PI), sig / wsig, pad_max);
    else if (wsig > 0)
      mhf_warnings_add(&L->warnings,
                       "the mode at %.6g Hz is undamped: zero padding cannot absorb its "
                       "response; see padding_energy_fraction for the wrap-around error",
                       wsig / (2 * M_PI));
    else
      mhf_warnings_add(&L->warnings,
                       "no mode is damped: zero padding cannot absorb the response; see "
                       "padding_energy_fraction for the wrap-around error");
  }
  double nreq = (double)nsig + ceil(pad / dt);
  if (nreq > (double)NFFT_MAX) {
    double cap = (double)NFFT_MAX - (double)nsig;
    if (cap < 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the record is too long for the FFT");
    mhf_warnings_add(&L->warnings, "zero padding capped at %.6g s (asked for %.6g s)", cap * dt,
                     pad);
    nreq = (double)NFFT_MAX;
  }
  size_t N = mhf__fft_good_size((size_t)nreq);
  if (N > NFFT_MAX * 2)
    N = NFFT_MAX;
  size_t nb = N / 2 + 1;

  outsel os;
  int rc = outsel_make(&os, req, n, nd, err);
  if (rc) {
    outsel_free(&os);
    return rc;
  }
  if (ground && (rc = outsel_twins(&os, L, m, n, err))) {
    outsel_free(&os);
    return rc;
  }
  const size_t *twin = os.twin, *tmul = os.tmul, ntwin = os.ntwin;
  size_t ny = os.ny, nds = os.nds;
  size_t nch = ground ? 2 * ny + 2 * nds : 2 * n;

  mhf__fft fft;
  memset(&fft, 0, sizeof fft);
  double complex *spec = NULL, *Yv = NULL;
  double *qK = NULL, *Minv = NULL, *ysamp = NULL, *fv = NULL, *x2 = NULL;
  mhf_history *h = NULL;
  mhf_freq_modal *plan = NULL;
  if (mhf__fft_init(&fft, N) != 0)
    goto nomem;
  spec = mhf__malloc_big(nch * nb * sizeof(double complex));
  Yv = malloc(n * sizeof(double complex));
  qK = malloc(4 * n * sizeof(double));
  Minv = malloc(n * n * sizeof(double));
  h = mhf_history_create(n, nd, nout, dt, err);
  if (!spec || !Yv || !qK || !Minv || !h)
    goto nomem;
  double *qC = qK + n, *qS = qK + 2 * n, *tv = qK + 3 * n;
  /* M^{-1} (for the high-frequency expansion and free-vibration equilibrium) */
  memset(Minv, 0, n * n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    Minv[i + i * n] = 1.0;
  int spd = mhf__solve_spd(m->M, n, Minv, n);
  if (spd != 0) { /* MHF__LA_NOMEM: its workspace could not be allocated */
    rc = spd == MHF__LA_NOMEM
             ? mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory inverting M")
             : mhf_error_set(err, MHF_EINPUT, NULL, 0, 0,
                             "the mass matrix is not positive definite");
    goto done;
  }
  mhf__dgemv(n, n, L->K, m->r, tv);
  mhf__dgemv(n, n, Minv, tv, qK);
  mhf__dgemv(n, n, L->C, m->r, tv);
  mhf__dgemv(n, n, Minv, tv, qC);
  mhf__dgemv(n, n, L->S, m->r, tv);
  mhf__dgemv(n, n, Minv, tv, qS);
  double dw = 2 * M_PI / ((double)N * dt), ws = 2 * M_PI / dt;
  /* columns nobody asked for are NaN: not computed, and visibly so */
  if (ny < n || nds + ntwin < nd) {
    char *want = calloc(n + nd + 1, 1);
    if (!want)
      goto nomem;
    for (size_t c = 0; c < ny; c++)
      want[os.dof[c]] = 1;
    for (size_t c = 0; c < nds; c++)
      want[n + os.dmp[c]] = 1;
    for (size_t t = 0; t < ntwin; t++)
      want[n + twin[2 * t]] = 1;
    for (size_t t = 0; t < nout; t++) {
      for (size_t i = 0; i < n; i++)
        if (!want[i])
          h->y[t * n + i] = h->a[t * n + i] = NAN;
      for (size_t j = 0; j < nd; j++)
        if (!want[n + j])
          h->d[t * nd + j] = h->f[t * nd + j] = NAN;
    }
    free(want);
  }

  if (ground) {
    /* the high-frequency expansion of the aliases needs them well above
     * every mode; otherwise solve the nearest ones exactly */
    double wmax = omega_max(L);
    /* clamped before the conversion: a huge wmax / ws would overflow int */
    double mexf = wmax < ws / 20 ? 0.0 : fmin(ceil(4 * wmax / ws), 8.0);
    int mex = (int)mexf;
    /* the solver: every exact alias is one more solve; the modal one is
     * also verified at two alias frequencies when there are any */
    size_t nsolve = nb * (size_t)(1 + 2 * mex);
    double extra[2] = {ws - wmax * 0.5, ws + 0.25 * ws};
    if ((rc = mhf_freq_solver_setup(L, solver, nsolve, NULL, dw, nb, extra, mex > 0 ? 2 : 0,
                                    NULL, NULL, &plan, rep, err)))
      goto done;
    memset(fft.x, 0, N * sizeof(double));
    for (size_t k = 0; k < rec->npts; k++)
      fft.x[k] = rec->a[k];
    mhf__fft_forward(&fft);
    ground_ctx g = {L, m, &os, n, nb, dt, dw, ws, mex, fft.X, qK, qC, qS, spec};
    rc = plan ? ground_modal(&g, plan, err) : ground_direct(&g, err);
    if (rc)
      goto done;
    /* force beyond j sgn(W) s + j W c (braces, causal model): linear.h */
    for (size_t c = 0; c < os.nds; c++)
      for (size_t k = 0; k < nb; k++)
        spec[(2 * os.ny + os.nds + c) * nb + k] +=
            mhf_linear_force_extra(L, os.dmp[c], (double)k * dw) * spec[(os.ny + c) * nb + k];
  } else {
    /* free vibration: load M v0 + C y0 + jW M y0; the jumps of y, y' and
     * y'' at t = 0 are carried by r(t) = (y0 + c1 t + c2 t^2 / 2) e^{-bt}
     * (r(0) = y0, r'(0) = v0, r''(0) = a0) and r_v(t) = (v0 + (a0 + b v0) t)
     * e^{-bt}, removed before the FFT and added back after, so that the
     * remainders fall off like W^-4 and W^-3 and barely alias. a0 is the
     * viscous-elastic initial acceleration -M^{-1}(C v0 + K y0): the
     * hysteretic force of a jump is log-singular at t = 0+ and stays in the
     * remainder. */
    double beta = fmax(w1 > 0 ? w1 : 1.0, 20.0 / ((double)N * dt));
    fv = calloc(10 * n, sizeof(double));
    if (!fv)
      goto nomem;
    double *y0v = fv, *v0v = fv + n, *b0 = fv + 2 * n, *My0 = fv + 3 * n, *Cy0 = fv + 4 * n;
    double *yv = fv + 5 * n, *vv = fv + 6 * n, *gv = fv + 7 * n, *f2 = fv + 8 * n;
    for (size_t i = 0; i < n; i++) {
      y0v[i] = y0 ? y0[i] : 0.0;
      v0v[i] = v0 ? v0[i] : 0.0;
    }
    mhf__dgemv(n, n, m->M, y0v, My0);
    mhf__dgemv(n, n, L->C, y0v, Cy0);
    mhf__dgemv(n, n, m->M, v0v, b0);
    for (size_t i = 0; i < n; i++)
      b0[i] += Cy0[i];
    double *a0v = fv + 9 * n;
    mhf__dgemv(n, n, L->C, v0v, yv);
    mhf__dgemv(n, n, L->K, y0v, vv);
    for (size_t i = 0; i < n; i++)
      yv[i] = -(yv[i] + vv[i]);
    mhf__dgemv(n, n, Minv, yv, a0v);
    if ((rc = mhf_freq_solver_setup(L, solver, nb, NULL, dw, nb, NULL, 0, b0, My0, &plan, rep,
                                    err)))
      goto done;
    double complex *SY = spec, *SV = spec + n * nb;
    double complex *Yb = NULL, *Gb = NULL, *Pt = NULL, *be = NULL;
    size_t nm = plan ? plan->nm : 0, nbk = nb;
    if (plan) {
      nbk = MODAL_BLOCK_ENTRIES / nm;
      nbk = nbk < 16 ? 16 : nbk > nb ? nb : nbk;
      Yb = malloc(n * nbk * sizeof(double complex));
      Gb = malloc(nm * nbk * sizeof(double complex));
      Pt = malloc(nm * n * sizeof(double complex));
      be = malloc(2 * nm * sizeof(double complex));
      if (!Yb || !Gb || !Pt || !be) {
        free(Yb);
        free(Gb);
        free(Pt);
        free(be);
        goto nomem;
      }
      for (size_t i = 0; i < n; i++)
        for (size_t r = 0; r < nm; r++)
          Pt[r + i * nm] = plan->Psi[i + r * n];
      mhf_freq_modal_load(plan, b0, be);
      mhf_freq_modal_load(plan, My0, be + nm);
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
            Yv[i] = b0[i] + I * w * My0[i];
          if ((rc = mhf_linear_solve(L, w, Yv, 1, err)))
            break;
        }
        double complex z = beta + I * w;
        for (size_t i = 0; i < n; i++) {
          double c1 = v0v[i] + beta * y0v[i];
          double c2 = a0v[i] + 2 * beta * v0v[i] + beta * beta * y0v[i];
          double complex R = y0v[i] / z + c1 / (z * z) + c2 / (z * z * z);
          double complex Rv = v0v[i] / z + (a0v[i] + beta * v0v[i]) / (z * z);
          double complex V = I * w * Yv[i] - y0v[i];
          SY[i * nb + k] = (Yv[i] - R) / dt;
          SV[i * nb + k] = (V - Rv) / dt;
        }
      }
    }
    free(Yb);
    free(Gb);
    free(Pt);
    free(be);
    if (rc)
      goto done;
    /* back to time: y and v on the whole buffer */
    ysamp = mhf__malloc_big(3 * n * N * sizeof(double));
    if (!ysamp)
      goto nomem;
    double *yt = ysamp, *vt = ysamp + n * N, *gt = ysamp + 2 * n * N;
    for (size_t i = 0; i < n; i++) {
      for (int pass = 0; pass < 2; pass++) {
        double complex *S = pass ? SV : SY;
        double *dst = pass ? vt : yt;
        memcpy(fft.X, S + i * nb, nb * sizeof(double complex));
        mhf__fft_inverse(&fft);
        for (size_t t = 0; t < N; t++) {
          double tt = (double)t * dt, e = exp(-beta * tt);
          double c1 = v0v[i] + beta * y0v[i];
          double c2 = a0v[i] + 2 * beta * v0v[i] + beta * beta * y0v[i];
          double add = pass ? (v0v[i] + (a0v[i] + beta * v0v[i]) * tt) * e
                            : (y0v[i] + c1 * tt + 0.5 * c2 * tt * tt) * e;
          dst[i * N + t] = fft.x[t] / (double)N + add;
        }
      }
      /* Hilbert-type transform j sgn(W) Y of the sampled displacement */
      memcpy(fft.x, yt + i * N, N * sizeof(double));
      mhf__fft_forward(&fft);
      fft.X[0] = 0;
      fft.X[nb - 1] = 0;
      for (size_t k = 1; k + 1 < nb; k++)
        fft.X[k] *= I;
      mhf__fft_inverse(&fft);
      for (size_t t = 0; t < N; t++)
        gt[i * N + t] = fft.x[t] / (double)N;
    }
    /* outputs on the window; a = -M^{-1} (C v + K y + S g) */
    double *f1 = My0; /* reused: My0 and Cy0 are no longer needed */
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
      mhf__dgemv(n, n, Minv, f1, f2);
      for (size_t c = 0; c < ny; c++) {
        size_t i = os.dof[c];
        h->y[t * n + i] = yv[i];
        h->a[t * n + i] = -f2[i];
      }
      for (size_t c = 0; c < nds; c++) {
        size_t j = os.dmp[c];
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
    /* every DOF is computed here, so the energy is over all of them */
    /* long double: the squares of a large but finite response (1e200) must
     * not overflow the energy estimate */
    long double ein = 0, eall = 0;
    for (size_t i = 0; i < n; i++)
      for (size_t t = 0; t < N; t++) {
        long double v = (long double)yt[i * N + t] * yt[i * N + t];
        eall += v;
        if (t >= nout)
          ein += v;
      }
    if (info) {
      info->duration = D;
      info->pad_s = (double)(N - nout) * dt;
      info->padding_energy_fraction = eall > 0 ? (double)(ein / eall) : 0.0;
      info->nfft = N;
      info->dt = dt;
    }
    goto finish;
  }

  /* ground: every channel back to time; the padding energy is that of the
   * displacements asked for (of the deformations when no DOF is) */
  {
    long double ein = 0, eall = 0; /* see above */
    size_t nyd = ny + nds;
    /* channels two at a time in one complex transform, within a kind (y,
     * d, a, f: numbers of one size, so that each channel's extra rounding
     * is of its own size) */
    x2 = malloc(N * sizeof(double));
    if (!x2)
      goto nomem;
    for (size_t c = 0; c < nch;) {
      size_t kend = c < ny ? ny : c < nyd ? nyd : c < nyd + ny ? nyd + ny : nch;
      size_t cnt = c + 1 < kend ? 2 : 1;
      if (cnt == 2) {
        mhf__fft_inverse_pair(&fft, spec + c * nb, spec + (c + 1) * nb, fft.x, x2);
      } else {
        memcpy(fft.X, spec + c * nb, nb * sizeof(double complex));
        fft.X[0] = creal(fft.X[0]);
        fft.X[nb - 1] = creal(fft.X[nb - 1]);
        mhf__fft_inverse(&fft);
      }
      for (size_t e = 0; e < cnt; e++, c++) {
        const double *xc = e ? x2 : fft.x;
        double inv = 1.0 / (double)N;
        double *dst;
        size_t stride, off;
        if ((ny > 0 && c < ny) || (ny == 0 && c < nds)) {
          long double wt = ny > 0 || !tmul ? 1 : (long double)tmul[c]; /* (twins) */
          for (size_t t = 0; t < N; t++) {
            long double v = (long double)xc[t] * inv;
            eall += wt * v * v;
            if (t >= nout)
              ein += wt * v * v;
          }
        }
        if (c < ny)
          dst = h->y, stride = n, off = os.dof[c];
        else if (c < nyd)
          dst = h->d, stride = nd, off = os.dmp[c - ny];
        else if (c < nyd + ny)
          dst = h->a, stride = n, off = os.dof[c - nyd];
        else
          dst = h->f, stride = nd, off = os.dmp[c - nyd - ny];
        for (size_t t = 0; t < nout; t++)
          dst[t * stride + off] = xc[t] * inv;
      }
    }
    for (size_t t = 0; t < ntwin; t++) /* the twins' columns */
      for (size_t k = 0; k < nout; k++) {
        h->d[k * nd + twin[2 * t]] = h->d[k * nd + twin[2 * t + 1]];
        h->f[k * nd + twin[2 * t]] = h->f[k * nd + twin[2 * t + 1]];
      }
    if (info) {
      info->duration = D;
      info->pad_s = (double)(N - nsig) * dt;
      info->padding_energy_fraction = eall > 0 ? (double)(ein / eall) : 0.0;
      info->nfft = N;
      info->dt = dt;
    }
  }
finish:
  *out = h;
  h = NULL;
  rc = MHF_OK;
  goto done;
nomem:
  rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                     "out of memory for the FFT response (%zu bins, %zu channels)", nb, nch);
done:
  mhf__fft_free(&fft);
  mhf_freq_modal_destroy(plan);
  outsel_free(&os);
  free(spec);
  free(Yv);
  free(qK);
  free(Minv);
  free(ysamp);
  free(x2);
  free(fv);
  mhf_history_destroy(h);
  return rc;
}
