/* cli_gallery.c - `mhf gallery`: one folder of pictures that reproduces the
 * model's behaviour (MODEL.md 2, 4, 6): the prior-local-peak operator, MHF
 * loops, the lag and lag + connector loops of 6.3, SDOF free vibration, the
 * decay ratio and equivalent damping against alpha (E11, E12), the SDOF
 * frequency-response family (E10 lines, exact MODEL.md 4 and stepped
 * points), and the six-storey frame under El Centro (Cases I-III). */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "mhf/mhf.h"
#include "mhf/element.h"
#include "plot.h"

#ifndef MHF_SOURCE_DIR
#define MHF_SOURCE_DIR "."
#endif

static const char *gallery_help =
    "usage: mhf gallery [-o DIR] [--records DIR]... [--cases DIR]\n"
    "\n"
    "Regenerates into DIR (default out/gallery), as PNG and SVG:\n"
    "  peak_operator        P[delta] of an irregular signal (E4)\n"
    "  mhf_loops            MHF loops under sinusoidal and decaying deformation\n"
    "  lag_loops            the lag loop and the lag + connector loop of MODEL.md 6.3\n"
    "  sdof_free            SDOF free vibration for several alpha\n"
    "  decay_ratio          decay ratio per cycle against alpha: stepper vs E11\n"
    "  equivalent_damping   equivalent damping ratio against alpha: stepper vs E12\n"
    "  sdof_frf             SDOF frequency-response family: E10 lines, exact (MODEL.md 4)\n"
    "                       and stepped nonlinear points\n"
    "  frame6_roof_cases    six-storey roof displacement, Cases I-III (nonlinear)\n"
    "  frame6_case3_roof    Case III roof displacement, linear against nonlinear\n"
    "The frame pictures need the El Centro record (--records ../shared/data/records)\n"
    "and the case files (--cases, default ./cases or the source tree's).\n";

static double *dalloc(size_t n) {
  return calloc(n ? n : 1, sizeof(double));
}

static int fail_lib(const mhf_error *e) {
  return cli_fail(e);
}

/* drive an element with delta(t) given by fn; fills t, d, P, f (n samples) */
typedef double (*sigfn)(double t, double *rate);

static int drive(const mhf_damper *dm, sigfn fn, double T, size_t n, double *t, double *d,
                 double *P, double *f) {
  mhf_error err;
  mhf_element *e = mhf_element_create(dm, &err);
  if (!e)
    return fail_lib(&err);
  double r0;
  double d0 = fn(0, &r0);
  mhf_element_reset(e, d0, r0);
  mhf_element_state st;
  mhf_element_get(e, &st);
  t[0] = 0;
  d[0] = d0;
  P[0] = st.P;
  f[0] = st.f;
  for (size_t k = 1; k < n; k++) {
    double tk = T * (double)k / (double)(n - 1), rk;
    double dk = fn(tk, &rk);
    if (mhf_element_step_cubic(e, tk, dk, rk, &st)) {
      mhf_element_destroy(e);
      return 1;
    }
    t[k] = tk;
    d[k] = dk;
    P[k] = st.P;
    f[k] = st.f;
  }
  mhf_element_destroy(e);
  return 0;
}

static double sig_irregular(double t, double *rate) {
  double w1 = 2 * M_PI * 0.7, w2 = 2 * M_PI * 1.9, w3 = 2 * M_PI * 3.3;
  *rate = w1 * cos(w1 * t) + 0.5 * w2 * cos(w2 * t + 1) + 0.3 * w3 * cos(w3 * t + 2);
  return sin(w1 * t) + 0.5 * sin(w2 * t + 1) + 0.3 * sin(w3 * t + 2);
}

static double sig_sine(double t, double *rate) {
  *rate = 2 * M_PI * cos(2 * M_PI * t);
  return sin(2 * M_PI * t);
}

static double sig_decay(double t, double *rate) {
  double e = exp(-0.2 * t), w = 2 * M_PI;
  *rate = e * (w * cos(w * t) - 0.2 * sin(w * t));
  return sin(w * t) * e;
}

static mhf_damper element(mhf_law law, double mu, double g, double tau, double kb) {
  mhf_damper d;
  memset(&d, 0, sizeof d);
  snprintf(d.name, sizeof d.name, "e");
  d.law = law;
  d.mu = mu;
  d.gain = g;
  d.count = 1;
  d.tau = tau;
  d.brace_stiffness = kb;
  return d;
}

static mhf_model *sdof(double alpha) {
  mhf_model *m = mhf_model_create(1, 1, NULL);
  if (!m)
    return NULL;
  m->M[0] = 1;
  m->K[0] = 4 * M_PI * M_PI;
  m->dampers[0] = (mhf_damper){.law = MHF_LAW_MHF,
                               .mu = 0.2,
                               .gain = alpha * m->K[0] / 0.2,
                               .L = m->dampers[0].L,
                               .count = 1};
  snprintf(m->dampers[0].name, sizeof m->dampers[0].name, "d1");
  m->dampers[0].L[0] = 1;
  return m;
}

/* free vibration from y0 = 1: history (caller destroys) */
static mhf_history *free_vib(double alpha, double T, double dt, mhf_error *err) {
  mhf_model *m = sdof(alpha);
  if (!m)
    return NULL;
  mhf_stepper_options so = {.dt = dt, .output_dt = dt};
  mhf_stepper *s = mhf_stepper_create(m, &so, err);
  mhf_history *h = NULL;
  double y0 = 1.0;
  mhf_excitation ex = {NULL, 0, 0};
  if (s)
    mhf_stepper_run(s, &ex, &y0, NULL, T, &h, NULL, err);
  mhf_stepper_destroy(s);
  mhf_model_destroy(m);
  return h;
}

static int g_element_pictures(const char *dir) {
  char base[4200];
  size_t n = 4001;
  double *t = dalloc(n), *d = dalloc(n), *P = dalloc(n), *f = dalloc(n);
  double *d2 = dalloc(n), *f2 = dalloc(n), *t2 = dalloc(n), *P2 = dalloc(n);
  int rc = 0;
  if (!t || !d || !P || !f || !d2 || !f2 || !t2 || !P2) {
    rc = 1;
    goto out;
  }
  /* 1. the prior-local-peak operator */
  mhf_damper e1 = element(MHF_LAW_MHF, 0.2, 1.0, 0, 0);
  if ((rc = drive(&e1, sig_irregular, 6.0, n, t, d, P, f)))
    goto out;
  {
    plot_series s[2] = {{t, d, n, "delta(t)", 2, PLOT_LINE},
                        {t, P, n, "P[delta](t), the prior local peak (E4)", 3, PLOT_LINE}};
    plot_chart c = {
        "the prior-local-peak operator on an irregular signal", "time (s)", "deformation", 0, 0, 0};
    snprintf(base, sizeof base, "%s/peak_operator", dir);
    rc |= plot_chart_write(base, &c, s, 2);
  }
  /* 2. MHF loops: sinusoidal and decaying */
  if ((rc = drive(&e1, sig_sine, 3.0, n, t, d, P, f)) ||
      (rc = drive(&e1, sig_decay, 8.0, n, t2, d2, P2, f2)))
    goto out;
  for (size_t k = 0; k < n; k++) {
    f[k] /= 0.2;
    f2[k] /= 0.2;
  }
  {
    plot_series s[2] = {
        {d, f, n, "delta = sin(2 pi t): the rectangle of height 2 mu g d0", 2, PLOT_LINE},
        {d2, f2, n, "delta = sin(2 pi t) exp(-0.2 t)", 3, PLOT_LINE}};
    plot_chart c = {
        "MHF loops (f / (mu g) against delta)", "deformation delta", "f / (mu g)", 0, 0, 1};
    snprintf(base, sizeof base, "%s/mhf_loops", dir);
    rc |= plot_chart_write(base, &c, s, 2);
  }
  /* 3. MODEL.md 6.3: lag (tau 0.05, mu 0.2, rigid) and lag + connector
   * (k_b / g = 1, mu 0.1, tau 0.05), force normalised by mu g */
  mhf_damper lag = element(MHF_LAW_MHF, 0.2, 1.0, 0.05, 0);
  mhf_damper lagc = element(MHF_LAW_MHF, 0.1, 1.0, 0.05, 1.0);
  if ((rc = drive(&lag, sig_decay, 8.0, n, t, d, P, f)) ||
      (rc = drive(&lagc, sig_decay, 8.0, n, t2, d2, P2, f2)))
    goto out;
  for (size_t k = 0; k < n; k++) {
    f[k] /= 0.2;
    f2[k] /= 0.1;
  }
  {
    plot_series s[2] = {
        {d, f, n, "lag: tau 0.05 s, mu 0.2, rigid connector", 2, PLOT_LINE},
        {d2, f2, n, "lag + connector: k_b / g = 1, mu 0.1, tau 0.05 s", 3, PLOT_LINE}};
    plot_chart c = {"MODEL.md 6.3: delta = sin(2 pi t) exp(-0.2 t)",
                    "deformation delta",
                    "f / (mu g)",
                    0,
                    0,
                    1};
    snprintf(base, sizeof base, "%s/lag_loops", dir);
    rc |= plot_chart_write(base, &c, s, 2);
  }
out:
  free(t);
  free(d);
  free(P);
  free(f);
  free(d2);
  free(f2);
  free(t2);
  free(P2);
  return rc;
}

/* positive peaks of y, refined by a parabola; returns their count */
static size_t peaks(const mhf_history *h, double *pk, size_t max) {
  size_t m = 0;
  for (size_t k = 1; k + 1 < h->nt && m < max; k++) {
    double a = h->y[k - 1], b = h->y[k], c = h->y[k + 1];
    if (b > a && b >= c && b > 0) {
      double den = a - 2 * b + c;
      pk[m++] = den < 0 ? b - 0.125 * (a - c) * (a - c) / den : b;
    }
  }
  return m;
}

static int g_sdof_pictures(const char *dir) {
  char base[4200];
  int rc = 0;
  mhf_error err;
  /* 4. free vibration for several alpha */
  const double al[4] = {0.05, 0.15, 0.30, 0.40};
  mhf_history *hs[4] = {0};
  double *tt = NULL;
  plot_series s[8];
  char lab[4][64];
  for (int i = 0; i < 4; i++) {
    hs[i] = free_vib(al[i], 5.0, 1e-3, &err);
    if (!hs[i]) {
      rc = fail_lib(&err);
      goto out;
    }
  }
  tt = dalloc(hs[0]->nt);
  if (!tt) {
    rc = 1;
    goto out;
  }
  for (size_t k = 0; k < hs[0]->nt; k++)
    tt[k] = (double)k * hs[0]->dt;
  for (int i = 0; i < 4; i++) {
    snprintf(lab[i], sizeof lab[i], "alpha = %.2f", al[i]);
    s[i] = (plot_series){tt,     hs[i]->y, hs[0]->nt < hs[i]->nt ? hs[0]->nt : hs[i]->nt,
                         lab[i], 2 + i,    PLOT_LINE};
  }
  {
    plot_chart c = {
        "SDOF free vibration from y0 = 1 (T = 1 s): each cycle multiplies the peak "
        "by (1 - 2 alpha)^2",
        "time (s)",
        "y / y0",
        0,
        0,
        0};
    snprintf(base, sizeof base, "%s/sdof_free", dir);
    rc |= plot_chart_write(base, &c, s, 4);
  }
  /* 5. decay ratio and equivalent damping against alpha */
  {
    enum { NA = 24, NL = 200 };
    double a_pts[NA], g_pts[NA], z_pts[NA], a_l[NL], g_l[NL], z_l[NL];
    size_t np = 0;
    for (int i = 0; i < NA; i++) {
      double a = 0.02 * (i + 1) - 0.01;
      mhf_history *h = free_vib(a, 4.2, 1e-3, &err);
      if (!h) {
        rc = fail_lib(&err);
        goto out;
      }
      double pk[8];
      size_t m = peaks(h, pk, 8);
      if (m >= 1) {
        /* first positive peak after y0 = 1 is one period later */
        a_pts[np] = a;
        g_pts[np] = pk[0];
        z_pts[np] = -log(pk[0]) / sqrt(4 * M_PI * M_PI + log(pk[0]) * log(pk[0]));
        np++;
      }
      mhf_history_destroy(h);
    }
    for (int i = 0; i < NL; i++) {
      double a = 0.4999 * (i + 1) / NL;
      double g = (1 - 2 * a) * (1 - 2 * a);
      a_l[i] = a;
      g_l[i] = g;
      z_l[i] = -log(g) / sqrt(4 * M_PI * M_PI + log(g) * log(g));
    }
    plot_series s1[2] = {{a_l, g_l, NL, "E11: (1 - 2 alpha)^2", 2, PLOT_LINE},
                         {a_pts, g_pts, np, "stepper: peak after one cycle", 3, PLOT_POINTS}};
    plot_chart c1 = {"decay ratio per cycle", "alpha = mu g / (m omega^2)", "gamma", 0, 0, 0};
    snprintf(base, sizeof base, "%s/decay_ratio", dir);
    rc |= plot_chart_write(base, &c1, s1, 2);
    plot_series s2[2] = {{a_l, z_l, NL, "E12 from E11", 2, PLOT_LINE},
                         {a_pts, z_pts, np, "stepper", 3, PLOT_POINTS}};
    plot_chart c2 = {"equivalent damping ratio", "alpha = mu g / (m omega^2)", "zeta_e", 0, 0, 1};
    snprintf(base, sizeof base, "%s/equivalent_damping", dir);
    rc |= plot_chart_write(base, &c2, s2, 2);
  }
  /* 6. the SDOF frequency-response family */
  {
    enum { NF = 400, NP = 24 };
    const double fam[4] = {0.05, 0.15, 0.30, 0.40};
    static double fl[NF], yl[4][NF], fp[NP], ye[4][NP], ys[4][NP];
    plot_series ss[12];
    char labs[12][64];
    size_t nss = 0;
    for (int k = 0; k < NF; k++)
      fl[k] = 0.3 + 1.7 * k / (NF - 1.0);
    for (int k = 0; k < NP; k++)
      fp[k] = 0.42 + 1.5 * k / (NP - 1.0);
    for (int i = 0; i < 4; i++) {
      mhf_model *m = sdof(fam[i]);
      mhf_linear *L = m ? mhf_linear_create(m, NULL, &err) : NULL;
      if (!L) {
        mhf_model_destroy(m);
        rc = fail_lib(&err);
        goto out;
      }
      for (int k = 0; k < NF; k++) {
        double complex Y;
        mhf_linear_ground(L, NULL, 2 * M_PI * fl[k], &Y, NULL);
        yl[i][k] = cabs(Y);
      }
      for (int k = 0; k < NP; k++) {
        double Y, ph, amp;
        int v = 0;
        ye[i][k] = NAN;
        if (mhf_sdof_exact_steady(fam[i], 2 * M_PI, 2 * M_PI * fp[k], 1.0, &Y, &ph, &v, NULL) ==
                MHF_OK &&
            v)
          ye[i][k] = Y;
        mhf_steady_info si;
        ys[i][k] = NAN;
        if (mhf_steady_harmonic(m, fp[k], 1.0, NULL, &amp, &si, NULL) == MHF_OK && si.converged)
          ys[i][k] = amp;
      }
      mhf_linear_destroy(L);
      mhf_model_destroy(m);
      snprintf(labs[nss], 64, "alpha %.2f: equivalent linear (E10)", fam[i]);
      ss[nss] = (plot_series){fl, yl[i], NF, labs[nss], 2 + i, PLOT_LINE};
      nss++;
    }
    for (int i = 0; i < 4; i++) {
      ss[nss] = (plot_series){
          fp, ys[i], NP, i == 0 ? "stepped nonlinear steady state" : NULL, 2 + i, PLOT_POINTS};
      nss++;
      ss[nss] = (plot_series){
          fp, ye[i], NP, i == 0 ? "exact steady state (MODEL.md 4)" : NULL, 1, PLOT_CROSSES};
      nss++;
    }
    plot_chart c = {"SDOF frequency response (T = 1 s): |Y / A_g|",
                    "frequency (Hz)",
                    "|Y / A_g| (s^2)",
                    0,
                    1,
                    0};
    snprintf(base, sizeof base, "%s/sdof_frf", dir);
    rc |= plot_chart_write(base, &c, ss, nss);
  }
out:
  for (int i = 0; i < 4; i++)
    mhf_history_destroy(hs[i]);
  free(tt);
  return rc;
}

static int g_frame_pictures(const char *dir, const char *cases, const char *const *rdirs,
                            size_t nr) {
  char base[4200], path[4200];
  mhf_case *cs[3] = {0};
  mhf_history *hn[3] = {0}, *hl = NULL;
  double *tt = NULL;
  int rc = 0;
  mhf_case_options opt = {rdirs, nr, 0};
  mhf_error err;
  for (int c = 0; c < 3; c++) {
    snprintf(path, sizeof path, "%s/frame6/case%d.yaml", cases, c + 1);
    if (mhf_case_read(path, &opt, &cs[c], &err)) {
      char buf[2200];
      fprintf(stderr, "mhf: gallery: skipping the frame pictures: %s\n",
              mhf_error_format(&err, buf, sizeof buf));
      goto out;
    }
  }
  for (int c = 0; c < 3; c++) {
    const mhf_record *r = cs[c]->record;
    mhf_excitation ex = {r->a, r->npts, r->dt};
    mhf_stepper *st = mhf_stepper_create(cs[c]->model, NULL, &err);
    if (!st || mhf_stepper_run(st, &ex, NULL, NULL, 40.0, &hn[c], NULL, &err)) {
      mhf_stepper_destroy(st);
      rc = fail_lib(&err);
      goto out;
    }
    mhf_stepper_destroy(st);
  }
  {
    mhf_linear *L = mhf_linear_create(cs[2]->model, NULL, &err);
    mhf_response_options ro = {.duration = 40.0, .pad = -1};
    if (!L || mhf_linear_response(L, cs[2]->record, NULL, NULL, &ro, &hl, NULL, &err)) {
      mhf_linear_destroy(L);
      rc = fail_lib(&err);
      goto out;
    }
    mhf_linear_destroy(L);
  }
  size_t nt = hn[0]->nt, n = cs[0]->model->n;
  tt = dalloc(nt);
  double *roof[4];
  for (int c = 0; c < 4; c++)
    roof[c] = dalloc(nt);
  for (size_t k = 0; k < nt; k++) {
    tt[k] = (double)k * hn[0]->dt;
    for (int c = 0; c < 3; c++)
      roof[c][k] = k < hn[c]->nt ? hn[c]->y[k * n + n - 1] : NAN;
    roof[3][k] = k < hl->nt ? hl->y[k * n + n - 1] : NAN;
  }
  {
    plot_series s[3] = {{tt, roof[0], nt, "Case I: bare frame (g = 0)", 7, PLOT_LINE},
                        {tt, roof[1], nt, "Case II: g = 98.1 kN/cm", 2, PLOT_LINE},
                        {tt, roof[2], nt, "Case III: g = 490.5 kN/cm", 3, PLOT_LINE}};
    plot_chart c = {"six-storey frame, El Centro 1940: roof displacement (nonlinear)",
                    "time (s)",
                    "roof displacement y6 (cm)",
                    0,
                    0,
                    0};
    snprintf(base, sizeof base, "%s/frame6_roof_cases", dir);
    rc |= plot_chart_write(base, &c, s, 3);
  }
  {
    plot_series s[2] = {{tt, roof[3], nt, "equivalent linear (E10, FFT)", 2, PLOT_LINE},
                        {tt, roof[2], nt, "nonlinear stepper", 3, PLOT_DASHED}};
    plot_chart c = {"six-storey frame, Case III: roof displacement, linear against nonlinear",
                    "time (s)",
                    "roof displacement y6 (cm)",
                    0,
                    0,
                    0};
    snprintf(base, sizeof base, "%s/frame6_case3_roof", dir);
    rc |= plot_chart_write(base, &c, s, 2);
  }
  for (int c = 0; c < 4; c++)
    free(roof[c]);
out:
  for (int c = 0; c < 3; c++) {
    mhf_history_destroy(hn[c]);
    mhf_case_destroy(cs[c]);
  }
  mhf_history_destroy(hl);
  free(tt);
  return rc;
}

int cmd_gallery(int argc, char **argv) {
  const char *out = "out/gallery", *cases = NULL;
  cli_common c;
  memset(&c, 0, sizeof c);
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(gallery_help, stdout);
      return 0;
    } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
      if (++i >= argc)
        return cli_usage_error("gallery: %s needs a folder", a);
      out = argv[i];
    } else if (strcmp(a, "--records") == 0) {
      if (++i >= argc)
        return cli_usage_error("gallery: --records needs a folder");
      if (c.nrecord_dirs < CLI_MAX_DIRS)
        c.record_dirs[c.nrecord_dirs++] = argv[i];
    } else if (strcmp(a, "--cases") == 0) {
      if (++i >= argc)
        return cli_usage_error("gallery: --cases needs a folder");
      cases = argv[i];
    } else
      return cli_usage_error("gallery: unknown argument '%s' (mhf gallery --help)", a);
  }
  struct stat st;
  if (!cases)
    cases = stat("cases/frame6", &st) == 0 ? "cases" : MHF_SOURCE_DIR "/cases";
  cli_add_env_dirs(&c);
  int rc = cli_make_dir(out);
  if (rc)
    return rc;
  rc = g_element_pictures(out);
  rc |= g_sdof_pictures(out);
  rc |= g_frame_pictures(out, cases, c.record_dirs, c.nrecord_dirs);
  free(c.env_dirs);
  if (!rc)
    printf("gallery written to %s\n", out);
  return rc ? 1 : 0;
}
