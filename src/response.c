/* response.c - FFT time responses of the equivalent linear system
 * (MODEL.md 3, E10; see mhf/response.h for the method). */
#include "mhf/response.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fft.h"
#include "la.h"

/* Aliases beyond the principal band: terms decay like 1/m^4, so 64 pairs
 * leave < 1e-7 of an already small correction. */
#define ALIAS_TERMS 64
/* Residual amplitude the automatic padding lets the slowest mode decay to. */
#define PAD_DECAY 1e-5
/* Largest FFT length accepted (2^25 samples, ~ 270 MB per channel set). */
#define NFFT_MAX ((size_t)1 << 25)

static double sigma_min(const mhf_linear *L, double *omega1) {
  double s = INFINITY, w1 = 0;
  for (size_t r = 0; r < L->n; r++) {
    double w = L->modes->omega[r];
    if (!(w > 0))
      continue;
    if (w1 == 0 || w < w1)
      w1 = w;
    double sr = w * (L->zeta_inherent[r] + L->zeta_equivalent[r]);
    if (sr < s)
      s = sr;
  }
  if (omega1)
    *omega1 = w1;
  return isfinite(s) ? s : 0.0;
}

static double omega_max(const mhf_linear *L) {
  double w = 0;
  for (size_t r = 0; r < L->n; r++)
    w = fmax(w, L->modes->omega[r]);
  return w;
}

double mhf_default_duration(const mhf_linear *L, const mhf_record *rec) {
  double w1 = 0;
  double s = sigma_min(L, &w1);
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

int mhf_linear_response(mhf_linear *L, const mhf_record *rec, const double *y0, const double *v0,
                        const mhf_response_options *opt, mhf_history **out,
                        mhf_response_info *info, mhf_error *err) {
  *out = NULL;
  const mhf_model *m = L->model;
  size_t n = L->n, nd = L->nd;
  int ground = rec && rec->npts > 0;
  mhf_response_options o = {0, -1, 0};
  if (opt)
    o = *opt;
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
  double w1 = 0;
  double sig = sigma_min(L, &w1);
  double T1 = w1 > 0 ? 2 * M_PI / w1 : D;
  double pad;
  if (o.pad >= 0)
    pad = o.pad;
  else if (sig > 0)
    pad = 1.25 * log(1.0 / PAD_DECAY) / sig; /* decay after + precursor before */
  else {
    pad = fmax(10 * T1, D);
    mhf_warnings_add(&L->warnings,
                     "the slowest mode is undamped: zero padding cannot absorb its response; "
                     "see padding_energy_fraction for the wrap-around error");
  }
  size_t nsig = ground ? (rec->npts > nout ? rec->npts : nout) : nout;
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
  size_t nch = 2 * n + 2 * nd;

  int rc = MHF_OK;
  mhf__fft fft;
  memset(&fft, 0, sizeof fft);
  double complex *spec = NULL, *Yv = NULL, *work = NULL;
  double *qK = NULL, *qC = NULL, *qS = NULL, *Minv = NULL, *ysamp = NULL;
  mhf_history *h = NULL;
  acc a = {0};
  if (mhf__fft_init(&fft, N) != 0)
    goto nomem;
  spec = malloc(nch * nb * sizeof(double complex));
  Yv = malloc(n * sizeof(double complex));
  work = malloc(4 * n * sizeof(double complex));
  qK = malloc(3 * n * sizeof(double));
  Minv = malloc(n * n * sizeof(double));
  h = mhf_history_create(n, nd, nout, dt, err);
  if (!spec || !Yv || !work || !qK || !Minv || !h)
    goto nomem;
  qC = qK + n;
  qS = qK + 2 * n;
  a.Y = work;
  a.Ys = work + n;
  a.Yx = work + 2 * n;
  a.A = work + 3 * n;
  /* M^{-1} (for the high-frequency expansion and free-vibration equilibrium) */
  memset(Minv, 0, n * n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    Minv[i + i * n] = 1.0;
  if (mhf__solve_spd(m->M, n, Minv, n) != 0) {
    rc = mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, "the mass matrix is not positive definite");
    goto done;
  }
  {
    double *t = malloc(n * sizeof(double));
    if (!t)
      goto nomem;
    mhf__dgemv(n, n, L->K, m->r, t);
    mhf__dgemv(n, n, Minv, t, qK);
    mhf__dgemv(n, n, L->C, m->r, t);
    mhf__dgemv(n, n, Minv, t, qC);
    mhf__dgemv(n, n, L->S, m->r, t);
    mhf__dgemv(n, n, Minv, t, qS);
    free(t);
  }
  double dw = 2 * M_PI / ((double)N * dt), ws = 2 * M_PI / dt;
  double complex *SY = spec, *SA = spec + n * nb, *SD = spec + 2 * n * nb,
                 *SF = spec + (2 * n + nd) * nb;

  if (ground) {
    /* the high-frequency expansion of the aliases needs them well above
     * every mode; otherwise solve the nearest ones exactly */
    double wmax = omega_max(L);
    int mex = wmax < ws / 20 ? 0 : (int)ceil(4 * wmax / ws);
    if (mex > 8)
      mex = 8;
    memset(fft.x, 0, N * sizeof(double));
    for (size_t k = 0; k < rec->npts; k++)
      fft.x[k] = rec->a[k];
    mhf__fft_forward(&fft);
    for (size_t k = 0; k < nb; k++) {
      double w = (double)k * dw;
      int nyq = (k == nb - 1);
      if ((rc = mhf_linear_ground(L, w, Yv, err)))
        goto done;
      memset(work, 0, 4 * n * sizeof(double complex));
      double half = 0.5 * w * dt;
      double sn2 = sin(half) * sin(half);
      double s20 = w == 0 ? 1.0 : sn2 / (half * half);
      add_exact(&a, n, s20, w, Yv, m->r);
      if (nyq) {
        for (size_t i = 0; i < n; i++)
          Yv[i] = conj(Yv[i]);
        add_exact(&a, n, s20, -w, Yv, m->r);
      }
      if (w > 0) {
        double P[5] = {0}, Q[5] = {0};
        for (int mm = -ALIAS_TERMS; mm <= ALIAS_TERMS; mm++) {
          if (mm == 0 || (nyq && mm == -1))
            continue;
          double x = w + mm * ws;
          double hx = 0.5 * x * dt;
          double s2 = sn2 / (hx * hx);
          if (abs(mm) <= mex) {
            if ((rc = mhf_linear_ground(L, x, Yv, err)))
              goto done;
            add_exact(&a, n, s2, x, Yv, m->r);
            continue;
          }
          double sg = x > 0 ? 1.0 : -1.0, ip = 1.0;
          for (int p = 1; p <= 4; p++) {
            ip /= x;
            P[p] += s2 * ip;
            Q[p] += sg * s2 * ip;
          }
        }
        /* Y(x) ~ r/x^2 + (qK + j x qC + j sgn(x) qS)/x^4 */
        for (size_t i = 0; i < n; i++) {
          double r = m->r[i];
          a.Y[i] += r * P[2] + qK[i] * P[4] + I * (qC[i] * P[3] + qS[i] * Q[4]);
          a.Ys[i] += r * Q[2] + qK[i] * Q[4] + I * (qC[i] * Q[3] + qS[i] * P[4]);
          a.Yx[i] += r * P[1] + qK[i] * P[3] + I * (qC[i] * P[2] + qS[i] * Q[3]);
          a.A[i] -= qK[i] * P[2] + I * (qC[i] * P[1] + qS[i] * Q[2]);
        }
      }
      double complex Ak = fft.X[k];
      for (size_t i = 0; i < n; i++) {
        SY[i * nb + k] = a.Y[i] * Ak;
        SA[i * nb + k] = a.A[i] * Ak;
      }
      for (size_t j = 0; j < nd; j++) {
        const double *Lj = m->dampers[j].L;
        double complex dY = 0, dYs = 0, dYx = 0;
        for (size_t i = 0; i < n; i++) {
          dY += Lj[i] * a.Y[i];
          dYs += Lj[i] * a.Ys[i];
          dYx += Lj[i] * a.Yx[i];
        }
        SD[j * nb + k] = dY * Ak;
        SF[j * nb + k] = (mhf_linear_force_extra(L, j, w) * dY +
                          I * (L->s_damper[j] * dYs + L->c_damper[j] * dYx)) * Ak;
      }
    }
  } else {
    /* free vibration: load M v0 + C y0 + jW M y0; the jumps of y and y'
     * at t = 0 are carried by r(t) = (y0 + (v0 + b y0) t) e^{-bt} and
     * r_v(t) = v0 e^{-bt}, removed before the FFT and added back after */
    double beta = fmax(w1 > 0 ? w1 : 1.0, 20.0 / ((double)N * dt));
    double *fy0 = calloc(3 * n, sizeof(double));
    if (!fy0)
      goto nomem;
    double *y0v = fy0, *v0v = fy0 + n, *b0 = fy0 + 2 * n;
    for (size_t i = 0; i < n; i++) {
      y0v[i] = y0 ? y0[i] : 0.0;
      v0v[i] = v0 ? v0[i] : 0.0;
    }
    double *My0 = malloc(2 * n * sizeof(double));
    if (!My0) {
      free(fy0);
      goto nomem;
    }
    double *Cy0 = My0 + n;
    mhf__dgemv(n, n, m->M, y0v, My0);
    mhf__dgemv(n, n, L->C, y0v, Cy0);
    mhf__dgemv(n, n, m->M, v0v, b0);
    for (size_t i = 0; i < n; i++)
      b0[i] += Cy0[i];
    for (size_t k = 0; k < nb; k++) {
      double w = (double)k * dw;
      for (size_t i = 0; i < n; i++)
        Yv[i] = b0[i] + I * w * My0[i];
      if ((rc = mhf_linear_solve(L, w, Yv, 1, err))) {
        free(fy0);
        free(My0);
        goto done;
      }
      double complex z = beta + I * w;
      for (size_t i = 0; i < n; i++) {
        double complex R = y0v[i] / z + (v0v[i] + beta * y0v[i]) / (z * z);
        double complex V = I * w * Yv[i] - y0v[i];
        SY[i * nb + k] = (Yv[i] - R) / dt;
        SA[i * nb + k] = (V - v0v[i] / z) / dt; /* velocity, for now */
      }
    }
    /* back to time: y and v on the whole buffer */
    ysamp = malloc(3 * n * N * sizeof(double));
    if (!ysamp) {
      free(fy0);
      free(My0);
      goto nomem;
    }
    double *yt = ysamp, *vt = ysamp + n * N, *gt = ysamp + 2 * n * N;
    for (size_t i = 0; i < n; i++) {
      for (int pass = 0; pass < 2; pass++) {
        double complex *S = pass ? SA : SY;
        double *dst = pass ? vt : yt;
        memcpy(fft.X, S + i * nb, nb * sizeof(double complex));
        mhf__fft_inverse(&fft);
        for (size_t t = 0; t < N; t++) {
          double tt = (double)t * dt, e = exp(-beta * tt);
          double add = pass ? v0v[i] * e : (y0v[i] + (v0v[i] + beta * y0v[i]) * tt) * e;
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
    double *tmp = malloc(3 * n * sizeof(double));
    if (!tmp) {
      free(fy0);
      free(My0);
      goto nomem;
    }
    double *yv = tmp, *vv = tmp + n, *gv = tmp + 2 * n;
    double *f1 = malloc(2 * n * sizeof(double));
    if (!f1) {
      free(tmp);
      free(fy0);
      free(My0);
      goto nomem;
    }
    double *f2 = f1 + n;
    for (size_t t = 0; t < nout; t++) {
      for (size_t i = 0; i < n; i++) {
        yv[i] = yt[i * N + t];
        vv[i] = vt[i * N + t];
        gv[i] = gt[i * N + t];
        h->y[t * n + i] = yv[i];
      }
      mhf__dgemv(n, n, L->C, vv, f1);
      mhf__dgemv(n, n, L->K, yv, f2);
      for (size_t i = 0; i < n; i++)
        f1[i] += f2[i];
      mhf__dgemv(n, n, L->S, gv, f2);
      for (size_t i = 0; i < n; i++)
        f1[i] += f2[i];
      mhf__dgemv(n, n, Minv, f1, f2);
      for (size_t i = 0; i < n; i++)
        h->a[t * n + i] = -f2[i];
      for (size_t j = 0; j < nd; j++) {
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
    double ein = 0, eall = 0;
    for (size_t i = 0; i < n; i++)
      for (size_t t = 0; t < N; t++) {
        double v = yt[i * N + t] * yt[i * N + t];
        eall += v;
        if (t >= nout)
          ein += v;
      }
    free(f1);
    free(tmp);
    free(fy0);
    free(My0);
    if (info) {
      info->duration = D;
      info->pad_s = (double)(N - nout) * dt;
      info->padding_energy_fraction = eall > 0 ? ein / eall : 0.0;
      info->nfft = N;
      info->dt = dt;
    }
    goto finish;
  }

  /* ground: every channel back to time */
  {
    double ein = 0, eall = 0;
    for (size_t c = 0; c < nch; c++) {
      memcpy(fft.X, spec + c * nb, nb * sizeof(double complex));
      fft.X[0] = creal(fft.X[0]);
      fft.X[nb - 1] = creal(fft.X[nb - 1]);
      mhf__fft_inverse(&fft);
      double inv = 1.0 / (double)N;
      double *dst;
      size_t stride, off;
      if (c < n) {
        dst = h->y, stride = n, off = c;
        for (size_t t = 0; t < N; t++) {
          double v = fft.x[t] * inv;
          eall += v * v;
          if (t >= nout)
            ein += v * v;
        }
      } else if (c < 2 * n)
        dst = h->a, stride = n, off = c - n;
      else if (c < 2 * n + nd)
        dst = h->d, stride = nd, off = c - 2 * n;
      else
        dst = h->f, stride = nd, off = c - 2 * n - nd;
      for (size_t t = 0; t < nout; t++)
        dst[t * stride + off] = fft.x[t] * inv;
    }
    if (info) {
      info->duration = D;
      info->pad_s = (double)(N - nsig) * dt;
      info->padding_energy_fraction = eall > 0 ? ein / eall : 0.0;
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
  free(spec);
  free(Yv);
  free(work);
  free(qK);
  free(Minv);
  free(ysamp);
  mhf_history_destroy(h);
  return rc;
}
