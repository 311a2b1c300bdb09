/* test_modal_freq.c - the modal frequency-domain solver (mhf/freq_modal.h)
 * against the direct solve of E10 at every frequency (a different
 * algorithm: one zsytrf per frequency), and the FFT time response through
 * either solver:
 *  - random-ish shear buildings with dampers in every storey: C = 0 and
 *    S proportional to K (classical), Rayleigh C with unrelated S and a
 *    viscous damper (state-space form), a consistent (non-diagonal) mass,
 *    the viscous linearization (a real pencil);
 *  - repeated frequencies (two identical uncoupled sub-structures; a
 *    symmetric ring) and a defective pencil: where the basis is
 *    ill-conditioned auto falls back to direct and says so, forced modal is
 *    an error, and the answer is right either way;
 *  - time responses (frame6 Case III, aliases solved exactly or not, a
 *    viscous damper, free vibration) modal vs direct, and a selection of
 *    outputs against the full run;
 *  - the case key analysis.outputs: what it stores, and its errors;
 *  - the variants of the many-bin path (the factors' SSE2, AVX2 and AVX-512
 *    code, the DGEMM of split factors and the ZGEMM): the same bits from
 *    every instruction set, each product against the direct solve, on bin
 *    sets that are unsorted, of odd length, with zeros and negatives; and a
 *    bin on an undamped resonance named alike by all.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "frame6.h"
#include "frequency/freq_modal_impl.h"
#include "harness.h"
#include "mhf/case.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/modal.h"
#include "mhf/response.h"

/* 1e-8: the agreement asked of the modal solver. The models here have
 * condition numbers below ~1e5 at their resonances, so both solvers are
 * good to ~1e-11: the tolerance leaves room but fails on any real error
 * (a dropped mode or a wrong conjugate is O(1)). */
#define TOL_AGREE 1e-8
/* 1e-9 of the peak: time histories of the two solvers, which differ only
 * by the rounding of the frequency-domain solves (see TOL_AGREE) */
#define TOL_HISTORY 1e-9

static unsigned long long rng_state = 0x9e3779b97f4a7c15ULL;
static double rnd(void) {
  rng_state = rng_state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rng_state >> 11) / 9007199254740992.0;
}

enum { C_NONE, C_RAYLEIGH };

/* n-storey shear building, an MHF damper in every storey; prop: gains
 * proportional to the storey stiffness (S proportional to K) */
static mhf_model *shear(size_t n, int damping, int prop) {
  mhf_model *m = mhf_model_create(n, n, NULL);
  double *k = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 1.0 + 0.5 * rnd();
    k[i] = 800.0 * (1.0 + 0.6 * rnd());
  }
  for (size_t i = 0; i < n; i++) {
    m->K[i + i * n] += k[i];
    if (i + 1 < n) {
      m->K[i + i * n] += k[i + 1];
      m->K[i + (i + 1) * n] -= k[i + 1];
      m->K[(i + 1) + i * n] -= k[i + 1];
    }
  }
  for (size_t s = 0; s < n; s++) {
    mhf_damper *d = &m->dampers[s];
    snprintf(d->name, sizeof d->name, "s%zu", s + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = prop ? 0.3 * k[s] : k[s] * (0.1 + 0.5 * rnd());
    d->L[s] = 1;
    if (s > 0)
      d->L[s - 1] = -1;
  }
  if (damping == C_RAYLEIGH)
    for (size_t i = 0; i < n * n; i++)
      m->C[i] = 0.05 * m->M[i] + 0.001 * m->K[i];
  free(k);
  return m;
}

static double wmax_of(const mhf_linear *L) {
  double w = 0;
  for (size_t r = 0; r < L->n; r++)
    w = fmax(w, L->modes->omega[r]);
  return w;
}

/* frequencies: 0, negatives, a grid to 2 omega_max and each natural
 * frequency (the resonances, where errors are largest) */
static size_t freq_set(const mhf_linear *L, double *w, size_t max) {
  size_t nw = 0;
  double wm = wmax_of(L);
  w[nw++] = 0.0;
  for (size_t r = 0; r < L->n && nw < max; r++)
    w[nw++] = L->modes->omega[r] * (1 + 1e-3 * (double)(r % 3));
  for (size_t k = 1; nw < max; k++)
    w[nw++] = (k % 7 == 0 ? -1.0 : 1.0) * 2.0 * wm * (double)k / 200.0;
  return nw;
}

/* largest over frequencies of ||Y - Y_direct||_inf / ||Y_direct||_inf */
static double worst_vs_direct(mhf_linear *L, const double *w, size_t nw, const double complex *Y) {
  size_t n = L->n;
  double complex *yd = malloc(n * sizeof(double complex));
  double worst = 0;
  for (size_t k = 0; k < nw; k++) {
    if (mhf_linear_ground(L, NULL, w[k], yd, NULL) != 0) {
      worst = INFINITY;
      break;
    }
    double dm = 0, ym = 0;
    for (size_t i = 0; i < n; i++) {
      dm = fmax(dm, cabs(Y[i + k * n] - yd[i]));
      ym = fmax(ym, cabs(yd[i]));
    }
    double e = dm / ym;
    if (!(e <= worst))
      worst = e;
  }
  free(yd);
  return worst;
}

static void check_modal(const char *what, mhf_model *m, mhf_linearization kind,
                        mhf_modal_form want) {
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, &(mhf_linear_options){.kind = kind}, &err);
  if (!check_true(what, L != NULL))
    return;
  double defect = 0, cond = 0;
  mhf_freq_modal *p = mhf_freq_modal_create(L, &defect, &cond, &err);
  char w[256];
  snprintf(w, sizeof w, "%s: modal plan made (defect %.2g, condition %.3g)", what, defect, cond);
  if (!check_true(w, p != NULL)) {
    printf("  %s\n", err.message);
    mhf_linear_destroy(L);
    return;
  }
  snprintf(w, sizeof w, "%s: form is %s (coupling %.2g)", what,
           want == MHF_MODAL_CLASSICAL ? "classical" : "state space", p->coupling);
  check_true(w, p->form == want);
  double wv[300];
  size_t nw = freq_set(L, wv, 300), n = m->n;
  double complex *Y = malloc(n * nw * sizeof(double complex));
  int rc = mhf_freq_modal_ground(p, L, NULL, n, wv, nw, Y, &err);
  snprintf(w, sizeof w, "%s: modal vs direct at %zu frequencies (0, negatives, resonances)", what,
           nw);
  check_le(w, rc ? INFINITY : worst_vs_direct(L, wv, nw, Y), TOL_AGREE);
  /* damper deformations through projected rows against L_j Y of the direct */
  size_t nd = m->nd;
  double *R = malloc(nd * n * sizeof(double));
  for (size_t j = 0; j < nd; j++)
    for (size_t l = 0; l < n; l++)
      R[j + l * nd] = m->dampers[j].L[l];
  double complex *D = malloc(nd * nw * sizeof(double complex)),
                 *yd = malloc(n * sizeof(double complex));
  rc = mhf_freq_modal_ground(p, L, R, nd, wv, nw, D, &err);
  double worst = rc ? INFINITY : 0;
  for (size_t k = 0; k < nw && !rc; k++) {
    mhf_linear_ground(L, NULL, wv[k], yd, NULL);
    double dm = 0, dx = 0;
    for (size_t j = 0; j < nd; j++) {
      double complex s = 0;
      for (size_t l = 0; l < n; l++)
        s += R[j + l * nd] * yd[l];
      dm = fmax(dm, cabs(D[j + k * nd] - s));
      dx = fmax(dx, cabs(s));
    }
    worst = fmax(worst, dm / dx);
  }
  snprintf(w, sizeof w, "%s: damper deformations (projected rows) vs direct", what);
  check_le(w, worst, TOL_AGREE);
  free(R);
  free(D);
  free(yd);
  free(Y);
  mhf_freq_modal_destroy(p);
  mhf_linear_destroy(L);
}

static void test_shear_buildings(void) {
  size_t ns[] = {3, 8, 40};
  for (size_t q = 0; q < 3; q++) {
    size_t n = ns[q];
    char w[96];
    mhf_model *m = shear(n, C_NONE, 0);
    snprintf(w, sizeof w, "shear n=%zu, C = 0", n);
    check_modal(w, m, MHF_LINEARIZATION_HYSTERETIC, MHF_MODAL_CLASSICAL);
    mhf_model_destroy(m);
    m = shear(n, C_RAYLEIGH, 1);
    snprintf(w, sizeof w, "shear n=%zu, Rayleigh C, S prop. to K", n);
    check_modal(w, m, MHF_LINEARIZATION_HYSTERETIC, MHF_MODAL_CLASSICAL);
    mhf_model_destroy(m);
    m = shear(n, C_RAYLEIGH, 0);
    snprintf(w, sizeof w, "shear n=%zu, Rayleigh C, unrelated S", n);
    check_modal(w, m, MHF_LINEARIZATION_HYSTERETIC, MHF_MODAL_STATE_SPACE);
    snprintf(w, sizeof w, "shear n=%zu, viscous linearization (real pencil)", n);
    check_modal(w, m, MHF_LINEARIZATION_VISCOUS, MHF_MODAL_CLASSICAL);
    /* a viscous damper in storey 1 on top of C = 0: non-classical */
    memset(m->C, 0, n * n * sizeof(double));
    m->dampers[0].law = MHF_LAW_VISCOUS;
    m->dampers[0].gain = 5.0;
    snprintf(w, sizeof w, "shear n=%zu, a viscous damper in storey 1", n);
    check_modal(w, m, MHF_LINEARIZATION_HYSTERETIC, MHF_MODAL_STATE_SPACE);
    /* consistent-mass-like coupling: the Cholesky path */
    for (size_t i = 0; i + 1 < n; i++)
      m->M[i + (i + 1) * n] = m->M[(i + 1) + i * n] = 0.1;
    snprintf(w, sizeof w, "shear n=%zu, non-diagonal mass", n);
    check_modal(w, m, MHF_LINEARIZATION_HYSTERETIC, MHF_MODAL_STATE_SPACE);
    mhf_model_destroy(m);
  }
}

/* auto and forced modal on a model whose basis may be ill-conditioned:
 * expect REFUSED (the plan refuses the basis), VERIFY_FAILS (the plan is
 * made, the check against the direct solve refuses it) or ACCEPTED; near >
 * 0: the plan must have made near-repeated modes orthogonal (near_error
 * > 0), 0: must not have, -1: either */
enum { ACCEPTED, REFUSED, VERIFY_FAILS };
static void check_fallback_near(const char *what, mhf_model *m, int expect, int near) {
  int expect_rejected = expect == REFUSED;
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  if (!check_true(what, L != NULL))
    return;
  double defect = 0, cond = 0;
  mhf_freq_modal *p = mhf_freq_modal_create(L, &defect, &cond, &err);
  char w[320];
  int rejected = p == NULL;
  snprintf(w, sizeof w, "%s: basis %s (defect %.3g, condition %.3g)", what,
           expect_rejected ? "rejected as ill-conditioned" : "accepted", defect, cond);
  check_true(w, rejected == expect_rejected);
  if (rejected) {
    snprintf(w, sizeof w, "%s: rejection is MHF_ESINGULAR saying why", what);
    check_true(w, err.code == MHF_ESINGULAR && strstr(err.message, "ill-conditioned") != NULL);
  }
  if (p && near >= 0) {
    snprintf(w, sizeof w, "%s: near-repeated modes made orthogonal: %s (near_error %.3g)", what,
             near ? "yes" : "no", p->near_error);
    check_true(w, near ? p->near_error > 0 : p->near_error == 0);
  }
  mhf_freq_modal_destroy(p);
  if (expect == VERIFY_FAILS)
    rejected = 1; /* what auto and forced modal do */
  size_t n = m->n;
  double wv[300];
  size_t nw = freq_set(L, wv, 300);
  double complex *Y = malloc(n * nw * sizeof(double complex));
  /* many frequencies, so that auto would pick the modal solver by size */
  double *wb = malloc(20000 * sizeof(double));
  double complex *Yb = malloc(n * 20000 * sizeof(double complex));
  for (size_t k = 0; k < 20000; k++)
    wb[k] = wv[k % nw];
  mhf_solver_report rep;
  mhf_warnings warn = {0};
  size_t nw0 = warn.n;
  int rc = mhf_freq_response(L, MHF_SOLVER_AUTO, wb, 20000, Yb, &rep, &warn, &err);
  snprintf(w, sizeof w, "%s: auto runs", what);
  check_true(w, rc == 0);
  if (rejected) {
    snprintf(w, sizeof w, "%s: auto fell back to direct", what);
    check_true(w, rep.used == MHF_SOLVER_DIRECT && rep.fell_back);
    snprintf(w, sizeof w, "%s: ... and says so in a warning", what);
    check_true(w, warn.n == nw0 + 1 && strstr(warn.text[nw0], "modal solver not used") != NULL);
    if (warn.n > nw0)
      printf("  warning: %s\n", warn.text[nw0]);
  } else {
    snprintf(w, sizeof w, "%s: auto used the modal solver", what);
    check_true(w, rep.used == MHF_SOLVER_MODAL);
  }
  snprintf(w, sizeof w, "%s: auto's answer vs direct", what);
  check_le(w, rc ? INFINITY : worst_vs_direct(L, wb, nw, Yb), TOL_AGREE);
  rc = mhf_freq_response(L, MHF_SOLVER_MODAL, wv, nw, Y, &rep, NULL, &err);
  if (rejected) {
    snprintf(w, sizeof w, "%s: forced modal is an error, not an answer", what);
    check_true(w, rc == (expect == REFUSED ? MHF_ESINGULAR : MHF_ENUMERIC) &&
                      strstr(err.message, "solver modal") != NULL);
  } else {
    snprintf(w, sizeof w, "%s: forced modal vs direct", what);
    check_le(w, rc ? INFINITY : worst_vs_direct(L, wv, nw, Y), TOL_AGREE);
  }
  free(Y);
  free(wb);
  free(Yb);
  mhf_linear_destroy(L);
}

static void check_fallback(const char *what, mhf_model *m, int expect_rejected) {
  check_fallback_near(what, m, expect_rejected ? REFUSED : ACCEPTED, -1);
}

/* two identical 3-storey sub-structures side by side, not connected */
static mhf_model *twin(int damping) {
  rng_state = 42;
  mhf_model *a = shear(3, C_NONE, 0);
  size_t n = 6;
  mhf_model *m = mhf_model_create(n, 6, NULL);
  for (size_t b = 0; b < 2; b++) {
    for (size_t i = 0; i < 3; i++)
      for (size_t j = 0; j < 3; j++) {
        m->M[(3 * b + i) + (3 * b + j) * n] = a->M[i + j * 3];
        m->K[(3 * b + i) + (3 * b + j) * n] = a->K[i + j * 3];
      }
    for (size_t s = 0; s < 3; s++) {
      mhf_damper *d = &m->dampers[3 * b + s];
      snprintf(d->name, sizeof d->name, "b%zus%zu", b + 1, s + 1);
      d->law = MHF_LAW_MHF;
      d->mu = a->dampers[s].mu;
      d->gain = a->dampers[s].gain;
      d->L[3 * b + s] = 1;
      if (s > 0)
        d->L[3 * b + s - 1] = -1;
    }
  }
  if (damping == C_RAYLEIGH)
    for (size_t i = 0; i < n * n; i++)
      m->C[i] = 0.05 * m->M[i] + 0.001 * m->K[i];
  mhf_model_destroy(a);
  return m;
}

/* a symmetric plan: nr identical masses on a ring, each tied to the ground
 * and to its neighbours, a damper on every ring spring and one from every
 * mass to the ground: every mode but two is double, and the model does not
 * split into blocks */
static mhf_model *ring(size_t nr, int damping) {
  mhf_model *m = mhf_model_create(nr, 2 * nr, NULL);
  double k0 = 1000, k = 400;
  for (size_t i = 0; i < nr; i++) {
    size_t j = (i + 1) % nr;
    m->M[i + i * nr] = 1.5;
    m->K[i + i * nr] += k0 + 2 * k;
    m->K[i + j * nr] -= k;
    m->K[j + i * nr] -= k;
    mhf_damper *d = &m->dampers[i];
    snprintf(d->name, sizeof d->name, "r%zu", i + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = 300;
    d->L[i] = 1;
    d->L[j] = -1;
    d = &m->dampers[nr + i];
    snprintf(d->name, sizeof d->name, "g%zu", i + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = 100;
    d->L[i] = 1;
  }
  /* the ground excites a mixture of the modes (not the uniform one only) */
  for (size_t i = 0; i < nr; i++)
    m->r[i] = cos(0.7 + 2 * M_PI * (double)i / (double)nr);
  if (damping == C_RAYLEIGH)
    for (size_t i = 0; i < nr * nr; i++)
      m->C[i] = 0.05 * m->M[i] + 0.001 * m->K[i];
  return m;
}

/* (K + jS, M) with M = I, K = [[k0, -k], [-k, k0]], S = diag(2k (1 + e), 0):
 * at e = 0 the discriminant (2jk)^2 + 4k^2 vanishes and the pencil is
 * defective (a double eigenvalue with a single eigenvector x, x^T x = 0) */
static mhf_model *defective(double e) {
  mhf_model *m = mhf_model_create(2, 1, NULL);
  double k0 = 1000, k = 300;
  m->M[0] = m->M[3] = 1;
  m->K[0] = m->K[3] = k0;
  m->K[1] = m->K[2] = -k;
  mhf_damper *d = &m->dampers[0];
  snprintf(d->name, sizeof d->name, "d1");
  d->law = MHF_LAW_MHF;
  d->mu = 0.2;
  d->gain = 2 * k * (1 + e) * M_PI / (4 * 0.2); /* s = 4 mu g / pi = 2k (1 + e) */
  d->L[0] = 1;
  return m;
}

/* twin with the second sub-structure stiffer by a factor 1 + e: its
 * frequencies are the first one's times sqrt(1 + e), near-repeated */
static mhf_model *twin_detuned(int damping, double e) {
  mhf_model *m = twin(damping);
  size_t n = m->n;
  for (size_t i = 3; i < 6; i++)
    for (size_t j = 3; j < 6; j++)
      m->K[i + j * n] *= 1 + e;
  return m;
}

static void test_ill_conditioned(void) {
  /* exactly repeated frequencies (identical sub-structures, symmetric
   * plans): the vectors of each cluster are re-orthonormalised and the
   * modal solver is right (CLUSTER_TOL in freq_modal.c) */
  mhf_model *m = twin(C_RAYLEIGH);
  check_fallback("twin sub-structures, Rayleigh C (state space, repeated poles)", m, 0);
  mhf_model_destroy(m);
  m = twin(C_NONE);
  check_fallback("twin sub-structures, C = 0", m, 0);
  mhf_model_destroy(m);
  m = ring(6, C_NONE);
  check_fallback("ring of 6 (symmetric plan, double modes), C = 0", m, 0);
  mhf_model_destroy(m);
  m = ring(6, C_RAYLEIGH);
  check_fallback("ring of 6 (symmetric plan, double modes), Rayleigh C", m, 0);
  mhf_model_destroy(m);
  m = ring(9, C_RAYLEIGH);
  check_fallback("ring of 9 (symmetric plan, double modes), Rayleigh C", m, 0);
  mhf_model_destroy(m);
  /* near-repeated, not equal: vectors mixed by rounding (eps / gap), not
   * orthogonal by as much, are made orthogonal pair by pair
   * (orthonormalise_near in freq_modal.c) and the answer is right; where
   * the blocks are uncoupled and C = 0, zgeev keeps them apart and there is
   * nothing to do */
  m = twin_detuned(C_NONE, 1e-8);
  check_fallback("twin detuned by 1e-8 (near-repeated, uncoupled blocks), C = 0", m, 0);
  mhf_model_destroy(m);
  {
    const double es[] = {1e-6, 1e-8, 1e-10, 1e-12};
    for (size_t k = 0; k < sizeof es / sizeof es[0]; k++) {
      char w[160];
      snprintf(w, sizeof w, "twin detuned by %.0e (near-repeated), Rayleigh C", es[k]);
      m = twin_detuned(C_RAYLEIGH, es[k]);
      check_fallback_near(w, m, ACCEPTED, 1);
      mhf_model_destroy(m);
    }
  }
  /* far enough apart: accepted and right, nothing to do */
  m = twin_detuned(C_RAYLEIGH, 1e-3);
  check_fallback_near("twin detuned by 1e-3, Rayleigh C", m, ACCEPTED, 0);
  mhf_model_destroy(m);
  m = defective(0.0);
  check_fallback("defective pencil", m, 1);
  mhf_model_destroy(m);
  /* near-defective: eigenvalue condition ~ 1/sqrt(1e-6), accepted, right */
  m = defective(1e-6);
  check_fallback("near-defective pencil (1e-6 away)", m, 0);
  mhf_model_destroy(m);
  /* nearer: condition 2e4 (below the plan's limit), the modal sum wrong by
   * ~ kappa^2 eps = 3e-7; the check against the direct solve refuses it */
  m = defective(1e-9);
  check_fallback_near("near-defective pencil (1e-9 away)", m, VERIFY_FAILS, -1);
  mhf_model_destroy(m);
}

/* ---- time responses ---- */

/* MODEL.md 6.2 with 0.5 % classical damping (of the undamped modes) */
static mhf_model *frame6(double g) {
  return test_frame6(g, 0.005);
}

static double *motion(size_t npts, double dt) {
  double *a = malloc((npts ? npts : 1) * sizeof(double));
  for (size_t k = 0; k < npts; k++) {
    double t = (double)k * dt;
    a[k] = 100 * exp(-0.3 * t) * (sin(7.1 * t) + 0.6 * sin(19.3 * t + 0.4) + 0.3 * sin(41 * t)) *
           (t < 8 ? 1.0 : 0.0);
  }
  if (npts)
    a[0] = 0;
  return a;
}

/* largest |a - b| / peak(b) over the columns both have (b's columns that
 * are NaN in a are skipped: not requested) */
static double hist_diff(const double *a, const double *b, size_t nt, size_t m) {
  double e = 0, pk = 0;
  for (size_t k = 0; k < nt * m; k++) {
    pk = fmax(pk, fabs(b[k]));
    if (!isnan(a[k]))
      e = fmax(e, fabs(a[k] - b[k]));
  }
  return pk > 0 ? e / pk : e;
}

static void compare_solvers(const char *what, mhf_model *m, double dt, size_t npts, int free_vib) {
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  double *ag = motion(npts, dt);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = npts;
  rec.dt = dt;
  rec.a = ag;
  double *y0 = calloc(m->n, sizeof(double));
  y0[m->n - 1] = 1.0;
  mhf_response_options ro = {.duration = free_vib ? 8.0 : 0.0,
                             .pad = -1,
                             .dt = free_vib ? dt : 0.0,
                             .solver = MHF_SOLVER_DIRECT};
  mhf_history *hd = NULL, *hm = NULL;
  mhf_response_info id, im;
  int rc = mhf_linear_response(L, free_vib ? NULL : &rec, free_vib ? y0 : NULL, NULL, &ro, &hd, &id,
                               &err);
  ro.solver = MHF_SOLVER_MODAL;
  rc |= mhf_linear_response(L, free_vib ? NULL : &rec, free_vib ? y0 : NULL, NULL, &ro, &hm, &im,
                            &err);
  ro.solver = MHF_SOLVER_AUTO;
  const mhf_solver_report rd = id.solver, rm = im.solver;
  char w[200];
  snprintf(w, sizeof w, "%s: both solvers run (modal %s, verified to %.2g at %zu frequencies)",
           what, rm.form == MHF_MODAL_CLASSICAL ? "classical" : "state space", rm.verify_rel,
           rm.verify_count);
  if (check_true(w, rc == 0 && rd.used == MHF_SOLVER_DIRECT && rm.used == MHF_SOLVER_MODAL)) {
    size_t nt = hd->nt, n = m->n, nd = m->nd;
    snprintf(w, sizeof w, "%s: displacements, modal vs direct (of the peak)", what);
    check_le(w, hist_diff(hm->y, hd->y, nt, n), TOL_HISTORY);
    snprintf(w, sizeof w, "%s: absolute accelerations, modal vs direct", what);
    check_le(w, hist_diff(hm->a, hd->a, nt, n), TOL_HISTORY);
    snprintf(w, sizeof w, "%s: deformations, modal vs direct", what);
    check_le(w, hist_diff(hm->d, hd->d, nt, nd), TOL_HISTORY);
    snprintf(w, sizeof w, "%s: damper forces, modal vs direct", what);
    check_le(w, hist_diff(hm->f, hd->f, nt, nd), TOL_HISTORY);
    snprintf(w, sizeof w, "%s: same padding energy fraction", what);
    check_rel(w, im.padding_energy_fraction, id.padding_energy_fraction, 1e-6);
  } else
    printf("  %s\n", err.message);
  if (!free_vib && hd) {
    /* outputs: the top DOF and two dampers */
    size_t dofs[1] = {m->n - 1}, dmp[2] = {0, m->nd - 1};
    mhf_response_options sel = ro;
    sel.dofs = dofs, sel.ndofs = 1, sel.dampers = dmp, sel.ndampers = 2;
    mhf_history *hs = NULL;
    rc = mhf_linear_response(L, &rec, NULL, NULL, &sel, &hs, NULL, &err);
    snprintf(w, sizeof w, "%s: selected outputs run", what);
    if (check_true(w, rc == 0)) {
      size_t nt = hd->nt, n = m->n, nd = m->nd;
      int nan_ok = 1, have = 1;
      for (size_t k = 0; k < nt; k++) {
        for (size_t i = 0; i < n; i++)
          if ((i == dofs[0]) == (isnan(hs->y[k * n + i]) || isnan(hs->a[k * n + i])))
            nan_ok = 0;
        for (size_t j = 0; j < nd; j++) {
          int want = j == dmp[0] || j == dmp[1];
          if (want == (isnan(hs->d[k * nd + j]) || isnan(hs->f[k * nd + j])))
            nan_ok = 0;
        }
      }
      snprintf(w, sizeof w, "%s: only the selected columns are computed (others NaN)", what);
      check_true(w, nan_ok && have);
      snprintf(w, sizeof w, "%s: selected displacement = the full run's", what);
      check_le(w, hist_diff(hs->y, hd->y, nt, n), TOL_HISTORY);
      snprintf(w, sizeof w, "%s: selected acceleration = the full run's", what);
      check_le(w, hist_diff(hs->a, hd->a, nt, n), TOL_HISTORY);
      snprintf(w, sizeof w, "%s: selected deformations and forces = the full run's", what);
      check_le(w, fmax(hist_diff(hs->d, hd->d, nt, nd), hist_diff(hs->f, hd->f, nt, nd)),
               TOL_HISTORY);
    }
    mhf_history_destroy(hs);
  }
  mhf_history_destroy(hd);
  mhf_history_destroy(hm);
  free(ag);
  free(y0);
  mhf_linear_destroy(L);
}

static void test_time_responses(void) {
  mhf_model *m = frame6(490.5);
  /* dt 0.02: the highest mode is above ws/20, the m = +-1 aliases are exact */
  compare_solvers("frame6 Case III, dt 0.02 (exact aliases)", m, 0.02, 600, 0);
  /* dt 0.002: all aliases by the high-frequency expansion */
  compare_solvers("frame6 Case III, dt 0.002", m, 0.002, 5000, 0);
  compare_solvers("frame6 Case III, free vibration", m, 0.01, 0, 1);
  /* a viscous damper (damper force j W c Delta) */
  m->dampers[3].law = MHF_LAW_VISCOUS;
  m->dampers[3].gain = 20.0;
  compare_solvers("frame6 with a viscous damper", m, 0.02, 600, 0);
  mhf_model_destroy(m);
  rng_state = 7;
  m = shear(40, C_RAYLEIGH, 0);
  compare_solvers("shear n=40, Rayleigh C", m, 0.01, 1200, 0);
  mhf_model_destroy(m);
}

static void test_response_fallback(void) {
  /* the time response with an ill-conditioned basis: auto falls back with
   * a warning, forced modal is an error */
  mhf_model *m = defective(0.0);
  mhf_linear *L = mhf_linear_create(m, NULL, NULL);
  double *ag = motion(400, 0.01);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = 400;
  rec.dt = 0.01;
  rec.a = ag;
  mhf_response_options rq = {.pad = -1, .solver = MHF_SOLVER_AUTO};
  mhf_history *ha = NULL, *hd = NULL, *hm = NULL;
  mhf_response_info ri;
  mhf_error err;
  int rc = mhf_linear_response(L, &rec, NULL, NULL, &rq, &ha, &ri, &err);
  check_true("defective pencil, time response, auto: runs on the direct solver",
             rc == 0 && ri.solver.used == MHF_SOLVER_DIRECT && ri.solver.fell_back);
  check_true("... with a warning", ri.warnings.n > 0);
  rq.solver = MHF_SOLVER_DIRECT;
  rc |= mhf_linear_response(L, &rec, NULL, NULL, &rq, &hd, NULL, &err);
  if (rc == 0)
    check_le("... and its answer is the direct one", hist_diff(ha->y, hd->y, ha->nt, 2), 0.0);
  rq.solver = MHF_SOLVER_MODAL;
  rc = mhf_linear_response(L, &rec, NULL, NULL, &rq, &hm, NULL, &err);
  check_true("defective pencil, time response, forced modal: an error, no history",
             rc == MHF_ESINGULAR && hm == NULL);
  mhf_history_destroy(ha);
  mhf_history_destroy(hd);
  free(ag);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

/* ---- analysis.outputs in a case file ---- */

static int parse_outputs(const char *outputs, mhf_case **cs, mhf_error *err) {
  char text[1024];
  snprintf(text, sizeof text,
           "structure: {mass: [1, 1, 1], stiffness: [[2, -1, 0], [-1, 2, -1], [0, -1, 1]]}\n"
           "dampers:\n"
           "  - {name: a, law: mhf, mu: 0.2, gain: 1, L: {1: 1}}\n"
           "  - {name: b, law: mhf, mu: 0.2, gain: 1, L: {1: -1, 2: 1}}\n"
           "  - {name: top, law: viscous, gain: 0.1, L: {2: -1, 3: 1}}\n"
           "initial: {displacement: [0, 0, 1]}\n"
           "analysis:\n"
           "  outputs: %s\n",
           outputs);
  return mhf_case_parse("outputs.yaml", NULL, text, strlen(text), NULL, cs, err);
}

static void test_case_outputs(void) {
  mhf_case *cs = NULL;
  mhf_error err;
  int rc = parse_outputs("{dofs: [3, 1], dampers: [top, a]}", &cs, &err);
  check_true("outputs {dofs: [3, 1], dampers: [top, a]} parses", rc == 0);
  if (!rc)
    check_true("... stored 0-based, increasing: dofs {0, 2}, dampers {0, 2}",
               cs->has_outputs && cs->nout_dofs == 2 && cs->out_dofs[0] == 0 &&
                   cs->out_dofs[1] == 2 && cs->nout_dampers == 2 && cs->out_dampers[0] == 0 &&
                   cs->out_dampers[1] == 2);
  mhf_case_destroy(cs);
  cs = NULL;
  rc = parse_outputs("{dofs: all}", &cs, &err);
  check_true("outputs {dofs: all}: every DOF, no damper",
             rc == 0 && cs->has_outputs && cs->nout_dofs == 3 && cs->nout_dampers == 0);
  mhf_case_destroy(cs);
  cs = NULL;
  /* without the key: everything, has_outputs 0 */
  const char *plain = "structure: {mass: 1, stiffness: 4}\ninitial: {displacement: [1]}\n";
  rc = mhf_case_parse("plain.yaml", NULL, plain, strlen(plain), NULL, &cs, &err);
  check_true("no outputs key: has_outputs 0", rc == 0 && !cs->has_outputs);
  mhf_case_destroy(cs);
  struct {
    const char *val, *msg;
  } bad[] = {{"{dampers: [tp]}", "no damper is named 'tp' (did you mean 'top'?)"},
             {"{dofs: [4]}", "whole number from 1 to 3"},
             {"{dofs: [2, 2]}", "lists DOF 2 twice"},
             {"{dampers: [a, a]}", "lists damper a twice"},
             {"{dofs: []}", "names no outputs"},
             {"{}", "names no outputs"},
             {"{dof: [1]}", "unknown key 'dof' in analysis.outputs (did you mean 'dofs'?)"},
             {"[1, 2]", "must be a mapping"}};
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    cs = NULL;
    rc = parse_outputs(bad[k].val, &cs, &err);
    char w[256];
    snprintf(w, sizeof w, "outputs: %s is an input error at line 8 saying \"%s\"", bad[k].val,
             bad[k].msg);
    check_true(w, rc == MHF_EINPUT && err.line == 8 && strstr(err.message, bad[k].msg) != NULL);
    if (rc == MHF_EINPUT && !strstr(err.message, bad[k].msg))
      printf("  got: %s\n", err.message);
    mhf_case_destroy(cs);
  }
}

/* ---- the variants of mhf_freq_modal_ground ---- */

static const char *isa_name[] = {"SSE2", "AVX2", "AVX-512"};
/* the products back to the outputs (mhf__modal_split) */
static const char *product_name[] = {"ZGEMM", "DGEMM", "small product",
                                     "small product, plain loops"};

/* Y (all DOFs) and D (damper deformations) of every available variant for
 * one plan: bit-equal across instruction sets, right against direct */
static void check_variants(const char *what, int form, mhf_model *m, const double *wv, size_t nw) {
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  mhf_freq_modal *p = L ? mhf_freq_modal_create(L, NULL, NULL, &err) : NULL;
  char w[256];
  snprintf(w, sizeof w, "%s: modal plan made", what);
  if (!check_true(w, p != NULL)) {
    mhf_linear_destroy(L);
    return;
  }
  int cnz = 0; /* some c_r != 0 */
  for (size_t r = 0; r < p->nm; r++)
    cnz |= p->c[r] != 0;
  snprintf(w, sizeof w, "%s: the intended form", what);
  check_true(w, form == 1 ? p->form == MHF_MODAL_STATE_SPACE
                          : p->form == MHF_MODAL_CLASSICAL && cnz == (form == 2));
  size_t n = m->n, nd = m->nd;
  double *R = malloc(nd * n * sizeof(double));
  for (size_t j = 0; j < nd; j++)
    for (size_t l = 0; l < n; l++)
      R[j + l * nd] = m->dampers[j].L[l];
  double complex *Y[3], *D[3], *yd = malloc(n * sizeof(double complex));
  for (int split = 0; split <= 3; split++) {
    mhf__modal_split = split;
    int have = -1;
    for (int isa = MHF__ISA_BASE; isa <= MHF__ISA_AVX512; isa++) {
      Y[isa] = D[isa] = NULL;
      if (!mhf__modal_isa_available(isa))
        continue;
      mhf__modal_isa = isa;
      Y[isa] = malloc(n * nw * sizeof(double complex));
      D[isa] = malloc(nd * nw * sizeof(double complex));
      int rc = mhf_freq_modal_ground(p, L, NULL, n, wv, nw, Y[isa], &err);
      rc = rc ? rc : mhf_freq_modal_ground(p, L, R, nd, wv, nw, D[isa], &err);
      snprintf(w, sizeof w, "%s, %s, %s: responses computed", what, isa_name[isa],
               product_name[split]);
      if (!check_true(w, rc == MHF_OK)) {
        printf("  %s\n", err.message);
        continue;
      }
      if (have < 0) { /* the first: against the direct solve */
        have = isa;
        snprintf(w, sizeof w, "%s, %s: modal vs direct at %zu bins", what, product_name[split], nw);
        check_le(w, worst_vs_direct(L, wv, nw, Y[isa]), TOL_AGREE);
        double worst = 0;
        for (size_t k = 0; k < nw; k++) {
          mhf_linear_ground(L, NULL, wv[k], yd, NULL);
          double dm = 0, dx = 0;
          for (size_t j = 0; j < nd; j++) {
            double complex s = 0;
            for (size_t l = 0; l < n; l++)
              s += R[j + l * nd] * yd[l];
            dm = fmax(dm, cabs(D[isa][j + k * nd] - s));
            dx = fmax(dx, cabs(s));
          }
          worst = fmax(worst, dm / dx);
        }
        snprintf(w, sizeof w, "%s, %s: damper deformations vs direct", what, product_name[split]);
        check_le(w, worst, TOL_AGREE);
      } else {
        snprintf(w, sizeof w, "%s, %s: %s gives the bits of %s", what, product_name[split],
                 isa_name[isa], isa_name[have]);
        check_true(w, memcmp(Y[isa], Y[have], n * nw * sizeof(double complex)) == 0 &&
                          memcmp(D[isa], D[have], nd * nw * sizeof(double complex)) == 0);
      }
    }
    for (int isa = MHF__ISA_BASE; isa <= MHF__ISA_AVX512; isa++) {
      free(Y[isa]);
      free(D[isa]);
    }
  }
  mhf__modal_isa = MHF__ISA_AUTO;
  mhf__modal_split = -1;
  free(yd);
  free(R);
  mhf_freq_modal_destroy(p);
  mhf_linear_destroy(L);
}

static void test_variants(void) {
  for (int isa = MHF__ISA_AVX2; isa <= MHF__ISA_AVX512; isa++)
    if (!mhf__modal_isa_available(isa)) /* a note, not a skip of the whole program */
      printf("NOTE: %s is not on this CPU (or in this build): its variant is not checked\n",
             isa_name[isa]);
  /* bins: 0 first and amid, negatives, the resonances, unsorted, and a
   * count that is no multiple of any lane width (617) */
  /* 0: classical, C = 0 (c_r = 0: the factors' shorter loop); 1: state
   * space; 2: classical with Rayleigh C and S proportional to K (c_r != 0) */
  static const char *form_name[] = {"variants, classical (n=9)", "variants, state space (n=7)",
                                    "variants, classical with C (n=8)"};
  for (int form = 0; form < 3; form++) {
    size_t n = form == 0 ? 9 : form == 1 ? 7 : 8;
    mhf_model *m = shear(n, form ? C_RAYLEIGH : C_NONE, form == 2);
    mhf_error err;
    mhf_linear *L = mhf_linear_create(m, NULL, &err);
    size_t nw = 617;
    double *wv = malloc(nw * sizeof(double));
    size_t k0 = freq_set(L, wv, nw);
    (void)k0;
    for (size_t k = 0; k < nw; k++)
      if (k % 97 == 50)
        wv[k] = 0.0;
    for (size_t k = 0; k + 1 < nw; k += 5) { /* swap pairs: unsorted */
      double t = wv[k];
      wv[k] = wv[k + 1];
      wv[k + 1] = t;
    }
    mhf_linear_destroy(L);
    check_variants(form_name[form], form, m, wv, nw);
    free(wv);
    mhf_model_destroy(m);
  }

  /* an undamped model with a bin on its second natural frequency: every
   * variant and both products stop there, naming that mode */
  mhf_model *m = shear(5, C_NONE, 0);
  for (size_t j = 0; j < m->nd; j++)
    m->dampers[j].mu = 0;
  mhf_error err;
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  mhf_freq_modal *p = L ? mhf_freq_modal_create(L, NULL, NULL, &err) : NULL;
  if (check_true("undamped model: modal plan made", p != NULL)) {
    double wv[40];
    for (size_t k = 0; k < 40; k++)
      wv[k] = 0.0437 * wmax_of(L) * ((double)k + 0.31); /* off the resonances */
    wv[23] = L->modes->omega[1]; /* the second natural frequency (ascending) */
    double complex *Y = malloc(5 * 40 * sizeof(double complex));
    for (int split = 0; split <= 3; split++)
      for (int isa = MHF__ISA_BASE; isa <= MHF__ISA_AVX512; isa++) {
        if (!mhf__modal_isa_available(isa))
          continue;
        mhf__modal_split = split;
        mhf__modal_isa = isa;
        mhf_error_clear(&err);
        int rc = mhf_freq_modal_ground(p, L, NULL, 5, wv, 40, Y, &err);
        char w[256];
        snprintf(w, sizeof w, "undamped, bin on mode 2, %s, %s: MHF_ESINGULAR naming mode 2",
                 isa_name[isa], product_name[split]);
        if (!check_true(w, rc == MHF_ESINGULAR && strstr(err.message, "undamped mode 2 ") != NULL))
          printf("  %s\n", err.message);
      }
    mhf__modal_isa = MHF__ISA_AUTO;
    mhf__modal_split = -1;
    free(Y);
  }
  mhf_freq_modal_destroy(p);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
}

/* Twins: each run of requested dampers with the same L row and
 * coefficients (the frame's pairs) is computed once and its columns copied.
 * The answer must be that of the same dampers listed so that no two
 * neighbours are alike (s1a, s2a, ..., s6a, s1b, ..., s6b: no runs), for
 * every column, for a selection of dampers only (no DOFs: the padding
 * energy then weighs each deformation channel by its run), and with a run
 * of three and a damper between runs. */
static void twin_case(const char *what, mhf_model *m, const size_t *perm, const size_t *dsel,
                      size_t nsel, int nodofs) {
  size_t nd = m->nd;
  mhf_error err;
  mhf_model *mp = mhf_model_copy(m, &err);
  mhf_damper own[64]; /* mp's dampers, back before its destroy */
  for (size_t j = 0; j < nd; j++)
    own[j] = mp->dampers[j];
  for (size_t j = 0; j < nd; j++) /* (with m's L arrays) */
    mp->dampers[j] = m->dampers[perm[j]];
  mhf_linear *La = mhf_linear_create(m, NULL, &err);
  mhf_linear *Lb = mhf_linear_create(mp, NULL, &err);
  size_t npts = 600;
  double *ag = motion(npts, 0.02);
  mhf_record rec;
  memset(&rec, 0, sizeof rec);
  rec.npts = npts;
  rec.dt = 0.02;
  rec.a = ag;
  size_t inv[64], selb[64];
  for (size_t j = 0; j < nd; j++)
    inv[perm[j]] = j;
  for (size_t c = 0; c < nsel; c++)
    selb[c] = inv[dsel[c]];
  for (size_t c = 1; c < nsel; c++) /* increasing, as a request wants them */
    for (size_t e = c; e > 0 && selb[e - 1] > selb[e]; e--) {
      size_t t = selb[e];
      selb[e] = selb[e - 1];
      selb[e - 1] = t;
    }
  for (int solver = 0; solver < 2; solver++) {
    mhf_solver sv = solver ? MHF_SOLVER_MODAL : MHF_SOLVER_DIRECT;
    size_t none[1] = {0}; /* (a list of no DOFs: none of them) */
    const size_t *dofs = nodofs ? none : NULL;
    mhf_response_options qa = {0, -1, 0, sv, dofs, 0, dsel, nsel},
                         qb = {0, -1, 0, sv, dofs, 0, selb, nsel};
    mhf_history *ha = NULL, *hb = NULL;
    mhf_response_info ia, ib;
    int rc = mhf_linear_response(La, &rec, NULL, NULL, &qa, &ha, &ia, &err);
    rc |= mhf_linear_response(Lb, &rec, NULL, NULL, &qb, &hb, &ib, &err);
    char w[200];
    snprintf(w, sizeof w, "%s, %s: both run", what, solver ? "modal" : "direct");
    if (check_true(w, rc == 0)) {
      double e = 0, pk = 0;
      int nan_ok = 1;
      for (size_t k = 0; k < ha->nt; k++)
        for (size_t j = 0; j < nd; j++) {
          double a[2] = {ha->d[k * nd + j], ha->f[k * nd + j]};
          double b[2] = {hb->d[k * nd + inv[j]], hb->f[k * nd + inv[j]]};
          for (int q = 0; q < 2; q++) {
            if (isnan(a[q]) != isnan(b[q]))
              nan_ok = 0;
            if (!isnan(a[q])) {
              e = fmax(e, fabs(a[q] - b[q]));
              pk = fmax(pk, fabs(b[q]));
            }
          }
        }
      snprintf(w, sizeof w, "%s, %s: the same columns computed", what, solver ? "modal" : "direct");
      check_true(w, nan_ok && pk > 0);
      snprintf(w, sizeof w, "%s, %s: deformations and forces = those without runs", what,
               solver ? "modal" : "direct");
      check_le(w, e / pk, 1e-13);
      snprintf(w, sizeof w, "%s, %s: the same padding energy fraction", what,
               solver ? "modal" : "direct");
      check_rel(w, ia.padding_energy_fraction, ib.padding_energy_fraction, 1e-12);
    }
    mhf_history_destroy(ha);
    mhf_history_destroy(hb);
  }
  free(ag);
  mhf_linear_destroy(La);
  mhf_linear_destroy(Lb);
  for (size_t j = 0; j < nd; j++)
    mp->dampers[j] = own[j];
  mhf_model_destroy(mp);
}

static void test_twins(void) {
  mhf_model *m = frame6(490.5);
  size_t all[12], perm[12];
  for (size_t j = 0; j < 12; j++) {
    all[j] = j;
    perm[j] = j < 6 ? 2 * j : 2 * (j - 6) + 1; /* s1a s2a .. s6a s1b .. s6b */
  }
  twin_case("twins: the frame's pairs", m, perm, all, 12, 0);
  size_t some[5] = {0, 1, 4, 5, 11};
  twin_case("twins: five dampers requested", m, perm, some, 5, 0);
  twin_case("twins: five dampers requested, no DOFs", m, perm, some, 5, 1);
  /* storey 1: s1a, s1b and s2a moved there (a run of three); s2b unlike
   * them (mu 0.1) between them and storey 3's pair */
  for (size_t k = 2; k < 4; k++) {
    m->dampers[k].L[0] = m->dampers[0].L[0];
    m->dampers[k].L[1] = 0.0;
  }
  m->dampers[3].mu = 0.1;
  size_t perm2[12] = {0, 4, 6, 8, 10, 1, 3, 2, 5, 7, 9, 11};
  twin_case("twins: a run of three and one unlike them", m, perm2, all, 12, 0);
  twin_case("twins: a run of three and one unlike them, no DOFs", m, perm2, all, 12, 1);
  mhf_model_destroy(m);
}

int main(void) {
  test_shear_buildings();
  test_variants();
  test_ill_conditioned();
  test_time_responses();
  test_response_fallback();
  test_case_outputs();
  test_twins();
  return mhf_test_summary();
}
