/* synthetic.c - synthetic ground motion: filtered white noise under an envelope.
 *
 * The excitation a_g(t) of MODEL.md (E1) when no record is given:
 *
 *   a_g(t) = c e(t) s(t),
 *
 * s(t) stationary Kanai-Tajimi noise (or Clough-Penzien: Kanai-Tajimi
 * followed by the second-order high-pass filter), e(t) the deterministic
 * envelope of mhf/record.h and c the constant that makes max |a_g| = pga.
 *
 * Kanai-Tajimi: x'' + 2 zeta_g omega_g x' + omega_g^2 x = -w(t), w white;
 * the ground (absolute) acceleration is x'' + w = -(2 zeta_g omega_g x' +
 * omega_g^2 x), whose spectrum is |H_KT|^2 =
 * (omega_g^4 + 4 zeta_g^2 omega_g^2 W^2) / ((omega_g^2 - W^2)^2 + 4 zeta_g^2 omega_g^2 W^2).
 * Clough-Penzien adds u'' + 2 zeta_f omega_f u' + omega_f^2 u = a_KT and
 * outputs u'', multiplying the spectrum by
 * W^4 / ((omega_f^2 - W^2)^2 + 4 zeta_f^2 omega_f^2 W^2).
 *
 * Discretisation is exact in distribution: the filter state z (2 or 4
 * components) obeys dz = A z dt + G dW, so z_{k+1} = Phi z_k + eta_k with
 * Phi = exp(A dt) and eta_k ~ N(0, Q), Q = int_0^dt exp(A s) G G^T exp(A^T s) ds
 * (Van Loan's block exponential). The first state is drawn from the
 * stationary covariance P = Phi P Phi^T + Q, so s(t_k) is the continuous
 * stationary process sampled at t_k: its periodogram follows the aliased
 * continuous spectrum sum_m |H(W + 2 pi m / dt)|^2 with no discretisation
 * error of its own.
 *
 * Reproducibility: only +, -, *, / and sqrt (all correctly rounded in
 * IEEE-754) touch the numbers, in a fixed order: the PRNG is ours
 * (xoshiro256** seeded with splitmix64), the Gaussians come from a ziggurat
 * (Marsaglia & Tsang, Doornik's 128-layer variant) whose tables are built
 * here from two constants, and exp/log are our own (sy_exp, sy_log) rather
 * than libm's, whose last bit differs between libraries. frexp, ldexp and
 * floor are exact. That leaves the compiler: no FMA contraction (GCC does
 * not contract in -std=c11 mode; clang is told so below) and
 * FLT_EVAL_METHOD == 0 (true on x86-64 and aarch64, not on x87).
 */
#include "mhf/record.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/fft.h"
#include "base/util.h"

/* Never fuse a * b + c into one rounding: the result would depend on the
 * machine (GCC contracts by default outside -std=c11, clang within
 * expressions). */
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

/* ---- PRNG ------------------------------------------------------------------ */

typedef struct sy_rng {
  uint64_t s[4];
} sy_rng;

static uint64_t sy_splitmix64(uint64_t *x) {
  uint64_t z = (*x += UINT64_C(0x9e3779b97f4a7c15));
  z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
  return z ^ (z >> 31);
}

static void sy_rng_seed(sy_rng *r, uint64_t seed) {
  uint64_t x = seed;
  for (int k = 0; k < 4; k++)
    r->s[k] = sy_splitmix64(&x);
}

static uint64_t sy_rotl(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

static uint64_t sy_next(sy_rng *r) {
  uint64_t *s = r->s;
  const uint64_t result = sy_rotl(s[1] * 5, 7) * 9;
  const uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = sy_rotl(s[3], 45);
  return result;
}

/* Uniform in the open interval (0, 1) from the top 53 bits. */
static double sy_open01(uint64_t x) {
  return ((double)(x >> 11) + 0.5) * 0x1p-53;
}

/* ---- exp and log from + - * / only --------------------------------------------- */

#define SY_LN2_HI 6.93147180369123816490e-01 /* fdlibm split: k * HI is exact */
#define SY_LN2_LO 1.90821492927058770002e-10
#define SY_INV_LN2 1.44269504088896338700e+00

static double sy_exp(double x) {
  if (x > 709.0)
    return HUGE_VAL;
  if (x < -745.0)
    return 0.0;
  double k = floor(x * SY_INV_LN2 + 0.5);
  double r = (x - k * SY_LN2_HI) - k * SY_LN2_LO; /* |r| <= 0.35 */
  double p = 1.0;
  for (int j = 18; j >= 1; j--) /* Taylor, Horner: r^19 / 19! < 1e-25 */
    p = 1.0 + p * r / (double)j;
  return ldexp(p, (int)k);
}

static double sy_log(double x) {
  int e;
  double m = frexp(x, &e); /* x = m 2^e, m in [0.5, 1) */
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  double s = (m - 1.0) / (m + 1.0), s2 = s * s; /* |s| <= 0.172 */
  double p = 0.0;
  for (int j = 13; j >= 1; j--) /* 2 atanh(s) = 2 s sum s^(2j) / (2j + 1) */
    p = s2 * (1.0 / (double)(2 * j + 1) + p);
  double de = (double)e;
  return de * SY_LN2_HI + (2.0 * s + (2.0 * s * p + de * SY_LN2_LO));
}

/* ---- Gaussians: the ziggurat ------------------------------------------------- */

#define SY_ZIG_C 128
#define SY_ZIG_R 3.442619855899      /* start of the tail            */
#define SY_ZIG_V 9.91256303526217e-3 /* area of each layer           */

typedef struct sy_zig {
  double x[SY_ZIG_C + 1]; /* layer edges; x[0] = V / f(R) is the base layer's virtual width */
  double f[SY_ZIG_C + 1]; /* f(x[i]) = exp(-x[i]^2 / 2)                                   */
  double r[SY_ZIG_C];     /* x[i + 1] / x[i]                                              */
} sy_zig;

static void sy_zig_init(sy_zig *z) {
  double f = sy_exp(-0.5 * SY_ZIG_R * SY_ZIG_R);
  z->x[0] = SY_ZIG_V / f;
  z->x[1] = SY_ZIG_R;
  z->f[0] = f; /* unused for layer 0 */
  z->f[1] = f;
  for (int i = 2; i < SY_ZIG_C; i++) {
    z->x[i] = sqrt(-2.0 * sy_log(SY_ZIG_V / z->x[i - 1] + f));
    f = sy_exp(-0.5 * z->x[i] * z->x[i]);
    z->f[i] = f;
  }
  z->x[SY_ZIG_C] = 0.0;
  z->f[SY_ZIG_C] = 1.0;
  for (int i = 0; i < SY_ZIG_C; i++)
    z->r[i] = z->x[i + 1] / z->x[i];
}

/* Layer i (1..127) is the rectangle [0, x[i]] x [f(x[i]), f(x[i+1])]; layer
 * 0 is [0, R] x [0, f(R)] plus the tail x > R. Each has area V. */
static double sy_gauss(const sy_zig *z, sy_rng *g) {
  for (;;) {
    uint64_t b = sy_next(g);
    int i = (int)(b & (SY_ZIG_C - 1));
    double u = 2.0 * sy_open01(b) - 1.0; /* bits 11..63: disjoint from i's */
    if (fabs(u) < z->r[i])
      return u * z->x[i];
    if (i == 0) { /* the tail beyond R (Marsaglia 1964) */
      double x, y;
      do {
        x = -sy_log(sy_open01(sy_next(g))) / SY_ZIG_R;
        y = -sy_log(sy_open01(sy_next(g)));
      } while (y + y < x * x);
      return u < 0 ? -(SY_ZIG_R + x) : SY_ZIG_R + x;
    }
    double x = u * z->x[i];
    double y = z->f[i] + sy_open01(sy_next(g)) * (z->f[i + 1] - z->f[i]);
    if (y < sy_exp(-0.5 * x * x))
      return x;
  }
}

/* ---- small dense matrices (row-major, n <= 8) ------------------------------------ */

#define SY_NMAX 8

typedef struct sy_mat {
  double m[SY_NMAX][SY_NMAX];
} sy_mat;

static void sy_mul(size_t n, const sy_mat *a, const sy_mat *b, sy_mat *c) {
  sy_mat t;
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++)
        s += a->m[i][k] * b->m[k][j];
      t.m[i][j] = s;
    }
  *c = t;
}

/* exp(a): scaling and squaring with an 18-term Taylor series (norm <= 1/2). */
static void sy_expm(size_t n, const sy_mat *a, sy_mat *e) {
  double norm = 0.0;
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t j = 0; j < n; j++)
      s += fabs(a->m[i][j]);
    norm = s > norm ? s : norm;
  }
  int sq = 0;
  while (norm > 0.5 && sq < 1000) {
    norm *= 0.5;
    sq++;
  }
  sy_mat b, term, sum;
  memset(&b, 0, sizeof b);
  memset(&sum, 0, sizeof sum);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++)
      b.m[i][j] = ldexp(a->m[i][j], -sq);
  term = sum;
  for (size_t i = 0; i < n; i++)
    term.m[i][i] = sum.m[i][i] = 1.0;
  for (int k = 1; k <= 18; k++) {
    sy_mul(n, &term, &b, &term);
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++) {
        term.m[i][j] /= (double)k;
        sum.m[i][j] += term.m[i][j];
      }
  }
  for (int k = 0; k < sq; k++)
    sy_mul(n, &sum, &sum, &sum);
  *e = sum;
}

/* Lower Cholesky factor of a symmetric positive semidefinite p; pivots below
 * a relative 1e-14 of the largest diagonal (rounding of a rank-deficient
 * covariance) give a zero column. */
static void sy_chol(size_t n, const sy_mat *p, sy_mat *l) {
  double dmax = 0.0;
  for (size_t i = 0; i < n; i++)
    dmax = p->m[i][i] > dmax ? p->m[i][i] : dmax;
  memset(l, 0, sizeof *l);
  for (size_t j = 0; j < n; j++) {
    double d = p->m[j][j];
    for (size_t k = 0; k < j; k++)
      d -= l->m[j][k] * l->m[j][k];
    if (!(d > 1e-14 * dmax))
      continue;
    double ljj = sqrt(d);
    l->m[j][j] = ljj;
    for (size_t i = j + 1; i < n; i++) {
      double s = p->m[i][j];
      for (size_t k = 0; k < j; k++)
        s -= l->m[i][k] * l->m[j][k];
      l->m[i][j] = s / ljj;
    }
  }
}

/* ---- the filter ------------------------------------------------------------------- */

typedef struct sy_filter {
  size_t n;    /* state size: 2 (KT) or 4 (CP)          */
  sy_mat phi;  /* state transition over dt              */
  sy_mat lq;   /* Cholesky factor of the step noise Q   */
  sy_mat lp;   /* Cholesky factor of the stationary P   */
  double c[4]; /* output row: a = c . z                 */
} sy_filter;

static int sy_filter_plan(const mhf_synthetic *p, sy_filter *f, mhf_error *err) {
  size_t n = p->model == MHF_SYNTH_CLOUGH_PENZIEN ? 4 : 2;
  double wg = p->omega_g, zg = p->zeta_g, wf = p->omega_f, zf = p->zeta_f;
  sy_mat a;
  memset(&a, 0, sizeof a);
  memset(f, 0, sizeof *f);
  f->n = n;
  /* z = [x, x'(, u, u')]: x'' = -wg^2 x - 2 zg wg x' - w */
  a.m[0][1] = 1.0;
  a.m[1][0] = -wg * wg;
  a.m[1][1] = -2.0 * zg * wg;
  f->c[0] = -wg * wg; /* a_KT = -(wg^2 x + 2 zg wg x') */
  f->c[1] = -2.0 * zg * wg;
  if (n == 4) {
    /* u'' = a_KT - wf^2 u - 2 zf wf u'; output u'' */
    a.m[2][3] = 1.0;
    a.m[3][0] = f->c[0];
    a.m[3][1] = f->c[1];
    a.m[3][2] = -wf * wf;
    a.m[3][3] = -2.0 * zf * wf;
    f->c[2] = -wf * wf;
    f->c[3] = -2.0 * zf * wf;
  }
  /* Van Loan: exp([[-A, G G^T], [0, A^T]] dt) = [[., F12], [0, F22]],
   * Phi = F22^T, Q = Phi F12; G = -e_1 (the noise enters x'). */
  sy_mat m, e;
  memset(&m, 0, sizeof m);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      m.m[i][j] = -a.m[i][j] * p->dt;
      m.m[n + i][n + j] = a.m[j][i] * p->dt;
    }
  m.m[1][n + 1] = p->dt;
  sy_expm(2 * n, &m, &e);
  sy_mat q;
  memset(&q, 0, sizeof q);
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++)
      f->phi.m[i][j] = e.m[n + j][n + i];
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < n; j++) {
      double s = 0.0;
      for (size_t k = 0; k < n; k++)
        s += f->phi.m[i][k] * e.m[k][n + j];
      q.m[i][j] = s;
    }
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < i; j++)
      q.m[i][j] = q.m[j][i] = 0.5 * (q.m[i][j] + q.m[j][i]);
  /* stationary covariance by doubling: P = sum_k Phi^k Q Phi^kT */
  sy_mat pp = q, fk = f->phi, t1, fkt;
  int converged = 0;
  for (int it = 0; it < 80 && !converged; it++) {
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        fkt.m[i][j] = fk.m[j][i];
    sy_mul(n, &fk, &pp, &t1);
    sy_mul(n, &t1, &fkt, &t1);
    double fmax = 0.0;
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        pp.m[i][j] += t1.m[i][j];
    sy_mul(n, &fk, &fk, &fk);
    for (size_t i = 0; i < n; i++)
      for (size_t j = 0; j < n; j++)
        fmax = fabs(fk.m[i][j]) > fmax ? fabs(fk.m[i][j]) : fmax;
    converged = fmax < 1e-20;
  }
  if (!converged)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "synthetic: the stationary state of the ground filter did not converge "
                         "(damping too small for dt?)");
  for (size_t i = 0; i < n; i++)
    for (size_t j = 0; j < i; j++)
      pp.m[i][j] = pp.m[j][i] = 0.5 * (pp.m[i][j] + pp.m[j][i]);
  sy_chol(n, &q, &f->lq);
  sy_chol(n, &pp, &f->lp);
  return MHF_OK;
}

/* ---- public ----------------------------------------------------------------------- */

void mhf_synthetic_defaults(mhf_synthetic *p) {
  if (!p)
    return;
  memset(p, 0, sizeof *p);
  p->model = MHF_SYNTH_KANAI_TAJIMI;
  p->pga = 350.0;
  p->duration = 30.0;
  p->dt = 0.01;
  p->seed = 1;
  p->omega_g = 15.6;
  p->zeta_g = 0.6;
  p->omega_f = 1.5;
  p->zeta_f = 0.6;
  p->t_rise = 2.0;
  p->t_strong = 12.0;
  p->decay = 0.25;
}

static double sy_envelope(const mhf_synthetic *p, double t) {
  if (p->envelope == MHF_ENVELOPE_NONE)
    return 1.0;
  if (t < p->t_rise) {
    double r = t / p->t_rise;
    return r * r;
  }
  if (t <= p->t_strong)
    return 1.0;
  return sy_exp(-p->decay * (t - p->t_strong));
}

#define SY_BAD(what, ...) \
  mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "synthetic: " what, __VA_ARGS__)

/* 1 when the level is the spectrum's own (S0, or a table without pga) */
static int sy_spectral_level(const mhf_synthetic *p) {
  return p->S0 > 0 || (p->model == MHF_SYNTH_TABLE && !(p->pga > 0));
}

static void sy_finish(mhf_record *r) {
  r->format = MHF_RECORD_AUTO;
  r->dt_source = MHF_RECORD_DT_SYNTHETIC;
  r->t0 = 0.0;
  r->path[0] = '\0';
}

/* Phi(W) of the white and table models, two-sided */
static double sy_phi(const mhf_synthetic *p, double w) {
  if (p->model == MHF_SYNTH_WHITE)
    return w <= p->cutoff ? p->S0 : 0.0;
  return mhf__interp_table(p->tab_w, p->tab_phi, p->ntab, w);
}

/* White and table models by spectral representation: N >= npts bins of
 * spacing dW = 2 pi / (N dt), X_k = sqrt(Phi(W_k) dW / 2) (g1 + j g2) for
 * 0 < k < N/2 (X_0 = X_{N/2} = 0), x_n = sum over the N bins (Hermitian):
 * a Gaussian process, periodic over N dt, whose variance is the Riemann
 * sum of Phi and whose periodogram averages to Phi(W_k). */
static int sy_spectral(const mhf_synthetic *p, double nd, mhf_record **out, mhf_error *err) {
  if (p->model == MHF_SYNTH_WHITE &&
      (!(p->cutoff > 0) || !isfinite(p->cutoff) || p->cutoff > 3.141592653589793 / p->dt))
    return SY_BAD("the white model needs a cutoff %g in (0, pi/dt = %g] rad/s", p->cutoff,
                  3.141592653589793 / p->dt);
  if (p->model == MHF_SYNTH_TABLE && (p->ntab < 2 || !p->tab_w || !p->tab_phi))
    return SY_BAD("the table model needs a table of at least %d points", 2);
  size_t npts = (size_t)nd, N = mhf__fft_good_size(npts);
  mhf_record *r = mhf_record_create(npts, p->dt, err);
  mhf__fft f;
  if (!r || mhf__fft_init(&f, N) != 0) {
    mhf_record_destroy(r);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for a synthetic motion");
  }
  sy_zig zig;
  sy_zig_init(&zig);
  sy_rng g;
  sy_rng_seed(&g, p->seed);
  double dw = 2.0 * 3.141592653589793 / ((double)N * p->dt);
  for (size_t k = 0; k <= N / 2; k++) {
    double g1 = sy_gauss(&zig, &g), g2 = sy_gauss(&zig, &g);
    double s = k == 0 || 2 * k == N ? 0.0 : sqrt(0.5 * sy_phi(p, (double)k * dw) * dw);
    f.X[k] = s * g1 + I * (s * g2);
  }
  mhf__fft_inverse(&f);
  double peak = 0.0;
  size_t ipeak = 0;
  for (size_t k = 0; k < npts; k++) {
    double a = sy_envelope(p, (double)k * p->dt) * f.x[k];
    r->a[k] = a;
    if (fabs(a) > peak) {
      peak = fabs(a);
      ipeak = k;
    }
  }
  mhf__fft_free(&f);
  if (!(peak > 0) || !isfinite(peak)) {
    mhf_record_destroy(r);
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "synthetic: the generated motion has peak %g (a spectrum zero below "
                         "the Nyquist frequency?)",
                         peak);
  }
  if (!sy_spectral_level(p)) {
    double c = p->pga / peak;
    for (size_t k = 0; k < npts; k++)
      r->a[k] = fmin(fmax(r->a[k] * c, -p->pga), p->pga);
    r->a[ipeak] = r->a[ipeak] < 0 ? -p->pga : p->pga;
  }
  sy_finish(r);
  *out = r;
  return MHF_OK;
}

int mhf_record_synthetic(const mhf_synthetic *p, mhf_record **out, mhf_error *err) {
  if (!out)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_synthetic: out is NULL");
  *out = NULL;
  if (!p)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_synthetic: no parameters");
  if ((unsigned)p->model > MHF_SYNTH_TABLE)
    return SY_BAD("unknown model %d", (int)p->model);
  if ((unsigned)p->envelope > MHF_ENVELOPE_NONE)
    return SY_BAD("unknown envelope %d", (int)p->envelope);
  if (!(p->S0 >= 0) || !isfinite(p->S0))
    return SY_BAD("S0 %g must be positive", p->S0);
  if (!sy_spectral_level(p) && (!(p->pga > 0) || !isfinite(p->pga)))
    return SY_BAD("pga %g must be positive", p->pga);
  if (!(p->dt > 0) || !isfinite(p->dt))
    return SY_BAD("dt %g must be positive", p->dt);
  if (!(p->duration > 0) || !isfinite(p->duration))
    return SY_BAD("duration %g must be positive", p->duration);
  double nd = floor(p->duration / p->dt + 0.5);
  if (nd < 2)
    return SY_BAD("duration %g is less than two steps of dt %g", p->duration, p->dt);
  if (nd > MHF_SYNTHETIC_NPTS_MAX)
    return SY_BAD("duration / dt = %.3g samples is more than the %d allowed", nd,
                  MHF_SYNTHETIC_NPTS_MAX);
  if (p->model == MHF_SYNTH_WHITE || p->model == MHF_SYNTH_TABLE)
    return sy_spectral(p, nd, out, err);
  if (!(p->omega_g > 0) || !isfinite(p->omega_g) || !(p->zeta_g > 0) || !isfinite(p->zeta_g))
    return SY_BAD("omega_g %g and zeta_g %g must be positive", p->omega_g, p->zeta_g);
  if (!(p->omega_g * p->dt < 3.141592653589793))
    return SY_BAD("omega_g %g rad/s is above the Nyquist frequency pi/dt = %g rad/s", p->omega_g,
                  3.141592653589793 / p->dt);
  if (p->model == MHF_SYNTH_CLOUGH_PENZIEN &&
      (!(p->omega_f > 0) || !isfinite(p->omega_f) || !(p->zeta_f > 0) || !isfinite(p->zeta_f)))
    return SY_BAD("omega_f %g and zeta_f %g must be positive for Clough-Penzien", p->omega_f,
                  p->zeta_f);
  if (!(p->t_rise >= 0) || !isfinite(p->t_rise))
    return SY_BAD("t_rise %g must be 0 or more", p->t_rise);
  if (!(p->t_strong >= p->t_rise) || !isfinite(p->t_strong))
    return SY_BAD("t_strong %g must not be before t_rise %g", p->t_strong, p->t_rise);
  if (!(p->decay >= 0) || !isfinite(p->decay))
    return SY_BAD("decay %g must be 0 or more", p->decay);

  sy_filter f;
  int rc = sy_filter_plan(p, &f, err);
  if (rc)
    return rc;
  size_t npts = (size_t)nd, n = f.n;
  mhf_record *r = mhf_record_create(npts, p->dt, err);
  if (!r)
    return err ? err->code : MHF_ENOMEM;

  sy_zig zig;
  sy_zig_init(&zig);
  sy_rng g;
  sy_rng_seed(&g, p->seed);
  double z[4] = {0, 0, 0, 0}, xi[4] = {0, 0, 0, 0}, zn[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < n; i++)
    xi[i] = sy_gauss(&zig, &g);
  for (size_t i = 0; i < n; i++) {
    double s = 0.0;
    for (size_t j = 0; j <= i; j++)
      s += f.lp.m[i][j] * xi[j];
    z[i] = s;
  }
  double peak = 0.0;
  size_t ipeak = 0;
  for (size_t k = 0; k < npts; k++) {
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
      s += f.c[i] * z[i];
    double a = sy_envelope(p, (double)k * p->dt) * s;
    r->a[k] = a;
    if (fabs(a) > peak) {
      peak = fabs(a);
      ipeak = k;
    }
    for (size_t i = 0; i < n; i++)
      xi[i] = sy_gauss(&zig, &g);
    for (size_t i = 0; i < n; i++) {
      double t = 0.0;
      for (size_t j = 0; j < n; j++)
        t += f.phi.m[i][j] * z[j];
      for (size_t j = 0; j <= i; j++)
        t += f.lq.m[i][j] * xi[j];
      zn[i] = t;
    }
    memcpy(z, zn, sizeof z);
  }
  if (!(peak > 0) || !isfinite(peak)) {
    mhf_record_destroy(r);
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "synthetic: the generated motion has peak %g", peak);
  }
  if (sy_spectral_level(p)) {
    /* the filters are driven by unit white noise (two-sided PSD 1 / (2 pi)) */
    double c = sqrt(2.0 * 3.141592653589793 * p->S0);
    for (size_t k = 0; k < npts; k++)
      r->a[k] *= c;
    sy_finish(r);
    *out = r;
    return MHF_OK;
  }
  /* scale; rounding may leave a sample a last bit above pga: clamp it */
  double c = p->pga / peak;
  for (size_t k = 0; k < npts; k++) {
    double a = r->a[k] * c;
    if (fabs(a) > p->pga)
      a = a < 0 ? -p->pga : p->pga;
    r->a[k] = a;
  }
  r->a[ipeak] = r->a[ipeak] < 0 ? -p->pga : p->pga;
  sy_finish(r);
  *out = r;
  return MHF_OK;
}
