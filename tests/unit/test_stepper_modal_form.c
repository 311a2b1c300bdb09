/* test_stepper_modal_form.c - the modal form of the full model's stepper
 * (docs/stepper.md section 2): small models with classical damping run in
 * the coordinates of their undamped modes. The same trapezoidal step in
 * other coordinates gives the same answer to rounding: every history, the
 * per-damper energies and stick fractions and the energy totals are
 * compared with the stepper in the model's own coordinates
 * (mhf__stepper_create_original), on models that take the modal form and
 * on ones that must not (non-classical C, a viscous damper, one DOF, too
 * many damper rows), which must then be the original stepper bit for bit.
 * Also the eigensolver the modal form takes (mhf__eig_sym, LAPACK, for
 * every size since the small models' Jacobi went: bench/README.md) against
 * its own residuals, repeated eigenvalues included. */
#include "stepper/stepper_impl.h"
#include "stepper/stepper_reduce.h"
#include "test_stepper_util.h"

typedef struct run_out {
  mhf_history *h;
  mhf_stepper_stats st;
  double ed[32], sf[32];
  int modal;
} run_out;

/* the modal form describes itself as the full model (mhf_stepper_basis) */
static void check_full_basis(mhf_stepper *s, size_t n, int original) {
  mhf_stepper_basis_info bi;
  mhf_error e;
  if (mhf_stepper_basis(s, NULL, &bi, &e))
    die_err("basis", &e);
  static int said[2];
  if (said[original]++)
    return;
  check_true(original ? "basis of the original stepper: the full model"
                      : "basis of mhf_stepper_create's stepper: the full model",
             bi.n == n && bi.size == n && bi.modes == n && bi.statics == 0 &&
                 bi.omega_mode == 0.0 && bi.mass_fraction == 1.0 && bi.omega_max > 0);
}

static void run(const mhf_model *m, const mhf_excitation *ex, const double *y0, double dur,
                int original, run_out *r) {
  mhf_error e;
  mhf_stepper_options o = {.dt = 0.001};
  mhf_stepper *s =
      original ? mhf__stepper_create_original(m, &o, &e) : mhf_stepper_create(m, &o, &e);
  if (!s)
    die_err("create", &e);
  r->modal = mhf__stepper_modal_form(s);
  memset(&r->st, 0, sizeof r->st);
  r->st.energy_dissipated = r->ed;
  r->st.stick_fraction = r->sf;
  if (mhf_stepper_run(s, ex, y0, NULL, dur, &r->h, &r->st, &e))
    die_err("run", &e);
  check_full_basis(s, m->n, original);
  mhf_stepper_destroy(s);
}

/* max |a - b| / max |b| */
static double rel(const double *a, const double *b, size_t len) {
  double d = 0, s = 0;
  for (size_t i = 0; i < len; i++) {
    if (!(fabs(a[i] - b[i]) <= d))
      d = fabs(a[i] - b[i]);
    s = fmax(s, fabs(b[i]));
  }
  return s > 0 ? d / s : d;
}

static int same_bits(const double *a, const double *b, size_t len) {
  return memcmp(a, b, len * sizeof(double)) == 0;
}

/* want_modal: whether mhf_stepper_create must take the modal form */
static void compare(const char *name, mhf_model *m, const mhf_excitation *ex, const double *y0,
                    double dur, int want_modal) {
  run_out a, b; /* a: mhf_stepper_create's choice, b: the original coordinates */
  run(m, ex, y0, dur, 0, &a);
  run(m, ex, y0, dur, 1, &b);
  char what[200];
  snprintf(what, sizeof what, "%s: %s", name,
           want_modal ? "the modal form is taken" : "the original coordinates are kept");
  check_true(what, a.modal == want_modal && !b.modal);
  size_t n = m->n, nd = m->nd, nt = b.h->nt;
  if (a.h->nt != nt) {
    check_true("same output grid", 0);
    return;
  }
  if (want_modal) {
    /* rounding only: the two step the same equations (1e-13 measured on
     * these, over thousands of stick-slip transitions) */
    double e = 0.0;
    e = fmax(e, rel(a.h->y, b.h->y, nt * n));
    e = fmax(e, rel(a.h->a, b.h->a, nt * n));
    e = fmax(e, rel(a.h->d, b.h->d, nt * nd));
    e = fmax(e, rel(a.h->f, b.h->f, nt * nd));
    e = fmax(e, rel(a.h->N, b.h->N, nt * nd));
    e = fmax(e, rel(a.h->P, b.h->P, nt * nd));
    e = fmax(e, rel(a.ed, b.ed, nd));
    double tot[2][3] = {{a.st.energy_input, a.st.energy_inherent, a.st.energy_dampers},
                        {b.st.energy_input, b.st.energy_inherent, b.st.energy_dampers}};
    e = fmax(e, rel(tot[0], tot[1], 3));
    /* a stick decision at a rate of rounding size may move by a step */
    double sfd = 0.0;
    for (size_t k = 0; k < nd; k++)
      sfd = fmax(sfd, fabs(a.sf[k] - b.sf[k]));
    snprintf(what, sizeof what,
             "%s: modal form = original coordinates (histories, energies: %.1e <= 1e-10; stick "
             "fractions: %.1e <= 1e-3)",
             name, e, sfd);
    check_true(what, e <= 1e-10 && sfd <= 1e-3);
    snprintf(what, sizeof what, "%s: energy balance %.2e <= 1e-4 in the modal form", name,
             a.st.energy_balance_error);
    check_true(what, a.st.energy_balance_error <= 1e-4);
  } else {
    int same = same_bits(a.h->y, b.h->y, nt * n) && same_bits(a.h->a, b.h->a, nt * n) &&
               same_bits(a.h->f, b.h->f, nt * nd) && same_bits(a.ed, b.ed, nd) &&
               a.st.energy_balance_error == b.st.energy_balance_error;
    snprintf(what, sizeof what, "%s: the original stepper, bit for bit", name);
    check_true(what, same);
  }
  mhf_history_destroy(a.h);
  mhf_history_destroy(b.h);
  mhf_model_destroy(m);
}

/* C = a M + b K (Rayleigh: classical) */
static void rayleigh(mhf_model *m, double a, double b) {
  size_t nn = m->n * m->n;
  for (size_t k = 0; k < nn; k++)
    m->C[k] = a * m->M[k] + b * m->K[k];
}

/* K phi = w^2 M phi by mhf__eig_sym: residual, M-orthonormality, order */
static void eig_case(const char *name, const double *K, const double *M, size_t n) {
  double w2[16], Phi[256];
  int rc = mhf__eig_sym(K, M, n, w2, Phi);
  double kn = 0.0, res = 0.0, orth = 0.0;
  for (size_t i = 0; i < n * n; i++)
    kn = fmax(kn, fabs(K[i]));
  for (size_t r = 0; r < n; r++) {
    for (size_t i = 0; i < n; i++) {
      double kp = 0.0, mp = 0.0;
      for (size_t j = 0; j < n; j++) {
        kp += K[i + j * n] * Phi[j + r * n];
        mp += M[i + j * n] * Phi[j + r * n];
      }
      res = fmax(res, fabs(kp - w2[r] * mp));
    }
    for (size_t q = 0; q < n; q++) {
      double t = 0.0;
      for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
          t += Phi[i + r * n] * M[i + j * n] * Phi[j + q * n];
      orth = fmax(orth, fabs(t - (r == q)));
    }
  }
  int asc = 1;
  for (size_t r = 1; r < n; r++)
    asc &= w2[r - 1] <= w2[r];
  char what[200];
  snprintf(what, sizeof what,
           "%s: eigenpairs (residual %.1e, Phi^T M Phi - I %.1e; both <= 1e-13 relative)", name,
           res / kn, orth);
  check_true(what, rc == 0 && asc && res <= 1e-13 * kn && orth <= 1e-13);
}

static void test_eig_small(void) {
  mhf_model *m = frame_model(490.5, 0, 0.005);
  eig_case("frame", m->K, m->M, 6);
  /* K = 3 M with a full M: one eigenvalue, six times */
  double M[16] = {4, 1, 0.5, 0.2, 1, 3, 0.4, 0.1, 0.5, 0.4, 2, 0.3, 0.2, 0.1, 0.3, 1}, K[16];
  for (size_t i = 0; i < 16; i++)
    K[i] = 3.0 * M[i];
  eig_case("K = 3 M (a fourfold eigenvalue)", K, M, 4);
  /* a pair: two uncoupled equal oscillators beside a third */
  double M3[9] = {2, 0, 0, 0, 2, 0, 0, 0, 1}, K3[9] = {8, 0, 0, 0, 8, 0, 0, 0, 5};
  eig_case("a repeated pair", K3, M3, 3);
  double M1 = 2.0, K1 = 18.0;
  eig_case("one DOF", &K1, &M1, 1);
  mhf_model_destroy(m);
}

int main(void) {
  test_eig_small();
  size_t npts = 1000;
  double *ag = synthetic_motion(npts, 0.02, 400.0);
  mhf_excitation ex = {ag, npts, 0.02};
  compare("frame, pairs, modal damping", frame_model(490.5, 1, 0.005), &ex, NULL, 20.0, 1);
  compare("frame, one a storey", frame_model(98.1, 0, 0.02), &ex, NULL, 20.0, 1);
  mhf_model *m = frame_model(490.5, 1, 0.005);
  rayleigh(m, 0.3, 0.0004);
  for (size_t k = 0; k < m->nd; k++)
    if (k / 2 % 2) {
      m->dampers[k].law = MHF_LAW_REID;
      m->dampers[k].gain = 2000.0;
    } else {
      m->dampers[k].tau = 0.03;
    }
  compare("frame, Rayleigh damping, Reid and lagged MHF dampers", m, &ex, NULL, 20.0, 1);
  m = frame_model(490.5, 0, 0.0);
  for (size_t k = 0; k < m->nd; k++) {
    m->dampers[k].law = k % 2 ? MHF_LAW_COULOMB : MHF_LAW_MHF;
    m->dampers[k].n_min = 20.0;
  }
  compare("frame, no inherent damping, Coulomb and n_min", m, &ex, NULL, 20.0, 1);
  m = frame_model(490.5, 0, 0.005);
  double y0[6] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0};
  mhf_excitation none = {NULL, 0, 0.0};
  compare("frame, free vibration", m, &none, y0, 8.0, 1);
  /* a dashpot from storey 1 to the ground: C is no longer classical */
  m = frame_model(490.5, 1, 0.005);
  m->C[0] += 5.0;
  compare("frame, non-classical C", m, &ex, NULL, 8.0, 0);
  m = frame_model(490.5, 1, 0.005);
  m->dampers[3].law = MHF_LAW_VISCOUS;
  m->dampers[3].gain = 5.0;
  compare("frame, a viscous damper", m, &ex, NULL, 8.0, 0);
  /* braces make more units than n * nu <= 64 allows (dense rows) */
  m = frame_model(490.5, 1, 0.005);
  for (size_t k = 0; k < m->nd; k++)
    m->dampers[k].brace_stiffness = 3000.0;
  compare("frame, braces", m, &ex, NULL, 8.0, 0);
  compare("SDOF", sdof_model(MHF_LAW_MHF, 0.2, 5.0), &ex, NULL, 8.0, 0);
  free(ag);
  return mhf_test_summary();
}
