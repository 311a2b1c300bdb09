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

int mhf__ritz_build(const mhf_model *m, const mhf__modal *md, size_t p, int modes_only,
                    mhf__ritz *out, mhf_error *err) {
  memset(out, 0, sizeof *out);
  size_t n = m->n, nd = m->nd;
  int rc = MHF_OK;
  const double *w2 = md->w2, *Phi = md->Phi, *Mr = md->Mr, *gam = md->gam;
  double total = md->total;
  double *X = NULL, *Kq = NULL, *Z = NULL, *ws = NULL, *QZ = NULL, *T = NULL, *Iq = NULL;
  if (p < 1)
    p = 1;
  if (p > n)
    p = n;

  /* ---- static vectors in the coordinates of the truncated modes ---- */
  size_t nt = n - p, ns0 = 0, ns = 0;
  int with_static = !modes_only && nt > 0;
  if (with_static) {
    ns0 = 1;
    for (size_t k = 0; k < nd; k++)
      if (m->dampers[k].law != MHF_LAW_OFF)
        ns0++;
    X = malloc(nt * ns0 * sizeof(double));
    if (!X) {
      rc = fail_nomem(err, n);
      goto done;
    }
    for (size_t k = 0; k <= nd; k++) {
      const double *f;
      if (k == 0)
        f = Mr;
      else if (m->dampers[k - 1].law != MHF_LAW_OFF)
        f = m->dampers[k - 1].L;
      else
        continue;
      double *x = X + ns * nt; /* candidate column, kept if independent */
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
        continue;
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
        continue;
      for (size_t a = 0; a < nt; a++)
        x[a] /= nrm;
      ns++;
    }
  }

  /* ---- Ritz step: diagonalise K in the static block ---- */
  if (ns > 0) {
    Kq = calloc(ns * ns, sizeof(double));
    Iq = calloc(ns * ns, sizeof(double));
    Z = malloc(ns * ns * sizeof(double));
    ws = malloc(ns * sizeof(double));
    QZ = calloc(nt * ns, sizeof(double));
    if (!Kq || !Iq || !Z || !ws || !QZ) {
      rc = fail_nomem(err, n);
      goto done;
    }
    for (size_t a = 0; a < ns; a++) {
      Iq[a + a * ns] = 1.0;
      for (size_t b = 0; b <= a; b++) {
        double t = 0.0;
        for (size_t i = 0; i < nt; i++)
          t += X[i + a * nt] * w2[p + i] * X[i + b * nt];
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
  }

  /* ---- Psi = [Phi_p, Phi_t QZ] ---- */
  size_t mm = p + ns;
  out->Psi = calloc(n * mm, sizeof(double));
  T = malloc(n * mm * sizeof(double));
  if (!out->Psi || !T) {
    rc = fail_nomem(err, n);
    goto done;
  }
  memcpy(out->Psi, Phi, n * p * sizeof(double));
  for (size_t b = 0; b < ns; b++) {
    double *psi = out->Psi + (p + b) * n;
    for (size_t a = 0; a < nt; a++) {
      double z = QZ[a + b * nt];
      const double *ph = Phi + (p + a) * n;
      for (size_t i = 0; i < n; i++)
        psi[i] += ph[i] * z;
    }
  }

  /* ---- the reduced model ---- */
  mhf_model *red = mhf_model_create(mm, nd, err);
  if (!red) {
    rc = err ? err->code : MHF_ENOMEM;
    goto done;
  }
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
  out->mass_fraction = total > 0 ? cum / total : 1.0;
  for (size_t a = 0; a < mm; a++) {
    red->M[a + a * mm] = 1.0;
    red->K[a + a * mm] = a < p ? fmax(w2[a], 0.0) : fmax(ws[a - p], 0.0);
    red->r[a] = a < p ? gam[a] : 0.0;
  }
  for (size_t b = 0; b < ns; b++) {
    double t = 0.0;
    for (size_t i = 0; i < n; i++)
      t += out->Psi[i + (p + b) * n] * Mr[i];
    red->r[p + b] = t;
  }
  /* C_r = Psi^T C Psi (symmetrised: the two triangles round differently) */
  memset(T, 0, n * mm * sizeof(double));
  for (size_t b = 0; b < mm; b++)
    for (size_t j = 0; j < n; j++) {
      double pj = out->Psi[j + b * n];
      if (pj == 0.0)
        continue;
      const double *cc = m->C + j * n;
      for (size_t i = 0; i < n; i++)
        T[i + b * n] += cc[i] * pj;
    }
  for (size_t a = 0; a < mm; a++)
    for (size_t b = 0; b <= a; b++) {
      double s1 = 0.0, s2 = 0.0;
      for (size_t i = 0; i < n; i++) {
        s1 += out->Psi[i + a * n] * T[i + b * n];
        s2 += out->Psi[i + b * n] * T[i + a * n];
      }
      red->C[a + b * mm] = red->C[b + a * mm] = 0.5 * (s1 + s2);
    }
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

done:
  free(X);
  free(Kq);
  free(Iq);
  free(Z);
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
