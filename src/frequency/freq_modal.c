/* freq_modal.c - the equivalent linear system (E10) at many frequencies
 * through one eigendecomposition (MODEL.md 3; see mhf/freq_modal.h).
 *
 * Everything is done in mass-normalised coordinates y = U^-1 q, M = U^T U
 * (U = diag(sqrt(m_i)) for a lumped mass), where the pencil (K + jS, M)
 * becomes the complex symmetric matrix At = U^-T (K + jS) U^-1.
 *
 * The limits, and why:
 * - MHF_MODAL_DEFECT_MAX 1e-10: the modal sum uses X^T B in place of X^-1;
 *   a defect d of X^T B X = I costs a relative error of about d (times the
 *   spread of the modal loads), so 1e-10 leaves two orders below the 1e-8
 *   agreement asked of the solver. Separated eigenvalues give ~ n eps
 *   (1e-13 - 1e-11 at n = 1000); near-repeated ones give eps / gap, and
 *   exactly repeated eigenvalues O(1), until such pairs are made orthogonal
 *   (orthonormalise_near below, whose error estimate near_error has the
 *   same limit).
 * - MHF_MODAL_CONDITION_MAX 1e6: eigenvalue errors are eps times the
 *   condition number; near a resonance they are divided by the half-power
 *   bandwidth, so beyond 1e6 the 1e-8 agreement cannot be expected. A
 *   defective pencil has an infinite condition (x^T B x = 0). A nearly
 *   defective pair costs the modal sum more, about kappa^2 eps (COND_VERIFY
 *   below), which the verification against the direct solve catches.
 * - MHF_MODAL_CLASSICAL_TOL 1e-10: the off-diagonal c_rs that the classical
 *   form drops changes the response by about c_rs^2 / (c_r c_s) at the
 *   resonance of the pair, so the pairwise ratio 1e-10 is far below 1e-8.
 * - SINGULAR_TOL 1e-13: as the direct solver's reciprocal condition limit,
 *   a modal denominator this small relative to its scale means an
 *   undamped natural frequency sits on the frequency.
 * - MHF_MODAL_VERIFY_TOL 1e-8: the agreement asked of the modal solver.
 */
#include "mhf/freq_modal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/cmplx.h"
#include "freq_modal_impl.h"
#include "base/la.h"
#include "base/util.h"
#include "linear/linear_impl.h"

#define SINGULAR_TOL 1e-13
/* frequencies verified against the direct solve: near the two lowest and
 * the highest mode, three spread ones, and up to four the caller adds;
 * from SAMPLE_LARGE_N DOFs, where each check is an O(n^3) factorisation
 * (1.5 % of the modal path at n = 1000), the first three only: the
 * extreme resonances, where a poor basis shows first */
#define SAMPLE_MAX 6
#define SAMPLE_LARGE_N 300
#define SAMPLE_LARGE 3
/* and near the worst-conditioned mode, when its condition is above this:
 * a nearly defective pair of condition kappa costs the modal sum about
 * kappa^2 eps relative (1.4e-10 at kappa = 707, 3e-7 at 2.2e4, measured).
 * In the cases tried that error showed at every sampled frequency, the
 * pair's resonance among them or not; checking there too is a precaution
 * (one factorisation) */
#define COND_VERIFY 1e2
#define EXTRA_MAX 4
/* complex entries of one block of modal factors: bounds the workspace of
 * mhf_freq_modal_ground to 4 MB whatever the number of frequencies, or to
 * BLOCK_BINS_MIN bins for large models: each ZGEMM packs all of Psi
 * again (at n = 1000, blocks of 262 bins: 3 % slower than 512) */
#define BLOCK_ENTRIES ((size_t)1 << 18)
#define BLOCK_BINS_MIN ((size_t)512)
/* outputs and modes from which the large product is done by the 3M method */
#define THREE_M_MIN ((size_t)400)
/* OpenBLAS runs a GEMM of m n k <= 2^18 on one thread (its default
 * GEMM_MULTITHREAD_THRESHOLD, 4 x 65536) and threads larger ones. Below
 * about 2^25 multiply-adds in all, threads cost more than they save
 * (bench/README.md), so such products go in blocks of at most 2^18. */
#define GEMM_SERIAL_MNK ((size_t)1 << 18)
#define GEMM_THREADED_MIN ((size_t)1 << 25)
/* up to this many outputs and modes the product is small_product's own
 * loop, faster than the DGEMM there (its calls, packing and zeroing of Y
 * cost as much as the arithmetic); from 40 the ZGEMM is faster
 * (docs/linear.md, bench/README.md) */
#define SMALL_PRODUCT_MAX ((size_t)32)

typedef struct impl {
  double *ud;   /* n: sqrt(M_ii) when M is diagonal, else NULL */
  double *U;    /* n x n Cholesky factor when M is not diagonal, else NULL */
  double *absp; /* nm: |pole_r|, the scale of the singularity test */
  double wnear; /* the frequency of the mode of near_error (0: none), verified */
  double wcond; /* that of the worst-conditioned mode when above COND_VERIFY (else 0) */
} impl;

void mhf_freq_modal_destroy(mhf_freq_modal *p) {
  if (!p)
    return;
  impl *im = p->impl;
  if (im) {
    free(im->ud);
    free(im->U);
    free(im->absp);
    free(im);
  }
  free(p->pole);
  free(p->c);
  free(p->Psi);
  free(p->beta);
  free(p);
}

/* A := U^-T A U^-1 (A symmetric, n x n) */
static int to_mass(const impl *im, size_t n, double *A) {
  if (im->ud) {
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++)
        A[i + j * n] /= im->ud[i] * im->ud[j];
    return 0;
  }
  return mhf__sygst_upper(A, im->U, n);
}

static int any_nonzero(const double *A, size_t len) {
  for (size_t k = 0; k < len; k++)
    if (A[k] != 0.0)
      return 1;
  return 0;
}

/* ||x|| ||t|| / |x^T t| (infinite when x^T t = 0), x^T t in *s */
static double condition_of(const double complex *x, const double complex *t, size_t len,
                           double complex *s) {
  double complex p = 0;
  double nx = 0, nt = 0;
  for (size_t i = 0; i < len; i++) {
    p += x[i] * t[i];
    nx += creal(x[i]) * creal(x[i]) + cimag(x[i]) * cimag(x[i]);
    nt += creal(t[i]) * creal(t[i]) + cimag(t[i]) * cimag(t[i]);
  }
  *s = p;
  double as = cabs(p);
  return as > 0 ? sqrt(nx) * sqrt(nt) / as : INFINITY;
}

/* x := x / sqrt(x^T t) column by column (t = x for the classical form; t
 * scaled alike when it is not x), returning the condition of each in kappa */
static void normalise(double complex *X, double complex *T, size_t len, size_t ncol,
                      double *kappa) {
  for (size_t r = 0; r < ncol; r++) {
    double complex *x = X + r * len, *t = T ? T + r * len : x, s;
    kappa[r] = condition_of(x, t, len, &s);
    if (cabs(s) > 0) {
      double complex f = 1.0 / csqrt(s);
      for (size_t i = 0; i < len; i++)
        x[i] *= f;
      if (T)
        for (size_t i = 0; i < len; i++)
          t[i] *= f;
    }
  }
}

/* largest |G_rs - delta_rs| over the upper triangle of G (ncol x ncol) */
static double defect_of(const double complex *G, size_t ncol) {
  double d = 0;
  for (size_t s = 0; s < ncol; s++)
    for (size_t r = 0; r <= s; r++) {
      double e = cabs(G[r + s * ncol] - (r == s ? 1.0 : 0.0));
      if (!(e <= d))
        d = e; /* NaN propagates */
    }
  return d;
}

static double max_of(const double *v, size_t len) {
  double m = 0;
  for (size_t k = 0; k < len; k++)
    if (!(v[k] <= m))
      m = v[k];
  return m;
}

/* Repeated and near-repeated eigenvalues. zgeev returns any basis of the
 * eigenspace of an exactly repeated eigenvalue (symmetric plans, identical
 * substructures), and for eigenvalues a gap g apart vectors mixed by about
 * eps ||A|| / g: harmless in themselves (a mixture of two modes of nearly
 * one eigenvalue is nearly a mode), but then not orthogonal in the
 * unconjugated product (x_r^T B x_s = O(1) for a repeated eigenvalue, ~1e-7
 * for two identical frames detuned by 1e-8), and the modal sum, which
 * takes X^T B for X^-1, would be wrong by as much. So the pairs that are
 * near (|lam_r - lam_s| within the smaller of the two modes' half-power
 * bandwidths bw) and not orthogonal (|G_rs| > NEAR_TOL, G = X^T B X of
 * normalised vectors, its upper triangle) are made orthogonal by modified
 * Gram-Schmidt, group by group in index order, their eigenvalues kept.
 * Taking c x_s out of x_r turns a mixture of the two modes into a
 * rotation of the pair, whose first-order error in the response cancels
 * but for the eigenvalue difference: about |c| |lam_r - lam_s| / bw
 * relative near the mode (less than the |c| that the pair would otherwise
 * cost). The largest such estimate is returned (its mode in *worst, -1 when
 * none changed): tiny where the mixing was rounding (c ~ eps / g, times g),
 * large where the vectors are truly not orthogonal (a nearly defective
 * pencil), which the plan then refuses. Pairs further apart are left: their
 * |c| is rounding (~1e-11 at n = 1000) and counts in the defect. -1 when
 * out of memory. */
#define NEAR_TOL 1e-11
static size_t find_root(size_t *up, size_t r) {
  while (up[r] != r)
    r = up[r] = up[up[r]];
  return r;
}

static int near_pair(const double complex *lam, const double *bw, size_t r, size_t s) {
  return cabs(lam[r] - lam[s]) <= fmin(bw[r], bw[s]);
}

static double orthonormalise_near(double complex *X, double complex *BX, size_t len, size_t ncol,
                                  const double complex *G, const double complex *lam,
                                  const double *bw, long *worst) {
  size_t *up = malloc(ncol * sizeof(size_t)), *mem = malloc(ncol * sizeof(size_t));
  *worst = -1;
  if (!up || !mem) {
    free(up);
    free(mem);
    return -1;
  }
  for (size_t r = 0; r < ncol; r++)
    up[r] = r;
  for (size_t s = 0; s < ncol; s++)
    for (size_t r = 0; r < s; r++)
      if (!(cabs(G[r + s * ncol]) <= NEAR_TOL) && near_pair(lam, bw, r, s)) {
        size_t a = find_root(up, r), b = find_root(up, s);
        if (a != b)
          up[a > b ? a : b] = a < b ? a : b; /* the root is the group's first member */
      }
  double err = 0;
  for (size_t r = 0; r < ncol; r++) {
    if (find_root(up, r) != r)
      continue;
    size_t k = 0;
    for (size_t q = r; q < ncol; q++)
      if (find_root(up, q) == r)
        mem[k++] = q;
    for (size_t a = 1; a < k; a++) {
      double complex *xa = X + mem[a] * len, *ba = BX ? BX + mem[a] * len : xa;
      int changed = 0;
      double shift = 0; /* sum |c| |lam_a - lam_b| over what was taken out */
      for (size_t b = 0; b < a; b++) {
        if (!near_pair(lam, bw, mem[a], mem[b]))
          continue;
        const double complex *xb = X + mem[b] * len, *bb = BX ? BX + mem[b] * len : xb;
        double complex pr = 0;
        for (size_t i = 0; i < len; i++)
          pr += bb[i] * xa[i];
        if (cabs(pr) <= NEAR_TOL)
          continue;
        for (size_t i = 0; i < len; i++)
          xa[i] -= pr * xb[i];
        if (BX)
          for (size_t i = 0; i < len; i++)
            ba[i] -= pr * bb[i];
        shift += cabs(pr) * cabs(lam[mem[a]] - lam[mem[b]]);
        changed = 1;
      }
      if (!changed)
        continue;
      double kap; /* the caller measures the conditions afterwards */
      normalise(xa, BX ? ba : NULL, len, 1, &kap);
      double q = shift / bw[mem[a]];
      if (*worst < 0 || !(q <= err)) {
        err = q;
        *worst = (long)mem[a];
      }
    }
  }
  free(up);
  free(mem);
  return err;
}

/* The half-power bandwidths of orthonormalise_near, the least |d_r(w)|
 * (mhf_freq_modal_inverse): classical |Im lambda_r + w_r Re c_r| at
 * w_r^2 = Re lambda_r, c_r = x_r^T Ct x_r (Ct NULL: 0); state space
 * |Re mu_r|; at least CLUSTER_TOL |lam_r|, so that an exactly repeated
 * undamped mode is still near its twin. */
#define CLUSTER_TOL 1e-11
static void bandwidths(const double complex *lam, const double complex *X, const double *Ct,
                       size_t n, size_t ncol, int classical, double *bw) {
  for (size_t r = 0; r < ncol; r++) {
    double b;
    if (classical) {
      double cr = 0;
      if (Ct) {
        const double complex *x = X + r * n;
        double complex s = 0;
        for (size_t j = 0; j < n; j++) {
          double complex t = 0;
          for (size_t i = 0; i < n; i++)
            t += Ct[i + j * n] * x[i];
          s += t * x[j];
        }
        cr = creal(s);
      }
      b = fabs(cimag(lam[r]) + sqrt(fmax(creal(lam[r]), 0.0)) * cr);
    } else {
      b = fabs(creal(lam[r]));
    }
    bw[r] = fmax(b, CLUSTER_TOL * cabs(lam[r]));
  }
}

/* the frequency of mode r (lam: classical lambda_r, else mu_r or s_r = -mu_r) */
static double mode_frequency(const double complex *lam, size_t r, int classical) {
  return classical ? sqrt(fmax(creal(lam[r]), 0.0)) : fabs(cimag(lam[r]));
}

/* orthonormalise_near on the normalised vectors X (B X in BX; NULL: B = I)
 * whose Gram matrix G = X^T B X (len x len) is in T: when it changed a
 * vector, the conditions of the new ones in kappa, T again and its defect
 * in *defect, the frequency of the mode of the error in *w. Returns the
 * error estimate, -1 when out of memory. */
static double near_pass(double complex *X, double complex *BX, size_t len, double complex *T,
                        const double complex *lam, const double *bw, double *kappa, double *defect,
                        double *w) {
  long worst;
  double err = orthonormalise_near(X, BX, len, len, T, lam, bw, &worst);
  if (err < 0 || worst < 0)
    return err;
  *w = mode_frequency(lam, (size_t)worst, BX == NULL);
  normalise(X, BX, len, len, kappa);
  if (BX)
    mhf__zgemm('T', 'N', len, len, len, 1.0, X, len, BX, len, 0.0, T, len);
  else
    mhf__zsyrk_t(len, len, X, len, T, len);
  *defect = defect_of(T, len);
  return err;
}

/* What the plan is built from, step by step (mhf_freq_modal_create). */
typedef struct mbuild {
  const mhf_linear *L;
  size_t n, nn;
  mhf_freq_modal *p;
  impl *im;
  double *Kt, *St, *Ct; /* K, S, C in mass-normalised coordinates (one block) */
  int hasS, hasC;
  double complex *V, *lam; /* classical candidate: vectors and eigenvalues */
  double complex *Xd;      /* displacement halves of the vectors, mass-normalised, n x nm */
  double *kappa, *bw;      /* condition numbers; bandwidths of near-repeated groups */
  double defect_cl, cond_cl, near_cl, near_wcl; /* of the classical candidate */
  double near_err, near_w;                      /* of the form kept */
} mbuild;

static int mb_nomem(const mbuild *b, mhf_error *err) {
  return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                       "out of memory planning the modal solver (n = %zu)", b->n);
}

static int eig_failed(int e, const char *what, mhf_error *err) {
  return e == MHF__LA_NOMEM
             ? mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory in the eigensolver")
             : mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0, "%s (info %d)", what, e);
}

/* the mass normalisation: a lumped mass U = diag(sqrt m_i); otherwise (a
 * non-positive diagonal too, which the Cholesky factor then refuses) its
 * factor; Kt, St, Ct = U^-T {K, S, C} U^-1 */
static int mb_mass(mbuild *b, mhf_error *err) {
  const mhf_linear *L = b->L;
  size_t n = b->n, nn = b->nn;
  impl *im = b->im;
  const double *M = L->model->M;
  if (!(im->ud = malloc(n * sizeof(double))))
    return mb_nomem(b, err);
  if (!mhf__diag_sqrt(M, n, im->ud)) {
    free(im->ud);
    im->ud = NULL;
    if (!(im->U = malloc(nn * sizeof(double))))
      return mb_nomem(b, err);
    if (mhf__chol_upper(M, n, im->U) != 0)
      return mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the mass matrix is not positive definite");
  }
  memcpy(b->Kt, L->K, nn * sizeof(double));
  memcpy(b->St, L->S, nn * sizeof(double));
  memcpy(b->Ct, L->C, nn * sizeof(double));
  if (to_mass(im, n, b->Kt) || to_mass(im, n, b->St) || to_mass(im, n, b->Ct))
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0, "mass normalisation failed");
  b->hasS = any_nonzero(b->St, nn);
  b->hasC = any_nonzero(b->Ct, nn);
  return MHF_OK;
}

/* the classical candidate: modes of Kt + j St, normalised, the defect of
 * V^T V = I with near-repeated groups made orthogonal first (S = 0:
 * dsygvd's real orthonormal vectors, even for repeated eigenvalues) */
static int mb_classical_modes(mbuild *b, mhf_error *err) {
  size_t n = b->n, nn = b->nn;
  b->V = mhf__malloc_big(nn * sizeof(double complex));
  b->lam = malloc(n * sizeof(double complex));
  b->kappa = malloc(2 * n * sizeof(double));
  if (!b->V || !b->lam || !b->kappa)
    return mb_nomem(b, err);
  if (!b->hasS) {
    double *aux = malloc((2 * nn + n) * sizeof(double));
    if (!aux)
      return mb_nomem(b, err);
    double *Id = aux, *Phi = aux + nn, *w2 = aux + 2 * nn;
    memset(Id, 0, nn * sizeof(double));
    for (size_t i = 0; i < n; i++)
      Id[i + i * n] = 1.0;
    int e = mhf__eig_sym(b->Kt, Id, n, w2, Phi);
    if (e == 0) {
      for (size_t k = 0; k < nn; k++)
        b->V[k] = Phi[k];
      for (size_t r = 0; r < n; r++)
        b->lam[r] = w2[r];
    }
    free(aux);
    if (e != 0)
      return eig_failed(e, "the symmetric eigensolver failed", err);
  } else {
    double complex *A = mhf__malloc_big(nn * sizeof(double complex));
    if (!A)
      return mb_nomem(b, err);
    for (size_t k = 0; k < nn; k++)
      A[k] = b->Kt[k] + I * b->St[k];
    int e = mhf__zgeev(n, A, b->lam, b->V);
    free(A);
    if (e != 0)
      return eig_failed(e, "the eigensolver (zgeev) did not converge", err);
  }
  normalise(b->V, NULL, n, n, b->kappa);
  b->cond_cl = max_of(b->kappa, n);
  b->bw = calloc(2 * n, sizeof(double));
  double complex *T = mhf__malloc_big(nn * sizeof(double complex));
  if (!b->bw || !T) {
    free(T);
    return mb_nomem(b, err);
  }
  mhf__zsyrk_t(n, n, b->V, n, T, n);
  b->defect_cl = defect_of(T, n);
  if (b->hasS && !(b->defect_cl <= NEAR_TOL)) {
    bandwidths(b->lam, b->V, b->hasC ? b->Ct : NULL, n, n, 1, b->bw);
    b->near_cl = near_pass(b->V, NULL, n, T, b->lam, b->bw, b->kappa, &b->defect_cl, &b->near_wcl);
    if (b->near_cl < 0) {
      free(T);
      return mb_nomem(b, err);
    }
    b->cond_cl = max_of(b->kappa, n);
  }
  free(T);
  return MHF_OK;
}

/* Cm = V^T Ct V: classical when its off-diagonal is negligible; *cm (n)
 * receives its diagonal then (NULL when C = 0) */
static int mb_coupling(mbuild *b, int *classical, double complex **cm, mhf_error *err) {
  size_t n = b->n, nn = b->nn;
  *classical = 1;
  *cm = NULL;
  if (!b->hasC)
    return MHF_OK;
  double complex *T = mhf__malloc_big(2 * nn * sizeof(double complex));
  if (!T)
    return mb_nomem(b, err);
  double complex *Cc = T + nn;
  for (size_t k = 0; k < nn; k++)
    Cc[k] = b->Ct[k];
  mhf__zgemm('N', 'N', n, n, n, 1.0, Cc, n, b->V, n, 0.0, T, n); /* T = Ct V */
  mhf__zgemm('T', 'N', n, n, n, 1.0, b->V, n, T, n, 0.0, Cc, n); /* Cc = V^T Ct V */
  double cpl = 0;
  for (size_t s = 0; s < n; s++)
    for (size_t r = 0; r < s; r++) {
      double den = sqrt(cabs(Cc[r + r * n]) * cabs(Cc[s + s * n]));
      double q = cabs(Cc[r + s * n]) / (den > 0 ? den : 1e-300);
      if (!(q <= cpl))
        cpl = q;
    }
  b->p->coupling = cpl;
  *classical = cpl <= MHF_MODAL_CLASSICAL_TOL;
  int rc = MHF_OK;
  if (*classical) {
    *cm = malloc(n * sizeof(double complex));
    if (!*cm)
      rc = mb_nomem(b, err);
    else
      for (size_t r = 0; r < n; r++)
        (*cm)[r] = Cc[r + r * n];
  }
  free(T);
  return rc;
}

/* the first-order form: Z = [0 -I; At Ct] (2n), vectors normalised by
 * x^T B x = 1 with B x = [Ct u + w; u] for x = [u; w] */
static int mb_state_space(mbuild *b, mhf_error *err) {
  size_t n = b->n, nn = b->nn, m2 = 2 * n, mm = m2 * m2;
  mhf_freq_modal *p = b->p;
  free(b->V);
  b->V = NULL;
  free(b->lam);
  b->lam = NULL;
  double complex *A = mhf__malloc_big(mm * sizeof(double complex));
  double complex *W = mhf__malloc_big(mm * sizeof(double complex));
  double complex *T = NULL, *Cc = NULL;
  b->lam = malloc(m2 * sizeof(double complex));
  double *k2 = realloc(b->kappa, m2 * sizeof(double));
  if (k2)
    b->kappa = k2;
  int rc = MHF_OK;
  if (!A || !W || !b->lam || !k2)
    goto nomem;
  memset(A, 0, mm * sizeof(double complex));
  for (size_t j = 0; j < n; j++) {
    A[j + (n + j) * m2] = -1.0;
    for (size_t i = 0; i < n; i++) {
      A[(n + i) + j * m2] = b->Kt[i + j * n] + I * b->St[i + j * n];
      A[(n + i) + (n + j) * m2] = b->Ct[i + j * n];
    }
  }
  int e = mhf__zgeev(m2, A, b->lam, W);
  if (e != 0) {
    rc = eig_failed(e, "the eigensolver (zgeev, first-order form) did not converge", err);
    goto done;
  }
  /* B x, built in A (2n x 2n): the top half rows Ct U (U = rows 0..n-1 of
   * W, leading dimension 2n) plus w, the bottom half u */
  if (!(Cc = mhf__malloc_big(nn * sizeof(double complex))))
    goto nomem;
  for (size_t k = 0; k < nn; k++)
    Cc[k] = b->Ct[k];
  mhf__zgemm('N', 'N', n, m2, n, 1.0, Cc, n, W, m2, 0.0, A, m2);
  for (size_t r = 0; r < m2; r++)
    for (size_t i = 0; i < n; i++) {
      A[i + r * m2] += W[n + i + r * m2];
      A[n + i + r * m2] = W[i + r * m2];
    }
  /* normalise x^T B x = 1 (scaling B x alike), condition ||x|| ||Bx|| / |x^T B x| */
  normalise(W, A, m2, m2, b->kappa);
  if (!(T = mhf__malloc_big(mm * sizeof(double complex)))) /* Gamma = X^T (B X) */
    goto nomem;
  mhf__zgemm('T', 'N', m2, m2, m2, 1.0, W, m2, A, m2, 0.0, T, m2);
  p->basis_defect = defect_of(T, m2);
  if (!(p->basis_defect <= NEAR_TOL)) {
    bandwidths(b->lam, NULL, NULL, 0, m2, 0, b->bw);
    b->near_err = near_pass(W, A, m2, T, b->lam, b->bw, b->kappa, &p->basis_defect, &b->near_w);
    if (b->near_err < 0)
      goto nomem;
  }
  p->condition = max_of(b->kappa, m2);
  p->form = MHF_MODAL_STATE_SPACE;
  p->nm = m2;
  p->pole = b->lam;
  b->lam = NULL;
  for (size_t r = 0; r < m2; r++)
    p->pole[r] = -p->pole[r]; /* s_r = -mu_r */
  p->c = calloc(m2, sizeof(double complex));
  /* displacement halves, contiguous n x 2n */
  b->Xd = mhf__malloc_big(n * m2 * sizeof(double complex));
  if (!p->c || !b->Xd)
    goto nomem;
  for (size_t r = 0; r < m2; r++)
    memcpy(b->Xd + r * n, W + r * m2, n * sizeof(double complex));
  goto done;
nomem:
  rc = mb_nomem(b, err);
done:
  free(A);
  free(W);
  free(T);
  free(Cc);
  return rc;
}

/* the worst-conditioned mode (verified when its condition is high: in the
 * state-space form over the (1 + |s|^2) / 2|s| that even a well-determined
 * mode of that normalisation has, x = [u; -s u]), the vectors in physical
 * coordinates Psi = U^-1 Xd, the modal ground load, |pole| */
static int mb_finish(mbuild *b, mhf_error *err) {
  mhf_freq_modal *p = b->p;
  impl *im = b->im;
  size_t n = b->n, nm = p->nm;
  const double *M = b->L->model->M;
  double kx = 0;
  size_t kw = 0;
  for (size_t r = 0; r < nm; r++) {
    double as = cabs(p->pole[r]), k0 = 1.0;
    if (p->form == MHF_MODAL_STATE_SPACE && as > 0)
      k0 = fmax(1.0, (1.0 + as * as) / (2.0 * as));
    double q = b->kappa[r] / k0;
    if (!(q <= kx)) {
      kx = q;
      kw = r;
    }
  }
  if (!(kx <= COND_VERIFY))
    im->wcond = mode_frequency(p->pole, kw, p->form == MHF_MODAL_CLASSICAL);
  if (im->ud) {
    for (size_t r = 0; r < nm; r++)
      for (size_t i = 0; i < n; i++)
        b->Xd[i + r * n] /= im->ud[i];
  } else {
    double complex *Uc = mhf__malloc_big(b->nn * sizeof(double complex));
    if (!Uc)
      return mb_nomem(b, err);
    mhf__trsm_upper_complex(im->U, n, b->Xd, nm, Uc);
    free(Uc);
  }
  p->Psi = b->Xd;
  b->Xd = NULL;
  p->beta = malloc(nm * sizeof(double complex));
  double *aux = malloc(n * sizeof(double));
  if (!p->beta || !aux) {
    free(aux);
    return mb_nomem(b, err);
  }
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t j = 0; j < n; j++)
      s += M[i + j * n] * b->L->model->r[j];
    aux[i] = -s;
  }
  mhf_freq_modal_load(p, aux, p->beta);
  free(aux);
  if (!(im->absp = malloc(nm * sizeof(double))))
    return mb_nomem(b, err);
  for (size_t r = 0; r < nm; r++)
    im->absp[r] = cabs(p->pole[r]);
  p->near_error = b->near_err;
  im->wnear = b->near_w;
  return MHF_OK;
}

mhf_freq_modal *mhf_freq_modal_create(const mhf_linear *L, double *defect, double *condition,
                                      mhf_error *err) {
  mbuild b;
  memset(&b, 0, sizeof b);
  b.L = L;
  b.n = L->n;
  b.nn = b.n * b.n;
  if (defect)
    *defect = 0;
  if (condition)
    *condition = 0;
  b.p = calloc(1, sizeof *b.p);
  b.im = calloc(1, sizeof *b.im);
  b.Kt = mhf__malloc_big(3 * b.nn * sizeof(double));
  if (!b.p || !b.im || !b.Kt) {
    free(b.p);
    free(b.im);
    free(b.Kt);
    mb_nomem(&b, err);
    return NULL;
  }
  mhf_freq_modal *p = b.p;
  p->impl = b.im;
  p->n = b.n;
  b.St = b.Kt + b.nn;
  b.Ct = b.Kt + 2 * b.nn;
  int classical = 1;
  double complex *cm = NULL;
  int rc = mb_mass(&b, err);
  if (!rc)
    rc = mb_classical_modes(&b, err);
  if (!rc)
    rc = mb_coupling(&b, &classical, &cm, err);
  if (!rc && classical) {
    p->form = MHF_MODAL_CLASSICAL;
    p->nm = b.n;
    p->pole = b.lam;
    b.lam = NULL;
    p->c = cm ? cm : calloc(b.n, sizeof(double complex));
    if (!p->c)
      rc = mb_nomem(&b, err);
    p->basis_defect = b.defect_cl;
    p->condition = b.cond_cl;
    b.near_err = b.near_cl;
    b.near_w = b.near_wcl;
    b.Xd = b.V;
    b.V = NULL;
  } else if (!rc)
    rc = mb_state_space(&b, err);
  if (!rc)
    rc = mb_finish(&b, err);
  if (!rc) {
    if (defect)
      *defect = p->basis_defect;
    if (condition)
      *condition = p->condition;
    if (!(p->basis_defect <= MHF_MODAL_DEFECT_MAX) || !(p->condition <= MHF_MODAL_CONDITION_MAX) ||
        !(p->near_error <= MHF_MODAL_DEFECT_MAX))
      rc = mhf_error_set(
          err, MHF_ESINGULAR, NULL, 0, 0,
          "the modal basis (%s form) is ill-conditioned: eigenvalue condition %.3g (limit "
          "%.0e), orthogonality defect %.3g (limit %.0e), error of the near-repeated modes made "
          "orthogonal %.3g (limit %.0e); the pencil has near-repeated or defective eigenvalues",
          p->form == MHF_MODAL_CLASSICAL ? "classical" : "state-space", p->condition,
          MHF_MODAL_CONDITION_MAX, p->basis_defect, MHF_MODAL_DEFECT_MAX, p->near_error,
          MHF_MODAL_DEFECT_MAX);
  }
  free(b.Kt);
  free(b.V);
  free(b.lam);
  free(b.kappa);
  free(b.bw);
  free(b.Xd);
  if (rc) {
    mhf_freq_modal_destroy(p);
    return NULL;
  }
  return p;
}

/* d_r(w) = lambda_r - w^2 + j w c_r (classical) or j w - s_r (state space),
 * and the scale of its singularity test */
static inline void denominator(const mhf_freq_modal *p, size_t r, double w, double *dr, double *di,
                               double *sc) {
  const double *pl = (const double *)p->pole, *c = (const double *)p->c;
  double ap = ((const impl *)p->impl)->absp[r];
  if (p->form == MHF_MODAL_CLASSICAL) {
    double w2 = w * w;
    *dr = pl[2 * r] - w2 - w * c[2 * r + 1];
    *di = pl[2 * r + 1] + w * c[2 * r];
    *sc = ap > w2 ? ap : w2;
  } else {
    *dr = -pl[2 * r];
    *di = w - pl[2 * r + 1];
    *sc = ap > w ? ap : w;
  }
}

/* h_r = 1 / d_r(w) as conj(d) / |d|^2 without the C99 division's special
 * cases (d is finite and, checked here, not negligible); the loads are
 * the caller's. Branch-free over the modes; returns 1 when some |d_r| is
 * negligible, which the caller then names. */
static int factors(const mhf_freq_modal *p, double w, double complex *h) {
  double *ho = (double *)h;
  const double tol2 = SINGULAR_TOL * SINGULAR_TOL;
  int bad = 0;
  for (size_t r = 0; r < p->nm; r++) {
    double dr, di, sc;
    denominator(p, r, w, &dr, &di, &sc);
    double a2 = dr * dr + di * di;
    bad |= !(a2 > tol2 * sc * sc);
    double inv = 1.0 / a2;
    ho[2 * r] = dr * inv;
    ho[2 * r + 1] = -di * inv;
  }
  return bad;
}

/* one block of modal factors h_rq = 1 / d_r(aw[q]) for the nm modes
 * and the nk bins of aw (|w|; nk a multiple of FB_LANES, ld >= nk), lanes
 * over bins, bins contiguous: split, real and imaginary parts apart
 * (h_rq = gs[2r ld + q] + j gs[(2r + 1) ld + q]); else complex
 * (h_rq = ((double complex *)gs)[r ld + q]). sw is workspace of 2 nk.
 * What depends on the bin alone is computed once for all modes. Returns 1
 * when some |d_r(aw[q])| is negligible.
 *
 * The loads beta_r are the caller's (in the product's other side, formed
 * once: four multiplies and two adds fewer here per factor, a third of
 * this loop's arithmetic). The operations are factors()'s in
 * the same order, without FMA, so every variant gives the same bits as
 * the scalar path: one body, compiled for
 * the baseline (SSE2: vectors of 4 split in two) and, on x86-64, for AVX2
 * (4 lanes) and AVX-512 (8 lanes), chosen at run time. At a few modes the
 * factors cost as much as the product back to the outputs; AVX-512 halves
 * them on the machine of bench/README.md. */
#define FB_LANES 8 /* the widest variant: blocks are padded to it */
#ifdef __clang__
#pragma STDC FP_CONTRACT OFF /* GCC: off already under -std=c11 */
#endif

/* split: real parts, then imaginary parts of each mode; else complex,
 * interleaved by two shuffles (storing lane by lane cost 3x the rest) */
#ifdef __clang__
#define SHUFFLE(V, VL, a, b, ...) __builtin_shufflevector(a, b, __VA_ARGS__)
#else
#define SHUFFLE(V, VL, a, b, ...) __builtin_shuffle(a, b, (VL){__VA_ARGS__})
#endif
#define ZIP_LO_4 0, 4, 1, 5
#define ZIP_HI_4 2, 6, 3, 7
#define ZIP_LO_8 0, 8, 1, 9, 2, 10, 3, 11
#define ZIP_HI_8 4, 12, 5, 13, 6, 14, 7, 15
#define ZIP(V, VL, a, b, half, LANES) SHUFFLE(V, VL, a, b, ZIP_##half##_##LANES)
#define FACTORS_STORE(V, VL, LANES)                                             \
  if (split) {                                                                  \
    memcpy(gre + q, &orr, sizeof orr);                                          \
    memcpy(gim + q, &oi, sizeof oi);                                            \
  } else {                                                                      \
    V z0 = ZIP(V, VL, orr, oi, LO, LANES), z1 = ZIP(V, VL, orr, oi, HI, LANES); \
    memcpy(gz + 2 * q, &z0, sizeof z0);                                         \
    memcpy(gz + 2 * q + (LANES), &z1, sizeof z1);                               \
  }

/* one pass over the bins for mode r: DR and ND (-Im d_r) give d_r, A2 its
 * |d_r|^2; CHECK: whether the singularity test is made */
#define FACTORS_LOOP(V, VL, LANES, DR, ND, A2, CHECK) \
  for (size_t q = 0; q < nk; q += LANES) {            \
    V w, w2, lq;                                      \
    memcpy(&w, aw + q, sizeof w);                     \
    memcpy(&w2, u + q, sizeof w2);                    \
    (void)w;                                          \
    (void)w2;                                         \
    V dr = DR, nd = ND;                               \
    V a2 = A2;                                        \
    if (CHECK) {                                      \
      memcpy(&lq, lim + q, sizeof lq);                \
      good &= (a2 > lq) & (a2 > th);                  \
    }                                                 \
    V inv = 1.0 / a2;                                 \
    V orr = dr * inv, oi = nd * inv;                  \
    FACTORS_STORE(V, VL, LANES)                       \
  }

/* A mode with C = 0 in the classical form (the common case: c_r = 0)
 * takes d_r = (lambda_r - W^2) + j Im lambda_r without the zero terms (the
 * same bits). The singularity test of a mode is made only where it can
 * fail: |d_r|^2 >= (Im d_r)^2 or (Re d_r)^2 when that part is constant
 * (classical with c_r = 0; state space), so a mode whose constant part
 * passes the test at the block's largest frequency passes at every bin. */
#define FACTORS_BLOCK_BODY(V, VL, LANES)                                                          \
  const double *pl = (const double *)p->pole, *c = (const double *)p->c,                          \
               *absp = ((const impl *)p->impl)->absp;                                             \
  const double tol2 = SINGULAR_TOL * SINGULAR_TOL;                                                \
  const int cl = p->form == MHF_MODAL_CLASSICAL;                                                  \
  double *u = sw, *lim = sw + nk; /* u = W^2 (classical) or W; lim = tol2 u^2 */                  \
  V umax = {0};                                                                                   \
  VL fin = ~(VL){0};                                                                              \
  for (size_t q = 0; q < nk; q += LANES) {                                                        \
    V w, uq, lq;                                                                                  \
    memcpy(&w, aw + q, sizeof w);                                                                 \
    uq = cl ? w * w : w;                                                                          \
    lq = tol2 * uq * uq;                                                                          \
    memcpy(u + q, &uq, sizeof uq);                                                                \
    memcpy(lim + q, &lq, sizeof lq);                                                              \
    VL gt = uq > umax;                                                                            \
    umax = (V)(((VL)uq & gt) | ((VL)umax & ~gt));                                                 \
    fin &= uq - uq == 0; /* no NaN or infinity */                                                 \
  }                                                                                               \
  double um = 0;                                                                                  \
  long long fall = -1;                                                                            \
  for (int j = 0; j < (LANES); j++) {                                                             \
    um = umax[j] > um ? umax[j] : um;                                                             \
    fall &= fin[j];                                                                               \
  }                                                                                               \
  const double lmax = fall == -1 ? tol2 * um * um : INFINITY;                                     \
  VL good = ~(VL){0};                                                                             \
  for (size_t r = 0; r < p->nm; r++) {                                                            \
    const double pr = pl[2 * r], pi = pl[2 * r + 1], npi = -pi, cr = c[2 * r], ci = c[2 * r + 1]; \
    const double th = tol2 * absp[r] * absp[r];                                                   \
    double *gre = gs + 2 * r * ld, *gim = gre + ld, *gz = gre;                                    \
    if (cl && cr == 0 && ci == 0) {                                                               \
      const double n2 = npi * npi;                                                                \
      if (n2 > th && n2 > lmax)                                                                   \
        FACTORS_LOOP(V, VL, LANES, pr - w2, npi - (V){0}, dr * dr + n2, 0)                        \
      else                                                                                        \
        FACTORS_LOOP(V, VL, LANES, pr - w2, npi - (V){0}, dr * dr + n2, 1)                        \
    } else if (cl) {                                                                              \
      FACTORS_LOOP(V, VL, LANES, pr - w2 - w * ci, npi - w * cr, dr * dr + nd * nd, 1)            \
    } else { /* d_r = -Re s_r + j (W - Im s_r): its real part is the mode's */                    \
      const double dr0 = -pr, d2 = dr0 * dr0;                                                     \
      if (d2 > th && d2 > lmax)                                                                   \
        FACTORS_LOOP(V, VL, LANES, dr0 - (V){0}, pi - w, d2 + nd * nd, 0)                         \
      else                                                                                        \
        FACTORS_LOOP(V, VL, LANES, dr0 - (V){0}, pi - w, d2 + nd * nd, 1)                         \
    }                                                                                             \
  }                                                                                               \
  long long all = -1;                                                                             \
  for (int j = 0; j < (LANES); j++)                                                               \
    all &= good[j];                                                                               \
  return all != -1;

#define FACTORS_BLOCK_ARGS \
  const mhf_freq_modal *p, const double *aw, size_t nk, double *gs, size_t ld, int split, double *sw

typedef double v4d __attribute__((vector_size(32)));
typedef long long v4l __attribute__((vector_size(32)));
static int factors_block_base(FACTORS_BLOCK_ARGS) {
  FACTORS_BLOCK_BODY(v4d, v4l, 4)
}

#if defined(__x86_64__) && defined(__GNUC__)
#define HAVE_WIDE_VARIANTS 1
__attribute__((target("avx2"))) static int factors_block_avx2(FACTORS_BLOCK_ARGS) {
  FACTORS_BLOCK_BODY(v4d, v4l, 4)
}
typedef double v8d __attribute__((vector_size(64)));
typedef long long v8l __attribute__((vector_size(64)));
__attribute__((target("avx512f"))) static int factors_block_avx512(FACTORS_BLOCK_ARGS) {
  FACTORS_BLOCK_BODY(v8d, v8l, 8)
}
#endif

int mhf__modal_isa = MHF__ISA_AUTO;
int mhf__modal_split = -1;

int mhf__modal_isa_available(int isa) {
  switch (isa) {
  case MHF__ISA_BASE:
    return 1;
#ifdef HAVE_WIDE_VARIANTS
  case MHF__ISA_AVX2:
    return __builtin_cpu_supports("avx2") != 0;
  case MHF__ISA_AVX512:
    return __builtin_cpu_supports("avx512f") != 0;
#endif
  default:
    return 0;
  }
}

static int factors_block(FACTORS_BLOCK_ARGS) {
#ifdef HAVE_WIDE_VARIANTS
  int isa = mhf__modal_isa;
  if (isa == MHF__ISA_AUTO)
    isa = mhf__modal_isa_available(MHF__ISA_AVX512) ? MHF__ISA_AVX512
          : mhf__modal_isa_available(MHF__ISA_AVX2) ? MHF__ISA_AVX2
                                                    : MHF__ISA_BASE;
  if (isa == MHF__ISA_AVX512 && mhf__modal_isa_available(isa))
    return factors_block_avx512(p, aw, nk, gs, ld, split, sw);
  if (isa == MHF__ISA_AVX2 && mhf__modal_isa_available(isa))
    return factors_block_avx2(p, aw, nk, gs, ld, split, sw);
#endif
  return factors_block_base(p, aw, nk, gs, ld, split, sw);
}

/* The product back to the outputs for a few outputs and modes (split
 * factors, see factors_block): Y[q nr + i] = sum_r a_ir h_rq for the bins
 * q < nk, with a_ir = ar[r nrp + i] + j ai[r nrp + i] (nrp = nr rounded up
 * to SP_ROWS, the rows past nr zero) and h_rq = gs[2 r ld + q] + j gs[(2 r + 1)
 * ld + q] for q < nkv (nk rounded up to 4: the padded lanes are computed,
 * not stored). Y is written, not added to. On x86-64 with AVX2 and FMA the
 * sums are fused multiply-adds over four bins at a time, SP_ROWS outputs in
 * registers; otherwise plain loops. The two differ in rounding only (the
 * factors' variants, which must agree bit for bit, use the same product
 * whatever the factors' instruction set). */
static void small_product_base(size_t nr, size_t nm, const double *ar, const double *ai, size_t nrp,
                               const double *gs, size_t ld, size_t nk, double complex *Y) {
  for (size_t q = 0; q < nk; q++)
    for (size_t i = 0; i < nr; i++) {
      double yr = 0, yi = 0;
      for (size_t r = 0; r < nm; r++) {
        double a = ar[r * nrp + i], b = ai[r * nrp + i];
        double gr = gs[2 * r * ld + q], gi = gs[(2 * r + 1) * ld + q];
        yr += a * gr - b * gi;
        yi += a * gi + b * gr;
      }
      Y[q * nr + i] = CMPLX(yr, yi);
    }
}

#ifdef HAVE_WIDE_VARIANTS
#include <immintrin.h>
/* three outputs at a time, in named accumulators re<u>, im<u> (arrays of
 * vectors were stored back to the stack at every step) */
#define SP_ROWS 3
#define SP_ACC(u)                                                                 \
  {                                                                               \
    __m256d a = _mm256_broadcast_sd(pa + (u)), b = _mm256_broadcast_sd(pb + (u)); \
    re##u = _mm256_fnmadd_pd(b, gi, _mm256_fmadd_pd(a, gr, re##u));               \
    im##u = _mm256_fmadd_pd(b, gr, _mm256_fmadd_pd(a, gi, im##u));                \
  }
#define SP_STORE(u)                                                                       \
  if ((u) < nu) { /* (re, im) of bins q, q+2 and q+1, q+3 */                              \
    __m256d lo = _mm256_unpacklo_pd(re##u, im##u), hi = _mm256_unpackhi_pd(re##u, im##u); \
    double *y = (double *)(Y + q * nr + row + (u));                                       \
    _mm_storeu_pd(y, _mm256_castpd256_pd128(lo));                                         \
    if (nl > 1)                                                                           \
      _mm_storeu_pd(y + 2 * nr, _mm256_castpd256_pd128(hi));                              \
    if (nl > 2)                                                                           \
      _mm_storeu_pd(y + 4 * nr, _mm256_extractf128_pd(lo, 1));                            \
    if (nl > 3)                                                                           \
      _mm_storeu_pd(y + 6 * nr, _mm256_extractf128_pd(hi, 1));                            \
  }
__attribute__((target("avx2,fma"))) static void small_product_avx2(size_t nr, size_t nm,
                                                                   const double *ar,
                                                                   const double *ai, size_t nrp,
                                                                   const double *gs, size_t ld,
                                                                   size_t nk, double complex *Y) {
  for (size_t q = 0; q < nk; q += 4) {
    size_t nl = nk - q < 4 ? nk - q : 4; /* bins stored */
    for (size_t row = 0; row < nr; row += SP_ROWS) {
      __m256d re0 = _mm256_setzero_pd(), re1 = re0, re2 = re0, im0 = re0, im1 = re0, im2 = re0;
      for (size_t r = 0; r < nm; r++) {
        __m256d gr = _mm256_loadu_pd(gs + 2 * r * ld + q);
        __m256d gi = _mm256_loadu_pd(gs + (2 * r + 1) * ld + q);
        const double *pa = ar + r * nrp + row, *pb = ai + r * nrp + row;
        SP_ACC(0) SP_ACC(1) SP_ACC(2)
      }
      size_t nu = nr - row < SP_ROWS ? nr - row : SP_ROWS;
      SP_STORE(0) SP_STORE(1) SP_STORE(2)
    }
  }
}
#else
#define SP_ROWS 1
#endif

static void small_product(size_t nr, size_t nm, const double *ar, const double *ai, size_t nrp,
                          const double *gs, size_t ld, size_t nk, double complex *Y, int plain) {
#ifdef HAVE_WIDE_VARIANTS
  if (!plain && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    small_product_avx2(nr, nm, ar, ai, nrp, gs, ld, nk, Y);
    return;
  }
#endif
  small_product_base(nr, nm, ar, ai, nrp, gs, ld, nk, Y);
}

/* the first mode whose |d_r(w)| is negligible, nm when none is */
static size_t singular_mode(const mhf_freq_modal *p, double w) {
  const double tol2 = SINGULAR_TOL * SINGULAR_TOL;
  for (size_t r = 0; r < p->nm; r++) {
    double dr, di, sc;
    denominator(p, r, w, &dr, &di, &sc);
    if (!(dr * dr + di * di > tol2 * sc * sc))
      return r;
  }
  return p->nm;
}

/* the error of a negligible |d_r| at w: the mode named by its rank in
 * frequency (state space: among the poles of positive frequency) */
static int singular_at(const mhf_freq_modal *p, double w, mhf_error *err) {
  size_t nm = p->nm, rbad = singular_mode(p, w);
  const double complex *pl = p->pole;
  int cl = p->form == MHF_MODAL_CLASSICAL;
  if (rbad == nm)
    rbad = 0; /* not reached: the callers found one */
  double fr = cl ? sqrt(fabs(creal(pl[rbad]))) : fabs(cimag(pl[rbad]));
  size_t rank = 1;
  for (size_t r = 0; r < nm; r++) {
    double fq = cl ? sqrt(fabs(creal(pl[r]))) : cimag(pl[r]);
    if ((cl || fq > 0) && fq < fr)
      rank++;
  }
  return mhf_error_set(err, MHF_ESINGULAR, NULL, 0, 0,
                       "the system matrix is singular at f = %.9g Hz (W = %.9g rad/s): "
                       "undamped mode %zu (f = %.9g Hz) falls on this frequency",
                       w / (2 * M_PI), w, rank, fr / (2 * M_PI));
}

int mhf_freq_modal_inverse(const mhf_freq_modal *p, double w, double complex *h, mhf_error *err) {
  return factors(p, w, h) ? singular_at(p, w, err) : MHF_OK;
}

void mhf_freq_modal_load(const mhf_freq_modal *p, const double *b, double complex *beta) {
  size_t n = p->n;
  for (size_t r = 0; r < p->nm; r++) {
    const double complex *ps = p->Psi + r * n;
    double complex s = 0;
    for (size_t i = 0; i < n; i++)
      s += ps[i] * b[i];
    beta[r] = s;
  }
}

void mhf_freq_modal_project(const mhf_freq_modal *p, const double *R, size_t nr,
                            double complex *P) {
  size_t n = p->n, nm = p->nm;
  for (size_t i = 0; i < nr; i++) {
    double complex *pi = P + i * nm;
    for (size_t r = 0; r < nm; r++)
      pi[r] = 0;
    for (size_t l = 0; l < n; l++) {
      double a = R[i + l * nr];
      if (a == 0.0)
        continue;
      const double complex *row = p->Psi + l;
      for (size_t r = 0; r < nm; r++)
        pi[r] += a * row[r * n];
    }
  }
}

int mhf_freq_modal_ground(const mhf_freq_modal *p, const mhf_linear *L, const double *R, size_t nr,
                          const double *w, size_t nw, double complex *Y, mhf_error *err) {
  size_t n = p->n, nm = p->nm;
  if (!R)
    nr = n;
  /* Y = A G with A = Psi (every DOF) or (R Psi). A small product runs in
   * real arithmetic, in blocks OpenBLAS keeps on one thread: G comes apart
   * (G = Gr + j Gi, bins contiguous: factors_block's lanes, stored without
   * shuffles) and Y, read as 2 nr real rows, is B [Gr_0; Gi_0; Gr_1; ...]
   * with B = [a_0, j a_0, a_1, j a_1, ...] for the columns a_r of A as 2 nr
   * reals: one DGEMM of the ZGEMM's flops, 10 % faster at a few DOFs; up to
   * SMALL_PRODUCT_MAX outputs and modes, small_product's loop over the
   * same split factors instead (no BLAS call at all). A
   * large one is a ZGEMM in big blocks (15 % faster than the DGEMM there),
   * by the 3M method when both sides are at least THREE_M_MIN (zgemm3m:
   * three real products instead of four, agreeing with ZGEMM to 1.5e-15
   * of the largest entry; faster from 400 outputs and modes, slower below:
   * docs/linear.md). */
  int three_m = nr >= THREE_M_MIN && nm >= THREE_M_MIN;
  /* 2: small_product (3: its plain loops, a test's); 1: DGEMM; 0: ZGEMM
   * (split: factors apart) */
  int mode = mhf__modal_split >= 0                                ? mhf__modal_split
             : nr <= SMALL_PRODUCT_MAX && nm <= SMALL_PRODUCT_MAX ? 2
             : 4 * nr * nm * nw <= GEMM_THREADED_MIN              ? 1
                                                                  : 0;
  int split = mode >= 1;
  size_t nrp = (nr + SP_ROWS - 1) / SP_ROWS * SP_ROWS;
  size_t nbk = BLOCK_ENTRIES / nm;
  if (nbk < BLOCK_BINS_MIN)
    nbk = BLOCK_BINS_MIN;
  if (split) {
    size_t ns = GEMM_SERIAL_MNK / (4 * nr * nm) / FB_LANES * FB_LANES;
    nbk = ns < 64 ? 64 : ns;
  }
  if (nbk < 16)
    nbk = 16;
  if (nbk > nw)
    nbk = nw;
  size_t ldg = (nbk + FB_LANES - 1) / FB_LANES * FB_LANES; /* whole vectors of bins */
  if (ldg == 0)
    ldg = FB_LANES;
  /* mode 1: B (see above); mode 2: a_ir apart, ar then ai (nm x nrp each) */
  double *B = split ? calloc(mode >= 2 ? 2 * nm * nrp : 4 * nr * nm, sizeof(double)) : NULL;
  double *Gs = mhf__malloc_big(2 * nm * ldg * sizeof(double));
  /* P^T = A diag(beta): the loads beta_r go to this side of the product */
  double complex *P = mhf__malloc_big(nm * nr * sizeof(double complex));
  double complex *y0 = malloc(n * sizeof(double complex));
  double *aw = malloc(3 * ldg * sizeof(double)); /* |w| and factors_block's workspace */
  int rc = MHF_OK, have0 = 0;
  if ((split && !B) || !Gs || !P || !y0 || !aw) {
    rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                       "out of memory for the modal responses (%zu modes, %zu outputs)", nm, nr);
    goto done;
  }
  if (R)
    mhf_freq_modal_project(p, R, nr, P); /* A = P^T */
  for (size_t i = 0; i < nr; i++)        /* P[r + i nm] = a_ir beta_r */
    for (size_t r = 0; r < nm; r++)
      P[r + i * nm] = (R ? P[r + i * nm] : p->Psi[i + r * n]) * p->beta[r];
  for (size_t r = 0; split && r < nm; r++) {
    double *br = B + 4 * r * nr, *bj = br + 2 * nr;
    double *ar = B + r * nrp, *ai = B + (nm + r) * nrp; /* mode >= 2 */
    for (size_t i = 0; i < nr; i++) {
      double complex a = P[r + i * nm];
      if (mode >= 2) {
        ar[i] = creal(a);
        ai[i] = cimag(a);
      } else {
        br[2 * i] = creal(a);
        br[2 * i + 1] = cimag(a);
        bj[2 * i] = -cimag(a);
        bj[2 * i + 1] = creal(a);
      }
    }
  }
  for (size_t k0 = 0; k0 < nw; k0 += nbk) {
    size_t nk = nw - k0 < nbk ? nw - k0 : nbk, nkv = (nk + FB_LANES - 1) / FB_LANES * FB_LANES;
    /* |w|; a zero bin (solved directly below) and the lanes past nk take
     * a nonzero frequency of the block, whose factors go unused. The bins
     * that need more than the factors (w <= 0) lie in [lo, hi): at a few
     * modes a second full pass over the bins costs as much as the factors */
    size_t lo = nk, hi = 0;
    for (size_t q = 0; q < nk; q++) {
      double x = w[k0 + q];
      aw[q] = fabs(x);
      if (!(x > 0)) {
        lo = q < lo ? q : lo;
        hi = q + 1;
      }
    }
    double wfill = 0;
    for (size_t q = 0; q < nk && wfill == 0; q++)
      wfill = aw[q];
    if (wfill == 0)
      memset(Gs, 0, 2 * nm * ldg * sizeof(double));
    else {
      for (size_t q = lo; q < hi; q++)
        if (aw[q] == 0)
          aw[q] = wfill;
      for (size_t q = nk; q < nkv; q++)
        aw[q] = wfill;
      if (factors_block(p, aw, nkv, Gs, ldg, split, aw + ldg)) {
        for (size_t q = 0; q < nk; q++)
          if (w[k0 + q] != 0 && singular_mode(p, aw[q]) < nm) {
            rc = singular_at(p, aw[q], err);
            goto done;
          }
      }
    }
    if (mode >= 2)
      small_product(nr, nm, B, B + nm * nrp, nrp, Gs, ldg, nk, Y + k0 * nr, mode == 3);
    else if (split)
      mhf__dgemm('N', 'T', 2 * nr, nk, 2 * nm, 1.0, B, 2 * nr, Gs, ldg, 0.0,
                 (double *)(Y + k0 * nr), 2 * nr);
    else
      mhf__zgemm_alg(three_m, 'T', 'T', nr, nk, nm, 1.0, P, nm, (double complex *)Gs, ldg, 0.0,
                     Y + k0 * nr, nr);
    for (size_t q = lo; q < hi; q++) {
      double wk = w[k0 + q];
      double complex *yk = Y + (k0 + q) * nr;
      if (wk < 0)
        for (size_t i = 0; i < nr; i++)
          yk[i] = conj(yk[i]);
      else if (wk == 0) {
        if (!have0 && (rc = mhf_linear_ground(L, NULL, 0.0, y0, err)))
          goto done;
        have0 = 1;
        for (size_t i = 0; i < nr; i++) {
          if (!R) {
            yk[i] = y0[i];
            continue;
          }
          double complex s = 0;
          for (size_t l = 0; l < n; l++)
            s += R[i + l * nr] * y0[l];
          yk[i] = s;
        }
      }
    }
  }
done:
  free(B);
  free(Gs);
  free(P);
  free(y0);
  free(aw);
  return rc;
}

int mhf_freq_modal_verify(const mhf_freq_modal *p, const mhf_linear *L, const double *b0,
                          const double *b1, const double *w, size_t nw, double *rel, double *worst,
                          mhf_error *err) {
  size_t n = p->n, nm = p->nm;
  *rel = 0;
  if (worst)
    *worst = 0;
  double complex *buf = malloc((3 * nm + 2 * n) * sizeof(double complex));
  double *bg = malloc(n * sizeof(double));
  mhf_linear_work *work = mhf_linear_work_create(L, NULL);
  if (!buf || !bg || !work) {
    free(buf);
    free(bg);
    mhf_linear_work_destroy(work);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory verifying the modal solver");
  }
  double complex *be0 = buf, *be1 = buf + nm, *h = buf + 2 * nm, *ym = buf + 3 * nm, *yd = ym + n;
  const mhf_model *m = L->model;
  if (!b0) {
    for (size_t i = 0; i < n; i++) {
      double s = 0;
      for (size_t j = 0; j < n; j++)
        s += m->M[i + j * n] * m->r[j];
      bg[i] = -s;
    }
    b0 = bg;
  }
  mhf_freq_modal_load(p, b0, be0);
  if (b1)
    mhf_freq_modal_load(p, b1, be1);
  int rc = MHF_OK;
  for (size_t k = 0; k < nw; k++) {
    double wk = w[k];
    if (!(wk > 0))
      continue;
    if ((rc = mhf_freq_modal_inverse(p, wk, h, err)))
      break;
    for (size_t r = 0; r < nm; r++)
      h[r] *= b1 ? be0[r] + I * wk * be1[r] : be0[r];
    for (size_t i = 0; i < n; i++)
      ym[i] = 0;
    for (size_t r = 0; r < nm; r++) {
      const double complex *ps = p->Psi + r * n;
      for (size_t i = 0; i < n; i++)
        ym[i] += ps[i] * h[r];
    }
    for (size_t i = 0; i < n; i++)
      yd[i] = b0[i] + (b1 ? I * wk * b1[i] : 0.0);
    if ((rc = mhf_linear_solve(L, work, wk, yd, 1, err)))
      break;
    double dmax = 0, ymax = 0;
    for (size_t i = 0; i < n; i++) {
      dmax = fmax(dmax, cabs(ym[i] - yd[i]));
      ymax = fmax(ymax, cabs(yd[i]));
    }
    double e = ymax > 0 ? dmax / ymax : dmax;
    if (!(e <= *rel)) {
      *rel = e; /* NaN sticks */
      if (worst)
        *worst = wk;
    }
  }
  free(buf);
  free(bg);
  mhf_linear_work_destroy(work);
  return rc;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* w[k] >= w[k - 1] throughout (NaN: no), four at a time without branches:
 * at a few modes this pass over the frequencies costs more than the rest
 * of the sampling */
static int ascending(const double *w, size_t nw) {
  typedef double v2d __attribute__((vector_size(16)));
  typedef long long v2l __attribute__((vector_size(16)));
  v2l ok0 = {-1, -1}, ok1 = {-1, -1};
  size_t k = 1;
  for (; k + 4 <= nw; k += 4) {
    v2d a0, b0, a1, b1;
    memcpy(&a0, w + k, sizeof a0);
    memcpy(&b0, w + k - 1, sizeof b0);
    memcpy(&a1, w + k + 2, sizeof a1);
    memcpy(&b1, w + k + 1, sizeof b1);
    ok0 &= a0 >= b0;
    ok1 &= a1 >= b1;
  }
  ok0 &= ok1;
  int up = ok0[0] && ok0[1];
  for (; k < nw; k++)
    up &= w[k] >= w[k - 1];
  return up;
}

/* the sample of mhf_freq_modal_sample around the frequencies wn and wc
 * (when positive: first), lo1, lo2, hi */
static size_t sample_near(double wn, double wc, double lo1, double lo2, double hi, const double *w,
                          double dw, size_t nw, double *out, size_t max) {
  if (max == 0 || nw == 0)
    return 0;
  double target[8];
  size_t nt = 0;
  double wmin, wmax;
  int sorted = w && ascending(w, nw); /* the usual case: bisection below */
  if (sorted) {
    size_t k = 0;
    while (k < nw && !(w[k] > 0))
      k++;
    if (k == nw)
      return 0;
    wmin = w[k];
    wmax = w[nw - 1];
  } else if (w) {
    wmin = INFINITY, wmax = 0;
    for (size_t k = 0; k < nw; k++)
      if (w[k] > 0) {
        wmin = w[k] < wmin ? w[k] : wmin;
        wmax = w[k] > wmax ? w[k] : wmax;
      }
    if (!(wmax > 0))
      return 0;
  } else {
    if (nw < 2)
      return 0;
    wmin = dw;
    wmax = (double)(nw - 1) * dw;
  }
  if (wn > 0)
    target[nt++] = wn;
  if (wc > 0)
    target[nt++] = wc;
  if (isfinite(lo1))
    target[nt++] = lo1;
  if (isfinite(lo2))
    target[nt++] = lo2;
  if (hi > 0)
    target[nt++] = hi;
  target[nt++] = wmin + (wmax - wmin) / 3;
  target[nt++] = wmin + 2 * (wmax - wmin) / 3;
  target[nt++] = wmax;
  /* the nearest frequency of the set to each target (one pass) */
  double best[8], bd[8];
  for (size_t t = 0; t < nt; t++) {
    target[t] = target[t] < wmin ? wmin : target[t] > wmax ? wmax : target[t];
    best[t] = NAN;
    bd[t] = INFINITY;
  }
  if (sorted) {
    for (size_t t = 0; t < nt; t++) {
      size_t lo = 0, up = nw; /* first w[k] >= target */
      while (lo < up) {
        size_t mid = lo + (up - lo) / 2;
        if (w[mid] < target[t])
          lo = mid + 1;
        else
          up = mid;
      }
      for (size_t k = lo > 0 ? lo - 1 : 0; k <= lo && k < nw; k++) {
        double d = fabs(w[k] - target[t]);
        if (w[k] > 0 && d < bd[t]) {
          bd[t] = d;
          best[t] = w[k];
        }
      }
    }
  } else if (w) {
    for (size_t k = 0; k < nw; k++) {
      if (!(w[k] > 0))
        continue;
      for (size_t t = 0; t < nt; t++) {
        double d = fabs(w[k] - target[t]);
        if (d < bd[t]) {
          bd[t] = d;
          best[t] = w[k];
        }
      }
    }
  } else {
    for (size_t t = 0; t < nt; t++) {
      double kk = floor(target[t] / dw + 0.5);
      kk = kk < 1.0 ? 1.0 : kk > (double)(nw - 1) ? (double)(nw - 1) : kk;
      best[t] = kk * dw;
    }
  }
  size_t cnt = 0;
  for (size_t t = 0; t < nt && cnt < max; t++) {
    int dup = 0;
    for (size_t c = 0; c < cnt; c++)
      if (out[c] == best[t])
        dup = 1;
    if (!dup && best[t] > 0)
      out[cnt++] = best[t];
  }
  qsort(out, cnt, sizeof *out, cmp_double);
  return cnt;
}

size_t mhf_freq_modal_sample(const mhf_freq_modal *p, const double *w, double dw, size_t nw,
                             double *out, size_t max) {
  /* the modal frequencies that matter: the two lowest and the highest */
  double lo1 = INFINITY, lo2 = INFINITY, hi = 0;
  for (size_t r = 0; r < p->nm; r++) {
    double f = mode_frequency(p->pole, r, p->form == MHF_MODAL_CLASSICAL);
    if (!(f > 0))
      continue;
    if (f < lo1) {
      lo2 = lo1;
      lo1 = f;
    } else if (f < lo2 && f != lo1)
      lo2 = f;
    hi = fmax(hi, f);
  }
  /* and first, one more than max each: the near-repeated mode made
   * orthogonal with the largest estimated error, and the worst-conditioned
   * mode when its condition is above COND_VERIFY */
  const impl *im = p->impl;
  return sample_near(im->wnear, im->wcond, lo1, lo2, hi, w, dw, nw, out,
                     max + (im->wnear > 0) + (im->wcond > 0));
}

int mhf_freq_modal_preferred(size_t n, size_t nsolve) {
  /* rough costs in flops: zsytrf+zsytrs ~ (4/3) n^3 plus a fixed call
   * overhead per solve (taken as 2000 flops); zgeev of the state-space form (2n) ~ 8 * 25 * 4 n^3
   * (the worst case, as the form is not known yet), then per frequency
   * ~ 8 n^2 for the modal factors and the ZGEMM */
  double dn = (double)n;
  double direct = (double)nsolve * (4.0 / 3.0 * dn * dn * dn + 2000.0);
  double modal = 800.0 * dn * dn * dn + 2e4 + (double)nsolve * (16.0 * dn * dn + 40.0 * dn) +
                 8.0 * (4.0 / 3.0 * dn * dn * dn + 2000.0);
  return modal < direct;
}

/* 1 when C is a multiple of M (0 included): the classical form is then
 * certain (U^-T C U^-1 is a multiple of I in any basis) */
static int c_proportional_to_m(const mhf_linear *L) {
  size_t n = L->n;
  const double *M = L->model->M, *C = L->C;
  double a = M[0] != 0 ? C[0] / M[0] : 0.0, cmax = 0;
  for (size_t k = 0; k < n * n; k++)
    cmax = fmax(cmax, fabs(C[k]));
  for (size_t k = 0; k < n * n; k++)
    if (fabs(C[k] - a * M[k]) > 1e-12 * cmax)
      return 0;
  return 1;
}

/* Auto's estimate, in the units of mhf_freq_modal_preferred (about 0.07
 * ns each on the 2 GHz Zen 1 host of bench/README.md), for nsolve solves
 * at nbins frequencies taken to nout output rows. Direct: a banded
 * factorisation costs about n (200 + 40 (b + 1)(2 b + 1)), else (4/3)
 * n^3. Modal: the eigendecomposition - the QL path of a tridiagonal
 * classical pencil (C a multiple of M, lumped M, b <= 1: 0.24 s at n =
 * 1000), zgeev of n when C is seen to be classical, else the state-space
 * form's zgeev of 2n (the form is not known before the plan) - the
 * factors (40 n a solve), the product back to the outputs (8 n a bin and
 * output, as mhf_freq_modal_preferred counts it) and the verifying
 * solves. The banded constant puts the crossover of a chain with every
 * DOF as output at about 50 DOFs, where it was measured (docs/linear.md:
 * chain_50 modal 1.14 s, direct 1.08 s of CPU); with a few outputs a
 * chain stays modal. */
static int auto_prefers_modal(const mhf_linear *L, size_t nsolve, size_t nbins, size_t nout) {
  double dn = (double)L->n, b = (double)L->bandwidth;
  double direct = mhf__linear_is_banded(L) ? dn * (200.0 + 40.0 * (b + 1) * (2 * b + 1)) + 2000.0
                                           : 4.0 / 3.0 * dn * dn * dn + 2000.0;
  int classical = c_proportional_to_m(L);
  double eig = !classical                                                    ? 800.0 * dn * dn * dn
               : L->bandwidth <= 1 && mhf__bandwidth(L->model->M, L->n) == 0 ? 4000.0 * dn * dn
                                                                             : 100.0 * dn * dn * dn;
  double no = nout > 0 ? (double)nout : 2 * dn;
  double modal =
      eig + 2e4 + (double)nsolve * 40.0 * dn + (double)nbins * 8.0 * dn * no + 8.0 * direct;
  return modal < (double)nsolve * direct;
}

int mhf_freq_solver_setup(const mhf_linear *L, mhf_solver solver, size_t nsolve, size_t nout,
                          const double *w, double dw, size_t nw, const double *extra, size_t nextra,
                          const double *b0, const double *b1, mhf_freq_modal **plan,
                          mhf_solver_report *rep, mhf_warnings *warn, mhf_error *err) {
  *plan = NULL;
  mhf_solver_report rr;
  memset(&rr, 0, sizeof rr);
  rr.requested = solver;
  rr.used = MHF_SOLVER_DIRECT;
  if (rep)
    *rep = rr;
  int forced = solver == MHF_SOLVER_MODAL;
  if (L->kind != MHF_LINEARIZATION_HYSTERETIC && L->kind != MHF_LINEARIZATION_VISCOUS) {
    /* a frequency-dependent hysteretic coefficient is not a fixed pencil */
    if (forced)
      return mhf_error_set(err, MHF_EUNSUPPORTED, NULL, 0, 0,
                           "solver modal: only the hysteretic and viscous linearizations have a "
                           "frequency-independent pencil; use the direct solver");
    return MHF_OK;
  }
  if (solver == MHF_SOLVER_DIRECT ||
      (solver == MHF_SOLVER_AUTO && !auto_prefers_modal(L, nsolve, nw, nout)))
    return MHF_OK;
  mhf_error e2;
  mhf_error_clear(&e2);
  double defect = 0, cond = 0;
  mhf_freq_modal *p = mhf_freq_modal_create(L, &defect, &cond, &e2);
  rr.basis_defect = defect;
  rr.condition = cond;
  if (!p) {
    if (rep)
      *rep = rr;
    if (forced || e2.code == MHF_ENOMEM || e2.code == MHF_EINPUT)
      return mhf_error_set(err, e2.code, NULL, 0, 0, "%s%s", forced ? "solver modal: " : "",
                           e2.message);
    if (warn)
      mhf_warnings_add(warn, "modal solver not used (solved frequency by frequency instead): %s",
                       e2.message);
    rr.fell_back = 1;
    if (rep)
      *rep = rr;
    return MHF_OK;
  }
  rr.form = p->form;
  rr.coupling = p->coupling;
  rr.near_error = p->near_error;
  double wv[SAMPLE_MAX + 2 + EXTRA_MAX];
  size_t nv =
      mhf_freq_modal_sample(p, w, dw, nw, wv, p->n >= SAMPLE_LARGE_N ? SAMPLE_LARGE : SAMPLE_MAX);
  for (size_t k = 0; k < nextra && k < EXTRA_MAX; k++)
    wv[nv++] = extra[k];
  double rel = 0, worst = 0;
  int rc = mhf_freq_modal_verify(p, L, b0, b1, wv, nv, &rel, &worst, &e2);
  rr.verify_rel = rel;
  rr.verify_count = nv;
  if (rc) {
    /* the direct solve itself failed at a frequency that is to be solved:
     * the case is at fault whatever the solver */
    mhf_freq_modal_destroy(p);
    if (rep)
      *rep = rr;
    mhf_error_set(err, e2.code, NULL, 0, 0, "%s", e2.message);
    if (err)
      err->detail = e2.detail; /* a free-floating model stays one */
    return e2.code;
  }
  if (!(rel <= MHF_MODAL_VERIFY_TOL)) {
    mhf_freq_modal_destroy(p);
    if (rep)
      *rep = rr;
    if (forced)
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "solver modal: the modal solution differs from the direct one by %.3g "
                           "(relative) at f = %.9g Hz, more than the %.0e allowed (eigenvalue "
                           "condition %.3g, orthogonality defect %.3g)",
                           rel, worst / (2 * M_PI), MHF_MODAL_VERIFY_TOL, cond, defect);
    if (warn)
      mhf_warnings_add(warn,
                       "modal solver not used (solved frequency by frequency instead): it "
                       "differs from the direct solve by %.3g (relative) at f = %.6g Hz, more "
                       "than %.0e",
                       rel, worst / (2 * M_PI), MHF_MODAL_VERIFY_TOL);
    rr.fell_back = 1;
    if (rep)
      *rep = rr;
    return MHF_OK;
  }
  rr.used = MHF_SOLVER_MODAL;
  if (rep)
    *rep = rr;
  *plan = p;
  return MHF_OK;
}

int mhf_freq_response(const mhf_linear *L, mhf_solver solver, const double *w, size_t nw,
                      double complex *Y, mhf_solver_report *rep, mhf_warnings *warn,
                      mhf_error *err) {
  size_t n = L->n;
  mhf_freq_modal *p = NULL;
  int rc =
      mhf_freq_solver_setup(L, solver, nw, n, w, 0.0, nw, NULL, 0, NULL, NULL, &p, rep, warn, err);
  if (rc)
    return rc;
  if (p) {
    rc = mhf_freq_modal_ground(p, L, NULL, n, w, nw, Y, err);
    mhf_freq_modal_destroy(p);
    return rc;
  }
  mhf_linear_work *work = mhf_linear_work_create(L, err);
  if (!work)
    return MHF_ENOMEM;
  for (size_t k = 0; k < nw && rc == MHF_OK; k++)
    rc = mhf_linear_ground(L, work, w[k], Y + k * n, err);
  mhf_linear_work_destroy(work);
  return rc;
}
