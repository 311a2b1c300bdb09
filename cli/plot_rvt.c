/* plot_rvt.c - the pictures of `mhf rvt` (docs/stochastic.md): the ground
 * and displacement PSDs of rvt.csv on log axes, and with rvt_check.csv the
 * distribution of the Monte Carlo peaks of the top displacement against
 * the RVT estimate of rvt.json. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "plot.h"
#include "tool.h"

/* PSD rows drawn: f > 0 and G above this fraction of the column's peak
 * (the quadrature's tail reaches far above any frequency of interest) */
#define PSD_FLOOR 1e-10
#define HIST_BINS 20

static int has(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* the rows of column y with f > 0 and y > floor * max y, as a series */
static int psd_series(const double *f, const double *y, size_t n, double *xs, double *ys,
                      size_t *m) {
  double mx = 0;
  for (size_t k = 0; k < n; k++)
    mx = fmax(mx, y[k]);
  *m = 0;
  for (size_t k = 0; k < n; k++)
    if (f[k] > 0 && y[k] > PSD_FLOOR * mx && isfinite(y[k])) {
      xs[*m] = f[k];
      ys[*m] = y[k];
      (*m)++;
    }
  return *m > 1;
}

static int plot_psds(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/rvt.csv", dir);
  plot_csv *t = plot_csv_read(path);
  if (!t)
    return 1;
  const double *f = plot_csv_col(t, "f_hz"), *g = plot_csv_col(t, "G_ag");
  size_t ny = 0;
  char name[32];
  for (;;) {
    snprintf(name, sizeof name, "G_y%zu", ny + 1);
    if (!plot_csv_col(t, name) || ny == 16)
      break;
    ny++;
  }
  double *buf = malloc(2 * (ny + 1) * t->nrow * sizeof(double));
  int rc = 0;
  if (!f || !g || !buf) {
    free(buf);
    plot_csv_free(t);
    return 1;
  }
  plot_series s[17];
  char labels[17][32];
  size_t m = 0, ns = 0;
  if (psd_series(f, g, t->nrow, buf, buf + t->nrow, &m)) {
    plot_series sg = {buf, buf + t->nrow, m, "ground acceleration G_ag", 2, PLOT_LINE};
    plot_chart ch = {"ground-motion PSD (one-sided, per Hz)",
                     "frequency (Hz)",
                     "G (acceleration^2 / Hz)",
                     1,
                     1,
                     0};
    snprintf(path, sizeof path, "%s/rvt_ground", dir);
    rc |= plot_chart_write(path, &ch, &sg, 1) ? 1 : 0;
  }
  for (size_t i = 0; i < ny; i++) {
    snprintf(name, sizeof name, "G_y%zu", i + 1);
    double *xs = buf + 2 * (i + 1) * t->nrow, *ys = xs + t->nrow;
    if (!psd_series(f, plot_csv_col(t, name), t->nrow, xs, ys, &m))
      continue;
    snprintf(labels[ns], sizeof labels[ns], "y%zu", i + 1);
    s[ns] = (plot_series){xs, ys, m, labels[ns], plot_series_color((int)i), PLOT_LINE};
    ns++;
  }
  if (ns) {
    plot_chart ch = {"response PSDs: relative displacements (one-sided, per Hz)",
                     "frequency (Hz)",
                     "G (length^2 / Hz)",
                     1,
                     1,
                     0};
    snprintf(path, sizeof path, "%s/rvt_psd", dir);
    rc |= plot_chart_write(path, &ch, s, ns) ? 1 : 0;
  }
  free(buf);
  plot_csv_free(t);
  return rc;
}

/* the k-th (0-based) number of "peak": [...] under "displacement" */
static double rvt_peak(const char *dir, size_t k) {
  char path[4200];
  snprintf(path, sizeof path, "%s/rvt.json", dir);
  char *text = NULL;
  size_t len = 0;
  if (mhf__read_file(path, 1 << 26, &text, &len, NULL))
    return NAN;
  double v = NAN;
  const char *p = strstr(text, "\"displacement\": {");
  p = p ? strstr(p, "\"peak\": [") : NULL;
  if (p) {
    p += strlen("\"peak\": [");
    for (size_t i = 0; p && i <= k; i++) {
      char *end = NULL;
      v = strtod(p, &end);
      p = end && *end == ',' ? end + 1 : NULL;
      if (!end || (i < k && !p))
        v = NAN;
    }
  }
  free(text);
  return v;
}

/* counts of x in HIST_BINS bins over [lo, hi] as a step outline */
static void histogram(const double *x, size_t n, double lo, double hi, double *hx, double *hy) {
  double c[HIST_BINS] = {0}, w = (hi - lo) / HIST_BINS;
  for (size_t k = 0; k < n; k++) {
    int b = w > 0 ? (int)((x[k] - lo) / w) : 0;
    c[b < 0 ? 0 : b >= HIST_BINS ? HIST_BINS - 1 : b] += 1;
  }
  for (int b = 0; b < HIST_BINS; b++) {
    hx[2 * b] = lo + b * w;
    hx[2 * b + 1] = lo + (b + 1) * w;
    hy[2 * b] = hy[2 * b + 1] = c[b];
  }
}

static int plot_check(const char *dir) {
  char path[4200], nl[48], li[48];
  snprintf(path, sizeof path, "%s/rvt_check.csv", dir);
  plot_csv *t = plot_csv_read(path);
  if (!t)
    return 1;
  size_t ny = 0;
  for (;;) {
    snprintf(nl, sizeof nl, "nl_peak_y%zu", ny + 1);
    if (!plot_csv_col(t, nl))
      break;
    ny++;
  }
  snprintf(nl, sizeof nl, "nl_peak_y%zu", ny);
  snprintf(li, sizeof li, "lin_peak_y%zu", ny);
  const double *xn = plot_csv_col(t, nl), *xl = plot_csv_col(t, li);
  double est = ny ? rvt_peak(dir, ny - 1) : NAN;
  int rc = 0;
  if (xn && t->nrow > 1) {
    double lo = est, hi = est;
    for (size_t k = 0; k < t->nrow; k++) {
      lo = fmin(lo, fmin(xn[k], xl ? xl[k] : xn[k]));
      hi = fmax(hi, fmax(xn[k], xl ? xl[k] : xn[k]));
    }
    double hx[2][2 * HIST_BINS], hy[2][2 * HIST_BINS], top = 0;
    histogram(xn, t->nrow, lo, hi, hx[0], hy[0]);
    if (xl)
      histogram(xl, t->nrow, lo, hi, hx[1], hy[1]);
    for (int k = 0; k < 2 * HIST_BINS; k++)
      top = fmax(top, fmax(hy[0][k], xl ? hy[1][k] : 0));
    double vx[2] = {est, est}, vy[2] = {0, top};
    char lab[3][64];
    snprintf(lab[0], sizeof lab[0], "nonlinear (stepper): peak y%zu", ny);
    snprintf(lab[1], sizeof lab[1], "linear (FFT): peak y%zu", ny);
    snprintf(lab[2], sizeof lab[2], "RVT expected peak");
    plot_series s[3] = {{hx[0], hy[0], 2 * HIST_BINS, lab[0], 2, PLOT_LINE},
                        {hx[1], hy[1], 2 * HIST_BINS, lab[1], 3, PLOT_DASHED},
                        {vx, vy, 2, lab[2], 1, PLOT_LINE}};
    if (!xl)
      s[1] = s[2];
    plot_chart ch = {
        "Monte Carlo peaks against the RVT estimate", "peak |y| (length)", "runs", 0, 0, 0};
    snprintf(path, sizeof path, "%s/rvt_check", dir);
    rc = plot_chart_write(path, &ch, s, isfinite(est) ? (xl ? 3 : 2) : (xl ? 2 : 1)) ? 1 : 0;
  }
  plot_csv_free(t);
  return rc;
}

int plot_rvt_dir(const char *dir) {
  char path[4200];
  int rc = 0;
  snprintf(path, sizeof path, "%s/rvt.csv", dir);
  if (has(path))
    rc |= plot_psds(dir);
  snprintf(path, sizeof path, "%s/rvt_check.csv", dir);
  if (has(path))
    rc |= plot_check(dir);
  return rc;
}
