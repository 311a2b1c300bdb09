/* plot_suite.c - the pictures of a suite folder (mhf suite --plot, mhf plot
 * DIR), drawn from suite.csv and criteria.csv (docs/suites.md):
 *  - profile_<key> (displacement, absolute_acceleration, drift): the peak
 *    per floor, each run a thin line, the median and the 16th-84th
 *    percentile band, linear and nonlinear overlaid in their colours, at
 *    intensity 1 (else the largest);
 *  - accuracy: the linear peak against the nonlinear one, a point per run
 *    and output (every y, a, d, f and the base shear), with the 1:1 line;
 *  - criteria: each J, its median and its maximum over the runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "suite.h"
#include "tool.h"

/* suite.csv (or criteria.csv) as text cells: rows x cols */
typedef struct table {
  size_t nrow, ncol;
  char **cell; /* row-major, header first */
  char *text;
} table;

static void table_free(table *t) {
  free(t->cell);
  free(t->text);
}

/* strsep (not in POSIX): the text up to d, NUL-terminated; *p past it */
static char *split(char **p, char d) {
  char *s = *p;
  if (!s)
    return NULL;
  char *e = strchr(s, d);
  if (e) {
    *e = '\0';
    *p = e + 1;
  } else
    *p = NULL;
  return s;
}

static int table_read(const char *path, table *t) {
  memset(t, 0, sizeof *t);
  size_t len = 0;
  if (mhf__read_file(path, (size_t)1 << 30, &t->text, &len, NULL))
    return -1;
  size_t cap = 0, ncell = 0;
  for (char *p = t->text, *line; (line = split(&p, '\n'));) {
    if (!*line)
      continue;
    size_t cols = 0;
    for (char *q = line, *f; (f = split(&q, ','));) {
      if (ncell == cap) {
        cap = cap ? 2 * cap : 1024;
        char **nc = realloc(t->cell, cap * sizeof *nc);
        if (!nc)
          return -1;
        t->cell = nc;
      }
      t->cell[ncell++] = f;
      cols++;
    }
    if (t->nrow == 0)
      t->ncol = cols;
    else if (cols != t->ncol)
      return -1;
    t->nrow++;
  }
  return t->nrow > 0 ? 0 : -1;
}

static const char *cell(const table *t, size_t r, size_t c) {
  return t->cell[r * t->ncol + c];
}

static int column(const table *t, const char *name) {
  for (size_t c = 0; c < t->ncol; c++)
    if (strcmp(cell(t, 0, c), name) == 0)
      return (int)c;
  return -1;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* the p-quantile of sorted x[0..n-1], linear between order statistics */
static double quantile(const double *x, size_t n, double p) {
  if (n == 0)
    return NAN;
  double h = p * (double)(n - 1);
  size_t k = (size_t)floor(h);
  return k + 1 < n ? x[k] + (h - (double)k) * (x[k + 1] - x[k]) : x[n - 1];
}

/* the intensity drawn in the profiles: "1" when present, else the largest */
static void pick_intensity(const table *t, char *out, size_t len) {
  double best = -1;
  out[0] = '\0';
  for (size_t r = 1; r < t->nrow; r++) {
    const char *x = cell(t, r, 1);
    if (strcmp(x, "1") == 0) {
      snprintf(out, len, "1");
      return;
    }
    double v = atof(x);
    if (v > best)
      best = v, snprintf(out, len, "%s", x);
  }
}

static int plot_profile(const char *dir, const table *t, const char *prefix, const char *key,
                        const char *label) {
  size_t n = 0;
  int c0 = -1;
  char name[32];
  for (;; n++) {
    snprintf(name, sizeof name, "%s%zu", prefix, n + 1);
    int c = column(t, name);
    if (c < 0)
      break;
    if (n == 0)
      c0 = c;
  }
  if (n == 0)
    return 0;
  char xs[64];
  pick_intensity(t, xs, sizeof xs);
  static const char *const methods[] = {"baseline", "linear", "nonlinear"};
  size_t cap = t->nrow * (n + 2) + 16;
  double *buf = calloc(cap * 4 + n * 8 + 64, sizeof(double));
  plot_series *s = calloc(t->nrow + 16, sizeof *s);
  char(*labels)[64] = calloc(16, sizeof *labels);
  if (!buf || !s || !labels) {
    free(buf), free(s), free(labels);
    return 1;
  }
  double *floors = buf, *at = buf + n + 1, *stat = at;
  for (size_t i = 0; i < n; i++)
    floors[i] = (double)(i + 1);
  size_t ns = 0, used = 0;
  for (int mth = 0; mth < 3; mth++) {
    size_t nrun = 0;
    double *runs = stat + used;
    for (size_t r = 1; r < t->nrow; r++) {
      if (strcmp(cell(t, r, 2), methods[mth]) || strcmp(cell(t, r, 1), xs) ||
          strcmp(cell(t, r, 3), "ok"))
        continue;
      double *v = runs + nrun * n;
      for (size_t i = 0; i < n; i++)
        v[i] = atof(cell(t, r, (size_t)c0 + i));
      s[ns++] = (plot_series){v, floors, n, NULL, plot_series_color(mth), PLOT_LINE};
      nrun++;
    }
    used += nrun * n;
    if (nrun == 0)
      continue;
    double *med = stat + used, *lo = med + n, *hi = lo + n;
    used += 3 * n;
    for (size_t i = 0; i < n; i++) {
      double *tmp = malloc(nrun * sizeof(double));
      if (!tmp)
        continue;
      for (size_t k = 0; k < nrun; k++)
        tmp[k] = runs[k * n + i];
      qsort(tmp, nrun, sizeof(double), cmp_d);
      med[i] = quantile(tmp, nrun, 0.5);
      lo[i] = quantile(tmp, nrun, 0.16);
      hi[i] = quantile(tmp, nrun, 0.84);
      free(tmp);
    }
    snprintf(labels[mth * 3], 64, "%s: median", methods[mth]);
    snprintf(labels[mth * 3 + 1], 64, "%s: 16th-84th percentile", methods[mth]);
    s[ns++] = (plot_series){med, floors, n, labels[mth * 3], plot_series_color(mth), PLOT_POINTS};
    s[ns++] =
        (plot_series){lo, floors, n, labels[mth * 3 + 1], plot_series_color(mth), PLOT_DASHED};
    s[ns++] = (plot_series){hi, floors, n, NULL, plot_series_color(mth), PLOT_DASHED};
  }
  int rc = 0;
  if (ns) {
    char title[160], path[4200];
    snprintf(title, sizeof title, "peak %s per floor (intensity %s): each run, median, band", label,
             xs);
    plot_chart ch = {title, label, "floor", 0, 0, 0};
    snprintf(path, sizeof path, "%s/profile_%s", dir, key);
    rc = plot_chart_write(path, &ch, s, ns) ? 1 : 0;
  }
  free(buf), free(s), free(labels);
  return rc;
}

static int plot_accuracy(const char *dir, const table *t) {
  size_t first = 4, nv = t->ncol - first;
  double *x = calloc(t->nrow * nv + 2, sizeof(double)),
         *y = calloc(t->nrow * nv + 2, sizeof(double));
  if (!x || !y) {
    free(x), free(y);
    return 1;
  }
  size_t np = 0;
  double lo = INFINITY, hi = 0;
  for (size_t r = 1; r < t->nrow; r++) {
    if (strcmp(cell(t, r, 2), "linear") || strcmp(cell(t, r, 3), "ok"))
      continue;
    for (size_t q = 1; q < t->nrow; q++) {
      if (strcmp(cell(t, q, 2), "nonlinear") || strcmp(cell(t, q, 3), "ok") ||
          strcmp(cell(t, q, 0), cell(t, r, 0)) || strcmp(cell(t, q, 1), cell(t, r, 1)))
        continue;
      for (size_t c = first; c < t->ncol; c++) {
        double a = atof(cell(t, r, c)), b = atof(cell(t, q, c));
        if (a > 0 && b > 0) {
          x[np] = b, y[np] = a, np++;
          lo = fmin(lo, fmin(a, b)), hi = fmax(hi, fmax(a, b));
        }
      }
    }
  }
  int rc = 0;
  if (np) {
    double line_x[2] = {lo, hi};
    plot_series s[2] = {{x, y, np, "a run's output", plot_series_color(1), PLOT_POINTS},
                        {line_x, line_x, 2, "1:1", plot_series_color(0), PLOT_LINE}};
    plot_chart ch = {"linear against nonlinear peaks (every output of every run)",
                     "nonlinear peak",
                     "linear peak",
                     1,
                     1,
                     1};
    char path[4200];
    snprintf(path, sizeof path, "%s/accuracy", dir);
    rc = plot_chart_write(path, &ch, s, 2) ? 1 : 0;
  }
  free(x), free(y);
  return rc;
}

static int plot_criteria(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/criteria.csv", dir);
  table t;
  if (table_read(path, &t) || t.nrow < 2 || t.ncol < 4) {
    table_free(&t);
    return 0;
  }
  size_t nj = t.ncol - 3;
  static const char *const methods[] = {"linear", "nonlinear"};
  double *pos = calloc(4 * nj + t.nrow + 2, sizeof(double));
  if (!pos) {
    table_free(&t);
    return 1;
  }
  double *med[2] = {pos + nj, pos + 2 * nj}, *mx[2] = {pos + 3 * nj, NULL}, *tmp = pos + 4 * nj;
  double *mx2 = calloc(nj + 1, sizeof(double));
  mx[1] = mx2;
  plot_series s[4];
  size_t ns = 0;
  char labels[4][48];
  for (size_t j = 0; j < nj; j++)
    pos[j] = (double)(j + 1);
  for (int m = 0; m < 2 && mx2; m++) {
    int any = 0;
    for (size_t j = 0; j < nj; j++) {
      size_t n = 0;
      for (size_t r = 1; r < t.nrow; r++)
        if (strcmp(cell(&t, r, 0), methods[m]) == 0 && cell(&t, r, 3 + j)[0])
          tmp[n++] = atof(cell(&t, r, 3 + j));
      qsort(tmp, n, sizeof(double), cmp_d);
      med[m][j] = quantile(tmp, n, 0.5);
      mx[m][j] = n ? tmp[n - 1] : NAN;
      any |= n > 0;
    }
    if (!any)
      continue;
    snprintf(labels[2 * m], 48, "%s: median", methods[m]);
    snprintf(labels[2 * m + 1], 48, "%s: maximum", methods[m]);
    s[ns++] = (plot_series){pos, med[m], nj, labels[2 * m], plot_series_color(m + 1), PLOT_POINTS};
    s[ns++] =
        (plot_series){pos, mx[m], nj, labels[2 * m + 1], plot_series_color(m + 1), PLOT_CROSSES};
  }
  int rc = 0;
  if (ns) {
    char title[256] = "criteria (";
    for (size_t j = 0; j < nj; j++) {
      char b[96];
      snprintf(b, sizeof b, "%zu = %s%s", j + 1, cell(&t, 0, 3 + j), j + 1 < nj ? ", " : ")");
      strncat(title, b, sizeof title - strlen(title) - 1);
    }
    plot_chart ch = {title, "criterion", "ratio to the baseline", 0, 0, 0};
    snprintf(path, sizeof path, "%s/criteria", dir);
    rc = plot_chart_write(path, &ch, s, ns) ? 1 : 0;
  }
  free(mx2);
  free(pos);
  table_free(&t);
  return rc;
}

int suite_plot_dir(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/suite.csv", dir);
  table t;
  if (table_read(path, &t) || t.ncol < 5) {
    table_free(&t);
    return 0; /* not a suite folder */
  }
  int rc = plot_profile(dir, &t, "y", "displacement", "displacement");
  rc |= plot_profile(dir, &t, "a", "absolute_acceleration", "absolute acceleration");
  rc |= plot_profile(dir, &t, "drift", "drift", "drift ratio");
  rc |= plot_accuracy(dir, &t);
  rc |= plot_criteria(dir);
  table_free(&t);
  return rc;
}
