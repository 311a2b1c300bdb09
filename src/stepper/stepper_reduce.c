/* stepper_reduce.c - the Ritz basis for the reduced stepper option (fast
 * nonlinear analysis): undamped modes of (K, M) plus the static responses
 * to the ground load M r and to the damper load vectors L_i^T, and the
 * reduced model of E1 in those coordinates. See stepper_reduce.h for the
 * construction and docs/stepper.md section 8 for the criterion and the
 * measured error.
 *
 * Why the static vectors: a friction damper applies its force along
 * L_i^T, and a stuck damper is a rigid constraint L_i y' = 0. The
 * deformation those loads cause in the truncated (high) modes is local and
 * quasi-static; K^{-1} L_i^T carries it exactly (the attachment modes of
 * component-mode synthesis), so the reduced model keeps the right damper
 * flexibility in every stick state. Without them a truncated modal model
 * is too stiff at the dampers.
 *
 * The static vectors are formed in the coordinates of the truncated modes
 * (component r is phi_r^T f / omega_r^2), which makes them exactly
 * M-orthogonal to the retained modes without subtracting nearly equal
 * vectors. When modes and static vectors span everything the reduced model
 * is the full model in other coordinates and the stepper gives the same
 * result to rounding (the trapezoidal rule and the relay are invariant
 * under a change of coordinates).
 */
#include "stepper_reduce.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"

#define MHF__RITZ_PI 3.14159265358979323846

/* A static vector is dropped as dependent when, normalised, less than
 * this much of it is left after orthogonalisation against the ones kept
 * (two Gram-Schmidt passes bring a dependent vector to ~1e-15; the
 * weaker independent ones of a 200-DOF shear building keep ~1e-4). */
#define MHF__RITZ_DEPENDENT 1e-9

void mhf__ritz_free(mhf__ritz *r) {
  if (!r)
    return;
  mhf_model_destroy(r->red);
  free(r->Psi);
  memset(r, 0, sizeof *r);
}

static int fail_nomem(mhf_error *err, size_t n) {
  return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0,
                       "out of memory building the reduced (Ritz) basis of %zu DOFs", n);
}

void mhf__modal_free(mhf__modal *md) {
  if (!md)
    return;
  free(md->w2);
  free(md->Phi);
  free(md->Mr);
  free(md->gam);
  memset(md, 0, sizeof *md);
}

/* K phi = w^2 M phi for the basis: small problems without LAPACK (a
 * threaded BLAS woken for a 6 x 6 eigenproblem spins its workers through
 * the run that follows). MHF_OK, or MHF_ENOMEM / MHF_ENUMERIC with err
 * filled (what: which eigenproblem, for the message). */
static int modes_of(const double *K, const double *M, size_t n, double *w2, double *Phi,
                    const char *what, mhf_error *err) {
  int info = mhf__eig_sym(K, M, n, w2, Phi);
  if (!info)
    return MHF_OK;
  if (info == MHF__LA_NOMEM)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "reduced stepper: out of memory in the %s",
                         what);
  if (info == MHF__LA_NAN)
    return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "reduced stepper: the %s failed (a matrix is not finite)", what);
  return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                       "reduced stepper: the %s failed (LAPACK info %d)", what, info);
}

int mhf__modal_compute(const mhf_model *m, mhf__modal *md, mhf_error *err) {
  memset(md, 0, sizeof *md);
  size_t n = m->n;
  md->n = n;
  md->w2 = malloc(n * sizeof(double));
  md->Phi = malloc(n * n * sizeof(double));
  md->Mr = malloc(n * sizeof(double));
  md->gam = malloc(n * sizeof(double));
  if (!md->w2 || !md->Phi || !md->Mr || !md->gam) {
    mhf__modal_free(md);
    return fail_nomem(err, n);
  }
  int rc = modes_of(m->K, m->M, n, md->w2, md->Phi, "eigenproblem K phi = w^2 M phi", err);
  if (rc) {
    mhf__modal_free(md);
    return rc;
  }
  double total = 0.0;
  for (size_t i = 0; i < n; i++) {
    double t = 0.0;
    for (size_t j = 0; j < n; j++)
      t += m->M[i + j * n] * m->r[j];
    md->Mr[i] = t;
    total += t * m->r[i];
  }
  md->total = total;
  for (size_t k = 0; k < n; k++) {
    double g = 0.0;
    for (size_t i = 0; i < n; i++)
      g += md->Phi[i + k * n] * md->Mr[i];
    md->gam[k] = g; /* participation; effective mass gam^2 (Phi^T M Phi = I) */
  }
  return MHF_OK;
}

size_t mhf__ritz_modes_for(const mhf__modal *md, double cutoff, double mass_fraction,
                           size_t modes) {
  size_t n = md->n, p = modes;
  if (cutoff > 0) {
    size_t pc = 0;
    while (pc < n && sqrt(fmax(md->w2[pc], 0.0)) / (2 * MHF__RITZ_PI) <= cutoff)
      pc++;
    if (pc > p)
      p = pc;
  }
  if (mass_fraction > 0 && md->total > 0) {
    double cum = 0.0;
    size_t pm = 0;
    while (pm < n && cum < mass_fraction * md->total * (1 - 1e-12)) {
      cum += md->gam[pm] * md->gam[pm];
      pm++;
    }
    if (pm > p)
      p = pm;
  }
  if (p < 1)
    p = 1;
  if (p > n)
    p = n;
  return p;
}

/* One candidate static vector for the load f in the coordinates of the
 * truncated modes p .. n-1 (component a: phi_{p+a}^T f / omega_{p+a}^2),
 * into x (nt), normalised and orthogonalised against the ns kept before it
 * (X, nt x ns). Returns 1 when it is independent of them (kept). */
static int static_vector(const double *Phi, const double *w2, size_t n, size_t p, size_t nt,
                         const double *f, const double *X, size_t ns, double *x) {
  double nrm = 0.0;
  for (size_t a = 0; a < nt; a++) {
    const double *ph = Phi + (p + a) * n;
    double w = w2[p + a];
    double t = 0.0;
    for (size_t i = 0; i < n; i++)
      t += ph[i] * f[i];
    /* a zero-frequency truncated mode has no static response */
    x[a] = w > 0 ? t / w : 0.0;
    nrm += x[a] * x[a];
  }
  if (!(nrm > 0))
    return 0;
  nrm = sqrt(nrm);
  for (size_t a = 0; a < nt; a++)
    x[a] /= nrm;
  for (int pass = 0; pass < 2; pass++) /* Gram-Schmidt, twice is enough */
    for (size_t b = 0; b < ns; b++) {
      const double *xb = X + b * nt;
      double d = 0.0;
      for (size_t a = 0; a < nt; a++)
        d += xb[a] * x[a];
      for (size_t a = 0; a < nt; a++)
        x[a] -= d * xb[a];
    }
  nrm = 0.0;
  for (size_t a = 0; a < nt; a++)
    nrm += x[a] * x[a];
  nrm = sqrt(nrm);
  if (!(nrm > MHF__RITZ_DEPENDENT) || ns >= nt)
    return 0;
  for (size_t a = 0; a < nt; a++)
    x[a] /= nrm;
  return 1;
}

/* The static vectors of the ground load M r and of each active damper's
 * L^T in the coordinates of the nt truncated modes: *X (nt x *ns, the
 * independent ones, orthonormal). MHF_OK or MHF_ENOMEM. */
static int static_vectors(const mhf_model *m, const mhf__modal *md, size_t p, double **X,
                          size_t *ns, mhf_error *err) {
  size_t n = m->n, nd = m->nd, nt = n - p, ns0 = 1;
  for (size_t k = 0; k < nd; k++)
    if (m->dampers[k].law != MHF_LAW_OFF)
      ns0++;
  *ns = 0;
  *X = malloc(nt * ns0 * sizeof(double));
  if (!*X)
    return fail_nomem(err, n);
  for (size_t k = 0; k <= nd; k++) {
    const double *f;
    if (k == 0)
      f = md->Mr;
    else if (m->dampers[k - 1].law != MHF_LAW_OFF)
      f = m->dampers[k - 1].L;
    else
      continue;
    /* the candidate column, kept if independent */
    if (static_vector(md->Phi, md->w2, n, p, nt, f, *X, *ns, *X + *ns * nt))
      (*ns)++;
  }
  return MHF_OK;
}

/* The Ritz step: K diagonalised in the static block (X, nt x ns, the
 * truncated modes' w2t; n the model's DOFs): its eigenvalues into ws (ns), its vectors in the
 * truncated modes' coordinates into QZ = X Z (nt x ns, zeroed). */
static int ritz_step(const double *X, const double *w2t, size_t n, size_t nt, size_t ns, double *ws,
                     double *QZ, mhf_error *err) {
  double *Kq = calloc(ns * ns, sizeof(double));
  double *Iq = calloc(ns * ns, sizeof(double));
  double *Z = malloc(ns * ns * sizeof(double));
  int rc = MHF_OK;
  if (!Kq || !Iq || !Z) {
    rc = fail_nomem(err, n);
    goto done;
  }
  for (size_t a = 0; a < ns; a++) {
    Iq[a + a * ns] = 1.0;
    for (size_t b = 0; b <= a; b++) {
      double t = 0.0;
      for (size_t i = 0; i < nt; i++)
        t += X[i + a * nt] * w2t[i] * X[i + b * nt];
      Kq[a + b * ns] = Kq[b + a * ns] = t;
    }
  }
  if ((rc = modes_of(Kq, Iq, ns, ws, Z, "Ritz eigenproblem", err)))
    goto done;
  for (size_t b = 0; b < ns; b++) /* QZ = X Z, (nt x ns) */
    for (size_t a = 0; a < ns; a++) {
      double z = Z[a + b * ns];
      for (size_t i = 0; i < nt; i++)
        QZ[i + b * nt] += X[i + a * nt] * z;
    }
done:
  free(Kq);
  free(Iq);
  free(Z);
  return rc;
}

/* Psi = [Phi_p, Phi_t QZ] (n x (p + ns), zeroed) */
static void ritz_basis(const double *Phi, size_t n, size_t p, size_t ns, const double *QZ,
                       double *Psi) {
  size_t nt = n - p;
  memcpy(Psi, Phi, n * p * sizeof(double));
  for (size_t b = 0; b < ns; b++) {
    double *psi = Psi + (p + b) * n;
    for (size_t a = 0; a < nt; a++) {
      double z = QZ[a + b * nt];
      const double *ph = Phi + (p + a) * n;
      for (size_t i = 0; i < n; i++)
        psi[i] += ph[i] * z;
    }
  }
}

/* C_r = Psi^T C Psi (mm x mm, symmetrised: the two triangles round
 * differently), T an n x mm workspace */
static void reduced_damping(const double *C, const double *Psi, size_t n, size_t mm, double *T,
                            double *Cr) {
  memset(T, 0, n * mm * sizeof(double));
  for (size_t b = 0; b < mm; b++)
    for (size_t j = 0; j < n; j++) {
      double pj = Psi[j + b * n];
      if (pj == 0.0)
        continue;
      const double *cc = C + j * n;
      for (size_t i = 0; i < n; i++)
        T[i + b * n] += cc[i] * pj;
    }
  for (size_t a = 0; a < mm; a++)
    for (size_t b = 0; b <= a; b++) {
      double s1 = 0.0, s2 = 0.0;
      for (size_t i = 0; i < n; i++) {
        s1 += Psi[i + a * n] * T[i + b * n];
        s2 += Psi[i + b * n] * T[i + a * n];
      }
      Cr[a + b * mm] = Cr[b + a * mm] = 0.5 * (s1 + s2);
    }
}

/* The reduced model of m in the basis out->Psi (p modes, ns static vectors
 * of Ritz eigenvalues ws) into out (red, sizes, frequencies, mass
 * fraction); T an n x (p + ns) workspace. MHF_OK or the model's error. */
static int reduced_model(const mhf_model *m, const mhf__modal *md, size_t p, size_t ns,
                         const double *ws, double *T, mhf__ritz *out, mhf_error *err) {
  size_t n = m->n, nd = m->nd, mm = p + ns;
  const double *w2 = md->w2, *gam = md->gam;
  mhf_model *red = mhf_model_create(mm, nd, err);
  if (!red)
    return err ? err->code : MHF_ENOMEM;
  out->red = red;
  out->n = n;
  out->m = mm;
  out->modes = p;
  out->statics = ns;
  out->omega_mode = sqrt(fmax(w2[p - 1], 0.0));
  out->omega_ritz = ns ? sqrt(fmax(ws[ns - 1], 0.0)) : 0.0;
  double cum = 0.0;
  for (size_t k = 0; k < p; k++)
    cum += gam[k] * gam[k];
  out->mass_fraction = md->total > 0 ? cum / md->total : 1.0;
  for (size_t a = 0; a < mm; a++) {
    red->M[a + a * mm] = 1.0;
    red->K[a + a * mm] = a < p ? fmax(w2[a], 0.0) : fmax(ws[a - p], 0.0);
    red->r[a] = a < p ? gam[a] : 0.0;
  }
  for (size_t b = 0; b < ns; b++) {
    double t = 0.0;
    for (size_t i = 0; i < n; i++)
      t += out->Psi[i + (p + b) * n] * md->Mr[i];
    red->r[p + b] = t;
  }
  reduced_damping(m->C, out->Psi, n, mm, T, red->C);
  for (size_t k = 0; k < nd; k++) {
    const mhf_damper *d = &m->dampers[k];
    mhf_damper *dr = &red->dampers[k];
    double *Lr = dr->L;
    *dr = *d;
    dr->L = Lr;
    for (size_t a = 0; a < mm; a++) {
      double t = 0.0;
      const double *psi = out->Psi + a * n;
      for (size_t i = 0; i < n; i++)
        t += d->L[i] * psi[i];
      Lr[a] = t;
    }
  }
  return MHF_OK;
}

int mhf__ritz_build(const mhf_model *m, const mhf__modal *md, size_t p, int modes_only,
                    mhf__ritz *out, mhf_error *err) {
  memset(out, 0, sizeof *out);
  size_t n = m->n;
  int rc = MHF_OK;
  double *X = NULL, *ws = NULL, *QZ = NULL, *T = NULL;
  if (p < 1)
    p = 1;
  if (p > n)
    p = n;
  /* the static vectors in the coordinates of the truncated modes */
  size_t nt = n - p, ns = 0;
  if (!modes_only && nt > 0 && (rc = static_vectors(m, md, p, &X, &ns, err)))
    goto done;
  /* the Ritz step: K diagonalised in the static block */
  if (ns > 0) {
    ws = malloc(ns * sizeof(double));
    QZ = calloc(nt * ns, sizeof(double));
    if (!ws || !QZ) {
      rc = fail_nomem(err, n);
      goto done;
    }
    if ((rc = ritz_step(X, md->w2 + p, n, nt, ns, ws, QZ, err)))
      goto done;
  }
  /* Psi = [Phi_p, Phi_t QZ] and the reduced model */
  size_t mm = p + ns;
  out->Psi = calloc(n * mm, sizeof(double));
  T = malloc(n * mm * sizeof(double));
  if (!out->Psi || !T) {
    rc = fail_nomem(err, n);
    goto done;
  }
  ritz_basis(md->Phi, n, p, ns, QZ, out->Psi);
  rc = reduced_model(m, md, p, ns, ws, T, out, err);

done:
  free(X);
  free(ws);
  free(QZ);
  free(T);
  if (rc)
    mhf__ritz_free(out);
  return rc;
}

int mhf__ritz_diagonal_damping(mhf__ritz *rz) {
  mhf_model *red = rz->red;
  size_t m = red->n;
  double cmax = 0.0;
  for (size_t a = 0; a < m; a++)
    cmax = fmax(cmax, fabs(red->C[a + a * m]));
  for (size_t b = 0; b < m; b++)
    for (size_t a = 0; a < m; a++) {
      double c = fabs(red->C[a + b * m]);
      if (a != b && !(c <= MHF__CLASSICAL_TOL * (sqrt(fabs(red->C[a + a * m] * red->C[b + b * m])) +
                                                 MHF__CLASSICAL_FLOOR * cmax)))
        return 0;
    }
  for (size_t b = 0; b < m; b++)
    for (size_t a = 0; a < m; a++)
      if (a != b)
        red->C[a + b * m] = 0.0;
  return 1;
}
